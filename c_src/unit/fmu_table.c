/* The table operations of fmu_unit.h: defaults, bounds, and access by row. */
#include <math.h>
#include <stdio.h>

#include "fmu_unit.h"

static void *field(const fmu_unit_class *cls, void *config, int row)
{
    return (char *)config + cls->vars[row].offset;
}

void fmu_table_defaults(const fmu_unit_class *cls, void *config)
{
    for (int i = 0; i < cls->nvars; ++i) {
        if (cls->vars[i].kind == FMU_REAL)
            *(double *)field(cls, config, i) = cls->vars[i].start;
        else
            *(int *)field(cls, config, i) = (int)cls->vars[i].start;
    }
}

double fmu_table_get(const fmu_unit_class *cls, const void *config, int row)
{
    if (row < 0 || row >= cls->nvars) return NAN;
    const char *p = (const char *)config + cls->vars[row].offset;
    return cls->vars[row].kind == FMU_REAL ? *(const double *)p : *(const int *)p;
}

/* Why value is not acceptable for row, or NULL if it is. */
static const char *rejection(const fmu_var *v, double value, char *why, size_t len)
{
    if (!isfinite(value)) return "it is not finite";
    if (v->kind != FMU_REAL && value != floor(value)) return "it is not a whole number";
    if (v->min_open ? !(value > v->min) : !(value >= v->min)) {
        snprintf(why, len, "it must be %s %g", v->min_open ? ">" : ">=", v->min);
        return why;
    }
    if (value > v->max) {
        snprintf(why, len, "it must be <= %g", v->max);
        return why;
    }
    return NULL;
}

static int refuse(const fmu_var *v, double value, char *msg, size_t msg_len)
{
    char why[64];
    const char *reason = rejection(v, value, why, sizeof why);
    if (!reason) return 0;
    snprintf(msg, msg_len, "%s = %.17g is not accepted: %s", v->name, value, reason);
    return -1;
}

int fmu_table_set(const fmu_unit_class *cls, void *config, int row, double value, char *msg,
                  size_t msg_len)
{
    if (row < 0 || row >= cls->nvars) {
        snprintf(msg, msg_len, "no variable has index %d", row);
        return -1;
    }
    if (refuse(&cls->vars[row], value, msg, msg_len)) return -1;
    if (cls->vars[row].kind == FMU_REAL)
        *(double *)field(cls, config, row) = value;
    else
        *(int *)field(cls, config, row) = (int)value;
    return 0;
}

int fmu_table_check(const fmu_unit_class *cls, const void *config, char *msg, size_t msg_len)
{
    for (int i = 0; i < cls->nvars; ++i)
        if (refuse(&cls->vars[i], fmu_table_get(cls, config, i), msg, msg_len)) return -1;
    return cls->check(config, msg, msg_len);
}

int fmu_table_row(const fmu_unit_class *cls, unsigned vr)
{
    for (int i = 0; i < cls->nvars; ++i)
        if (cls->vars[i].vr == vr) return i;
    return -1;
}
