/* The one configuration block of a muscle.fmu instance: the input and the parameters
 * of the muscle and its load, each written through the one table of variables. */
#ifndef MUSCLE_CONFIG_H
#define MUSCLE_CONFIG_H

#include "fmu_unit.h"
#include "muscle_model.h"

typedef struct muscle_config {
    muscle_params par;
} muscle_config;

/* The table of settable variables (name, reference, kind, start, bounds), the names
 * of the computed ones in MUSCLE_OUT_* order, and the GUID of the model description. */
#define MUSCLE_NVARIABLES 16
extern const fmu_var MUSCLE_VARIABLES[MUSCLE_NVARIABLES];
extern const char *const MUSCLE_OUTPUT_NAMES[];
extern const char MUSCLE_GUID[];

/* muscle.fmu's unit: the model and its solver (muscle_unit.c). */
extern const fmu_unit_class MUSCLE_UNIT;

#endif
