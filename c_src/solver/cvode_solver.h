/* CVODE around a system of ODEs (ode_system.h): create, restart, and advance to a time
 * while stopping exactly at every discontinuity of the system (docs/model.md, section
 * 8). The method and its counters belong here, not to the physics. Messages go to a
 * callback; nothing is written to stderr. */
#ifndef CVODE_SOLVER_H
#define CVODE_SOLVER_H

#include <stddef.h>

#include "ode_system.h"

enum { CVODE_SOLVER_BDF = 1, CVODE_SOLVER_ADAMS = 2 };

/* CVODE's method: BDF with Newton iteration and the analytic Jacobian, or Adams with
 * fixed-point iteration; and its maximum order (BDF at most 5, Adams at most 12). */
typedef struct {
    int method, max_order;
} cvode_solver_settings;

/* 0, or -1 with a message naming the settings that do not go together. */
int cvode_solver_check(const cvode_solver_settings *settings, char *msg, size_t msg_len);

/* CVODE's counters, summed over every restart. */
typedef struct {
    long steps, rhs_evals, err_test_fails, nonlin_conv_fails, jac_evals, restarts;
} cvode_solver_stats;

/* What a solver message reports. */
enum { CVODE_SOLVER_LOG_ERROR, CVODE_SOLVER_LOG_WARNING, CVODE_SOLVER_LOG_EVENT };
typedef void (*cvode_solver_log)(void *env, int level, const char *message);

typedef struct cvode_solver cvode_solver;

/* Starts at the system's t0 from y0. rtol is CVODE's relative tolerance; the absolute
 * tolerances are rtol times each state's nominal. The system's ctx must outlive the
 * solver. NULL on failure (logged). */
cvode_solver *cvode_solver_create(const ode_system *ode, const double *y0, double rtol,
                                  const cvode_solver_settings *settings, cvode_solver_log log,
                                  void *env);
void cvode_solver_free(cvode_solver *s);

/* The right-hand side changed at the current time (an input was set): the next
 * advance restarts CVODE there. */
void cvode_solver_request_restart(cvode_solver *s);

/* Puts the solver at (t, y), physical units, and restarts it there: after a restore
 * of an FMU state, CVODE's history belongs to another trajectory. 0 or -1 (logged). */
int cvode_solver_restore(cvode_solver *s, double t, const double *y);

/* Integrates to t_end. 0 on success, -1 on failure (logged); time and state then hold
 * the last point CVODE reached. */
int cvode_solver_advance(cvode_solver *s, double t_end);

double cvode_solver_time(const cvode_solver *s);
const double *cvode_solver_state(const cvode_solver *s);
void cvode_solver_stats_get(const cvode_solver *s, cvode_solver_stats *stats);
/* The counters a log reports, as one line of text: steps, right-hand sides, error-test
 * failures and restarts. */
void cvode_solver_describe(const cvode_solver *s, char *text, size_t len);

#endif
