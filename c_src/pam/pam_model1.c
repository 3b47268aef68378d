/* Model 1, the paper's one-cell distributed model (docs/model.md, section 5): the
 * pipeline of pam_pipeline.c feeding a bladder that is itself one moving gas mass
 * between two half-volumes, eqs. 23-27. State [v, v0, p12, p22, p1, p2, mL, m]. */
#include "pam_flow_laws.h"
#include "pam_layout.h"
#include "pam_pipeline.h"

enum { V, V0, P12, P22, P1, P2, ML, M, NSTATES };

static const pam_pipe_index PIPE = {V, P12, P22, P1, ML};

static int nstates(const pam_params *par)
{
    (void)par;
    return NSTATES;
}

static void initial_state(pam_system s, double *y0)
{
    /* every volume at p_init, the gas at rest */
    const double p = s.par->p_init;
    const double y[NSTATES] = {0.0, 0.0, p, p, p, p, s.geo->mL_start, s.geo->m_start};
    for (int i = 0; i < NSTATES; ++i) y0[i] = y[i];
}

static void nominals(pam_system s, const double *y0, double *nominal)
{
    (void)s;
    for (int i = 0; i < NSTATES; ++i) nominal[i] = (i == V || i == V0) ? 1.0 : i < ML ? 1e5 : y0[i];
}

/* eq. 23 with eq. 26: p2* = p2(t0) = p_init until t0 + L0/c (reading 8) */
static pam_line_terms bladder_momentum(pam_system s, const pam_drive *d, const double *y)
{
    const double p2s = d->p2_frozen ? s.par->p_init : y[P2];
    return pam_line_momentum(s.par, s.par->L0, s.par->D0, s.geo->V0, s.geo->f0, y[P1], p2s,
                             d->p2_frozen, y[M], y[V0]);
}

/* reading 3: the bladder's mean flow G = M*v0/L0 with M = m, or mL as eq. 24 prints */
static int mean_flow_mass(const pam_params *p) { return p->G_from_mL ? ML : M; }

static int rhs(pam_system s, const pam_drive *d, const double *y, double *ydot)
{
    static const int positive[] = {P12, P22, P1, P2, ML, M};
    if (!pam_layout_physical(y, NSTATES, positive, 6)) return 1;
    const double G_1 = pam_pipeline_rhs(s, d, y, PIPE, ydot);
    const pam_line_terms bladder = bladder_momentum(s, d, y);
    const double G = y[mean_flow_mass(s.par)] * y[V0] / s.par->L0;
    const double b = s.geo->cap * 2.0 * s.geo->RT / s.geo->V0;
    ydot[V0] = bladder.dv;    /* eq. 23 */
    ydot[P1] = b * (G_1 - G); /* eq. 24 */
    ydot[P2] = b * G;         /* eq. 25 */
    ydot[M] = G_1;            /* eq. 27 */
    return 0;
}

static void jacobian(pam_system s, const pam_drive *d, const double *y, ode_jac_add add, void *ctx)
{
    double G1_a, G1_b;
    pam_pipeline_jacobian(s, d, y, PIPE, add, ctx, &G1_a, &G1_b);
    const pam_line_terms bladder = bladder_momentum(s, d, y);
    const double b = s.geo->cap * 2.0 * s.geo->RT / s.geo->V0;
    const int mass = mean_flow_mass(s.par);
    const double G_v0 = y[mass] / s.par->L0, G_mass = y[V0] / s.par->L0;
    add(ctx, V0, V0, bladder.dv_dv);
    add(ctx, V0, M, bladder.dv_dm);
    add(ctx, V0, P1, bladder.dv_dpin);
    add(ctx, V0, P2, bladder.dv_dpout);
    add(ctx, P1, P22, b * G1_a);
    add(ctx, P1, P1, b * G1_b);
    add(ctx, P1, V0, -b * G_v0);
    add(ctx, P1, mass, -b * G_mass);
    add(ctx, P2, V0, b * G_v0);
    add(ctx, P2, mass, b * G_mass);
    add(ctx, M, P22, G1_a);
    add(ctx, M, P1, G1_b);
}

static void outputs(pam_system s, const pam_drive *d, const double *y, double *out)
{
    const pam_params *p = s.par;
    out[PAM_OUT_P2] = d->p2_frozen ? p->p_init : y[P2]; /* the output is p2*, eq. 23 */
    out[PAM_OUT_P1] = y[P1];
    out[PAM_OUT_V0] = y[V0];
    out[PAM_OUT_M] = y[M];
    pam_pipeline_outputs(s, d, y, PIPE, y[M], out);
}

static void profile(pam_system s, const double *y, double *pipeline, double *bladder)
{
    (void)s;
    pipeline[0] = y[P12], pipeline[1] = y[P22];
    bladder[0] = y[P1], bladder[1] = y[P2];
}

const pam_layout PAM_LAYOUT_MODEL1 = {"Model 1, one cell per line",
                                      pam_layout_dense,
                                      1,
                                      nstates,
                                      initial_state,
                                      nominals,
                                      rhs,
                                      jacobian,
                                      outputs,
                                      profile};
