/* Sums of exponentials for the memory of a gas in a tube: the wall shear that follows
 * the history of the flow's acceleration (unsteady friction), and the heat exchanged
 * with the wall that follows the history of the pressure (frequency-dependent
 * polytropic behaviour). Each term is one extra ODE state. The coefficients are fitted
 * to the exact laminar results for a circular tube by tools/kernels.py, which
 * writes pam_kernels.c and states the accuracy reached. */
#ifndef PAM_KERNELS_H
#define PAM_KERNELS_H

#define PAM_KERNEL_MAX_TERMS 16

/* weight[k] * exp(-rate[k] * tau) summed over terms, tau a dimensionless time. */
typedef struct {
    int terms;
    double weight[PAM_KERNEL_MAX_TERMS];
    double rate[PAM_KERNEL_MAX_TERMS];
} pam_kernel;

/* Zielke's laminar weighting function W(tau), tau = nu*t/R^2: the unsteady wall shear
 * is (2*mu/R) * integral of W(t - u) dv/du du. */
extern const pam_kernel PAM_KERNEL_ZIELKE;

/* The short-time part of it alone, 1/(2*sqrt(pi*tau)): Vardy and Brown's turbulent
 * weighting function is this times exp(-tau/C*), i.e. the same terms with every rate
 * raised by 1/C*(Re). */
extern const pam_kernel PAM_KERNEL_STOKES;

/* Radial heat conduction to an isothermal wall: the mean gas temperature follows the
 * pressure through H(s) = sum of weight[k] * s/(s + rate[k]), s in units of
 * alpha/R^2 (alpha = nu/Pr the thermal diffusivity), with the weights summing to 1 so
 * that the high-frequency limit is exactly adiabatic. */
extern const pam_kernel PAM_KERNEL_THERMAL;

#endif
