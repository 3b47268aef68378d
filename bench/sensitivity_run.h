/* pam's model integrated by CVODES with the forward sensitivities of its state to some of
 * its parameters, for the benchmark's comparison with the fit's finite differences
 * (bench/sensitivities.c runs it). The run follows the core's own (c_src/solver): the
 * same scaled variables and tolerances, a solver stop at every output time and every
 * discontinuity, a restart where the law changes. */
#ifndef SENSITIVITY_RUN_H
#define SENSITIVITY_RUN_H

#include <stddef.h>

#include "pam_config.h"

/* How CVODES corrects the sensitivities: not at all (the state alone), with the state
 * in one Newton iteration, or after it; each in CVODES's error test. SENS_UNCHECKED is
 * the staggered corrector with the sensitivities left out of the error test: not a
 * method to use, the measure of what that control costs. */
enum { SENS_NONE, SENS_SIMULTANEOUS, SENS_STAGGERED, SENS_UNCHECKED };

enum { SENS_MAX_FREE = 8 };

typedef struct {
    long steps, rhs_evals, sens_rhs_evals, err_test_fails, restarts;
} sens_stats;

typedef struct sens_run sens_run;

/* A run at t = 0 of the configuration with the sensitivities to the table rows
 * free_rows[0..nfree), real parameters whose values in the configuration are value[i]
 * (none 0), under the corrector `ism` (SENS_NONE: the state alone). NULL with a message
 * on failure. */
sens_run *sens_run_create(const pam_config *config, const int *free_rows, const double *value,
                          int nfree, int ism, double rtol, char *msg, size_t msg_len);
void sens_run_free(sens_run *r);

/* Integrates to t_end: 0, or -1 with a message. */
int sens_run_advance(sens_run *r, double t_end, char *msg, size_t msg_len);
double sens_run_time(const sens_run *r);

/* Sets input `index` (a row of the table) at the run's time, in every copy of the
 * model, as the core sets it: 0, or -1 with a message. */
int sens_run_set_input(sens_run *r, int index, double value, char *msg, size_t msg_len);

/* p2 at the run's time and its derivative with respect to each free parameter:
 * 1 + nfree values. */
void sens_run_p2(sens_run *r, double *row);

void sens_run_stats(const sens_run *r, sens_stats *stats);

#endif
