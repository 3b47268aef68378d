/* The one-cell line of pam_pipeline.h: its momentum equation, and the pipeline's rows
 * of the right-hand side and the Jacobian. */
#include "pam_pipeline.h"

#include "pam_flow_laws.h"

pam_line_terms pam_line_momentum(const pam_params *p, double Lx, double Dx, double Vx, double fx,
                                 double pin, double pout, int pout_held, double mx, double v)
{
    pam_line_terms t;
    double F_v, F_m;
    /* eqs. 20 and 26: the friction loss of the whole line */
    const double F = pam_friction_loss_d(p->friction == PAM_FRICTION_REYNOLDS, p->lambda, p->mu, Lx,
                                         Dx, Vx, mx, v, &F_v, &F_m);
    t.G = mx * v / Lx;
    t.dG_dv = mx / Lx;
    t.dG_dm = v / Lx;
    t.dv = fx * (pin - pout - F) / mx;
    t.dv_dv = -fx * F_v / mx;
    t.dv_dm = -(fx * F_m + t.dv) / mx;
    t.dv_dpin = fx / mx;
    t.dv_dpout = pout_held ? 0.0 : -fx / mx;
    return t;
}

/* eq. 4 as the pipeline's: p22* = p22(t0) = p_init until the front arrives */
static pam_line_terms pipe_momentum(pam_system s, const pam_drive *d, const double *y,
                                    pam_pipe_index x)
{
    const double p22s = d->p22_frozen ? s.par->p_init : y[x.p22];
    return pam_line_momentum(s.par, s.par->L, s.par->D_L, s.geo->VL, s.geo->fL, y[x.p12], p22s,
                             d->p22_frozen, y[x.mL], y[x.v]);
}

double pam_pipeline_rhs(pam_system s, const pam_drive *d, const double *y, pam_pipe_index x,
                        double *ydot)
{
    double unused_a, unused_b;
    const double G_S = pam_supply_flow(s, d, y[x.p12], &unused_a); /* eq. 21 */
    /* eq. 22, with continuity G22 = G_1 (reading 5) */
    const double G_1 = pam_inlet_flow(s, y[x.p22], y[x.inlet], &unused_a, &unused_b);
    const pam_line_terms line = pipe_momentum(s, d, y, x);
    const double a = s.geo->cap * 2.0 * s.geo->RT / s.geo->VL;
    ydot[x.v] = line.dv;              /* eq. 4 */
    ydot[x.p12] = a * (G_S - line.G); /* eq. 13 */
    ydot[x.p22] = a * (line.G - G_1); /* eq. 18 */
    ydot[x.mL] = G_S - G_1;           /* reading 2: conservation, not mA + mB */
    return G_1;
}

void pam_pipeline_jacobian(pam_system s, const pam_drive *d, const double *y, pam_pipe_index x,
                           ode_jac_add add, void *ctx, double *G1_dp22, double *G1_dinlet)
{
    const double a = s.geo->cap * 2.0 * s.geo->RT / s.geo->VL;
    double S_b;
    pam_supply_flow(s, d, y[x.p12], &S_b);
    pam_inlet_flow(s, y[x.p22], y[x.inlet], G1_dp22, G1_dinlet);
    const pam_line_terms line = pipe_momentum(s, d, y, x);
    add(ctx, x.v, x.v, line.dv_dv);
    add(ctx, x.v, x.mL, line.dv_dm);
    add(ctx, x.v, x.p12, line.dv_dpin);
    add(ctx, x.v, x.p22, line.dv_dpout);
    add(ctx, x.p12, x.p12, a * S_b);
    add(ctx, x.p12, x.v, -a * line.dG_dv);
    add(ctx, x.p12, x.mL, -a * line.dG_dm);
    add(ctx, x.p22, x.v, a * line.dG_dv);
    add(ctx, x.p22, x.mL, a * line.dG_dm);
    add(ctx, x.p22, x.p22, -a * *G1_dp22);
    add(ctx, x.p22, x.inlet, -a * *G1_dinlet);
    add(ctx, x.mL, x.p12, S_b);
    add(ctx, x.mL, x.p22, -*G1_dp22);
    add(ctx, x.mL, x.inlet, -*G1_dinlet);
}

void pam_pipeline_outputs(pam_system s, const pam_drive *d, const double *y, pam_pipe_index x,
                          double m, double *out)
{
    out[PAM_OUT_P12] = y[x.p12];
    out[PAM_OUT_P22] = y[x.p22];
    out[PAM_OUT_V] = y[x.v];
    out[PAM_OUT_ML] = y[x.mL];
    double unused_a, unused_b;
    out[PAM_OUT_GS] = pam_supply_flow(s, d, y[x.p12], &unused_a);
    out[PAM_OUT_G1] = pam_inlet_flow(s, y[x.p22], y[x.inlet], &unused_a, &unused_b);
    /* no state of a one-cell layout counts the delivered mass; conservation gives it */
    out[PAM_OUT_MIN] = y[x.mL] + m - (s.geo->mL_start + s.geo->m_start);
}
