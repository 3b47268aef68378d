/* FMI 3.0 co-simulation: which functions may be called in which state, in one table (the
 * standard's state machine, without the event mode, reconfiguration mode and
 * intermediate update this FMU does not have). Every state is in the super state "FMU
 * state settable", so that the FMU-state functions, fmi3SetDebugLogging and fmi3Reset
 * are allowed everywhere; fmi3Instantiate* and fmi3FreeInstance, and the functions this
 * FMU does not support, need no rule. */
#include "fmi3_instance.h"

#define ANY (S3_INSTANTIATED | S3_CONFIGURATION | S3_INIT | S3_STEP | S3_TERMINATED)

static const unsigned RULES[R3_COUNT] = {
    [R3_ANY] = ANY,
    /* from step mode it would be reconfiguration mode: there are no tunable structural
     * parameters to change there */
    [R3_ENTER_CONFIGURATION] = S3_INSTANTIATED,
    [R3_EXIT_CONFIGURATION] = S3_CONFIGURATION,
    [R3_ENTER_INIT] = S3_INSTANTIATED,
    [R3_EXIT_INIT] = S3_INIT,
    [R3_TERMINATE] = S3_STEP,
    [R3_DO_STEP] = S3_STEP,
    /* configuration mode allows setting structural parameters and leaving, nothing else */
    [R3_GET] = S3_INSTANTIATED | S3_INIT | S3_STEP | S3_TERMINATED,
    /* the set functions admit the union of their causalities' rules; each value is then
     * held to its own causality's rule below */
    [R3_SET] = S3_INSTANTIATED | S3_CONFIGURATION | S3_INIT | S3_STEP,
    [R3_SET_INPUT] = S3_INSTANTIATED | S3_INIT | S3_STEP,
    [R3_SET_PARAMETER] = S3_INSTANTIATED | S3_INIT,
    [R3_SET_STRUCTURAL] = S3_CONFIGURATION,
};

int fmi3_rule_admits(fmi3_rule rule, unsigned state) { return (RULES[rule] & state) != 0; }

int fmi3_allowed(fmi3_instance *inst, const char *fn, fmi3_rule rule)
{
    return inst ? fmu_allowed(&inst->fmu, fn, RULES[rule]) : 0;
}
