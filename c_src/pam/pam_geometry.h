/* What follows from the parameters once: areas, volumes, orifice coefficients and the
 * gas present at the start. */
#ifndef PAM_GEOMETRY_H
#define PAM_GEOMETRY_H

#include "pam_flow_laws.h"
#include "pam_params.h"

typedef struct {
    double fL, VL, f0, V0;            /* line areas and volumes; reading 1: fL = pi*D_L^2/4 */
    pam_orifice orifice_S, orifice_1; /* supply and PAM inlet orifices, eqs. 21, 22 */
    double RT;
    double cap;               /* factor on every dp/dt: 1 isothermal, k adiabatic */
    double mL_start, m_start; /* gas in pipeline and bladder at p_init */
} pam_geometry;

void pam_geometry_init(pam_geometry *g, const pam_params *p);

#endif
