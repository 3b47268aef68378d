/* The muscle and its load (docs/muscle.md, section 4): M x'' = F(p - p_A, x/L_n) - M g
 * - c x' + F_stop(x, x'), with the stops at x = 0 (full length) and x = kappa_max*L_n
 * (the maximum contraction). */
#include "muscle_model.h"

#include <math.h>
#include <stdio.h>

int muscle_params_check(const muscle_params *par, char *msg, size_t msg_len)
{
    const double x_max = par->kappa_max * par->L_n;
    if (par->x_start > x_max) {
        snprintf(msg, msg_len,
                 "x_start = %.17g is not accepted with kappa_max = %.17g and L_n = %.17g: the "
                 "load must start within the stroke, x_start <= kappa_max*L_n = %.17g",
                 par->x_start, par->kappa_max, par->L_n, x_max);
        return -1;
    }
    /* beyond 1/epsilon the braid's term of the law turns up again: a muscle whose pull
     * grows as it contracts has no stable equilibrium under a load */
    if (!(par->law.epsilon * par->kappa_max < 1.0)) {
        snprintf(msg, msg_len,
                 "epsilon = %.17g is not accepted with kappa_max = %.17g: epsilon*kappa_max "
                 "must be < 1",
                 par->law.epsilon, par->kappa_max);
        return -1;
    }
    return 0;
}

void muscle_model_init(muscle_model *m, const muscle_params *par, double t0, double *y0)
{
    m->par = par;
    muscle_law_init(&m->law, &par->law);
    m->t0 = t0;
    m->x_max = par->kappa_max * par->L_n;
    y0[MUSCLE_STATE_X] = par->x_start;
    y0[MUSCLE_STATE_V] = 0.0;
}

typedef struct {
    muscle_value muscle, lower, upper;
} forces;

static forces forces_at(const muscle_model *m, double x, double v)
{
    const muscle_params *par = m->par;
    forces f;
    f.muscle = muscle_law_force(&m->law, par->p - par->p_A, x / par->L_n);
    /* the lower stop holds the load at full length, the upper one at full contraction */
    f.lower = muscle_stop_force(par->k_stop, par->c_stop, -x, -v);
    f.upper = muscle_stop_force(par->k_stop, par->c_stop, x - m->x_max, v);
    return f;
}

/* Beyond a contraction or stretch of the whole length the law means nothing: such a
 * state is an overshoot of the solver, never one of the muscle. */
static int admissible(const muscle_model *m, double x, double v)
{
    return isfinite(x) && isfinite(v) && fabs(x) <= m->par->L_n;
}

int muscle_model_rhs(const muscle_model *m, const double *y, double *ydot)
{
    const muscle_params *par = m->par;
    const double x = y[MUSCLE_STATE_X], v = y[MUSCLE_STATE_V];
    if (!admissible(m, x, v)) return 1;
    const forces f = forces_at(m, x, v);
    const double push = f.muscle.value + f.lower.value - f.upper.value - par->c * v;
    ydot[MUSCLE_STATE_X] = v;
    ydot[MUSCLE_STATE_V] = push / par->M - par->g;
    return isfinite(ydot[MUSCLE_STATE_V]) ? 0 : 1;
}

void muscle_model_jacobian(const muscle_model *m, const double *y, ode_jac_add add, void *ctx)
{
    const muscle_params *par = m->par;
    const double x = y[MUSCLE_STATE_X], v = y[MUSCLE_STATE_V];
    if (!admissible(m, x, v)) return; /* the right-hand side refuses it anyway */
    const forces f = forces_at(m, x, v);
    /* the stops' depths are -x and x - x_max, their rates -v and v */
    const double d_x = f.muscle.d2 / par->L_n - f.lower.d1 - f.upper.d1;
    const double d_v = -par->c - f.lower.d2 - f.upper.d2;
    add(ctx, MUSCLE_STATE_X, MUSCLE_STATE_V, 1.0);
    add(ctx, MUSCLE_STATE_V, MUSCLE_STATE_X, d_x / par->M);
    add(ctx, MUSCLE_STATE_V, MUSCLE_STATE_V, d_v / par->M);
}

void muscle_model_outputs(const muscle_model *m, const double *y, double *out)
{
    const double x = y[MUSCLE_STATE_X], v = y[MUSCLE_STATE_V];
    const forces f = forces_at(m, x, v);
    out[MUSCLE_OUT_X] = x;
    out[MUSCLE_OUT_F] = f.muscle.value;
    out[MUSCLE_OUT_V] = v;
    out[MUSCLE_OUT_KAPPA] = x / m->par->L_n;
    out[MUSCLE_OUT_F_STOP] = f.lower.value - f.upper.value;
}

int muscle_model_check_state(const muscle_model *m, const double *y, char *msg, size_t msg_len)
{
    if (!admissible(m, y[MUSCLE_STATE_X], y[MUSCLE_STATE_V])) {
        snprintf(msg, msg_len,
                 "its position %.17g m or velocity %.17g m/s is not finite, or the position "
                 "lies beyond the muscle's length L_n = %.17g m",
                 y[MUSCLE_STATE_X], y[MUSCLE_STATE_V], m->par->L_n);
        return -1;
    }
    return 0;
}

static int ode_rhs(void *ctx, double t, const double *y, double *ydot)
{
    (void)t;
    return muscle_model_rhs(ctx, y, ydot);
}

static void ode_jacobian(void *ctx, double t, const double *y, ode_jac_add add, void *jac_ctx)
{
    (void)t;
    muscle_model_jacobian(ctx, y, add, jac_ctx);
}

/* The stroke for the position, a stroke in a tenth of a second for the velocity: the
 * scales of a lift, which a start at rest at x = 0 does not show. */
static void ode_nominals(void *ctx, const double *y0, double *nominal)
{
    const muscle_model *m = ctx;
    (void)y0;
    nominal[MUSCLE_STATE_X] = m->x_max;
    nominal[MUSCLE_STATE_V] = 10.0 * m->x_max;
}

/* No law changes in time: the input p is held between communication points, and its
 * new values restart the solver through cvode_solver_request_restart. */
static int ode_enter(void *ctx, double t)
{
    (void)ctx, (void)t;
    return 0;
}

static double ode_next_event(void *ctx, double t)
{
    (void)ctx, (void)t;
    return INFINITY;
}

ode_system muscle_model_ode(muscle_model *m)
{
    /* ode_system.h's fields in order: a dense Jacobian, no law to describe */
    const ode_system ode = {
        m,         MUSCLE_NSTATES, 0,    m->t0, ode_rhs, ode_jacobian, ode_nominals,
        ode_enter, ode_next_event, NULL,
    };
    return ode;
}
