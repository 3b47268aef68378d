/* FMI 2.0 FMU states (fmi2GetFMUstate and the five functions around it): each checks its
 * rule, then hands over to fmu_state.c, which holds the primary data, its serialized
 * form and the checks of a state before it is accepted. */
#include "fmi2Functions.h"
#include "fmi2_instance.h"

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *state)
{
    fmi2_instance *inst = (fmi2_instance *)c;
    if (!fmi2_allowed(inst, FN_GET_FMU_STATE)) return fmi2Error;
    return (fmi2Status)fmu_state_get(&inst->fmu, "fmi2GetFMUstate", state);
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate state)
{
    fmi2_instance *inst = (fmi2_instance *)c;
    if (!fmi2_allowed(inst, FN_SET_FMU_STATE)) return fmi2Error;
    return (fmi2Status)fmu_state_set(&inst->fmu, "fmi2SetFMUstate", state);
}

fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *state)
{
    fmi2_instance *inst = (fmi2_instance *)c;
    if (!fmi2_allowed(inst, FN_FREE_FMU_STATE)) return fmi2Error;
    return (fmi2Status)fmu_state_free(&inst->fmu, "fmi2FreeFMUstate", state);
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate state, size_t *size)
{
    fmi2_instance *inst = (fmi2_instance *)c;
    if (!fmi2_allowed(inst, FN_SERIALIZED_SIZE)) return fmi2Error;
    return (fmi2Status)fmu_state_size(&inst->fmu, "fmi2SerializedFMUstateSize", state, size);
}

fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate state, fmi2Byte serialized[],
                                 size_t size)
{
    fmi2_instance *inst = (fmi2_instance *)c;
    if (!fmi2_allowed(inst, FN_SERIALIZE)) return fmi2Error;
    return (fmi2Status)fmu_state_serialize(&inst->fmu, "fmi2SerializeFMUstate",
                                           "fmi2SerializedFMUstateSize", state,
                                           (unsigned char *)serialized, size);
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte serialized[], size_t size,
                                   fmi2FMUstate *state)
{
    fmi2_instance *inst = (fmi2_instance *)c;
    if (!fmi2_allowed(inst, FN_DESERIALIZE)) return fmi2Error;
    return (fmi2Status)fmu_state_deserialize(&inst->fmu, "fmi2DeSerializeFMUstate",
                                             (const unsigned char *)serialized, size, state);
}
