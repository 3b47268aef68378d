/* The state of one FMI 2.0 instance, shared by the FMI 2.0 glue files: the part every FMI
 * version has (fmu_glue.h) and the master's callbacks. No globals: everything an
 * instance needs lives here, so instances in one process stay independent. The glue
 * serves any unit of fmu_unit.h. */
#ifndef FMI2_INSTANCE_H
#define FMI2_INSTANCE_H

#include "fmi2Functions.h"
#include "fmu_glue.h"

/* FMI 2.0 co-simulation states (section 4.2.4), one bit each so that a function's
 * rule is one mask. */
enum {
    ST_INSTANTIATED = 1 << 0,
    ST_INIT = 1 << 1,
    ST_STEP_COMPLETE = 1 << 2,
    ST_STEP_FAILED = 1 << 3,
    ST_TERMINATED = 1 << 4,
    ST_ERROR = 1 << 5
};

/* The functions whose calls the state machine rules, in fmi2_rules.c's table. Setting
 * a variable has two rules, one per causality. */
typedef enum {
    FN_SET_DEBUG_LOGGING,
    FN_SETUP_EXPERIMENT,
    FN_ENTER_INIT,
    FN_EXIT_INIT,
    FN_TERMINATE,
    FN_RESET,
    FN_DO_STEP,
    FN_GET_REAL,
    FN_GET_INTEGER,
    FN_GET_BOOLEAN,
    FN_GET_STRING,
    FN_SET_REAL,
    FN_SET_INTEGER,
    FN_SET_BOOLEAN,
    FN_SET_STRING,
    FN_SET_INPUT,
    FN_SET_PARAMETER,
    FN_GET_STATUS,
    FN_GET_REAL_STATUS,
    FN_GET_INTEGER_STATUS,
    FN_GET_BOOLEAN_STATUS,
    FN_GET_STRING_STATUS,
    FN_GET_FMU_STATE,
    FN_SET_FMU_STATE,
    FN_FREE_FMU_STATE,
    FN_SERIALIZED_SIZE,
    FN_SERIALIZE,
    FN_DESERIALIZE,
    FN_COUNT
} fmi2_function;

/* The shared part first, so that an instance is its fmu_instance too. */
typedef struct {
    fmu_instance fmu;
    fmi2CallbackFunctions cb;
} fmi2_instance;

/* What the shared code knows of FMI 2.0 (fmi2_log.c). */
extern const fmu_glue FMI2_GLUE;

/* The one call-sequence check: 1 if fn may be called in the instance's state, else
 * logs, moves to the error state and returns 0. A NULL instance is never allowed. */
int fmi2_allowed(fmi2_instance *inst, fmi2_function fn);
/* fn's name and whether its rule admits the state, for messages and other rules */
const char *fmi2_function_name(fmi2_function fn);
int fmi2_rule_admits(fmi2_function fn, unsigned state);

#endif
