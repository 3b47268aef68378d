/* The CVODE wrapper of cvode_solver.h: CVODE in scaled variables, with the dense or
 * banded Newton solver (BDF) or fixed-point iteration (Adams), stopped and restarted
 * at every discontinuity the system announces. The only file that sees SUNDIALS. */
#include "cvode_solver.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_band.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_band.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

/* Steps one cvode_solver_advance may take, whatever the number of discontinuities on
 * the way: a bound on the work of one communication step (a few seconds of CPU), so
 * that an impossible problem or an absurd step fails instead of hanging. The fuzzing
 * build lowers it: under its sanitizers a step costs 20 to 50 times more, and the
 * fuzzer counts an input that runs over 60 s as a hang. */
#ifndef PAM_MAX_STEPS_PER_ADVANCE
#define PAM_MAX_STEPS_PER_ADVANCE 2000000
#endif
static const long MAX_STEPS_PER_ADVANCE = PAM_MAX_STEPS_PER_ADVANCE;

/* Above this many states a banded system (segmented lines) takes CVODE's band solver.
 * Measured faster than dense at every segmented size, from 11 states up
 * (docs/performance.md). A build may move the threshold to compare the two. */
#ifndef PAM_BAND_MIN_STATES
#define PAM_BAND_MIN_STATES 0
#endif
static const int BAND_MIN_STATES = PAM_BAND_MIN_STATES;

struct cvode_solver {
    ode_system ode;
    SUNContext ctx;
    N_Vector y, abstol;
    SUNMatrix jac;
    SUNLinearSolver ls;
    SUNNonlinearSolver nls; /* Adams: fixed-point iteration, no Jacobian */
    int banded;
    void *cvode;
    double t;
    int nstates;
    int restart_pending;
    long restarts;
    cvode_solver_stats before_restart; /* CVodeReInit zeroes CVODE's counters */
    cvode_solver_log log;
    void *env;
    /* CVODE integrates y/nominal: masses (1e-4 kg) and pressures (1e5 Pa) in one
     * unscaled dense LU would mix nine orders of magnitude, and its round-off alone
     * breaks the mass invariants of section 5 at 1e-9. */
    double *nominal;
    double *y_phys;    /* the state in physical units, as the caller reads it */
    double *scratch_y; /* the right-hand side's and Jacobian's physical state */
    double *scratch_ydot;
};

static void log_message(cvode_solver *s, int level, const char *msg)
{
    if (s->log) s->log(s->env, level, msg);
}

static void error_handler(int code, const char *module, const char *function, char *msg, void *data)
{
    char line[512];
    snprintf(line, sizeof line, "%s %s (flag %d): %s", module, function, code, msg);
    log_message((cvode_solver *)data,
                code == CV_WARNING ? CVODE_SOLVER_LOG_WARNING : CVODE_SOLVER_LOG_ERROR, line);
}

static void to_physical(const cvode_solver *s, const double *scaled, double *phys)
{
    for (int i = 0; i < s->nstates; ++i) phys[i] = scaled[i] * s->nominal[i];
}

static int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void *data)
{
    cvode_solver *s = (cvode_solver *)data;
    double *out = N_VGetArrayPointer(ydot);
    to_physical(s, N_VGetArrayPointer(y), s->scratch_y);
    const int flag = s->ode.rhs(s->ode.ctx, t, s->scratch_y, s->scratch_ydot);
    for (int i = 0; i < s->nstates; ++i) out[i] = s->scratch_ydot[i] / s->nominal[i];
    return flag;
}

typedef struct {
    SUNMatrix J;
    const double *nominal;
    int banded;
} scaled_matrix;

static void add_scaled(void *ctx, int i, int j, double value)
{
    scaled_matrix *m = (scaled_matrix *)ctx;
    const double v = value * m->nominal[j] / m->nominal[i];
    if (m->banded)
        SM_ELEMENT_B(m->J, i, j) += v;
    else
        SM_ELEMENT_D(m->J, i, j) += v;
}

/* The model's Jacobian in CVODE's scaled variables: J_ij * nominal_j / nominal_i. */
static int jacobian(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J, void *data, N_Vector tmp1,
                    N_Vector tmp2, N_Vector tmp3)
{
    cvode_solver *s = (cvode_solver *)data;
    scaled_matrix target = {J, s->nominal, s->banded};
    (void)fy, (void)tmp1, (void)tmp2, (void)tmp3;
    to_physical(s, N_VGetArrayPointer(y), s->scratch_y);
    SUNMatZero(J);
    s->ode.jacobian(s->ode.ctx, t, s->scratch_y, add_scaled, &target);
    return 0;
}

static int failed(cvode_solver *s, const char *what, int flag)
{
    char line[160];
    snprintf(line, sizeof line, "CVODE failed in %s (flag %d)", what, flag);
    log_message(s, CVODE_SOLVER_LOG_ERROR, line);
    return -1;
}

int cvode_solver_check(const cvode_solver_settings *settings, char *msg, size_t msg_len)
{
    const int top = settings->method == CVODE_SOLVER_BDF ? 5 : 12;
    if (settings->max_order > top) {
        snprintf(msg, msg_len, "max_order = %d is not accepted with solver = %d: it must be <= %d",
                 settings->max_order, settings->method, top);
        return -1;
    }
    return 0;
}

static int configure(cvode_solver *s, const double *y0, double rtol,
                     const cvode_solver_settings *settings)
{
    int flag;
    s->ode.nominals(s->ode.ctx, y0, s->nominal);
    for (int i = 0; i < s->nstates; ++i) {
        /* atol = rtol*nominal in physical units is rtol in scaled ones */
        NV_Ith_S(s->y, i) = y0[i] / s->nominal[i];
        NV_Ith_S(s->abstol, i) = rtol;
        s->y_phys[i] = y0[i];
    }
    const int adams = settings->method == CVODE_SOLVER_ADAMS;
    s->cvode = CVodeCreate(adams ? CV_ADAMS : CV_BDF, s->ctx);
    if (!s->cvode) return failed(s, "CVodeCreate", 0);
    /* first, so that nothing CVODE reports can reach stderr */
    if ((flag = CVodeSetErrHandlerFn(s->cvode, error_handler, s)))
        return failed(s, "CVodeSetErrHandlerFn", flag);
    if ((flag = CVodeInit(s->cvode, rhs, s->ode.t0, s->y))) return failed(s, "CVodeInit", flag);
    if ((flag = CVodeSetUserData(s->cvode, s))) return failed(s, "CVodeSetUserData", flag);
    if ((flag = CVodeSVtolerances(s->cvode, rtol, s->abstol)))
        return failed(s, "CVodeSVtolerances", flag);
    if ((flag = CVodeSetMaxOrd(s->cvode, settings->max_order)))
        return failed(s, "CVodeSetMaxOrd", flag);
    if (adams) {
        if ((flag = CVodeSetNonlinearSolver(s->cvode, s->nls)))
            return failed(s, "CVodeSetNonlinearSolver", flag);
    } else {
        if ((flag = CVodeSetLinearSolver(s->cvode, s->ls, s->jac)))
            return failed(s, "CVodeSetLinearSolver", flag);
        if ((flag = CVodeSetJacFn(s->cvode, jacobian))) return failed(s, "CVodeSetJacFn", flag);
    }
    if ((flag = CVodeSetMaxNumSteps(s->cvode, MAX_STEPS_PER_ADVANCE)))
        return failed(s, "CVodeSetMaxNumSteps", flag);
    return 0;
}

cvode_solver *cvode_solver_create(const ode_system *ode, const double *y0, double rtol,
                                  const cvode_solver_settings *settings, cvode_solver_log log,
                                  void *env)
{
    cvode_solver *s = calloc(1, sizeof *s);
    if (!s) {
        if (log) log(env, CVODE_SOLVER_LOG_ERROR, "out of memory creating the solver");
        return NULL;
    }
    s->ode = *ode;
    s->log = log;
    s->env = env;
    s->t = ode->t0;
    s->nstates = ode->n;
    if (SUNContext_Create(NULL, &s->ctx)) {
        log_message(s, CVODE_SOLVER_LOG_ERROR, "SUNContext_Create failed");
        free(s);
        return NULL;
    }
    const int n = s->nstates;
    s->nominal = malloc(4 * (size_t)n * sizeof(double));
    s->y_phys = s->nominal + n;
    s->scratch_y = s->nominal + 2 * n;
    s->scratch_ydot = s->nominal + 3 * n;
    s->y = N_VNew_Serial(n, s->ctx);
    s->abstol = N_VNew_Serial(n, s->ctx);
    int ready = s->nominal && s->y && s->abstol;
    if (ready && settings->method == CVODE_SOLVER_ADAMS) {
        s->nls = SUNNonlinSol_FixedPoint(s->y, 0, s->ctx);
        ready = s->nls != NULL;
    } else if (ready) {
        const int width = ode->bandwidth;
        s->banded = width > 0 && n > BAND_MIN_STATES;
        s->jac = s->banded ? SUNBandMatrix(n, width, width, s->ctx) : SUNDenseMatrix(n, n, s->ctx);
        s->ls = !s->jac     ? NULL
                : s->banded ? SUNLinSol_Band(s->y, s->jac, s->ctx)
                            : SUNLinSol_Dense(s->y, s->jac, s->ctx);
        ready = s->ls != NULL;
    }
    if (!ready) {
        log_message(s, CVODE_SOLVER_LOG_ERROR, "out of memory creating the solver's vectors");
        cvode_solver_free(s);
        return NULL;
    }
    if (configure(s, y0, rtol, settings)) {
        cvode_solver_free(s);
        return NULL;
    }
    return s;
}

void cvode_solver_free(cvode_solver *s)
{
    if (!s) return;
    if (s->cvode) CVodeFree(&s->cvode);
    if (s->nls) SUNNonlinSolFree(s->nls);
    if (s->ls) SUNLinSolFree(s->ls);
    if (s->jac) SUNMatDestroy(s->jac);
    if (s->abstol) N_VDestroy(s->abstol);
    if (s->y) N_VDestroy(s->y);
    if (s->ctx) SUNContext_Free(&s->ctx);
    free(s->nominal);
    free(s);
}

void cvode_solver_request_restart(cvode_solver *s) { s->restart_pending = 1; }

/* A counter CVODE cannot give reads 0. */
static long counter(int (*get)(void *, long *), void *cvode)
{
    long v = 0;
    return get(cvode, &v) == CV_SUCCESS ? v : 0;
}

static void read_counters(const cvode_solver *s, cvode_solver_stats *c)
{
    c->steps = counter(CVodeGetNumSteps, s->cvode);
    c->rhs_evals = counter(CVodeGetNumRhsEvals, s->cvode);
    c->err_test_fails = counter(CVodeGetNumErrTestFails, s->cvode);
    c->nonlin_conv_fails = counter(CVodeGetNumNonlinSolvConvFails, s->cvode);
    /* Adams iterates without a Jacobian: CVODE has no linear solver to ask, and asking
     * would log a false error */
    c->jac_evals = s->ls ? counter(CVodeGetNumJacEvals, s->cvode) : 0;
}

static void accumulate(cvode_solver_stats *sum, const cvode_solver_stats *add)
{
    sum->steps += add->steps;
    sum->rhs_evals += add->rhs_evals;
    sum->err_test_fails += add->err_test_fails;
    sum->nonlin_conv_fails += add->nonlin_conv_fails;
    sum->jac_evals += add->jac_evals;
}

static int restart(cvode_solver *s)
{
    cvode_solver_stats now;
    read_counters(s, &now);
    accumulate(&s->before_restart, &now);
    s->restarts++;
    s->restart_pending = 0;
    const int flag = CVodeReInit(s->cvode, s->t, s->y);
    return flag == CV_SUCCESS ? 0 : failed(s, "CVodeReInit", flag);
}

int cvode_solver_restore(cvode_solver *s, double t, const double *y)
{
    for (int i = 0; i < s->nstates; ++i) {
        NV_Ith_S(s->y, i) = y[i] / s->nominal[i];
        s->y_phys[i] = y[i];
    }
    s->t = t;
    return restart(s);
}

#ifdef PAM_STEP_TRACE
/* A diagnostic build only (the benchmark makes one to locate error-test failures): every
 * internal step goes to the file named by $PAM_STEP_TRACE as "t h order
 * new_error_test_failures first_step_after_restart state...", physical units. The
 * process-wide file is acceptable there, never in the FMU. */
static int cvode_to(cvode_solver *s, double stop, sunrealtype *reached)
{
    static FILE *trace;
    if (!trace)
        trace = fopen(getenv("PAM_STEP_TRACE") ? getenv("PAM_STEP_TRACE") : "/dev/null", "w");
    for (;;) {
        const long failures = counter(CVodeGetNumErrTestFails, s->cvode);
        const long steps = counter(CVodeGetNumSteps, s->cvode);
        const int flag = CVode(s->cvode, stop, s->y, reached, CV_ONE_STEP);
        if (flag < 0) return flag;
        double h = 0.0;
        int order = 0;
        CVodeGetLastStep(s->cvode, &h);
        CVodeGetLastOrder(s->cvode, &order);
        to_physical(s, N_VGetArrayPointer(s->y), s->scratch_y);
        fprintf(trace, "%.17g %.6g %d %ld %d", *reached, h, order,
                counter(CVodeGetNumErrTestFails, s->cvode) - failures, steps == 0);
        for (int i = 0; i < s->nstates; ++i) fprintf(trace, " %.12g", s->scratch_y[i]);
        fputc('\n', trace);
        if (flag == CV_TSTOP_RETURN) return flag;
    }
}
#else
static int cvode_to(cvode_solver *s, double stop, sunrealtype *reached)
{
    return CVode(s->cvode, stop, s->y, reached, CV_NORMAL);
}
#endif

/* Steps taken since the last restart; CVODE counts from there. */
static long steps_now(const cvode_solver *s) { return counter(CVodeGetNumSteps, s->cvode); }

int cvode_solver_advance(cvode_solver *s, double t_end)
{
    const double tol = ode_time_tol(t_end);
    long budget = MAX_STEPS_PER_ADVANCE;
    while (t_end - s->t > tol) {
        if (budget <= 0) {
            char line[200];
            snprintf(line, sizeof line,
                     "the solver took %ld steps between two communication points and stopped at t "
                     "= %.17g: split the step, or the parameters make the problem too stiff",
                     MAX_STEPS_PER_ADVANCE, s->t);
            log_message(s, CVODE_SOLVER_LOG_ERROR, line);
            to_physical(s, N_VGetArrayPointer(s->y), s->y_phys);
            return -1;
        }
        /* every interval starts by deciding its law; a new law needs a fresh start */
        const int law_changed = s->ode.enter_interval(s->ode.ctx, s->t);
        if (law_changed || s->restart_pending) {
            if (law_changed && s->log) {
                char law[96] = "", line[192];
                if (s->ode.describe_law) s->ode.describe_law(s->ode.ctx, law, sizeof law);
                snprintf(line, sizeof line, "t = %.17g: discontinuity (%s), solver restarted", s->t,
                         law);
                log_message(s, CVODE_SOLVER_LOG_EVENT, line);
            } else if (s->log) {
                char line[96];
                snprintf(line, sizeof line, "t = %.17g: inputs changed, solver restarted", s->t);
                log_message(s, CVODE_SOLVER_LOG_EVENT, line);
            }
            if (restart(s)) return -1;
        }
        double stop = s->ode.next_event(s->ode.ctx, s->t);
        /* an event within the drift allowance of t_end is handled by the next call */
        if (stop > t_end - tol) stop = t_end;
        sunrealtype reached = s->t;
        const long before = steps_now(s);
        int flag = CVodeSetMaxNumSteps(s->cvode, budget);
        /* SUNDIALS 6.4.1 forgets the stop time once reached: set it before every call */
        if (flag == CV_SUCCESS) flag = CVodeSetStopTime(s->cvode, stop);
        if (flag != CV_SUCCESS) {
            to_physical(s, N_VGetArrayPointer(s->y), s->y_phys);
            return failed(s, "CVodeSetMaxNumSteps/CVodeSetStopTime", flag);
        }
        flag = cvode_to(s, stop, &reached);
        budget -= steps_now(s) - before + 1; /* + 1: an interval costs a restart too */
        if (flag != CV_SUCCESS && flag != CV_TSTOP_RETURN) {
            if (reached > s->t) s->t = reached;
            to_physical(s, N_VGetArrayPointer(s->y), s->y_phys);
            return -1;
        }
        s->t = stop;
    }
    to_physical(s, N_VGetArrayPointer(s->y), s->y_phys);
    return 0;
}

double cvode_solver_time(const cvode_solver *s) { return s->t; }

const double *cvode_solver_state(const cvode_solver *s) { return s->y_phys; }

void cvode_solver_stats_get(const cvode_solver *s, cvode_solver_stats *stats)
{
    cvode_solver_stats now;
    read_counters(s, &now);
    *stats = s->before_restart;
    accumulate(stats, &now);
    stats->restarts = s->restarts;
}

void cvode_solver_describe(const cvode_solver *s, char *text, size_t len)
{
    cvode_solver_stats st;
    cvode_solver_stats_get(s, &st);
    snprintf(text, len, "%ld steps, %ld rhs evaluations, %ld error-test failures, %ld restarts",
             st.steps, st.rhs_evals, st.err_test_fails, st.restarts);
}
