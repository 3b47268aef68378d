/* The state of one FMI 3.0 co-simulation instance, shared by the FMI 3.0 glue files: the
 * part every FMI version has (fmu_glue.h), the master's callbacks and what it allowed at
 * instantiation. No globals. */
#ifndef FMI3_INSTANCE_H
#define FMI3_INSTANCE_H

#include "fmi3Functions.h"
#include "fmi3_unit.h"
#include "fmu_glue.h"

/* The states of FMI 3.0's co-simulation state machine, one bit each. This FMU has no
 * event mode, no tunable structural parameters (so no reconfiguration mode) and no
 * intermediate update; an fmi3Error leaves an instance terminated, as FMI 3.0 says. */
enum {
    S3_INSTANTIATED = 1 << 0,
    S3_CONFIGURATION = 1 << 1,
    S3_INIT = 1 << 2,
    S3_STEP = 1 << 3,
    S3_TERMINATED = 1 << 4
};

/* The rules of fmi3_rules.c's table: one per group of functions that FMI 3.0 allows in
 * the same states. Setting a variable has a rule per causality besides. */
typedef enum {
    R3_ANY,
    R3_ENTER_CONFIGURATION,
    R3_EXIT_CONFIGURATION,
    R3_ENTER_INIT,
    R3_EXIT_INIT,
    R3_TERMINATE,
    R3_DO_STEP,
    R3_GET,
    R3_SET,
    R3_SET_INPUT,
    R3_SET_PARAMETER,
    R3_SET_STRUCTURAL,
    R3_COUNT
} fmi3_rule;

/* The shared part first, so that an instance is its fmu_instance too. */
typedef struct {
    fmu_instance fmu;
    const fmi3_unit_class *cls3;
    fmi3InstanceEnvironment env;
    fmi3LogMessageCallback log_message; /* may be NULL: then nothing is logged */
    int early_return_allowed;
    double *before_step; /* the unit's primary data at a step's start, to go back to */
    size_t before_step_len;
} fmi3_instance;

/* What the shared code knows of FMI 3.0 (fmi3_log.c). */
extern const fmu_glue FMI3_GLUE;

/* An instance that exists only to tell the master why none could be made: errors on,
 * through its logMessage, under the name it asked for. */
void fmi3_probe(fmi3_instance *probe, fmi3String name, fmi3InstanceEnvironment env,
                fmi3LogMessageCallback log_message);

/* The one call-sequence check: 1 if rule admits the instance's state, else logs "fn: not
 * allowed in state ...", terminates the instance and returns 0. NULL is never allowed. */
int fmi3_allowed(fmi3_instance *inst, const char *fn, fmi3_rule rule);
int fmi3_rule_admits(fmi3_rule rule, unsigned state);

/* fmi3Error for a function whose capability modelDescription.xml declares false. */
fmi3Status fmi3_unsupported(fmi3Instance instance, const char *fn, const char *why);

/* The FMI 3.0 type of table row row, and whether it is a structural parameter. */
int fmi3_row_type(const fmi3_instance *inst, int row);
int fmi3_row_structural(const fmi3_instance *inst, int row);
/* The index of vr among the unit's arrays, or -1; an array's length now. */
int fmi3_array_index(const fmi3_instance *inst, unsigned vr);
size_t fmi3_array_length(const fmi3_instance *inst, int k);

#endif
