/* FMI 3.0 FMU states (fmi3GetFMUState and the five functions around it): each checks its
 * rule, then hands over to fmu_state.c, which holds the primary data, its serialized
 * form and the checks of a state before it is accepted. Every FMI 3.0 state belongs to
 * the super state in which FMU states may be got and set. */
#include "fmi3_instance.h"

fmi3Status fmi3GetFMUState(fmi3Instance instance, fmi3FMUState *FMUState)
{
    fmi3_instance *inst = instance;
    if (!fmi3_allowed(inst, "fmi3GetFMUState", R3_ANY)) return fmi3Error;
    return (fmi3Status)fmu_state_get(&inst->fmu, "fmi3GetFMUState", FMUState);
}

fmi3Status fmi3SetFMUState(fmi3Instance instance, fmi3FMUState FMUState)
{
    fmi3_instance *inst = instance;
    if (!fmi3_allowed(inst, "fmi3SetFMUState", R3_ANY)) return fmi3Error;
    return (fmi3Status)fmu_state_set(&inst->fmu, "fmi3SetFMUState", FMUState);
}

fmi3Status fmi3FreeFMUState(fmi3Instance instance, fmi3FMUState *FMUState)
{
    fmi3_instance *inst = instance;
    if (!fmi3_allowed(inst, "fmi3FreeFMUState", R3_ANY)) return fmi3Error;
    return (fmi3Status)fmu_state_free(&inst->fmu, "fmi3FreeFMUState", FMUState);
}

fmi3Status fmi3SerializedFMUStateSize(fmi3Instance instance, fmi3FMUState FMUState, size_t *size)
{
    fmi3_instance *inst = instance;
    if (!fmi3_allowed(inst, "fmi3SerializedFMUStateSize", R3_ANY)) return fmi3Error;
    return (fmi3Status)fmu_state_size(&inst->fmu, "fmi3SerializedFMUStateSize", FMUState, size);
}

fmi3Status fmi3SerializeFMUState(fmi3Instance instance, fmi3FMUState FMUState,
                                 fmi3Byte serializedState[], size_t size)
{
    fmi3_instance *inst = instance;
    if (!fmi3_allowed(inst, "fmi3SerializeFMUState", R3_ANY)) return fmi3Error;
    return (fmi3Status)fmu_state_serialize(&inst->fmu, "fmi3SerializeFMUState",
                                           "fmi3SerializedFMUStateSize", FMUState, serializedState,
                                           size);
}

fmi3Status fmi3DeserializeFMUState(fmi3Instance instance, const fmi3Byte serializedState[],
                                   size_t size, fmi3FMUState *FMUState)
{
    fmi3_instance *inst = instance;
    if (!fmi3_allowed(inst, "fmi3DeserializeFMUState", R3_ANY)) return fmi3Error;
    return (fmi3Status)fmu_state_deserialize(&inst->fmu, "fmi3DeserializeFMUState", serializedState,
                                             size, FMUState);
}
