/* pam.fmu's simulation unit for the FMI glue: the model and its CVODE solver, with the
 * FMU state as primary data only. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "pam_config.h"
#include "pam_vr.h"

typedef char outputs_fit[PAM_NOUT <= FMU_MAX_OUTPUTS ? 1 : -1];

/* The solver's message levels are the glue's. */
typedef char log_levels_agree[((int)CVODE_SOLVER_LOG_ERROR == (int)FMU_LOG_ERROR &&
                               (int)CVODE_SOLVER_LOG_WARNING == (int)FMU_LOG_WARNING &&
                               (int)CVODE_SOLVER_LOG_EVENT == (int)FMU_LOG_EVENT)
                                  ? 1
                                  : -1];

typedef struct {
    const pam_config *cfg;
    pam_model model;
    cvode_solver *solver;
} pam_unit;

/* A state's primary data: the solver's time, the PWM's period and latched duty, the
 * valve's opening then, and the state vector. Everything else is rebuilt from the
 * configuration. */
enum { STATE_T, STATE_PERIOD, STATE_DUTY, STATE_AREA, STATE_Y };

static int check(const void *config, char *msg, size_t msg_len)
{
    const pam_config *cfg = config;
    if (pam_params_check(&cfg->model, msg, msg_len)) return -1;
    return cvode_solver_check(&cfg->solver, msg, msg_len);
}

static void *create(const void *config, double t0, double rtol, fmu_log log, void *env)
{
    pam_unit *u = calloc(1, sizeof *u);
    double *y0 = u ? pam_model_start(&u->model, &((const pam_config *)config)->model, t0) : NULL;
    if (!y0) {
        free(u);
        if (log) log(env, FMU_LOG_ERROR, "out of memory creating the model");
        return NULL;
    }
    u->cfg = config;
    const ode_system ode = pam_model_ode(&u->model);
    u->solver = cvode_solver_create(&ode, y0, rtol, &u->cfg->solver, log, env);
    free(y0);
    if (!u->solver) {
        free(u);
        return NULL;
    }
    return u;
}

static void destroy(void *unit)
{
    pam_unit *u = unit;
    if (!u) return;
    cvode_solver_free(u->solver);
    free(u);
}

static int advance(void *unit, double t_end)
{
    return cvode_solver_advance(((pam_unit *)unit)->solver, t_end);
}

static double time_of(const void *unit)
{
    return cvode_solver_time(((const pam_unit *)unit)->solver);
}

static void read_outputs(const void *unit, double *out)
{
    const pam_unit *u = unit;
    pam_model_outputs(&u->model, cvode_solver_time(u->solver), cvode_solver_state(u->solver), out);
}

static void start_outputs(const void *config, double t0, double *out)
{
    const pam_config *cfg = config;
    pam_model start;
    double *y0 = pam_model_start(&start, &cfg->model, t0);
    if (!y0) { /* out of memory: nothing to show but that the values are unknown */
        for (int i = 0; i < PAM_NOUT; ++i) out[i] = NAN;
        return;
    }
    pam_model_outputs(&start, t0, y0, out);
    free(y0);
}

static void input_changed(void *unit, int var)
{
    pam_unit *u = unit;
    /* the model reads the new value in place; the solver restarts only if the law of
     * the interval in progress changed */
    if (pam_model_input_acts_now(&u->model, PAM_VARIABLES[var].vr == VR_DUTY))
        cvode_solver_request_restart(u->solver);
}

static int state_size(const void *config)
{
    return STATE_Y + pam_model_nstates(&((const pam_config *)config)->model);
}

static void save(const void *unit, double *state)
{
    const pam_unit *u = unit;
    state[STATE_T] = cvode_solver_time(u->solver);
    state[STATE_PERIOD] = (double)u->model.pwm.period;
    state[STATE_DUTY] = u->model.pwm.duty_latched;
    state[STATE_AREA] = pam_pwm_area(&u->model.pwm, u->model.par, state[STATE_T]);
    memcpy(state + STATE_Y, cvode_solver_state(u->solver),
           (size_t)u->model.nstates * sizeof *state);
}

static int restore(void *unit, const double *state, char *msg, size_t msg_len)
{
    pam_unit *u = unit;
    const double t = state[STATE_T], period = state[STATE_PERIOD];
    if (!isfinite(t) || !(t >= u->model.t0 - ode_time_tol(u->model.t0))) {
        snprintf(msg, msg_len, "its time %.17g is not finite or before the start %.17g", t,
                 u->model.t0);
        return -1;
    }
    if (!(fabs(period) < 4e18) || period != floor(period)) {
        snprintf(msg, msg_len, "its PWM period %.17g is not a whole number in range", period);
        return -1;
    }
    for (int i = 0; i < u->model.nstates; ++i) {
        if (!isfinite(state[STATE_Y + i])) {
            snprintf(msg, msg_len, "its state value %d is not finite", i);
            return -1;
        }
    }
    pam_pwm pwm = u->model.pwm;
    pwm.period = (long long)period;
    pwm.duty_latched = state[STATE_DUTY];
    /* the ramp resumes from this opening when the next interval starts */
    pwm.area_at = state[STATE_AREA];
    pwm.area_t = t;
    pwm.area_rate = 0.0;
    if (pam_pwm_check(&pwm, u->model.par, t, msg, msg_len)) return -1;
    u->model.pwm = pwm;
    if (cvode_solver_restore(u->solver, t, state + STATE_Y)) {
        snprintf(msg, msg_len, "the solver could not be restarted at t = %.17g", t);
        return -1;
    }
    return 0;
}

static void describe(const void *unit, char *text, size_t len)
{
    cvode_solver_describe(((const pam_unit *)unit)->solver, text, len);
}

const pam_model *pam_unit_model(const void *unit) { return &((const pam_unit *)unit)->model; }

const double *pam_unit_state(const void *unit)
{
    return cvode_solver_state(((const pam_unit *)unit)->solver);
}

const fmu_unit_class PAM_UNIT = {PAM_GUID,
                                 PAM_VARIABLES,
                                 PAM_NVARIABLES,
                                 PAM_OUTPUT_NAMES,
                                 PAM_NOUT,
                                 VR_P2,
                                 sizeof(pam_config),
                                 check,
                                 create,
                                 destroy,
                                 advance,
                                 time_of,
                                 read_outputs,
                                 start_outputs,
                                 input_changed,
                                 state_size,
                                 save,
                                 restore,
                                 describe};
