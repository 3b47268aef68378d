/* FMI 2.0 co-simulation: which function may be called in which state (the standard's
 * section 4.2.4 state machine), in one table. fmi2Instantiate, fmi2FreeInstance and
 * the functions this FMU does not support need no rule. */
#include "fmi2_instance.h"

/* Reading values needs a state that has values; after fmi2Error only reset, free and
 * the set-state functions are accepted. */
#define ANY (ST_INSTANTIATED | ST_INIT | ST_STEP_COMPLETE | ST_STEP_FAILED | ST_TERMINATED)
#define READABLE ANY
#define AFTER_INIT (ST_STEP_COMPLETE | ST_STEP_FAILED | ST_TERMINATED)

static const struct {
    const char *name;
    unsigned states;
} RULES[FN_COUNT] = {
    [FN_SET_DEBUG_LOGGING] = {"fmi2SetDebugLogging", ANY},
    [FN_SETUP_EXPERIMENT] = {"fmi2SetupExperiment", ST_INSTANTIATED},
    [FN_ENTER_INIT] = {"fmi2EnterInitializationMode", ST_INSTANTIATED},
    [FN_EXIT_INIT] = {"fmi2ExitInitializationMode", ST_INIT},
    [FN_TERMINATE] = {"fmi2Terminate", ST_STEP_COMPLETE | ST_STEP_FAILED},
    /* a reset is the way out of every state, the error state included */
    [FN_RESET] = {"fmi2Reset", ANY | ST_ERROR},
    [FN_DO_STEP] = {"fmi2DoStep", ST_STEP_COMPLETE},
    [FN_GET_REAL] = {"fmi2GetReal", READABLE},
    [FN_GET_INTEGER] = {"fmi2GetInteger", READABLE},
    [FN_GET_BOOLEAN] = {"fmi2GetBoolean", READABLE},
    [FN_GET_STRING] = {"fmi2GetString", READABLE},
    /* the set functions admit the union of their causalities' rules; each value is
     * then held to its own causality's rule below */
    [FN_SET_REAL] = {"fmi2SetReal", ST_INSTANTIATED | ST_INIT | ST_STEP_COMPLETE},
    [FN_SET_INTEGER] = {"fmi2SetInteger", ST_INSTANTIATED | ST_INIT | ST_STEP_COMPLETE},
    [FN_SET_BOOLEAN] = {"fmi2SetBoolean", ST_INSTANTIATED | ST_INIT | ST_STEP_COMPLETE},
    [FN_SET_STRING] = {"fmi2SetString", ST_INSTANTIATED | ST_INIT | ST_STEP_COMPLETE},
    [FN_SET_INPUT] = {"setting an input", ST_INSTANTIATED | ST_INIT | ST_STEP_COMPLETE},
    [FN_SET_PARAMETER] = {"setting a fixed parameter", ST_INSTANTIATED | ST_INIT},
    [FN_GET_STATUS] = {"fmi2GetStatus", AFTER_INIT},
    [FN_GET_REAL_STATUS] = {"fmi2GetRealStatus", AFTER_INIT},
    [FN_GET_INTEGER_STATUS] = {"fmi2GetIntegerStatus", AFTER_INIT},
    [FN_GET_BOOLEAN_STATUS] = {"fmi2GetBooleanStatus", AFTER_INIT},
    [FN_GET_STRING_STATUS] = {"fmi2GetStringStatus", AFTER_INIT},
    /* a state may be taken wherever the instance can be resumed, never in the error
     * state; setting one is the master's way out of it (FMI 2.0, 2.1.3), deserializing
     * its first half, and freeing never hurts */
    [FN_GET_FMU_STATE] = {"fmi2GetFMUstate", ANY},
    [FN_SET_FMU_STATE] = {"fmi2SetFMUstate", ANY | ST_ERROR},
    [FN_FREE_FMU_STATE] = {"fmi2FreeFMUstate", ANY | ST_ERROR},
    [FN_SERIALIZED_SIZE] = {"fmi2SerializedFMUstateSize", ANY},
    [FN_SERIALIZE] = {"fmi2SerializeFMUstate", ANY},
    [FN_DESERIALIZE] = {"fmi2DeSerializeFMUstate", ANY | ST_ERROR},
};

const char *fmi2_function_name(fmi2_function fn) { return RULES[fn].name; }

int fmi2_rule_admits(fmi2_function fn, unsigned state) { return (RULES[fn].states & state) != 0; }

int fmi2_allowed(fmi2_instance *inst, fmi2_function fn)
{
    return inst ? fmu_allowed(&inst->fmu, RULES[fn].name, RULES[fn].states) : 0;
}
