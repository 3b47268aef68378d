/* The combinations of parameters that single bounds cannot express (pam_params.h):
 * refused with a message naming the variables. */
#include "pam_params.h"

#include <stdio.h>

int pam_params_check(const pam_params *par, char *msg, size_t msg_len)
{
    if (par->model == PAM_MODEL_LUMPED && par->N_0 > 1) {
        snprintf(msg, msg_len,
                 "N_0 = %d is not accepted with model = 2: the lumped bladder has no segments",
                 par->N_0);
        return -1;
    }
    if (par->G_from_mL && (par->N_L > 1 || par->N_0 > 1)) {
        snprintf(msg, msg_len,
                 "G_from_mL = true is not accepted with N_L = %d, N_0 = %d: it is a reading of the "
                 "one-cell eq. 24",
                 par->N_L, par->N_0);
        return -1;
    }
    const int segmented = par->N_L > 1 || par->N_0 > 1;
    if (!segmented && par->friction == PAM_FRICTION_UNSTEADY) {
        snprintf(msg, msg_len,
                 "friction = 3 is not accepted with N_L = N_0 = 1: the unsteady wall shear lives "
                 "in segmented lines (set N_L or N_0 > 1)");
        return -1;
    }
    if (!segmented && par->capacitance == PAM_CAPACITANCE_HEAT) {
        snprintf(msg, msg_len,
                 "capacitance = 3 is not accepted with N_L = N_0 = 1: the heat exchange with the "
                 "wall lives in segmented lines (set N_L or N_0 > 1)");
        return -1;
    }
    if (par->capacitance == PAM_CAPACITANCE_HEAT && par->model == PAM_MODEL_LUMPED &&
        par->lumped_factor != 1.0) {
        snprintf(msg, msg_len,
                 "lumped_factor = %g is not accepted with capacitance = 3: it is a reading of the "
                 "isothermal eq. 28, and the heat exchange needs the bladder's true density",
                 par->lumped_factor);
        return -1;
    }
    return 0;
}
