/* muscle.fmu's simulation unit for the FMI glue: the muscle and its load, integrated by
 * the CVODE wrapper of cvode_solver.c, with the FMU state as primary data only. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "cvode_solver.h"
#include "muscle_config.h"
#include "muscle_vr.h"

typedef char outputs_fit[MUSCLE_NOUT <= FMU_MAX_OUTPUTS ? 1 : -1];

/* The solver's message levels are the glue's. */
typedef char log_levels_agree[((int)CVODE_SOLVER_LOG_ERROR == (int)FMU_LOG_ERROR &&
                               (int)CVODE_SOLVER_LOG_WARNING == (int)FMU_LOG_WARNING &&
                               (int)CVODE_SOLVER_LOG_EVENT == (int)FMU_LOG_EVENT)
                                  ? 1
                                  : -1];

/* Two states and a smooth law: BDF with Newton iteration and the analytic Jacobian, which
 * the stops' stiffness calls for. */
static const cvode_solver_settings SETTINGS = {CVODE_SOLVER_BDF, 5};

typedef struct {
    muscle_model model;
    cvode_solver *solver;
} muscle_unit;

/* A state's primary data: the solver's time and the state vector. Nothing is latched:
 * the input p is part of the configuration, which the glue stores. */
enum { STATE_T, STATE_Y, STATE_SIZE = STATE_Y + MUSCLE_NSTATES };

static int check(const void *config, char *msg, size_t msg_len)
{
    return muscle_params_check(&((const muscle_config *)config)->par, msg, msg_len);
}

static void *create(const void *config, double t0, double rtol, fmu_log log, void *env)
{
    muscle_unit *u = calloc(1, sizeof *u);
    double y0[MUSCLE_NSTATES];
    if (!u) {
        if (log) log(env, FMU_LOG_ERROR, "out of memory creating the model");
        return NULL;
    }
    muscle_model_init(&u->model, &((const muscle_config *)config)->par, t0, y0);
    const ode_system ode = muscle_model_ode(&u->model);
    u->solver = cvode_solver_create(&ode, y0, rtol, &SETTINGS, log, env);
    if (!u->solver) {
        free(u);
        return NULL;
    }
    return u;
}

static void destroy(void *unit)
{
    muscle_unit *u = unit;
    if (!u) return;
    cvode_solver_free(u->solver);
    free(u);
}

static int advance(void *unit, double t_end)
{
    return cvode_solver_advance(((muscle_unit *)unit)->solver, t_end);
}

static double time_of(const void *unit)
{
    return cvode_solver_time(((const muscle_unit *)unit)->solver);
}

static void read_outputs(const void *unit, double *out)
{
    const muscle_unit *u = unit;
    muscle_model_outputs(&u->model, cvode_solver_state(u->solver), out);
}

static void start_outputs(const void *config, double t0, double *out)
{
    muscle_model start;
    double y0[MUSCLE_NSTATES];
    muscle_model_init(&start, &((const muscle_config *)config)->par, t0, y0);
    muscle_model_outputs(&start, y0, out);
}

static void input_changed(void *unit, int var)
{
    /* the one input, p, is held over a step: a new value is a jump of the law */
    (void)var;
    cvode_solver_request_restart(((muscle_unit *)unit)->solver);
}

static int state_size(const void *config)
{
    (void)config;
    return STATE_SIZE;
}

static void save(const void *unit, double *state)
{
    const muscle_unit *u = unit;
    const double *y = cvode_solver_state(u->solver);
    state[STATE_T] = cvode_solver_time(u->solver);
    for (int i = 0; i < MUSCLE_NSTATES; ++i) state[STATE_Y + i] = y[i];
}

static int restore(void *unit, const double *state, char *msg, size_t msg_len)
{
    muscle_unit *u = unit;
    const double t = state[STATE_T], t0 = u->model.t0;
    if (!isfinite(t) || !(t >= t0 - ode_time_tol(t0))) {
        snprintf(msg, msg_len, "its time %.17g is not finite or before the start %.17g", t, t0);
        return -1;
    }
    if (muscle_model_check_state(&u->model, state + STATE_Y, msg, msg_len)) return -1;
    if (cvode_solver_restore(u->solver, t, state + STATE_Y)) {
        snprintf(msg, msg_len, "the solver could not be restarted at t = %.17g", t);
        return -1;
    }
    return 0;
}

static void describe(const void *unit, char *text, size_t len)
{
    cvode_solver_describe(((const muscle_unit *)unit)->solver, text, len);
}

const fmu_unit_class MUSCLE_UNIT = {MUSCLE_GUID,
                                    MUSCLE_VARIABLES,
                                    MUSCLE_NVARIABLES,
                                    MUSCLE_OUTPUT_NAMES,
                                    MUSCLE_NOUT,
                                    MUSCLE_VR_X,
                                    sizeof(muscle_config),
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
