/* FMI 2.0 status inquiries, and the optional functions whose capability flags are
 * false in modelDescription.xml: each answers fmi2Error with the reason. */
#include "fmi2Functions.h"
#include "fmi2_instance.h"

/* No status kind: a getter that answers none. */
enum { NO_KIND = -1 };

/* What every status getter checks: its rule; if it answers a kind, the value pointer;
 * then the kind asked for, refused with a warning that says why. fmi2OK when the getter
 * may write its answer, else the status to return. */
static fmi2Status inquiry(fmi2_instance *inst, fmi2_function fn, fmi2StatusKind s, int answers,
                          const void *value, const char *why)
{
    const char *name = fmi2_function_name(fn);
    if (!fmi2_allowed(inst, fn)) return fmi2Error;
    if (answers != NO_KIND && !value)
        return (fmi2Status)fmu_fail(&inst->fmu, "%s: value is NULL", name);
    if (answers == NO_KIND || (int)s != answers) {
        fmu_logf(&inst->fmu, FMU_DISCARD, LOG_WARNING, "%s: status kind %d %s", name, (int)s, why);
        return fmi2Discard;
    }
    return fmi2OK;
}

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *value)
{
    return inquiry((fmi2_instance *)c, FN_GET_STATUS, s, NO_KIND, value,
                   "is not available: fmi2DoStep never returns fmi2Pending");
}

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *value)
{
    fmi2_instance *inst = (fmi2_instance *)c;
    const fmi2Status st =
        inquiry(inst, FN_GET_REAL_STATUS, s, fmi2LastSuccessfulTime, value, "is not a Real status");
    if (st != fmi2OK) return st;
    *value = inst->fmu.t_last_success;
    return fmi2OK;
}

fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *value)
{
    return inquiry((fmi2_instance *)c, FN_GET_INTEGER_STATUS, s, NO_KIND, value,
                   "is not an Integer status");
}

fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *value)
{
    fmi2_instance *inst = (fmi2_instance *)c;
    const fmi2Status st =
        inquiry(inst, FN_GET_BOOLEAN_STATUS, s, fmi2Terminated, value, "is not a Boolean status");
    if (st != fmi2OK) return st;
    /* after a failed step the simulation cannot go on: the master must terminate */
    *value = inst->fmu.state == ST_STEP_FAILED || inst->fmu.state == ST_TERMINATED;
    return fmi2OK;
}

fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *value)
{
    return inquiry((fmi2_instance *)c, FN_GET_STRING_STATUS, s, NO_KIND, value,
                   "is not available: fmi2DoStep never returns fmi2Pending");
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
