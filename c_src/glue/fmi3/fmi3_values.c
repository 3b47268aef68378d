/* FMI 3.0 variable access by value reference: the table's inputs, parameters and
 * structural parameters by their FMI 3.0 types (Float64, Int32, Enumeration as Int64,
 * UInt64, Boolean), the computed outputs and locals, the independent variable time, and
 * the computed arrays, whose values come flattened, one after the other, in the order of
 * the value references. */
#include <stdint.h>
#include <stdlib.h>

#include "fmi3_instance.h"

static const char *const TYPE_NAMES[] = {"a Float64", "an Int32", "an Int64 or Enumeration",
                                         "a UInt64", "a Boolean"};

static int listed(unsigned vr, const unsigned *list, int n)
{
    for (int i = 0; i < n; ++i)
        if (list[i] == vr) return 1;
    return 0;
}

int fmi3_row_structural(const fmi3_instance *inst, int row)
{
    const fmi3_unit_class *c = inst->cls3;
    return listed(inst->fmu.cls->vars[row].vr, c->structural, c->nstructural);
}

int fmi3_row_type(const fmi3_instance *inst, int row)
{
    const fmu_var *v = &inst->fmu.cls->vars[row];
    if (v->kind == FMU_REAL) return FMI3_FLOAT64;
    if (v->kind == FMU_BOOLEAN) return FMI3_BOOLEAN;
    if (fmi3_row_structural(inst, row)) return FMI3_UINT64;
    return listed(v->vr, inst->cls3->int32, inst->cls3->nint32) ? FMI3_INT32 : FMI3_INT64;
}

int fmi3_array_index(const fmi3_instance *inst, unsigned vr)
{
    for (int k = 0; k < inst->cls3->narrays; ++k)
        if (inst->cls3->arrays[k].vr == vr) return k;
    return -1;
}

size_t fmi3_array_length(const fmi3_instance *inst, int k)
{
    const int row = fmu_table_row(inst->fmu.cls, inst->cls3->arrays[k].size_vr);
    return (size_t)fmu_table_get(inst->fmu.cls, inst->fmu.config, row);
}

/* Row of vr in the table, if it holds a variable of that type. */
static int row_of(const fmi3_instance *inst, fmi3ValueReference vr, int type)
{
    const int row = fmu_table_row(inst->fmu.cls, vr);
    return (row >= 0 && fmi3_row_type(inst, row) == type) ? row : -1;
}

static fmi3Status unknown(fmi3_instance *inst, const char *fn, size_t i, fmi3ValueReference vr,
                          const char *type_name)
{
    return (fmi3Status)fmu_fail(&inst->fmu, "%s: vr[%zu] = %u is not %s variable of this FMU", fn,
                                i, vr, type_name);
}

/* The name of a computed variable (an output, a local, time or an array), or NULL. */
static const char *computed_name(const fmi3_instance *inst, fmi3ValueReference vr)
{
    const int out = fmu_output_index(&inst->fmu, vr);
    const int k = fmi3_array_index(inst, vr);
    if (out >= 0) return inst->fmu.cls->outputs[out];
    if (k >= 0) return inst->cls3->arrays[k].name;
    return vr == inst->cls3->time_vr ? "time" : NULL;
}

static int count_ok(fmi3_instance *inst, const char *fn, size_t n_values, size_t expected)
{
    if (n_values == expected) return 1;
    fmu_fail(&inst->fmu, "%s: nValues = %zu, but the variables of vr hold %zu values", fn, n_values,
             expected);
    return 0;
}

/* Whether the variable of row may be set now, by its causality; 0 with a message. */
static int settable(fmi3_instance *inst, const char *fn, int row)
{
    const fmu_var *v = &inst->fmu.cls->vars[row];
    const unsigned st = inst->fmu.state;
    if (fmi3_row_structural(inst, row)) {
        if (fmi3_rule_admits(R3_SET_STRUCTURAL, st)) return 1;
        fmu_fail(&inst->fmu,
                 "%s: %s is a structural parameter: it can be set in configuration "
                 "mode only",
                 fn, v->name);
        return 0;
    }
    if (st == S3_CONFIGURATION) {
        fmu_fail(&inst->fmu,
                 "%s: %s cannot be set in configuration mode, which is for the "
                 "structural parameters",
                 fn, v->name);
        return 0;
    }
    if (fmi3_rule_admits(v->causality == FMU_INPUT ? R3_SET_INPUT : R3_SET_PARAMETER, st)) return 1;
    fmu_fail(&inst->fmu, "%s: %s is a fixed parameter and cannot be set after initialization", fn,
             v->name);
    return 0;
}

static double value_at(const void *values, int type, size_t i)
{
    switch (type) {
    case FMI3_FLOAT64: return ((const fmi3Float64 *)values)[i];
    case FMI3_INT32: return ((const fmi3Int32 *)values)[i];
    case FMI3_INT64: return (double)((const fmi3Int64 *)values)[i];
    case FMI3_UINT64: return (double)((const fmi3UInt64 *)values)[i];
    default: return ((const fmi3Boolean *)values)[i] ? 1.0 : 0.0;
    }
}

/* The one setter of every type: each value checked against its causality's rule, then
 * its bounds, then stored. Every settable variable is a scalar. */
static fmi3Status set_values(fmi3Instance instance, const char *fn, const fmi3ValueReference vr[],
                             size_t nvr, const void *values, size_t n_values, int type)
{
    fmi3_instance *inst = instance;
    if (!fmi3_allowed(inst, fn, R3_SET)) return fmi3Error;
    if (!fmu_arguments_ok(&inst->fmu, fn, vr, nvr, values)) return fmi3Error;
    if (!count_ok(inst, fn, n_values, nvr)) return fmi3Error;
    for (size_t i = 0; i < nvr; ++i) {
        const int row = row_of(inst, vr[i], type);
        const char *computed = computed_name(inst, vr[i]);
        if (row < 0 && computed && type == FMI3_FLOAT64)
            return (fmi3Status)fmu_fail(&inst->fmu,
                                        "%s: vr[%zu] = %u (%s) is calculated by the FMU and "
                                        "cannot be set",
                                        fn, i, vr[i], computed);
        if (row < 0) return unknown(inst, fn, i, vr[i], TYPE_NAMES[type]);
        if (!settable(inst, fn, row)) return fmi3Error;
        if (fmu_store(&inst->fmu, fn, row, value_at(values, type, i)) != FMU_OK) return fmi3Error;
    }
    return fmi3OK;
}

static void put(void *values, int type, size_t i, double x)
{
    switch (type) {
    case FMI3_FLOAT64: ((fmi3Float64 *)values)[i] = x; break;
    case FMI3_INT32: ((fmi3Int32 *)values)[i] = (fmi3Int32)x; break;
    case FMI3_INT64: ((fmi3Int64 *)values)[i] = (fmi3Int64)x; break;
    case FMI3_UINT64: ((fmi3UInt64 *)values)[i] = (fmi3UInt64)x; break;
    default: ((fmi3Boolean *)values)[i] = x != 0.0; break;
    }
}

/* The getter of the whole-number and Boolean types: table values only. */
static fmi3Status get_values(fmi3Instance instance, const char *fn, const fmi3ValueReference vr[],
                             size_t nvr, void *values, size_t n_values, int type)
{
    fmi3_instance *inst = instance;
    if (!fmi3_allowed(inst, fn, R3_GET)) return fmi3Error;
    if (!fmu_arguments_ok(&inst->fmu, fn, vr, nvr, values)) return fmi3Error;
    for (size_t i = 0; i < nvr; ++i)
        if (row_of(inst, vr[i], type) < 0) return unknown(inst, fn, i, vr[i], TYPE_NAMES[type]);
    if (!count_ok(inst, fn, n_values, nvr)) return fmi3Error;
    for (size_t i = 0; i < nvr; ++i)
        put(values, type, i,
            fmu_table_get(inst->fmu.cls, inst->fmu.config, row_of(inst, vr[i], type)));
    return fmi3OK;
}

/* Every array's values now, in one block, each array's start in start[k]; NULL (logged)
 * if memory runs out. */
static double *read_arrays(fmi3_instance *inst, const char *fn, double **start)
{
    const fmi3_unit_class *c = inst->cls3;
    size_t total = 0;
    for (int k = 0; k < c->narrays; ++k) total += fmi3_array_length(inst, k);
    double *block = malloc((total ? total : 1) * sizeof *block);
    if (!block) return fmu_fail(&inst->fmu, "%s: out of memory for the arrays", fn), NULL;
    size_t at = 0;
    for (int k = 0; k < c->narrays; ++k) {
        start[k] = block + at;
        at += fmi3_array_length(inst, k);
    }
    c->read_arrays(inst->fmu.unit, inst->fmu.config, inst->fmu.t_start, start);
    return block;
}

/* Each variable of vr in turn: a scalar's value, or an array's values in their order.
 * The count is checked before anything is written. */
fmi3Status fmi3GetFloat64(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                          fmi3Float64 values[], size_t nValues)
{
    static const char *const FN = "fmi3GetFloat64";
    fmi3_instance *inst = instance;
    if (!fmi3_allowed(inst, FN, R3_GET)) return fmi3Error;
    fmu_instance *fi = &inst->fmu;
    if (!fmu_arguments_ok(fi, FN, vr, nvr, values)) return fmi3Error;
    size_t total = 0;
    int arrays = 0, outputs = 0;
    for (size_t i = 0; i < nvr; ++i) {
        const int k = fmi3_array_index(inst, vr[i]);
        arrays |= k >= 0;
        outputs |= fmu_output_index(fi, vr[i]) >= 0;
        if (k < 0 && !computed_name(inst, vr[i]) && row_of(inst, vr[i], FMI3_FLOAT64) < 0)
            return unknown(inst, FN, i, vr[i], TYPE_NAMES[FMI3_FLOAT64]);
        total += k >= 0 ? fmi3_array_length(inst, k) : 1;
    }
    if (!count_ok(inst, FN, nValues, total)) return fmi3Error;
    double out[FMU_MAX_OUTPUTS], *start[FMI3_MAX_ARRAYS], *block = NULL;
    if (arrays && !(block = read_arrays(inst, FN, start))) return fmi3Error;
    if (outputs) fmu_current_outputs(fi, out);
    size_t at = 0;
    for (size_t i = 0; i < nvr; ++i) {
        const int k = fmi3_array_index(inst, vr[i]), o = fmu_output_index(fi, vr[i]);
        if (k >= 0) {
            for (size_t j = 0, n = fmi3_array_length(inst, k); j < n; ++j)
                values[at++] = start[k][j];
        } else if (o >= 0) {
            values[at++] = out[o];
        } else if (vr[i] == inst->cls3->time_vr) {
            values[at++] = fi->unit ? fi->cls->time(fi->unit) : fi->t_start;
        } else {
            values[at++] = fmu_table_get(fi->cls, fi->config, row_of(inst, vr[i], FMI3_FLOAT64));
        }
    }
    free(block);
    return fmi3OK;
}

fmi3Status fmi3SetFloat64(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                          const fmi3Float64 values[], size_t nValues)
{
    return set_values(instance, "fmi3SetFloat64", vr, nvr, values, nValues, FMI3_FLOAT64);
}

fmi3Status fmi3GetInt32(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                        fmi3Int32 values[], size_t nValues)
{
    return get_values(instance, "fmi3GetInt32", vr, nvr, values, nValues, FMI3_INT32);
}

fmi3Status fmi3SetInt32(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                        const fmi3Int32 values[], size_t nValues)
{
    return set_values(instance, "fmi3SetInt32", vr, nvr, values, nValues, FMI3_INT32);
}

fmi3Status fmi3GetInt64(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                        fmi3Int64 values[], size_t nValues)
{
    return get_values(instance, "fmi3GetInt64", vr, nvr, values, nValues, FMI3_INT64);
}

fmi3Status fmi3SetInt64(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                        const fmi3Int64 values[], size_t nValues)
{
    return set_values(instance, "fmi3SetInt64", vr, nvr, values, nValues, FMI3_INT64);
}

fmi3Status fmi3GetUInt64(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                         fmi3UInt64 values[], size_t nValues)
{
    return get_values(instance, "fmi3GetUInt64", vr, nvr, values, nValues, FMI3_UINT64);
}

fmi3Status fmi3SetUInt64(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                         const fmi3UInt64 values[], size_t nValues)
{
    return set_values(instance, "fmi3SetUInt64", vr, nvr, values, nValues, FMI3_UINT64);
}

fmi3Status fmi3GetBoolean(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                          fmi3Boolean values[], size_t nValues)
{
    return get_values(instance, "fmi3GetBoolean", vr, nvr, values, nValues, FMI3_BOOLEAN);
}

fmi3Status fmi3SetBoolean(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                          const fmi3Boolean values[], size_t nValues)
{
    return set_values(instance, "fmi3SetBoolean", vr, nvr, values, nValues, FMI3_BOOLEAN);
}
