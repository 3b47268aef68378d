/* muscle.fmu is the FMI 2.0 glue with the muscle unit: the muscle, its load and its solver. */
#include "muscle_config.h"

const fmu_unit_class *fmu_unit(void) { return &MUSCLE_UNIT; }
