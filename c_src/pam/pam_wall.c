/* The wall's memory of pam_wall.h: the terms of the unsteady shear and of the heat
 * exchange, and the shear memory's weights and rates at a Reynolds number. */
#include "pam_wall.h"

#include <math.h>

static const double RE_LAMINAR = 2300.0, RE_TURBULENT = 4000.0;

const pam_kernel *const PAM_HEAT_KERNEL = &PAM_KERNEL_THERMAL;

int pam_shear_terms(void) { return PAM_KERNEL_ZIELKE.terms; }

int pam_heat_terms(void) { return PAM_KERNEL_THERMAL.terms; }

/* Vardy and Brown's decay rate 1/C* = Re^kappa/12.86, kappa = log10(15.29/Re^0.0567),
 * and its derivative with respect to Re. */
static double vardy_brown_rate(double Re, double *d_Re)
{
    const double kappa = log10(15.29) - 0.0567 * log10(Re);
    const double rate = exp(kappa * log(Re)) / 12.86;
    *d_Re = rate * (kappa / Re - 0.0567 * log(Re) / (Re * log(10.0)));
    return rate;
}

void pam_shear_memory_at(double Re, pam_shear_memory *m)
{
    /* both kernels share their rates (tools/kernels.py fits them so), so that the
     * states keep their meaning when the flow turns turbulent */
    const pam_kernel *lam = &PAM_KERNEL_ZIELKE, *turb = &PAM_KERNEL_STOKES;
    m->terms = lam->terms;
    m->rate = lam->rate;
    double s = 0.0, s_Re = 0.0, c = 0.0, c_Re = 0.0;
    if (Re > RE_LAMINAR) {
        const double c_at = vardy_brown_rate(fmax(Re, RE_LAMINAR), &c_Re);
        if (Re < RE_TURBULENT) {
            s = (Re - RE_LAMINAR) / (RE_TURBULENT - RE_LAMINAR);
            s_Re = 1.0 / (RE_TURBULENT - RE_LAMINAR);
            c_Re = s * c_Re + s_Re * c_at;
            c = s * c_at;
        } else {
            s = 1.0;
            c = c_at;
        }
    } else {
        c_Re = 0.0;
    }
    m->shift = c;
    m->shift_Re = c_Re;
    for (int k = 0; k < m->terms; ++k) {
        m->weight[k] = (1.0 - s) * lam->weight[k] + s * turb->weight[k];
        m->weight_Re[k] = s_Re * (turb->weight[k] - lam->weight[k]);
    }
}
