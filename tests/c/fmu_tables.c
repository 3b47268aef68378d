/* Prints the table of variables of every unit of the project as JSON, so that a test can
 * hold each hand-written modelDescription.xml against the C code it describes:
 *
 *   fmu_tables > tables.json
 *
 * {"pam": {"guid": ..., "first_output_vr": ..., "outputs": [...], "variables": [{"name",
 * "vr", "kind", "causality", "start", "min", "max", "min_open", "unit", "description"},
 * ...]}, "muscle": ..., "controller": ...}. Infinite bounds print as Infinity and
 * -Infinity, which Python's json reads. Only the units' data is linked, none of their
 * code. */
#include <math.h>
#include <stdio.h>

#include "controller_config.h"
#include "controller_vr.h"
#include "muscle_config.h"
#include "muscle_vr.h"
#include "pam_config.h"
#include "pam_vr.h"

typedef struct {
    const char *name, *guid;
    const fmu_var *vars;
    int nvars;
    const char *const *outputs;
    int noutputs;
    unsigned first_output_vr;
} table;

static void string(const char *s)
{
    putchar('"');
    for (; *s; ++s) {
        if (*s == '"' || *s == '\\') putchar('\\');
        putchar(*s);
    }
    putchar('"');
}

static void number(double x)
{
    if (isinf(x))
        fputs(x > 0 ? "Infinity" : "-Infinity", stdout);
    else
        printf("%.17g", x);
}

static void print_table(const table *t)
{
    static const char *const KINDS[] = {"Real", "Integer", "Boolean"};
    static const char *const CAUSALITIES[] = {"input", "parameter"};
    string(t->name);
    printf(": {\"guid\": ");
    string(t->guid);
    printf(", \"first_output_vr\": %u, \"outputs\": [", t->first_output_vr);
    for (int i = 0; i < t->noutputs; ++i) {
        if (i) printf(", ");
        string(t->outputs[i]);
    }
    printf("], \"variables\": [");
    for (int i = 0; i < t->nvars; ++i) {
        const fmu_var *v = &t->vars[i];
        printf("%s\n  {\"name\": ", i ? "," : "");
        string(v->name);
        printf(", \"vr\": %u, \"kind\": \"%s\", \"causality\": \"%s\", \"start\": ", v->vr,
               KINDS[v->kind], CAUSALITIES[v->causality]);
        number(v->start);
        printf(", \"min\": ");
        number(v->min);
        printf(", \"max\": ");
        number(v->max);
        printf(", \"min_open\": %s, \"unit\": ", v->min_open ? "true" : "false");
        string(v->unit);
        printf(", \"description\": ");
        string(v->description);
        putchar('}');
    }
    printf("]}");
}

int main(void)
{
    const table tables[] = {
        {"pam", PAM_GUID, PAM_VARIABLES, PAM_NVARIABLES, PAM_OUTPUT_NAMES, PAM_NOUT, VR_P2},
        {"muscle", MUSCLE_GUID, MUSCLE_VARIABLES, MUSCLE_NVARIABLES, MUSCLE_OUTPUT_NAMES,
         MUSCLE_NOUT, MUSCLE_VR_X},
        {"controller", CONTROLLER_GUID, CONTROLLER_VARIABLES, CONTROLLER_NVARIABLES,
         CONTROLLER_OUTPUT_NAMES, CONTROLLER_NOUT, CONTROLLER_VR_DUTY},
    };
    putchar('{');
    for (size_t i = 0; i < sizeof tables / sizeof tables[0]; ++i) {
        if (i) printf(",\n");
        print_table(&tables[i]);
    }
    printf("}\n");
    return 0;
}
