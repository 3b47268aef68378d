/* The CVODES run of sensitivity_run.h.
 *
 * The free parameters reach the right-hand side through what pam_model_init derives from
 * them (orifice coefficients, volumes), so CVODES's own difference quotients on a
 * parameter array would not see them. The sensitivity equations are given instead:
 * s_i' = J s_i + df/dp_i, with J the model's analytic Jacobian and df/dp_i a central
 * difference of the right-hand sides of two copies of the model built with p_i moved by
 * +-STEP relative, which enter every interval with the model, at the same times. A
 * difference of right-hand sides at one state has no integrator noise in it, only the
 * step's truncation and round-off: at rtol 1e-12, Model 1's zeta and d1 columns move by
 * 7e-11 from a STEP of 1e-5 to 1e-6 (round-off), by 6e-9 to 1e-4 (truncation).
 *
 * Each sensitivity is taken with respect to p_i/|p_i| (a relative change), so that
 * CVODES's estimated tolerances for it are the state's own. */
#include "sensitivity_run.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "pam_api.h"

static const double STEP = 1e-5;
/* the output's dependence on the state, by differences of this size times each state's
 * nominal: p2 is a state or a constant, so the quotient is 1 or 0 up to round-off */
static const double OUTPUT_STEP = 1e-4;
static const long MAX_STEPS = 2000000;

static const char *name_of(int row)
{
    pam_var_info info;
    return pam_var_get(row, &info) ? "?" : info.name;
}

typedef struct {
    pam_config config; /* read in place by the model */
    pam_model model;
} instance;

struct sens_run {
    int n, nfree, ism, cv_ism;
    int free[SENS_MAX_FREE];
    double scale[SENS_MAX_FREE]; /* |p_i| */
    double width[SENS_MAX_FREE]; /* (p_i+ - p_i-)/|p_i| */
    instance *inst;              /* the model, then the p_i+ and p_i- copies of each i */
    double t;
    int restart_pending;
    sens_stats before_restart;
    double *nominal, *y, *f, *fp, *fm, *jac, *jz, *dfdp, *cache_z, cache_t;
    int cached;
    SUNContext ctx;
    N_Vector z, abstol, *zs;
    SUNMatrix J;
    SUNLinearSolver ls;
    void *cvode;
    char error[256]; /* CVODES's first message */
};

static void keep_error(int code, const char *module, const char *function, char *text, void *data)
{
    sens_run *r = data;
    if (code != CV_WARNING && !r->error[0])
        snprintf(r->error, sizeof r->error, "%s %s (flag %d): %s", module, function, code, text);
}

static void physical(const sens_run *r, const double *z, double *y)
{
    for (int i = 0; i < r->n; ++i) y[i] = z[i] * r->nominal[i];
}

static int rhs(sunrealtype t, N_Vector z, N_Vector zdot, void *data)
{
    sens_run *r = data;
    double *out = N_VGetArrayPointer(zdot);
    physical(r, N_VGetArrayPointer(z), r->y);
    const int flag = pam_model_rhs(&r->inst[0].model, t, r->y, r->f);
    for (int i = 0; i < r->n; ++i) out[i] = r->f[i] / r->nominal[i];
    return flag;
}

static void add_entry(void *ctx, int i, int j, double value)
{
    sens_run *r = ctx;
    r->jac[i * r->n + j] += value;
}

/* The Jacobian at the physical state r->y, row-major into r->jac. */
static void physical_jacobian(sens_run *r, double t)
{
    memset(r->jac, 0, (size_t)r->n * r->n * sizeof *r->jac);
    pam_model_jacobian(&r->inst[0].model, t, r->y, add_entry, r);
}

/* Its entry (i, j) in the scaled variables. */
static double scaled(const sens_run *r, int i, int j)
{
    return r->jac[i * r->n + j] * r->nominal[j] / r->nominal[i];
}

/* the Newton matrix's Jacobian: r->jac is scratch, the sensitivities' r->jz is not touched */
static int jacobian(sunrealtype t, N_Vector z, N_Vector fz, SUNMatrix J, void *data, N_Vector t1,
                    N_Vector t2, N_Vector t3)
{
    sens_run *r = data;
    (void)fz, (void)t1, (void)t2, (void)t3;
    physical(r, N_VGetArrayPointer(z), r->y);
    physical_jacobian(r, t);
    for (int i = 0; i < r->n; ++i)
        for (int j = 0; j < r->n; ++j) SM_ELEMENT_D(J, i, j) = scaled(r, i, j);
    return 0;
}

/* J and every df/dp_i at (t, z), scaled; kept while the staggered corrector iterates on
 * the sensitivities at one state. 0, or 1 if a copy finds the state not physical. */
static int linearise(sens_run *r, double t, const double *z)
{
    const int n = r->n;
    if (r->cached && t == r->cache_t && !memcmp(z, r->cache_z, (size_t)n * sizeof *z)) return 0;
    r->cached = 0;
    physical(r, z, r->y);
    physical_jacobian(r, t);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) r->jz[i * n + j] = scaled(r, i, j);
    for (int i = 0; i < r->nfree; ++i) {
        if (pam_model_rhs(&r->inst[1 + 2 * i].model, t, r->y, r->fp) ||
            pam_model_rhs(&r->inst[2 + 2 * i].model, t, r->y, r->fm))
            return 1;
        for (int j = 0; j < n; ++j)
            r->dfdp[i * n + j] = (r->fp[j] - r->fm[j]) / r->width[i] / r->nominal[j];
    }
    memcpy(r->cache_z, z, (size_t)n * sizeof *z);
    r->cache_t = t;
    r->cached = 1;
    return 0;
}

static int sens_rhs(int ns, sunrealtype t, N_Vector z, N_Vector zdot, N_Vector *zs, N_Vector *zsdot,
                    void *data, N_Vector t1, N_Vector t2)
{
    sens_run *r = data;
    (void)zdot, (void)t1, (void)t2;
    if (linearise(r, t, N_VGetArrayPointer(z))) return 1;
    for (int i = 0; i < ns; ++i) {
        const double *s = N_VGetArrayPointer(zs[i]);
        double *out = N_VGetArrayPointer(zsdot[i]);
        for (int a = 0; a < r->n; ++a) {
            double sum = r->dfdp[i * r->n + a];
            for (int b = 0; b < r->n; ++b) sum += r->jz[a * r->n + b] * s[b];
            out[a] = sum;
        }
    }
    return 0;
}

static int fail(char *msg, size_t msg_len, const char *what, int flag)
{
    snprintf(msg, msg_len, "%s failed (flag %d)", what, flag);
    return -1;
}

/* The model and its copies, at t = 0; the scaled initial state and sensitivities. */
static int build_models(sens_run *r, const pam_config *config, const double *value, char *msg,
                        size_t msg_len)
{
    const int copies = 1 + 2 * r->nfree;
    double *y0 = malloc((size_t)copies * r->n * sizeof *y0);
    if (!y0) return fail(msg, msg_len, "malloc", 0);
    for (int k = 0; k < copies; ++k) {
        r->inst[k].config = *config;
        if (k > 0) {
            const int i = (k - 1) / 2;
            const double moved = value[i] * (k % 2 ? 1.0 + STEP : 1.0 - STEP);
            if (pam_config_set(&r->inst[k].config, r->free[i], moved, msg, msg_len)) {
                free(y0);
                return -1;
            }
        }
        pam_model_init(&r->inst[k].model, &r->inst[k].config.model, 0.0, y0 + (size_t)k * r->n);
    }
    pam_model_nominals(&r->inst[0].model, y0, r->nominal);
    for (int j = 0; j < r->n; ++j) NV_Ith_S(r->z, j) = y0[j] / r->nominal[j];
    for (int i = 0; i < r->nfree && r->zs; ++i) {
        const double *plus = y0 + (size_t)(1 + 2 * i) * r->n, *minus = plus + r->n;
        for (int j = 0; j < r->n; ++j)
            NV_Ith_S(r->zs[i], j) = (plus[j] - minus[j]) / r->width[i] / r->nominal[j];
    }
    free(y0);
    return 0;
}

static int configure(sens_run *r, const pam_config *config, const double *value, double rtol,
                     char *msg, size_t msg_len)
{
    int flag;
    if (build_models(r, config, value, msg, msg_len)) return -1;
    for (int j = 0; j < r->n; ++j) NV_Ith_S(r->abstol, j) = rtol; /* rtol * nominal, scaled */
    if (!(r->cvode = CVodeCreate(CV_BDF, r->ctx))) return fail(msg, msg_len, "CVodeCreate", 0);
    if ((flag = CVodeSetErrHandlerFn(r->cvode, keep_error, r)) ||
        (flag = CVodeInit(r->cvode, rhs, 0.0, r->z)) || (flag = CVodeSetUserData(r->cvode, r)) ||
        (flag = CVodeSVtolerances(r->cvode, rtol, r->abstol)) ||
        (flag = CVodeSetMaxOrd(r->cvode, config->solver.max_order)) ||
        (flag = CVodeSetLinearSolver(r->cvode, r->ls, r->J)) ||
        (flag = CVodeSetJacFn(r->cvode, jacobian)) ||
        (flag = CVodeSetMaxNumSteps(r->cvode, MAX_STEPS)))
        return fail(msg, msg_len, "the CVODES set-up", flag);
    if (r->ism == SENS_NONE) return 0;
    r->cv_ism = r->ism == SENS_SIMULTANEOUS ? CV_SIMULTANEOUS : CV_STAGGERED;
    const booleantype checked = r->ism != SENS_UNCHECKED;
    if ((flag = CVodeSensInit(r->cvode, r->nfree, r->cv_ism, sens_rhs, r->zs)) ||
        (flag = CVodeSensEEtolerances(r->cvode)) || (flag = CVodeSetSensErrCon(r->cvode, checked)))
        return fail(msg, msg_len, "the sensitivities' set-up", flag);
    return 0;
}

sens_run *sens_run_create(const pam_config *config, const int *free_rows, const double *value,
                          int nfree, int ism, double rtol, char *msg, size_t msg_len)
{
    msg[0] = '\0';
    if (nfree < 0 || nfree > SENS_MAX_FREE || (ism != SENS_NONE && nfree == 0)) {
        snprintf(msg, msg_len, "1 to %d free parameters, or the state alone", SENS_MAX_FREE);
        return NULL;
    }
    for (int i = 0; i < nfree; ++i) {
        pam_var_info info;
        if (pam_var_get(free_rows[i], &info) || info.kind != 0 || info.causality != 1) {
            snprintf(msg, msg_len, "free parameter %s: a real parameter of the table only",
                     name_of(free_rows[i]));
            return NULL;
        }
        if (!(value[i] != 0.0 && isfinite(value[i]))) {
            snprintf(msg, msg_len, "free parameter %s = %g: no relative step", info.name, value[i]);
            return NULL;
        }
    }
    if (pam_config_check(config, msg, msg_len)) return NULL;
    if (config->solver.method != 1 || pam_layout_for(&config->model)->bandwidth(&config->model)) {
        snprintf(msg, msg_len, "BDF and a one-cell model (a dense Jacobian) only");
        return NULL;
    }
    sens_run *r = calloc(1, sizeof *r);
    if (!r) return NULL;
    r->n = pam_model_nstates(&config->model);
    r->nfree = ism == SENS_NONE ? 0 : nfree;
    r->ism = ism;
    const size_t n = (size_t)r->n;
    for (int i = 0; i < r->nfree; ++i) {
        r->free[i] = free_rows[i];
        r->scale[i] = fabs(value[i]);
        r->width[i] = (value[i] * (1.0 + STEP) - value[i] * (1.0 - STEP)) / r->scale[i];
    }
    r->inst = malloc((1 + 2 * (size_t)r->nfree) * sizeof *r->inst);
    r->nominal = malloc((7 * n + 2 * n * n + (size_t)r->nfree * n) * sizeof(double));
    int made = r->inst && r->nominal && !SUNContext_Create(NULL, &r->ctx);
    if (made) {
        r->y = r->nominal + n, r->f = r->y + n, r->fp = r->f + n, r->fm = r->fp + n;
        r->cache_z = r->fm + n, r->jac = r->cache_z + n, r->jz = r->jac + n * n;
        r->dfdp = r->jz + n * n;
        r->z = N_VNew_Serial(r->n, r->ctx);
        r->abstol = N_VNew_Serial(r->n, r->ctx);
        r->J = SUNDenseMatrix(r->n, r->n, r->ctx);
        r->ls = r->z && r->J ? SUNLinSol_Dense(r->z, r->J, r->ctx) : NULL;
        if (r->z && r->nfree) r->zs = N_VCloneVectorArray(r->nfree, r->z);
        made = r->abstol && r->ls && (!r->nfree || r->zs);
    }
    if (!made) snprintf(msg, msg_len, "out of memory creating the run");
    if (!made || configure(r, config, value, rtol, msg, msg_len)) {
        sens_run_free(r);
        return NULL;
    }
    return r;
}

void sens_run_free(sens_run *r)
{
    if (!r) return;
    if (r->cvode) CVodeFree(&r->cvode);
    if (r->ls) SUNLinSolFree(r->ls);
    if (r->J) SUNMatDestroy(r->J);
    if (r->zs) N_VDestroyVectorArray(r->zs, r->nfree);
    if (r->abstol) N_VDestroy(r->abstol);
    if (r->z) N_VDestroy(r->z);
    if (r->ctx) SUNContext_Free(&r->ctx);
    free(r->nominal);
    free(r->inst);
    free(r);
}

static long counter(int (*get)(void *, long *), void *cvode)
{
    long v = 0;
    return get(cvode, &v) == CV_SUCCESS ? v : 0;
}

void sens_run_stats(const sens_run *r, sens_stats *st)
{
    *st = r->before_restart;
    st->steps += counter(CVodeGetNumSteps, r->cvode);
    st->rhs_evals += counter(CVodeGetNumRhsEvals, r->cvode);
    st->err_test_fails += counter(CVodeGetNumErrTestFails, r->cvode);
    if (r->ism != SENS_NONE) st->sens_rhs_evals += counter(CVodeGetSensNumRhsEvals, r->cvode);
}

static int restart(sens_run *r, char *msg, size_t msg_len)
{
    sens_run_stats(r, &r->before_restart);
    r->before_restart.restarts++;
    r->restart_pending = 0;
    r->cached = 0;
    int flag = CVodeReInit(r->cvode, r->t, r->z);
    if (!flag && r->ism != SENS_NONE) flag = CVodeSensReInit(r->cvode, r->cv_ism, r->zs);
    return flag ? fail(msg, msg_len, "CVodeReInit/CVodeSensReInit", flag) : 0;
}

/* Every copy enters the interval at t with the model and must keep its events: the
 * sensitivity equations have no terms for a parameter that moves a discontinuity. */
static int enter_interval(sens_run *r, double t, int *changed, char *msg, size_t msg_len)
{
    *changed = pam_model_enter_interval(&r->inst[0].model, t);
    const double next = pam_model_next_event(&r->inst[0].model, t);
    for (int k = 1; k < 1 + 2 * r->nfree; ++k) {
        const int copy_changed = pam_model_enter_interval(&r->inst[k].model, t);
        if (copy_changed != *changed ||
            fabs(pam_model_next_event(&r->inst[k].model, t) - next) > ode_time_tol(next)) {
            snprintf(msg, msg_len, "free parameter %s moves the model's discontinuities",
                     name_of(r->free[(k - 1) / 2]));
            return -1;
        }
    }
    return 0;
}

int sens_run_advance(sens_run *r, double t_end, char *msg, size_t msg_len)
{
    const double tol = ode_time_tol(t_end);
    while (t_end - r->t > tol) {
        int changed, flag;
        if (enter_interval(r, r->t, &changed, msg, msg_len)) return -1;
        r->cached = 0; /* a new interval may evaluate the same state under another law */
        if ((changed || r->restart_pending) && restart(r, msg, msg_len)) return -1;
        double stop = pam_model_next_event(&r->inst[0].model, r->t);
        if (stop > t_end - tol) stop = t_end;
        sunrealtype reached = r->t;
        if ((flag = CVodeSetStopTime(r->cvode, stop))) return fail(msg, msg_len, "stop", flag);
        flag = CVode(r->cvode, stop, r->z, &reached, CV_NORMAL);
        if (flag < 0) {
            snprintf(msg, msg_len, "CVODES failed at t = %.17g: %s", (double)reached, r->error);
            return -1;
        }
        /* the sensitivities at the stop itself, where CVODES put the state */
        if (r->ism != SENS_NONE && (flag = CVodeGetSensDky(r->cvode, stop, 0, r->zs)))
            return fail(msg, msg_len, "CVodeGetSensDky", flag);
        r->t = stop;
    }
    return 0;
}

double sens_run_time(const sens_run *r) { return r->t; }

int sens_run_set_input(sens_run *r, int index, double value, char *msg, size_t msg_len)
{
    const int is_duty = index == pam_var_find("duty");
    const pam_params *now = &r->inst[0].config.model;
    const double before = is_duty ? now->duty : now->p_supply;
    r->cached = 0;
    for (int k = 0; k < 1 + 2 * r->nfree; ++k)
        if (pam_config_set(&r->inst[k].config, index, value, msg, msg_len)) return -1;
    if (before != value && pam_model_input_acts_now(&r->inst[0].model, is_duty))
        r->restart_pending = 1;
    return 0;
}

void sens_run_p2(sens_run *r, double *row)
{
    double out[PAM_NOUT], up[PAM_NOUT], down[PAM_NOUT];
    const pam_model *m = &r->inst[0].model;
    physical(r, N_VGetArrayPointer(r->z), r->y);
    pam_model_outputs(m, r->t, r->y, out);
    row[0] = out[PAM_OUT_P2];
    for (int i = 0; i < r->nfree; ++i) row[1 + i] = 0.0;
    for (int j = 0; j < r->n && r->nfree; ++j) {
        const double y = r->y[j], d = OUTPUT_STEP * r->nominal[j];
        r->y[j] = y + d;
        const double hi = r->y[j];
        pam_model_outputs(m, r->t, r->y, up);
        r->y[j] = y - d;
        const double lo = r->y[j];
        pam_model_outputs(m, r->t, r->y, down);
        r->y[j] = y;
        const double g = (up[PAM_OUT_P2] - down[PAM_OUT_P2]) / (hi - lo);
        for (int i = 0; i < r->nfree; ++i) row[1 + i] += g * NV_Ith_S(r->zs[i], j) * r->nominal[j];
    }
    for (int i = 0; i < r->nfree; ++i) {
        pam_model_outputs(&r->inst[1 + 2 * i].model, r->t, r->y, up);
        pam_model_outputs(&r->inst[2 + 2 * i].model, r->t, r->y, down);
        row[1 + i] += (up[PAM_OUT_P2] - down[PAM_OUT_P2]) / r->width[i];
        row[1 + i] /= r->scale[i];
    }
}
