/* pam.fmu is the FMI 2.0 glue with the pam unit: the model and its solver. */
#include "pam_config.h"

const fmu_unit_class *fmu_unit(void) { return &PAM_UNIT; }
