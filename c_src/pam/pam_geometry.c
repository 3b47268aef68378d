/* The geometry of pam_geometry.h, derived once from the parameters: areas, volumes,
 * each orifice's law and coefficient, the initial masses. */
#include "pam_geometry.h"

#include <math.h>

static const double PI = 3.14159265358979323846;

/* The paper's beta = A/sqrt(zeta*R*T_S) (eqs. 21, 22), or ISO 6358's K = C*rho0*sqrt(T0/T_S). */
static pam_orifice orifice(const pam_params *p, int law, double d, double zeta, double C, double b,
                           double RT)
{
    pam_orifice o = {law, 0.0, b, p->k, p->dp_reg};
    o.coefficient = law == PAM_ORIFICE_ISO6358 ? C * PAM_ISO_RHO0 * sqrt(PAM_ISO_T0 / p->T_S)
                                               : (PI * d * d / 4.0) / sqrt(zeta * RT);
    return o;
}

void pam_geometry_init(pam_geometry *g, const pam_params *p)
{
    g->fL = PI * p->D_L * p->D_L / 4.0; /* reading 1: an area, not pi*D_L/4 */
    g->VL = g->fL * p->L;
    g->f0 = PI * p->D0 * p->D0 / 4.0;
    g->V0 = g->f0 * p->L0;
    g->RT = p->R * p->T_S;
    g->cap = p->capacitance == PAM_CAPACITANCE_ADIABATIC ? p->k : 1.0;
    g->orifice_S = orifice(p, p->orifice_S, p->d, p->zeta, p->C_S, p->b_S, g->RT);
    g->orifice_1 = orifice(p, p->orifice_1, p->d1, p->zeta1, p->C_1, p->b_1, g->RT);
    g->mL_start = p->p_init * g->VL / g->RT;
    g->m_start = p->p_init * g->V0 / g->RT;
}
