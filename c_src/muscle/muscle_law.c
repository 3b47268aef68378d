/* The force law of a FESTO DMSP-10-250 and the end stops of its load (docs/muscle.md).
 *
 * Force: F = max(0, f), f = (pi D0^2/4) p_g (a (1 - epsilon kappa)^2 - b) - F_el(kappa),
 * a = 3/tan^2(alpha0), b = 1/sin^2(alpha0): the ideal braid of Chou and Hannaford
 * (1996) with the end-effect factor epsilon of Tondu and Lopez (2000), less the
 * bladder's elastic resistance F_el = F_e0 + F_e1 (1 - exp(-kappa/kappa_e)). The
 * defaults of muscle_variables.c are a least-squares fit to the force map of a
 * DMSP-10-250 that Martens and Boblan measured (Actuators 2017, 6(4), 33, Appendix,
 * Table A2: 0.5..6.5 bar, contraction 0..20.8 %); docs/muscle.md gives the fit and its
 * error. */
#include "muscle_law.h"

#include <math.h>

static const double PI = 3.14159265358979323846;

void muscle_law_init(muscle_law *law, const muscle_law_params *p)
{
    const double t = tan(p->alpha0), s = sin(p->alpha0);
    law->p = *p;
    law->area = PI * p->D0 * p->D0 / 4.0;
    law->a = 3.0 / (t * t);
    law->b = 1.0 / (s * s);
}

/* max(f, 0) with its corner rounded over [0, w] by 2 f^2/w - f^3/w^2: continuous with
 * its slope, so that CVODE's Newton iteration does not chatter where a muscle goes
 * slack or a stop lets go, and exactly f from w on, so that no force is offset. */
static double rounded_max0(double f, double w, double *slope)
{
    if (f <= 0.0) {
        *slope = 0.0;
        return 0.0;
    }
    if (f >= w) {
        *slope = 1.0;
        return f;
    }
    const double r = f / w;
    *slope = r * (4.0 - 3.0 * r);
    return f * r * (2.0 - r);
}

muscle_value muscle_law_force(const muscle_law *law, double p_gauge, double kappa)
{
    const muscle_law_params *p = &law->p;
    const double u = 1.0 - p->epsilon * kappa;
    const double braid = law->area * (law->a * u * u - law->b); /* N per Pa */
    const double braid_dk = -2.0 * law->area * law->a * p->epsilon * u;
    double elastic, elastic_dk;
    if (kappa >= 0.0) {
        const double e = exp(-kappa / p->kappa_e);
        elastic = p->F_e0 + p->F_e1 * (1.0 - e);
        elastic_dk = p->F_e1 * e / p->kappa_e;
    } else {
        /* stretched beyond full length (only inside the lower stop's compliance): the
         * tangent, since the exponential would grow without bound there */
        elastic = p->F_e0 + p->F_e1 * kappa / p->kappa_e;
        elastic_dk = p->F_e1 / p->kappa_e;
    }
    double slope;
    muscle_value F;
    F.value = rounded_max0(p_gauge * braid - elastic, MUSCLE_FORCE_ROUNDING, &slope);
    F.d1 = slope * braid;
    F.d2 = slope * (p_gauge * braid_dk - elastic_dk);
    return F;
}

muscle_value muscle_stop_force(double k_stop, double c_stop, double depth, double rate)
{
    /* the depth's contact is rounded too: the spring starts with zero slope and the
     * damper with zero strength, so that neither force jumps when the load touches at
     * speed; the push is never a pull, even when the load leaves the stop faster than
     * the spring relaxes */
    double engaged, total_slope;
    const double s = rounded_max0(depth, MUSCLE_STOP_ROUNDING, &engaged);
    double engaged_dd = 0.0;
    if (depth > 0.0 && depth < MUSCLE_STOP_ROUNDING)
        engaged_dd = (4.0 - 6.0 * depth / MUSCLE_STOP_ROUNDING) / MUSCLE_STOP_ROUNDING;
    const double push = k_stop * s + c_stop * engaged * rate;
    muscle_value F;
    F.value = rounded_max0(push, MUSCLE_FORCE_ROUNDING, &total_slope);
    F.d1 = total_slope * (k_stop * engaged + c_stop * engaged_dd * rate);
    F.d2 = total_slope * c_stop * engaged;
    return F;
}
