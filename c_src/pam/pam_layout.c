/* What every state layout of pam_layout.h shares: the choice of layout, the check of a
 * physical state, and the flows through the supply and the bladder inlet orifices. */
#include "pam_layout.h"

#include <math.h>

const pam_layout *pam_layout_for(const pam_params *par)
{
    if (par->N_L > 1 || par->N_0 > 1) return &PAM_LAYOUT_LINES;
    return par->model == PAM_MODEL_LUMPED ? &PAM_LAYOUT_MODEL2 : &PAM_LAYOUT_MODEL1;
}

int pam_layout_dense(const pam_params *par)
{
    (void)par;
    return 0;
}

int pam_layout_physical(const double *y, int n, const int *positive, int npositive)
{
    for (int i = 0; i < n; ++i)
        if (!isfinite(y[i])) return 0;
    for (int i = 0; i < npositive; ++i)
        if (!(y[positive[i]] > 0.0)) return 0;
    return 1;
}

double pam_supply_flow(pam_system s, const pam_drive *d, double p_in, double *d_pin)
{
    const pam_orifice *o = &s.geo->orifice_S;
    double d_up, d_hi, d_lo;
    if (d->area <= 0.0 || d->area >= 1.0) return pam_orifice_eval(o, d->pS, p_in, &d_up, d_pin);
    /* mid-switch: both passages open in part; each flow is proportional to its area */
    const double hi = pam_orifice_eval(o, s.par->p_supply, p_in, &d_up, &d_hi);
    const double lo = pam_orifice_eval(o, s.par->p_A, p_in, &d_up, &d_lo);
    *d_pin = d->area * d_hi + (1.0 - d->area) * d_lo;
    return d->area * hi + (1.0 - d->area) * lo;
}

double pam_inlet_flow(pam_system s, double p_end, double p_bladder, double *d_end,
                      double *d_bladder)
{
    return pam_orifice_eval(&s.geo->orifice_1, p_end, p_bladder, d_end, d_bladder);
}
