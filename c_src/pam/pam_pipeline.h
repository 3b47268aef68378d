/* The one-cell line of the paper: one moving gas mass between two half-volumes. Its
 * momentum equation serves the pipeline (eq. 4) and Model 1's bladder (eq. 23); its
 * pipeline rows serve Model 1 and Model 2 alike. */
#ifndef PAM_PIPELINE_H
#define PAM_PIPELINE_H

#include "pam_layout.h"

/* Momentum and mean flow of a line of length Lx, diameter Dx, volume Vx, area fx whose
 * gas mass mx moves at v between pressures pin and pout (pout already the held p*
 * when the start-up rule applies), with the partial derivatives. */
typedef struct {
    double G, dG_dv, dG_dm;                     /* mean mass flow mx*v/Lx, eq. 12 */
    double dv, dv_dv, dv_dm, dv_dpin, dv_dpout; /* dv/dt, eqs. 4 and 23 */
} pam_line_terms;

pam_line_terms pam_line_momentum(const pam_params *p, double Lx, double Dx, double Vx, double fx,
                                 double pin, double pout, int pout_held, double mx, double v);

/* Where the pipeline's quantities sit in a one-cell state vector; inlet is the
 * bladder pressure that the second orifice feeds. */
typedef struct {
    int v, p12, p22, inlet, mL;
} pam_pipe_index;

/* The pipeline rows (eqs. 4, 12, 13, 18, 20, 21, 22, and the mass balance of reading 2):
 * ydot of v, p12, p22 and mL. Returns G_1, the flow into the bladder. */
double pam_pipeline_rhs(pam_system s, const pam_drive *d, const double *y, pam_pipe_index x,
                        double *ydot);

/* The same rows of the Jacobian, and dG_1/dp22, dG_1/dinlet for the bladder's rows. */
void pam_pipeline_jacobian(pam_system s, const pam_drive *d, const double *y, pam_pipe_index x,
                           ode_jac_add add, void *ctx, double *G1_dp22, double *G1_dinlet);

/* The pipeline's outputs (p12, p22, v, mL), the flows through both orifices, and the
 * mass delivered, for a bladder whose gas mass is m. */
void pam_pipeline_outputs(pam_system s, const pam_drive *d, const double *y, pam_pipe_index x,
                          double m, double *out);

#endif
