/* FMI 2.0 variable access by value reference: the inputs and parameters of the unit's
 * table, and its computed outputs and locals. */
#include <math.h>
#include <stdio.h>

#include "fmi2Functions.h"
#include "fmi2_instance.h"

static const char *const KIND_NAMES[] = {"a Real", "an Integer", "a Boolean"};

/* Row of vr in the table, if it holds a variable of that kind. */
static int row_of(const fmi2_instance *inst, fmi2ValueReference vr, int kind)
{
    const int row = fmu_table_row(inst->fmu.cls, vr);
    return (row >= 0 && inst->fmu.cls->vars[row].kind == kind) ? row : -1;
}

static fmi2Status unknown(fmi2_instance *inst, const char *fn, size_t i, fmi2ValueReference vr,
                          int kind)
{
    return (fmi2Status)fmu_fail(&inst->fmu, "%s: vr[%zu] = %u is not %s variable of this FMU", fn,
                                i, vr, KIND_NAMES[kind]);
}

/* The one setter behind fmi2SetReal/Integer/Boolean: checks the rule of the variable's
 * causality, then its bounds, then stores it in the configuration. */
static fmi2Status set_values(fmi2_instance *inst, fmi2_function fn, const fmi2ValueReference vr[],
                             size_t nvr, const double *values, int kind)
{
    const char *name = fmi2_function_name(fn);
    if (!fmi2_allowed(inst, fn)) return fmi2Error;
    fmu_instance *fi = &inst->fmu;
    if (!fmu_arguments_ok(fi, name, vr, nvr, values)) return fmi2Error;
    for (size_t i = 0; i < nvr; ++i) {
        const int row = row_of(inst, vr[i], kind);
        if (row < 0) {
            const int out = fmu_output_index(fi, vr[i]);
            if (out >= 0 && kind == FMU_REAL)
                return (fmi2Status)fmu_fail(
                    fi, "%s: vr[%zu] = %u (%s) is calculated by the FMU and cannot be set", name, i,
                    vr[i], fi->cls->outputs[out]);
            return unknown(inst, name, i, vr[i], kind);
        }
        const fmu_var *v = &fi->cls->vars[row];
        const int input = v->causality == FMU_INPUT;
        if (!fmi2_rule_admits(input ? FN_SET_INPUT : FN_SET_PARAMETER, fi->state))
            return (fmi2Status)fmu_fail(
                fi, "%s: %s is a fixed parameter and cannot be set after initialization", name,
                v->name);
        if (fmu_store(fi, name, row, values[i]) != FMU_OK) return fmi2Error;
    }
    return fmi2OK;
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                       const fmi2Real value[])
{
    return set_values((fmi2_instance *)c, FN_SET_REAL, vr, nvr, value, FMU_REAL);
}

static fmi2Status set_whole(fmi2Component c, fmi2_function fn, const fmi2ValueReference vr[],
                            size_t nvr, const int value[], int kind)
{
    fmi2_instance *inst = (fmi2_instance *)c;
    if (!fmi2_allowed(inst, fn)) return fmi2Error;
    if (!fmu_arguments_ok(&inst->fmu, fmi2_function_name(fn), vr, nvr, value)) return fmi2Error;
    for (size_t i = 0; i < nvr; ++i) {
        const double as_real = value[i];
        const fmi2Status st = set_values(inst, fn, vr + i, 1, &as_real, kind);
        if (st != fmi2OK) return st;
    }
    return fmi2OK;
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Integer value[])
{
    return set_whole(c, FN_SET_INTEGER, vr, nvr, value, FMU_INTEGER);
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Boolean value[])
{
    return set_whole(c, FN_SET_BOOLEAN, vr, nvr, value, FMU_BOOLEAN);
}

/* fmi2GetString and fmi2SetString: the FMU has no String variable, so once the rule
 * and the arguments pass, any reference is unknown. */
static fmi2Status no_strings(fmi2Component c, fmi2_function fn, const fmi2ValueReference vr[],
                             size_t nvr, const void *value)
{
    fmi2_instance *inst = (fmi2_instance *)c;
    const char *name = fmi2_function_name(fn);
    if (!fmi2_allowed(inst, fn)) return fmi2Error;
    if (!fmu_arguments_ok(&inst->fmu, name, vr, nvr, value)) return fmi2Error;
    if (nvr > 0)
        return (fmi2Status)fmu_fail(
            &inst->fmu, "%s: vr[0] = %u is not a String variable of this FMU", name, vr[0]);
    return fmi2OK;
}

fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                         const fmi2String value[])
{
    return no_strings(c, FN_SET_STRING, vr, nvr, value);
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[])
{
    fmi2_instance *inst = (fmi2_instance *)c;
    double out[FMU_MAX_OUTPUTS];
    int have_out = 0;
    if (!fmi2_allowed(inst, FN_GET_REAL)) return fmi2Error;
    fmu_instance *fi = &inst->fmu;
    if (!fmu_arguments_ok(fi, "fmi2GetReal", vr, nvr, value)) return fmi2Error;
    for (size_t i = 0; i < nvr; ++i) {
        const int k = fmu_output_index(fi, vr[i]);
        if (k >= 0) {
            if (!have_out) fmu_current_outputs(fi, out), have_out = 1;
            value[i] = out[k];
            continue;
        }
        const int row = row_of(inst, vr[i], FMU_REAL);
        if (row < 0) return unknown(inst, "fmi2GetReal", i, vr[i], FMU_REAL);
        value[i] = fmu_table_get(fi->cls, fi->config, row);
    }
    return fmi2OK;
}

static fmi2Status get_whole(fmi2Component c, fmi2_function fn, const fmi2ValueReference vr[],
                            size_t nvr, int value[], int kind)
{
    fmi2_instance *inst = (fmi2_instance *)c;
    const char *name = fmi2_function_name(fn);
    if (!fmi2_allowed(inst, fn)) return fmi2Error;
    if (!fmu_arguments_ok(&inst->fmu, name, vr, nvr, value)) return fmi2Error;
    for (size_t i = 0; i < nvr; ++i) {
        const int row = row_of(inst, vr[i], kind);
        if (row < 0) return unknown(inst, name, i, vr[i], kind);
        value[i] = (int)fmu_table_get(inst->fmu.cls, inst->fmu.config, row);
    }
    return fmi2OK;
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          fmi2Integer value[])
{
    return get_whole(c, FN_GET_INTEGER, vr, nvr, value, FMU_INTEGER);
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          fmi2Boolean value[])
{
    return get_whole(c, FN_GET_BOOLEAN, vr, nvr, value, FMU_BOOLEAN);
}

fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                         fmi2String value[])
{
    return no_strings(c, FN_GET_STRING, vr, nvr, value);
}
