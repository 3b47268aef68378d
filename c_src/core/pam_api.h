/* The C API of the core shared library (libpamcore), read by Python's cffi. Plain
 * declarations only: cffi parses this file as it is, once the # lines are dropped. */
#ifndef PAM_API_H
#define PAM_API_H
#include <stddef.h>

/* A settable variable of the table: kind 0 Real, 1 Integer, 2 Boolean; causality 0
 * input, 1 parameter. */
typedef struct {
    const char *name;
    int vr;
    int kind;
    int causality;
    double start;
    double min;
    double max;
    int min_open; /* 1: the value must be strictly above min */
    const char *unit;
    const char *description;
} pam_var_info;

/* Every settable value of a configuration: the physics' parameters and the solver's
 * settings. Opaque: sized by pam_config_size, written through the table. */
struct pam_config;

int pam_var_count(void);
/* 0, or -1 if index is not a row of the table */
int pam_var_get(int index, pam_var_info *info);
int pam_var_find(const char *name);
int pam_out_count(void);
const char *pam_out_name(int index);

size_t pam_config_size(void);
void pam_config_defaults(struct pam_config *config);
/* 0 on success; otherwise writes a message naming the variable and value into msg. */
int pam_config_set(struct pam_config *config, int index, double value, char *msg, size_t msg_len);
/* every value within its bounds, and the combinations: 0, or -1 with a message */
int pam_config_check(const struct pam_config *config, char *msg, size_t msg_len);

/* Solver statistics, summed over all restarts. */
typedef struct {
    long steps;
    long rhs_evals;
    long err_test_fails;
    long nonlin_conv_fails;
    long jac_evals;
    long restarts;
} pam_stats;

/* The right-hand side and its analytic Jacobian (row-major, n x n) at (t, y), in the
 * law of the interval that starts at t, for a model started at t0 = 0. y0 receives the
 * initial state when not NULL. Returns the state count n, or -1 with a message. */
int pam_state_count(const struct pam_config *config);
int pam_linearise(const struct pam_config *config, double t, const double *y, double *y0,
                  double *ydot, double *jac, char *msg, size_t msg_len);

/* A run that can be continued: created at t0 in the initial state, then advanced
 * through grids of output times. Every t_out[i] is a solver stop, as a communication
 * point of the FMU is. out receives n_out rows of pam_out_count() values. Functions
 * return 0, or -1 with a message (for advance: the rows before the failure are filled
 * and *n_done says how many). */
typedef struct pam_run pam_run;
pam_run *pam_run_create(const struct pam_config *config, double rtol, double t0, char *msg,
                        size_t msg_len);
int pam_run_advance(pam_run *run, const double *t_out, int n_out, double *out, int *n_done,
                    char *msg, size_t msg_len);
double pam_run_time(const pam_run *run);
/* Sets input `index` (a row of the table whose causality is input) at the run's time, as
 * fmi2SetReal sets it between two communication points: checked against the table, read
 * by the model in place, and a changed value restarts the solver where it acts at once. */
int pam_run_set_input(pam_run *run, int index, double value, char *msg, size_t msg_len);
/* The run's state vector at its time (pam_state_count values), and the valve's opening
 * then (0..1) in *area if not NULL. */
int pam_run_state(const pam_run *run, double *y, double *area);
/* Puts the run at (t, y), the valve's supply passage open by area (0..1; it matters
 * only with switching times), and restarts the solver there, as a restored FMU state
 * does. t must be finite and not before the run's start; the PWM period and the
 * start-up rule follow t, and a period that starts at t latches the duty then. 0, or -1
 * with a message. */
int pam_run_set_state(pam_run *run, double t, const double *y, double area, char *msg,
                      size_t msg_len);
void pam_run_stats(const pam_run *run, pam_stats *stats);
/* Node pressures along the lines at the run's time: pipeline N_L + 1 values, bladder
 * N_0 + 1 (Model 2: 1, its p). */
int pam_run_profile(const pam_run *run, double *pipeline, double *bladder);
void pam_run_free(pam_run *run);

/* The whole run in one call: starts at t_out[0], whose row is the initial state. */
int pam_simulate(const struct pam_config *config, double rtol, const double *t_out, int n_out,
                 double *out, int *n_done, pam_stats *stats, char *msg, size_t msg_len);

/* The closed loop of pam.fmu, muscle.fmu and controller.fmu (pam_loop.c) in one
 * process, stepped as the project's co-simulation runners step the FMUs: a fixed step
 * h, every unit stepping from t_k = k*h with the values passed at t_k (Jacobi), then
 * pam.p2 -> muscle.p, muscle.x -> controller.x, controller.duty -> pam.duty. Units are
 * numbered PAM_LOOP_PAM, _MUSCLE, _CONTROLLER; their variables are their FMUs'. */
enum { PAM_LOOP_PAM, PAM_LOOP_MUSCLE, PAM_LOOP_CONTROLLER, PAM_LOOP_UNITS };
/* a trace row: t, then muscle.x, controller.duty, pam.p2, muscle.F, muscle.kappa,
 * muscle.v, as read at t after the step that ends there */
enum { PAM_LOOP_TRACE = 7 };
typedef struct pam_loop pam_loop;
/* the row of a unit's variable, or -1 */
int pam_loop_var_find(int unit, const char *name);
/* 0, or -1 if row is not a variable of the unit */
int pam_loop_var_get(int unit, int row, pam_var_info *info);
/* Sets values[i] on row rows[i] of unit units[i] over the defaults, checks every unit's
 * values, creates the units at t = 0 and passes the start values once. NULL with a
 * message naming the unit and the value on failure. */
pam_loop *pam_loop_create(int count, const int *units, const int *rows, const double *values,
                          double step, double rtol, char *msg, size_t msg_len);
/* `steps` steps; rows (NULL: none kept) receives a trace row after each. 0, or -1 with a
 * message and *n_done the steps made. A step that fails with some units past its start
 * leaves them at different times: every later advance is refused until a restore. */
int pam_loop_advance(pam_loop *loop, long steps, double *rows, long *n_done, char *msg,
                     size_t msg_len);
/* the trace row of the loop's current point; right after a restore, the outputs that
 * follow an input at once (muscle.F, a due controller.duty) are those of the inputs the
 * units hold, not of the saved point (the next step sets them from the passed values) */
void pam_loop_read(const pam_loop *loop, double *row);
/* Sets a unit's input that no other unit feeds (pam's p_supply) before the next step, as
 * a master sets an unconnected input: checked, and a changed value restarts the unit.
 * 0, or -1 with a message naming the unit and the value. */
int pam_loop_set_input(pam_loop *loop, int unit, int row, double value, char *msg, size_t msg_len);
/* The loop's state at its current point: [k, the three values passed (into pam.duty,
 * muscle.p, controller.x), then each unit's FMU-state primary data from offsets[unit]]
 * (pam: t, PWM period, latched duty, valve opening, state vector; muscle: t, x, v;
 * controller: t, last sample, its duty, error and integral). The size; offsets may be
 * NULL. */
int pam_loop_state_size(const pam_loop *loop, int *offsets);
void pam_loop_save(const pam_loop *loop, double *state);
/* every unit's restore checks, and each unit's time against the step index; 0, or -1
 * with a message naming the part refused and the loop as it was */
int pam_loop_restore(pam_loop *loop, const double *state, char *msg, size_t msg_len);
void pam_loop_free(pam_loop *loop);

#endif
