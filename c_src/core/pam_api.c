/* The core library's API (pam_api.h): the variable table, configurations, and runs of
 * the same model and solver as the FMU, stopped at every output time as an FMI master
 * stops the FMU at its communication points. */
#include "pam_api.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "pam_config.h"
#include "pam_vr.h"

int pam_var_count(void) { return PAM_NVARIABLES; }

int pam_var_get(int index, pam_var_info *info)
{
    if (index < 0 || index >= PAM_NVARIABLES || !info) return -1;
    const fmu_var *v = &PAM_VARIABLES[index];
    const pam_var_info copy = {v->name, (int)v->vr, v->kind,     v->causality, v->start,
                               v->min,  v->max,     v->min_open, v->unit,      v->description};
    *info = copy;
    return 0;
}

int pam_var_find(const char *name)
{
    for (int i = 0; name && i < PAM_NVARIABLES; ++i)
        if (strcmp(PAM_VARIABLES[i].name, name) == 0) return i;
    return -1;
}

int pam_out_count(void) { return PAM_NOUT; }

const char *pam_out_name(int index)
{
    return (index >= 0 && index < PAM_NOUT) ? PAM_OUTPUT_NAMES[index] : NULL;
}

size_t pam_config_size(void) { return sizeof(pam_config); }

void pam_config_defaults(pam_config *config) { fmu_table_defaults(&PAM_UNIT, config); }

int pam_config_set(pam_config *config, int index, double value, char *msg, size_t msg_len)
{
    return fmu_table_set(&PAM_UNIT, config, index, value, msg, msg_len);
}

int pam_config_check(const pam_config *config, char *msg, size_t msg_len)
{
    if (!config) {
        snprintf(msg, msg_len, "no configuration given");
        return -1;
    }
    return fmu_table_check(&PAM_UNIT, config, msg, msg_len);
}

struct pam_run {
    pam_config config; /* the run's own copy: the model reads it in place */
    pam_model model;
    cvode_solver *solver;
    char *msg; /* where the solver's first error goes during a call */
    size_t msg_len;
};

/* Keeps the first error of a call: it names the cause, later ones its consequences. */
static void keep_first_error(void *env, int level, const char *text)
{
    pam_run *run = (pam_run *)env;
    if (level == CVODE_SOLVER_LOG_ERROR && run->msg && run->msg_len && run->msg[0] == '\0')
        snprintf(run->msg, run->msg_len, "%s", text);
}

static void clear(char *msg, size_t msg_len)
{
    if (msg && msg_len) msg[0] = '\0';
}

pam_run *pam_run_create(const pam_config *config, double rtol, double t0, char *msg, size_t msg_len)
{
    clear(msg, msg_len);
    if (!(rtol > 0.0 && rtol < 1.0)) {
        snprintf(msg, msg_len, "rtol = %g is not accepted: it must be in (0, 1)", rtol);
        return NULL;
    }
    if (!isfinite(t0)) {
        snprintf(msg, msg_len, "t0 = %g is not accepted: it must be finite", t0);
        return NULL;
    }
    if (pam_config_check(config, msg, msg_len)) return NULL;
    pam_run *run = calloc(1, sizeof *run);
    if (!run) {
        snprintf(msg, msg_len, "out of memory");
        return NULL;
    }
    run->config = *config;
    run->msg = msg;
    run->msg_len = msg_len;
    double *y0 = pam_model_start(&run->model, &run->config.model, t0);
    const ode_system ode = pam_model_ode(&run->model);
    run->solver =
        y0 ? cvode_solver_create(&ode, y0, rtol, &run->config.solver, keep_first_error, run) : NULL;
    free(y0);
    run->msg = NULL;
    if (!run->solver) {
        if (!y0 && msg && msg_len && msg[0] == '\0') snprintf(msg, msg_len, "out of memory");
        free(run);
        return NULL;
    }
    return run;
}

int pam_run_advance(pam_run *run, const double *t_out, int n_out, double *out, int *n_done,
                    char *msg, size_t msg_len)
{
    clear(msg, msg_len);
    if (n_done) *n_done = 0;
    if (!run || !t_out || !out || n_out < 0) {
        snprintf(msg, msg_len, "pam_run_advance needs a run, output times and a buffer");
        return -1;
    }
    double t = cvode_solver_time(run->solver);
    for (int i = 0; i < n_out; ++i) {
        if (!isfinite(t_out[i]) || t_out[i] < t - ode_time_tol(t)) {
            snprintf(msg, msg_len,
                     "t_out[%d] = %.17g is not accepted: the times must be finite, increasing, and "
                     "not before the run's time %.17g",
                     i, t_out[i], t);
            return -1;
        }
        t = t_out[i];
    }
    run->msg = msg;
    run->msg_len = msg_len;
    int status = 0;
    for (int i = 0; i < n_out; ++i) {
        if (cvode_solver_advance(run->solver, t_out[i])) {
            if (msg && msg_len && msg[0] == '\0')
                snprintf(msg, msg_len, "the solver failed at t = %.17g",
                         cvode_solver_time(run->solver));
            status = -1;
            break;
        }
        pam_model_outputs(&run->model, cvode_solver_time(run->solver),
                          cvode_solver_state(run->solver), out + (size_t)i * PAM_NOUT);
        if (n_done) *n_done = i + 1;
    }
    run->msg = NULL;
    return status;
}

double pam_run_time(const pam_run *run) { return run ? cvode_solver_time(run->solver) : NAN; }

int pam_run_set_input(pam_run *run, int index, double value, char *msg, size_t msg_len)
{
    clear(msg, msg_len);
    if (!run) {
        snprintf(msg, msg_len, "pam_run_set_input needs a run");
        return -1;
    }
    if (index < 0 || index >= PAM_NVARIABLES || PAM_VARIABLES[index].causality != FMU_INPUT) {
        snprintf(msg, msg_len, "variable %d is not an input of the table", index);
        return -1;
    }
    const double before = fmu_table_get(&PAM_UNIT, &run->config, index);
    if (fmu_table_set(&PAM_UNIT, &run->config, index, value, msg, msg_len)) return -1;
    /* as the FMU's unit: the model reads the value in place, and CVODE restarts only if
     * the law of the interval in progress changed with it */
    if (before != value &&
        pam_model_input_acts_now(&run->model, PAM_VARIABLES[index].vr == VR_DUTY))
        cvode_solver_request_restart(run->solver);
    return 0;
}

int pam_run_state(const pam_run *run, double *y, double *area)
{
    if (!run || !y) return -1;
    const double t = cvode_solver_time(run->solver);
    const double *x = cvode_solver_state(run->solver);
    for (int i = 0; i < run->model.nstates; ++i) y[i] = x[i];
    if (area) *area = pam_pwm_area(&run->model.pwm, &run->config.model, t);
    return 0;
}

int pam_run_set_state(pam_run *run, double t, const double *y, double area, char *msg,
                      size_t msg_len)
{
    clear(msg, msg_len);
    if (!run || !y) {
        snprintf(msg, msg_len, "pam_run_set_state needs a run and a state");
        return -1;
    }
    if (!isfinite(t) || t < run->model.t0 - ode_time_tol(run->model.t0)) {
        snprintf(
            msg, msg_len,
            "t = %.17g is not accepted: it must be finite and not before the run's start %.17g", t,
            run->model.t0);
        return -1;
    }
    for (int i = 0; i < run->model.nstates; ++i) {
        if (!isfinite(y[i])) {
            snprintf(msg, msg_len, "y[%d] = %g is not finite", i, y[i]);
            return -1;
        }
    }
    if (!(area >= 0.0 && area <= 1.0)) {
        snprintf(msg, msg_len, "area = %g is not accepted: it must be in [0, 1]", area);
        return -1;
    }
    pam_pwm *w = &run->model.pwm;
    /* the period containing t, as an FMU state would hold it; the next interval latches
     * and decides the law from there */
    const double j = floor((t - w->t0) * run->config.model.n + ode_time_tol(t));
    w->period = run->config.model.waveform == PAM_WAVE_SQUARE ? (long long)fmax(j, 0.0) : 0;
    w->area_at =
        run->config.model.t_open > 0.0 || run->config.model.t_close > 0.0 ? area : w->area_at;
    w->area_t = t;
    w->area_rate = 0.0;
    run->msg = msg;
    run->msg_len = msg_len;
    const int status = cvode_solver_restore(run->solver, t, y);
    run->msg = NULL;
    return status;
}

void pam_run_stats(const pam_run *run, pam_stats *stats)
{
    if (!run || !stats) return;
    cvode_solver_stats st;
    cvode_solver_stats_get(run->solver, &st);
    const pam_stats copy = {st.steps,     st.rhs_evals, st.err_test_fails, st.nonlin_conv_fails,
                            st.jac_evals, st.restarts};
    *stats = copy;
}

int pam_run_profile(const pam_run *run, double *pipeline, double *bladder)
{
    if (!run || !pipeline || !bladder) return -1;
    pam_model_profile(&run->model, cvode_solver_state(run->solver), pipeline, bladder);
    return 0;
}

void pam_run_free(pam_run *run)
{
    if (!run) return;
    cvode_solver_free(run->solver);
    free(run);
}

typedef struct {
    double *J;
    int n;
} dense_target;

static void add_dense(void *ctx, int i, int j, double value)
{
    dense_target *d = (dense_target *)ctx;
    d->J[i * d->n + j] += value;
}

int pam_state_count(const pam_config *config)
{
    return config ? pam_model_nstates(&config->model) : -1;
}

/* A valve with switching times remembers: its opening at t depends on every edge
 * since the start, so the model goes through them all (the edges alone, not the ODE).
 * An instant valve's law follows from t itself. */
static int replay_valve(pam_model *m, double t, char *msg, size_t msg_len)
{
    const pam_params *p = m->par;
    if (p->waveform != PAM_WAVE_SQUARE || (p->t_open <= 0.0 && p->t_close <= 0.0)) return 0;
    if (!((t - m->t0) * p->n < 1e6)) {
        snprintf(msg, msg_len,
                 "t = %.17g is more than a million PWM periods from the start: too far to replay "
                 "the switching valve",
                 t);
        return -1;
    }
    const double tol = ode_time_tol(t);
    for (double te = pam_model_next_event(m, m->t0); te < t - tol; te = pam_model_next_event(m, te))
        pam_model_enter_interval(m, te);
    return 0;
}

int pam_linearise(const pam_config *config, double t, const double *y, double *y0, double *ydot,
                  double *jac, char *msg, size_t msg_len)
{
    pam_model model;
    clear(msg, msg_len);
    if (pam_config_check(config, msg, msg_len)) return -1;
    double *start = pam_model_start(&model, &config->model, 0.0);
    if (!start) {
        snprintf(msg, msg_len, "out of memory");
        return -1;
    }
    if (replay_valve(&model, t, msg, msg_len)) {
        free(start);
        return -1;
    }
    pam_model_enter_interval(&model, t);
    const int n = model.nstates;
    if (y0)
        for (int i = 0; i < n; ++i) y0[i] = start[i];
    free(start);
    if (!y) return n;
    if (ydot && pam_model_rhs(&model, t, y, ydot)) {
        snprintf(msg, msg_len, "the state is not physical (a pressure or mass <= 0)");
        return -1;
    }
    if (jac) {
        dense_target target = {jac, n};
        for (int i = 0; i < n * n; ++i) jac[i] = 0.0;
        pam_model_jacobian(&model, t, y, add_dense, &target);
    }
    return n;
}

int pam_simulate(const pam_config *config, double rtol, const double *t_out, int n_out, double *out,
                 int *n_done, pam_stats *stats, char *msg, size_t msg_len)
{
    if (n_done) *n_done = 0;
    if (!t_out || n_out < 1) {
        snprintf(msg, msg_len, "pam_simulate needs at least one output time");
        return -1;
    }
    pam_run *run = pam_run_create(config, rtol, t_out[0], msg, msg_len);
    if (!run) return -1;
    const int status = pam_run_advance(run, t_out, n_out, out, n_done, msg, msg_len);
    if (stats) pam_run_stats(run, stats);
    pam_run_free(run);
    return status;
}
