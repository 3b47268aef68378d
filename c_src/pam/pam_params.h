/* The parameters of the physics (docs/model.md, section 2) and the choices of law.
 * Plain data: the one table of settable variables (pam_variables.c) writes them. */
#ifndef PAM_PARAMS_H
#define PAM_PARAMS_H

#include <stddef.h>

enum { PAM_MODEL_DISTRIBUTED = 1, PAM_MODEL_LUMPED = 2 };
enum { PAM_WAVE_SQUARE = 1, PAM_WAVE_SINE = 2, PAM_WAVE_DIRECT = 3 };
/* friction: the paper's constant lambda; Reynolds-dependent quasi-steady; and that plus
 * the unsteady wall shear of the flow's history (segmented lines) */
enum { PAM_FRICTION_CONSTANT = 1, PAM_FRICTION_REYNOLDS = 2, PAM_FRICTION_UNSTEADY = 3 };
/* capacitance: isothermal (the paper); adiabatic small-signal; heat exchange with the
 * wall, isothermal at low frequency and adiabatic at high (segmented lines) */
enum { PAM_CAPACITANCE_ISOTHERMAL = 1, PAM_CAPACITANCE_ADIABATIC = 2, PAM_CAPACITANCE_HEAT = 3 };

/* p_supply and duty are the FMU's inputs: they may change between communication
 * points; everything else is fixed once initialisation ends. */
typedef struct pam_params {
    double p_supply, duty;
    int model, waveform, friction, G_from_mL;
    int N_L, N_0, capacitance;
    int orifice_S, orifice_1; /* the law of each orifice: 1 the paper's, 2 ISO 6358 */
    double n, L, D_L, d, zeta, L0, D0, d1, zeta1;
    double R, k, T_S, c, lambda, p_A, p_init, mu, dp_reg, lumped_factor, Pr;
    double C_S, b_S, C_1, b_1; /* ISO 6358 sonic conductances and critical ratios */
    double t_open, t_close;    /* the valve's switching times (square PWM) */
} pam_params;

#define PAM_MAX_SEGMENTS 256

/* The combinations of values that single-parameter bounds cannot express: 0, or -1
 * with a message naming the parameters. */
int pam_params_check(const pam_params *par, char *msg, size_t msg_len);

#endif
