/* The one configuration block of a controller.fmu instance: the input and the law's
 * parameters, each written through the one table of variables. */
#ifndef CONTROLLER_CONFIG_H
#define CONTROLLER_CONFIG_H

#include "controller_law.h"
#include "fmu_unit.h"

typedef struct controller_config {
    controller_params par;
} controller_config;

/* The computed variables, in the order of the value references from CONTROLLER_VR_DUTY. */
enum { CONTROLLER_OUT_DUTY, CONTROLLER_OUT_E, CONTROLLER_OUT_INTEGRAL, CONTROLLER_NOUT };

/* The table of settable variables (name, reference, kind, start, bounds), the names
 * of the computed ones in CONTROLLER_OUT_* order, and the GUID of the model
 * description. */
#define CONTROLLER_NVARIABLES 6
extern const fmu_var CONTROLLER_VARIABLES[CONTROLLER_NVARIABLES];
extern const char *const CONTROLLER_OUTPUT_NAMES[];
extern const char CONTROLLER_GUID[];

/* controller.fmu's unit: the sampled law (controller_unit.c). */
extern const fmu_unit_class CONTROLLER_UNIT;

#endif
