/* The one configuration block of a pam.fmu instance: the physics' parameters and the
 * solver's settings, each written through the one table of variables. */
#ifndef PAM_CONFIG_H
#define PAM_CONFIG_H

#include "cvode_solver.h"
#include "fmu_unit.h"
#include "pam_model.h"
#include "pam_params.h"

typedef struct pam_config {
    pam_params model;
    cvode_solver_settings solver;
} pam_config;

/* The table of settable variables (name, reference, kind, start, bounds), the names
 * of the computed ones in PAM_OUT_* order, and the GUID of modelDescription.xml. */
#define PAM_NVARIABLES 39
extern const fmu_var PAM_VARIABLES[PAM_NVARIABLES];
extern const char *const PAM_OUTPUT_NAMES[];
extern const char PAM_GUID[];

/* pam.fmu's unit: the model and its solver (pam_unit.c). */
extern const fmu_unit_class PAM_UNIT;
/* A running unit's model and state vector, read by pam3.fmu's arrays and events
 * (pam_fmi3_binding.c), which FMI 2.0 has no place for. */
const pam_model *pam_unit_model(const void *unit);
const double *pam_unit_state(const void *unit);

#endif
