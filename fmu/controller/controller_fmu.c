/* controller.fmu is the FMI 2.0 glue with the controller unit: the sampled position law. */
#include "controller_config.h"

const fmu_unit_class *fmu_unit(void) { return &CONTROLLER_UNIT; }
