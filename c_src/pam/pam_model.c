/* The model of pam_model.h: the start-up rule and the front times, the valve's
 * intervals and the next discontinuity, the chosen layout's right-hand side, Jacobian
 * and outputs, and the model as a system of ODEs for the solver (pam_model_ode). */
#include "pam_model.h"

#include <stdio.h>
#include <stdlib.h>

static pam_system system_of(const pam_model *m)
{
    const pam_system s = {m->par, &m->geo};
    return s;
}

int pam_model_nstates(const pam_params *par) { return pam_layout_for(par)->nstates(par); }

void pam_model_init(pam_model *m, const pam_params *par, double t0, double *y0)
{
    m->par = par;
    m->layout = pam_layout_for(par);
    pam_geometry_init(&m->geo, par);
    m->nstates = m->layout->nstates(par);
    m->t0 = t0;
    m->t_front_L = t0 + par->L / par->c;   /* eq. 1: a front's travel time */
    m->t_front_L0 = t0 + par->L0 / par->c; /* reading 8: counted from t0, as eq. 23 prints */
    m->layout->initial_state(system_of(m), y0);
    pam_pwm_start(&m->pwm, par, t0);
    m->p22_frozen = m->p2_frozen = -1; /* neither: the first interval reports a change */
    pam_model_enter_interval(m, t0);
}

double *pam_model_start(pam_model *m, const pam_params *par, double t0)
{
    double *y0 = malloc((size_t)pam_model_nstates(par) * sizeof *y0);
    if (y0) pam_model_init(m, par, t0, y0);
    return y0;
}

/* The start-up rule of eqs. 4 and 23 at t, for the one-cell layouts only: segmented
 * lines resolve the wave travel themselves. */
static void startup_rule(const pam_model *m, double t, int *p22_frozen, int *p2_frozen)
{
    const double tol = ode_time_tol(t);
    const int rule = m->layout->startup_rule;
    *p22_frozen = rule && t < m->t_front_L - tol;
    *p2_frozen = rule && m->par->model != PAM_MODEL_LUMPED && t < m->t_front_L0 - tol;
}

int pam_model_enter_interval(pam_model *m, double t)
{
    const int before_22 = m->p22_frozen, before_2 = m->p2_frozen;
    const int valve_switched = pam_pwm_enter(&m->pwm, m->par, t);
    startup_rule(m, t, &m->p22_frozen, &m->p2_frozen);
    return valve_switched || before_22 != m->p22_frozen || before_2 != m->p2_frozen;
}

int pam_model_input_acts_now(const pam_model *m, int is_duty)
{
    if (is_duty) return 0;
    /* p_supply: unless a square valve's supply passage is shut (its opening is an event) */
    return m->par->waveform != PAM_WAVE_SQUARE || m->pwm.area_at > 0.0 || m->pwm.area_rate > 0.0;
}

static double earliest_after(double t, double tol, double best, double candidate)
{
    return (candidate > t + tol && candidate < best) ? candidate : best;
}

double pam_model_next_event(const pam_model *m, double t)
{
    const double tol = ode_time_tol(t);
    double next = pam_pwm_next_edge(&m->pwm, m->par, t);
    if (m->layout->startup_rule) {
        next = earliest_after(t, tol, next, m->t_front_L);
        if (m->par->model != PAM_MODEL_LUMPED) next = earliest_after(t, tol, next, m->t_front_L0);
    }
    return next;
}

static pam_drive drive_at(const pam_model *m, double t)
{
    const pam_drive d = {pam_valve_pressure(&m->pwm, m->par, t), pam_pwm_area(&m->pwm, m->par, t),
                         m->p22_frozen, m->p2_frozen};
    return d;
}

int pam_model_rhs(const pam_model *m, double t, const double *y, double *ydot)
{
    const pam_drive d = drive_at(m, t);
    return m->layout->rhs(system_of(m), &d, y, ydot);
}

void pam_model_jacobian(const pam_model *m, double t, const double *y, ode_jac_add add, void *ctx)
{
    const pam_drive d = drive_at(m, t);
    m->layout->jacobian(system_of(m), &d, y, add, ctx);
}

void pam_model_nominals(const pam_model *m, const double *y0, double *nominal)
{
    m->layout->nominals(system_of(m), y0, nominal);
}

void pam_model_outputs(const pam_model *m, double t, const double *y, double *out)
{
    /* the law that starts at t ("pS = p_supply while the phase is below the duty"),
     * whatever interval the solver just ended */
    pam_model starting = *m;
    pam_model_enter_interval(&starting, t);
    const pam_drive d = drive_at(&starting, t);
    m->layout->outputs(system_of(m), &d, y, out);
    out[PAM_OUT_PS] = d.pS;
    out[PAM_OUT_F2] = m->geo.f0 * out[PAM_OUT_P2]; /* eqs. 31, 32 */
}

void pam_model_profile(const pam_model *m, const double *y, double *pipeline, double *bladder)
{
    m->layout->profile(system_of(m), y, pipeline, bladder);
}

static int ode_rhs(void *ctx, double t, const double *y, double *ydot)
{
    return pam_model_rhs(ctx, t, y, ydot);
}

static void ode_jacobian(void *ctx, double t, const double *y, ode_jac_add add, void *jac_ctx)
{
    pam_model_jacobian(ctx, t, y, add, jac_ctx);
}

static void ode_nominals(void *ctx, const double *y0, double *nominal)
{
    pam_model_nominals(ctx, y0, nominal);
}

static int ode_enter(void *ctx, double t) { return pam_model_enter_interval(ctx, t); }

static double ode_next_event(void *ctx, double t) { return pam_model_next_event(ctx, t); }

static void ode_describe(void *ctx, char *text, size_t len)
{
    const pam_model *m = ctx;
    snprintf(text, len, "valve %s, p22* %s, p2* %s", m->pwm.open ? "open" : "closed",
             m->p22_frozen ? "frozen" : "live", m->p2_frozen ? "frozen" : "live");
}

ode_system pam_model_ode(pam_model *m)
{
    const ode_system ode = {m,
                            m->nstates,
                            m->layout->bandwidth(m->par),
                            m->t0,
                            ode_rhs,
                            ode_jacobian,
                            ode_nominals,
                            ode_enter,
                            ode_next_event,
                            ode_describe};
    return ode;
}
