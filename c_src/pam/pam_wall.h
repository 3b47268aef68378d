/* What the wall does to the gas of a segmented line beyond quasi-steady friction: the
 * unsteady wall shear (Zielke's laminar weighting function, Vardy and Brown's turbulent
 * one) and the heat exchanged with an isothermal wall, both as sums of exponentials
 * (pam_kernels.h), each term one ODE state. The coefficients here depend on the flow
 * state; their derivatives serve the analytic Jacobian. */
#ifndef PAM_WALL_H
#define PAM_WALL_H

#include "pam_kernels.h"

/* The shear memory at Reynolds number Re: the unsteady pressure loss of a segment is
 * (16 mu dx/D^2) * sum weight[k] * y[k], where each state y[k] follows
 * dy/dt = -(nu/R^2) (rate[k] + shift) y + dv/dt. Laminar below Re 2300 (Zielke),
 * turbulent above 4000 (Vardy and Brown: the short-time kernel with every rate raised
 * by 1/C*), blended linearly between, as the quasi-steady friction is. */
typedef struct {
    int terms;
    const double *rate;
    double weight[PAM_KERNEL_MAX_TERMS], weight_Re[PAM_KERNEL_MAX_TERMS];
    double shift, shift_Re;
} pam_shear_memory;

void pam_shear_memory_at(double Re, pam_shear_memory *m);

/* The number of memory states of a segment and of a node. */
int pam_shear_terms(void);
int pam_heat_terms(void);

/* The heat memory of a node: radial heat conduction to an isothermal wall, the
 * mechanism behind the frequency-dependent polytropic factor of Kirchhoff (1868, "Ueber
 * den Einfluss der Wärmeleitung in einem Gase auf die Schallbewegung") that Bergh and
 * Tijdeman (1965) use. With theta[k] its states (K) and theta their sum, the mean gas
 * temperature excess over T_S, each obeys
 * dtheta[k]/dt = -rate[k] * alpha/R^2 * theta[k] + weight[k] * c * dp/dt,
 * c = ((k-1)/k) T_S/p (pam_lines.c solves the coupling with dp/dt). */
extern const pam_kernel *const PAM_HEAT_KERNEL;

#endif
