/* Model 2, the lumped bladder (docs/model.md, section 6): the pipeline of
 * pam_pipeline.c feeding one volume at pressure p, eqs. 28 and 29.
 * State [v, p12, p22, p, mL, m]. */
#include "pam_flow_laws.h"
#include "pam_layout.h"
#include "pam_pipeline.h"

enum { V, P12, P22, P, ML, M, NSTATES };

static const pam_pipe_index PIPE = {V, P12, P22, P, ML};

static int nstates(const pam_params *par)
{
    (void)par;
    return NSTATES;
}

static void initial_state(pam_system s, double *y0)
{
    const double p = s.par->p_init;
    const double y[NSTATES] = {0.0, p, p, p, s.geo->mL_start, s.geo->m_start};
    for (int i = 0; i < NSTATES; ++i) y0[i] = y[i];
}

static void nominals(pam_system s, const double *y0, double *nominal)
{
    (void)s;
    for (int i = 0; i < NSTATES; ++i) nominal[i] = i == V ? 1.0 : i < ML ? 1e5 : y0[i];
}

/* reading 4: R*T_S/V0 for the whole volume, times the lumped_factor option (the printed
 * eq. 28 has the factor 2 of a half-volume) */
static double lumped_coefficient(pam_system s)
{
    return s.geo->cap * s.par->lumped_factor * s.geo->RT / s.geo->V0;
}

static int rhs(pam_system s, const pam_drive *d, const double *y, double *ydot)
{
    static const int positive[] = {P12, P22, P, ML, M};
    if (!pam_layout_physical(y, NSTATES, positive, 5)) return 1;
    const double G_1 = pam_pipeline_rhs(s, d, y, PIPE, ydot);
    ydot[P] = lumped_coefficient(s) * G_1; /* eq. 28 */
    ydot[M] = G_1;                         /* eq. 29 */
    return 0;
}

static void jacobian(pam_system s, const pam_drive *d, const double *y, ode_jac_add add, void *ctx)
{
    double G1_a, G1_b;
    pam_pipeline_jacobian(s, d, y, PIPE, add, ctx, &G1_a, &G1_b);
    const double c = lumped_coefficient(s);
    add(ctx, P, P22, c * G1_a);
    add(ctx, P, P, c * G1_b);
    add(ctx, M, P22, G1_a);
    add(ctx, M, P, G1_b);
}

static void outputs(pam_system s, const pam_drive *d, const double *y, double *out)
{
    out[PAM_OUT_P2] = y[P]; /* section 7: in Model 2 the output is p */
    out[PAM_OUT_P1] = y[P];
    out[PAM_OUT_V0] = 0.0;
    out[PAM_OUT_M] = y[M];
    pam_pipeline_outputs(s, d, y, PIPE, y[M], out);
}

static void profile(pam_system s, const double *y, double *pipeline, double *bladder)
{
    (void)s;
    pipeline[0] = y[P12], pipeline[1] = y[P22], bladder[0] = y[P];
}

const pam_layout PAM_LAYOUT_MODEL2 = {"Model 2, one-cell pipeline and lumped bladder",
                                      pam_layout_dense,
                                      1,
                                      nstates,
                                      initial_state,
                                      nominals,
                                      rhs,
                                      jacobian,
                                      outputs,
                                      profile};
