/* FMI 2.0 status inquiries, and the optional functions whose capability flags are
 * false in modelDescription.xml: each answers fmi2Error with the reason. */
#include "fmi2Functions.h"
#include "fmi2_instance.h"

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *value)
{
    fmi2_instance *inst = (fmi2_instance *)c;
    (void)value;
    if (!fmi2_allowed(inst, FN_GET_STATUS)) return fmi2Error;
    fmu_logf(&inst->fmu, FMU_DISCARD, LOG_WARNING,
             "fmi2GetStatus: status kind %d is not available: fmi2DoStep never returns fmi2Pending",
             (int)s);
    return fmi2Discard;
}

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *value)
{
    fmi2_instance *inst = (fmi2_instance *)c;
    if (!fmi2_allowed(inst, FN_GET_REAL_STATUS)) return fmi2Error;
    if (!value) return (fmi2Status)fmu_fail(&inst->fmu, "fmi2GetRealStatus: value is NULL");
    if (s != fmi2LastSuccessfulTime) {
        fmu_logf(&inst->fmu, FMU_DISCARD, LOG_WARNING,
                 "fmi2GetRealStatus: status kind %d is not a Real status", (int)s);
        return fmi2Discard;
    }
    *value = inst->fmu.t_last_success;
    return fmi2OK;
}

fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *value)
{
    fmi2_instance *inst = (fmi2_instance *)c;
    (void)value;
    if (!fmi2_allowed(inst, FN_GET_INTEGER_STATUS)) return fmi2Error;
    fmu_logf(&inst->fmu, FMU_DISCARD, LOG_WARNING,
             "fmi2GetIntegerStatus: status kind %d is not an Integer status", (int)s);
    return fmi2Discard;
}

fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *value)
{
    fmi2_instance *inst = (fmi2_instance *)c;
    if (!fmi2_allowed(inst, FN_GET_BOOLEAN_STATUS)) return fmi2Error;
    if (!value) return (fmi2Status)fmu_fail(&inst->fmu, "fmi2GetBooleanStatus: value is NULL");
    if (s != fmi2Terminated) {
        fmu_logf(&inst->fmu, FMU_DISCARD, LOG_WARNING,
                 "fmi2GetBooleanStatus: status kind %d is not a Boolean status", (int)s);
        return fmi2Discard;
    }
    /* after a failed step the simulation cannot go on: the master must terminate */
    *value = inst->fmu.state == ST_STEP_FAILED || inst->fmu.state == ST_TERMINATED;
    return fmi2OK;
}

fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *value)
{
    fmi2_instance *inst = (fmi2_instance *)c;
    (void)value;
    if (!fmi2_allowed(inst, FN_GET_STRING_STATUS)) return fmi2Error;
    fmu_logf(&inst->fmu, FMU_DISCARD, LOG_WARNING,
             "fmi2GetStringStatus: status kind %d is not available: fmi2DoStep never returns "
             "fmi2Pending",
             (int)s);
    return fmi2Discard;
}

static fmi2Status unsupported(fmi2Component c, const char *fn, const char *flag)
{
    fmi2_instance *inst = (fmi2_instance *)c;
    return inst ? (fmi2Status)fmu_fail(&inst->fmu, "%s is not supported: %s is false", fn, flag)
                : fmi2Error;
}

fmi2Status fmi2CancelStep(fmi2Component c)
{
    return unsupported(c, "fmi2CancelStep",
                       "asynchronous stepping (fmi2DoStep never returns fmi2Pending)");
}

fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                       const fmi2Integer order[], const fmi2Real value[])
{
    (void)vr, (void)nvr, (void)order, (void)value;
    return unsupported(c, "fmi2SetRealInputDerivatives", "canInterpolateInputs");
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                        const fmi2Integer order[], fmi2Real value[])
{
    (void)vr, (void)nvr, (void)order, (void)value;
    return unsupported(c, "fmi2GetRealOutputDerivatives", "maxOutputDerivativeOrder > 0");
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference vUnknown[],
                                        size_t nUnknown, const fmi2ValueReference vKnown[],
                                        size_t nKnown, const fmi2Real dvKnown[],
                                        fmi2Real dvUnknown[])
{
    (void)vUnknown, (void)nUnknown, (void)vKnown, (void)nKnown, (void)dvKnown, (void)dvUnknown;
    return unsupported(c, "fmi2GetDirectionalDerivative", "providesDirectionalDerivative");
}
