/* controller.fmu's simulation unit for the FMI glue: the sampled position law, which
 * has no ODE; a step takes the samples that fall in it. The FMU state is the law's
 * primary data. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "controller_config.h"
#include "controller_vr.h"

typedef char outputs_fit[CONTROLLER_NOUT <= FMU_MAX_OUTPUTS ? 1 : -1];

/* Samples one step may take: a bound on its work (milliseconds), as cvode_solver bounds
 * CVODE's, so that an absurd step fails with a message instead of hanging. At 40 Hz it
 * is a step of about seven hours. */
static const long long MAX_SAMPLES_PER_STEP = 1000000;

typedef struct {
    const controller_params *par; /* the caller's block, read in place: x changes */
    controller_state law;
    double t;
    fmu_log log;
    void *env;
} controller_unit;

/* A state's primary data: the time, the last sample's index, the duty it set, the error
 * it sampled and the integral after it. */
enum { STATE_T, STATE_LAST, STATE_DUTY, STATE_ERROR, STATE_INTEGRAL, STATE_SIZE };

/* Every combination of values within their bounds is a law. */
static int check(const void *config, char *msg, size_t msg_len)
{
    (void)config, (void)msg, (void)msg_len;
    return 0;
}

static void *create(const void *config, double t0, double rtol, fmu_log log, void *env)
{
    controller_unit *u = calloc(1, sizeof *u);
    (void)rtol; /* nothing is integrated */
    if (!u) {
        if (log) log(env, FMU_LOG_ERROR, "out of memory creating the controller");
        return NULL;
    }
    u->par = &((const controller_config *)config)->par;
    controller_start(&u->law, t0);
    u->t = t0;
    u->log = log;
    u->env = env;
    return u;
}

static void destroy(void *unit) { free(unit); }

static int advance(void *unit, double t_end)
{
    controller_unit *u = unit;
    const long long due = controller_pending(&u->law, u->par, t_end) - 1;
    if (due - u->law.last > MAX_SAMPLES_PER_STEP) {
        char line[200];
        snprintf(line, sizeof line,
                 "the step to t = %.17g spans %lld PWM periods, more than the %lld one step may "
                 "sample: split the step",
                 t_end, due - u->law.last, MAX_SAMPLES_PER_STEP);
        if (u->log) u->log(u->env, FMU_LOG_ERROR, line);
        return -1;
    }
    /* the input is held over the step: each sample in it reads the value set at its start */
    while (u->law.last < due) controller_sample(&u->law, u->par);
    u->t = t_end;
    return 0;
}

static double time_of(const void *unit) { return ((const controller_unit *)unit)->t; }

static void outputs_of(const controller_state *law, double *out)
{
    out[CONTROLLER_OUT_DUTY] = law->duty;
    out[CONTROLLER_OUT_E] = law->error;
    out[CONTROLLER_OUT_INTEGRAL] = law->integral;
}

static void read_outputs(const void *unit, double *out)
{
    const controller_unit *u = unit;
    const controller_state now = controller_in_force(&u->law, u->par, u->t);
    outputs_of(&now, out);
}

static void start_outputs(const void *config, double t0, double *out)
{
    const controller_params *par = &((const controller_config *)config)->par;
    controller_state start;
    controller_start(&start, t0);
    const controller_state now = controller_in_force(&start, par, t0);
    outputs_of(&now, out);
}

/* The input is read where it lives when a sample is taken or shown. */
static void input_changed(void *unit, int var) { (void)unit, (void)var; }

static int state_size(const void *config)
{
    (void)config;
    return STATE_SIZE;
}

static void save(const void *unit, double *state)
{
    const controller_unit *u = unit;
    state[STATE_T] = u->t;
    state[STATE_LAST] = (double)u->law.last;
    state[STATE_DUTY] = u->law.duty;
    state[STATE_ERROR] = u->law.error;
    state[STATE_INTEGRAL] = u->law.integral;
}

static int restore(void *unit, const double *state, char *msg, size_t msg_len)
{
    controller_unit *u = unit;
    const double t = state[STATE_T], t0 = u->law.t0;
    if (!isfinite(t) || !(t >= t0 - controller_time_tol(t0))) {
        snprintf(msg, msg_len, "its time %.17g is not finite or before the start %.17g", t, t0);
        return -1;
    }
    controller_state law = u->law;
    if (controller_index_of(state[STATE_LAST], &law.last)) {
        snprintf(msg, msg_len, "its sample index %.17g is not a whole number in range",
                 state[STATE_LAST]);
        return -1;
    }
    law.duty = state[STATE_DUTY];
    law.error = state[STATE_ERROR];
    law.integral = state[STATE_INTEGRAL];
    if (controller_check(&law, u->par, t, msg, msg_len)) return -1;
    u->law = law;
    u->t = t;
    return 0;
}

static void describe(const void *unit, char *text, size_t len)
{
    const controller_unit *u = unit;
    snprintf(text, len, "%lld samples, duty %.17g", u->law.last + 1, u->law.duty);
}

const fmu_unit_class CONTROLLER_UNIT = {CONTROLLER_GUID,
                                        CONTROLLER_VARIABLES,
                                        CONTROLLER_NVARIABLES,
                                        CONTROLLER_OUTPUT_NAMES,
                                        CONTROLLER_NOUT,
                                        CONTROLLER_VR_DUTY,
                                        sizeof(controller_config),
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
