/* The orifice laws (the paper's and ISO 6358's) and the pipe friction of
 * pam_flow_laws.h, each with its partial derivatives for the analytic Jacobian. */
#include "pam_flow_laws.h"

#include <math.h>

/* sqrt(x) has an infinite slope at x = 0, where an orifice flow reverses; below x0 a
 * cubic that matches sqrt in value and slope at x0 replaces it (section 4). Also gives
 * the partial derivatives with respect to x and x0. */
static double regularised_sqrt(double x, double x0, double *dr_dx, double *dr_dx0)
{
    if (x >= x0) {
        const double r = sqrt(x);
        *dr_dx = r > 0.0 ? 0.5 / r : 0.0;
        *dr_dx0 = 0.0;
        return r;
    }
    const double s = sqrt(x0), q = x / x0;
    *dr_dx = (1.5 - q) / s;
    *dr_dx0 = 0.75 * q * (q - 1.0) / s;
    return x / s * (1.5 - 0.5 * q);
}

double pam_orifice_flow_d(double pa, double pb, double beta, double k, double dp_reg,
                          double *dQ_dpa, double *dQ_dpb)
{
    double r_x, r_x0;
    if (pa >= pb) {
        const double r = regularised_sqrt(pa * pa - pb * pb, dp_reg * (pa + pb), &r_x, &r_x0);
        *dQ_dpa = beta * (2.0 * pa * r_x + dp_reg * r_x0);
        *dQ_dpb = beta * (-2.0 * pb * r_x + dp_reg * r_x0);
        return beta * r;
    }
    /* backward flow: emptying towards a, with the factor (upstream/downstream)^((k-1)/2k)
     * that eqs. 21 and 27 print */
    const double e = (k - 1.0) / (2.0 * k);
    const double phi = pow(pb / pa, e);
    const double r = regularised_sqrt(pb * pb - pa * pa, dp_reg * (pa + pb), &r_x, &r_x0);
    *dQ_dpa = -beta * (-e * phi / pa * r + phi * (-2.0 * pa * r_x + dp_reg * r_x0));
    *dQ_dpb = -beta * (e * phi / pb * r + phi * (2.0 * pb * r_x + dp_reg * r_x0));
    return -beta * phi * r;
}

/* The forward ISO 6358 flow, pa >= pb. With u = (1 - pb/pa)/(1 - b) the ellipse is
 * sqrt(x), x = u (2 - u), choked (x = 1) from u = 1 on; near equal pressures x is about
 * 2u, and the same regularised root as the paper's law keeps the slope finite. */
static double iso_forward(double pa, double pb, double K, double b, double dp_reg, double *d_pa,
                          double *d_pb)
{
    const double u = (1.0 - pb / pa) / (1.0 - b);
    if (u >= 1.0) {
        *d_pa = K;
        *d_pb = 0.0;
        return K * pa;
    }
    const double u_pa = pb / (pa * pa) / (1.0 - b), u_pb = -1.0 / (pa * (1.0 - b));
    const double u0 = fmin(dp_reg / (pa * (1.0 - b)), 1.0), u0_pa = -u0 / pa;
    double r_x, r_x0;
    const double psi = regularised_sqrt(u * (2.0 - u), u0 * (2.0 - u0), &r_x, &r_x0);
    const double x_u = 2.0 - 2.0 * u, x0_u0 = 2.0 - 2.0 * u0;
    *d_pa = K * psi + K * pa * (r_x * x_u * u_pa + r_x0 * x0_u0 * u0_pa);
    *d_pb = K * pa * r_x * x_u * u_pb;
    return K * pa * psi;
}

double pam_iso6358_flow_d(double pa, double pb, double K, double b, double dp_reg, double *dQ_dpa,
                          double *dQ_dpb)
{
    if (pa >= pb) return iso_forward(pa, pb, K, b, dp_reg, dQ_dpa, dQ_dpb);
    /* the same law the other way: an isothermal gas has no temperature factor to add */
    const double q = iso_forward(pb, pa, K, b, dp_reg, dQ_dpb, dQ_dpa);
    *dQ_dpa = -*dQ_dpa;
    *dQ_dpb = -*dQ_dpb;
    return -q;
}

double pam_orifice_eval(const pam_orifice *o, double pa, double pb, double *dQ_dpa, double *dQ_dpb)
{
    if (o->law == PAM_ORIFICE_ISO6358)
        return pam_iso6358_flow_d(pa, pb, o->coefficient, o->b, o->dp_reg, dQ_dpa, dQ_dpb);
    return pam_orifice_flow_d(pa, pb, o->coefficient, o->k, o->dp_reg, dQ_dpa, dQ_dpb);
}

static const double RE_LAMINAR = 2300.0, RE_TURBULENT = 4000.0;

/* above Re 2300 the air resistance coefficient printed after eq. 2 is Blasius' (reading 6) */
static double blasius(double re) { return 0.3164 / pow(re, 0.25); }

double pam_friction_loss_d(int reynolds, double lambda, double mu, double Lx, double Dx, double Vx,
                           double mx, double v, double *dF_dv, double *dF_dm)
{
    const double rho = mx / Vx, K = Lx / (2.0 * Dx);
    /* with F = lambda(Re)*K*rho*v*|v| and Re = rho*|v|*Dx/mu, lambda_re_re is
     * Re*dlambda/dRe: dF/dv = K*rho*|v|*(Re*lambda' + 2*lambda) and
     * dF/drho = K*v*|v|*(Re*lambda' + lambda) */
    double lambda_re_re = 0.0;
    if (reynolds) {
        const double re = rho * fabs(v) * Dx / mu;
        /* laminar 64/Re written so that v -> 0 stays finite (section 9) */
        if (re <= RE_LAMINAR) {
            *dF_dv = 32.0 * mu * Lx / (Dx * Dx);
            *dF_dm = 0.0;
            return 32.0 * mu * Lx * v / (Dx * Dx);
        }
        if (re >= RE_TURBULENT) {
            lambda = blasius(re);
            lambda_re_re = -0.25 * lambda;
        } else {
            const double slope =
                (blasius(RE_TURBULENT) - 64.0 / RE_LAMINAR) / (RE_TURBULENT - RE_LAMINAR);
            lambda = 64.0 / RE_LAMINAR + slope * (re - RE_LAMINAR);
            lambda_re_re = slope * re;
        }
    }
    /* eq. 2 with the mean density rho = mx/Vx of eq. 19, which is eqs. 20, 26:
     * lambda*(Lx/Dx)*mx*v*|v|/(2*Vx) */
    *dF_dv = K * rho * fabs(v) * (lambda_re_re + 2.0 * lambda);
    *dF_dm = K * v * fabs(v) * (lambda_re_re + lambda) / Vx;
    return lambda * K * rho * v * fabs(v);
}
