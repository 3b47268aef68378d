/* The FMI 3.0 variable types this FMU has no variable of: each getter and setter checks
 * its rule and its arguments like the others, then refuses any value reference. */
#include "fmi3_instance.h"

static fmi3Status none(fmi3Instance instance, const char *fn, fmi3_rule rule,
                       const fmi3ValueReference vr[], size_t nvr, const void *values,
                       const char *type_name)
{
    fmi3_instance *inst = instance;
    if (!fmi3_allowed(inst, fn, rule)) return fmi3Error;
    if (!fmu_arguments_ok(&inst->fmu, fn, vr, nvr, values)) return fmi3Error;
    if (nvr > 0)
        return (fmi3Status)fmu_fail(&inst->fmu, "%s: vr[0] = %u is not %s variable of this FMU", fn,
                                    vr[0], type_name);
    return fmi3OK;
}

/* A getter and a setter of TYPE, whose variables would be "a TYPE" (or "an TYPE"). */
#define NONE(TYPE, ARTICLE)                                                                    \
    fmi3Status fmi3Get##TYPE(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, \
                             fmi3##TYPE values[], size_t nValues)                              \
    {                                                                                          \
        (void)nValues;                                                                         \
        return none(instance, "fmi3Get" #TYPE, R3_GET, vr, nvr, values, ARTICLE " " #TYPE);    \
    }                                                                                          \
    fmi3Status fmi3Set##TYPE(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, \
                             const fmi3##TYPE values[], size_t nValues)                        \
    {                                                                                          \
        (void)nValues;                                                                         \
        return none(instance, "fmi3Set" #TYPE, R3_SET, vr, nvr, values, ARTICLE " " #TYPE);    \
    }

NONE(Float32, "a")
NONE(Int8, "an")
NONE(UInt8, "a")
NONE(Int16, "an")
NONE(UInt16, "a")
NONE(UInt32, "a")
NONE(String, "a")

fmi3Status fmi3GetBinary(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                         size_t valueSizes[], fmi3Binary values[], size_t nValues)
{
    (void)valueSizes, (void)nValues;
    return none(instance, "fmi3GetBinary", R3_GET, vr, nvr, values, "a Binary");
}

fmi3Status fmi3SetBinary(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                         const size_t valueSizes[], const fmi3Binary values[], size_t nValues)
{
    (void)valueSizes, (void)nValues;
    return none(instance, "fmi3SetBinary", R3_SET, vr, nvr, values, "a Binary");
}

fmi3Status fmi3GetClock(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                        fmi3Clock values[])
{
    return none(instance, "fmi3GetClock", R3_GET, vr, nvr, values, "a Clock");
}

fmi3Status fmi3SetClock(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                        const fmi3Clock values[])
{
    return none(instance, "fmi3SetClock", R3_SET, vr, nvr, values, "a Clock");
}
