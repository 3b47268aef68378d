/* The closed loop of pam.fmu, muscle.fmu and controller.fmu in one process (pam_api.h):
 * the three units the FMUs are built from, stepped by the co-simulation scheme of the
 * project's loop runners (python/pam/loop/cosimulation.py), so that a period of the loop
 * costs one call and its state can be saved and restored as a vector, which shooting
 * on the loop's period map needs. The scheme, as the runners apply it to the FMUs:
 * a fixed step h; at t_k = k*h (the container's clock) every unit takes its inputs from
 * the values passed at t_k, then steps to t_k + h (the glue's end, c + h); then every
 * output is read and passed on. Before the first step the start outputs are passed
 * once. Inputs are set as fmi2SetReal sets them: a changed value restarts the unit. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "controller_config.h"
#include "muscle_config.h"
#include "ode_system.h"
#include "pam_api.h"
#include "pam_config.h"

enum { PASS_DUTY, PASS_P, PASS_X, NPASS }; /* the values passed: into pam, muscle, controller */
/* the state: the step index, the passed values, then each unit's primary data */
enum { STATE_K, STATE_PASSED, STATE_UNITS = STATE_PASSED + NPASS };

static const fmu_unit_class *const CLASSES[PAM_LOOP_UNITS] = {&PAM_UNIT, &MUSCLE_UNIT,
                                                              &CONTROLLER_UNIT};
/* (unit, input) fed by (unit, output), in the runners' connection order */
static const struct {
    int into, from;
    const char *input, *output;
} LINKS[NPASS] = {
    {PAM_LOOP_PAM, PAM_LOOP_CONTROLLER, "duty", "duty"},
    {PAM_LOOP_MUSCLE, PAM_LOOP_PAM, "p", "p2"},
    {PAM_LOOP_CONTROLLER, PAM_LOOP_MUSCLE, "x", "x"},
};
/* the trace's columns after the time, in pam_api.h's order */
static const struct {
    int unit;
    const char *output;
} TRACE[PAM_LOOP_TRACE - 1] = {{PAM_LOOP_MUSCLE, "x"},     {PAM_LOOP_CONTROLLER, "duty"},
                               {PAM_LOOP_PAM, "p2"},       {PAM_LOOP_MUSCLE, "F"},
                               {PAM_LOOP_MUSCLE, "kappa"}, {PAM_LOOP_MUSCLE, "v"}};

struct pam_loop {
    void *config[PAM_LOOP_UNITS], *unit[PAM_LOOP_UNITS];
    int input_row[NPASS], output_index[NPASS], trace_index[PAM_LOOP_TRACE - 1];
    int state_at[PAM_LOOP_UNITS + 1];
    double step, passed[NPASS];
    double out[PAM_LOOP_UNITS][FMU_MAX_OUTPUTS];
    long long k;
    /* a step failed with the units at different times: no step until a restore */
    int failed;
    double *scratch; /* the state before a restore, put back if the restore is refused */
    char error[256]; /* the last error a unit logged */
};

static void unit_message(void *env, int level, const char *message)
{
    pam_loop *loop = env;
    if (level == FMU_LOG_ERROR) snprintf(loop->error, sizeof loop->error, "%s", message);
}

static int fail(char *msg, size_t msg_len, const char *fmt, ...)
{
    va_list args;
    va_start(args, fmt);
    if (msg && msg_len) vsnprintf(msg, msg_len, fmt, args);
    va_end(args);
    return -1;
}

static int output_index(const fmu_unit_class *cls, const char *name)
{
    for (int i = 0; i < cls->noutputs; ++i)
        if (strcmp(cls->outputs[i], name) == 0) return i;
    return -1;
}

int pam_loop_var_find(int unit, const char *name)
{
    if (unit < 0 || unit >= PAM_LOOP_UNITS || !name) return -1;
    const fmu_unit_class *cls = CLASSES[unit];
    for (int i = 0; i < cls->nvars; ++i)
        if (strcmp(cls->vars[i].name, name) == 0) return i;
    return -1;
}

int pam_loop_var_get(int unit, int row, pam_var_info *info)
{
    if (unit < 0 || unit >= PAM_LOOP_UNITS || !info) return -1;
    const fmu_unit_class *cls = CLASSES[unit];
    if (row < 0 || row >= cls->nvars) return -1;
    const fmu_var *v = &cls->vars[row];
    const pam_var_info copy = {v->name, (int)v->vr, v->kind,     v->causality, v->start,
                               v->min,  v->max,     v->min_open, v->unit,      v->description};
    *info = copy;
    return 0;
}

static void read_all(pam_loop *loop)
{
    for (int u = 0; u < PAM_LOOP_UNITS; ++u) CLASSES[u]->read_outputs(loop->unit[u], loop->out[u]);
}

static void pass_on(pam_loop *loop)
{
    for (int i = 0; i < NPASS; ++i)
        loop->passed[i] = loop->out[LINKS[i].from][loop->output_index[i]];
}

void pam_loop_free(pam_loop *loop)
{
    if (!loop) return;
    for (int u = 0; u < PAM_LOOP_UNITS; ++u) {
        if (loop->unit[u]) CLASSES[u]->destroy(loop->unit[u]);
        free(loop->config[u]);
    }
    free(loop->scratch);
    free(loop);
}

static int configure(pam_loop *loop, int count, const int *units, const int *rows,
                     const double *values, char *msg, size_t msg_len)
{
    for (int u = 0; u < PAM_LOOP_UNITS; ++u) {
        loop->config[u] = calloc(1, CLASSES[u]->config_size);
        if (!loop->config[u]) return fail(msg, msg_len, "out of memory");
        fmu_table_defaults(CLASSES[u], loop->config[u]);
    }
    char why[200];
    for (int i = 0; i < count; ++i) {
        const int u = units[i];
        if (u < 0 || u >= PAM_LOOP_UNITS)
            return fail(msg, msg_len,
                        "value %d: unit %d is not 0 (pam), 1 (muscle) or 2 (controller)", i, u);
        if (rows[i] < 0 || rows[i] >= CLASSES[u]->nvars)
            return fail(msg, msg_len, "value %d: row %d is not a variable of unit %d", i, rows[i],
                        u);
        if (fmu_table_set(CLASSES[u], loop->config[u], rows[i], values[i], why, sizeof why))
            return fail(msg, msg_len, "unit %d: %s", u, why);
    }
    for (int u = 0; u < PAM_LOOP_UNITS; ++u)
        if (fmu_table_check(CLASSES[u], loop->config[u], why, sizeof why))
            return fail(msg, msg_len, "unit %d: %s", u, why);
    return 0;
}

pam_loop *pam_loop_create(int count, const int *units, const int *rows, const double *values,
                          double step, double rtol, char *msg, size_t msg_len)
{
    if (count < 0) {
        fail(msg, msg_len, "count = %d is not accepted: it must be >= 0", count);
        return NULL;
    }
    if (count > 0 && (!units || !rows || !values)) {
        fail(msg, msg_len, "count = %d with a NULL array", count);
        return NULL;
    }
    /* a step within the units' drift allowance would be taken as no step at all */
    if (!(isfinite(step) && step > ode_time_tol(0.0))) {
        fail(msg, msg_len, "step = %g is not accepted: it must be finite and > %g s", step,
             ode_time_tol(0.0));
        return NULL;
    }
    if (!(rtol > 0.0 && rtol < 1.0)) {
        fail(msg, msg_len, "rtol = %g is not accepted: it must be in (0, 1)", rtol);
        return NULL;
    }
    pam_loop *loop = calloc(1, sizeof *loop);
    if (!loop) {
        fail(msg, msg_len, "out of memory");
        return NULL;
    }
    loop->step = step;
    if (configure(loop, count, units, rows, values, msg, msg_len)) {
        pam_loop_free(loop);
        return NULL;
    }
    int missing = 0;
    for (int i = 0; i < NPASS; ++i) {
        loop->input_row[i] = pam_loop_var_find(LINKS[i].into, LINKS[i].input);
        loop->output_index[i] = output_index(CLASSES[LINKS[i].from], LINKS[i].output);
        missing |= loop->input_row[i] < 0 || loop->output_index[i] < 0;
    }
    for (int i = 0; i < PAM_LOOP_TRACE - 1; ++i) {
        loop->trace_index[i] = output_index(CLASSES[TRACE[i].unit], TRACE[i].output);
        missing |= loop->trace_index[i] < 0;
    }
    if (missing) { /* the units' tables and this file disagree: a build error, caught here */
        fail(msg, msg_len, "a linked or traced variable is missing from its unit's table");
        pam_loop_free(loop);
        return NULL;
    }
    loop->state_at[0] = STATE_UNITS;
    for (int u = 0; u < PAM_LOOP_UNITS; ++u) {
        loop->unit[u] = CLASSES[u]->create(loop->config[u], 0.0, rtol, unit_message, loop);
        if (!loop->unit[u]) {
            fail(msg, msg_len, "unit %d could not be created: %s", u, loop->error);
            pam_loop_free(loop);
            return NULL;
        }
        loop->state_at[u + 1] = loop->state_at[u] + CLASSES[u]->state_size(loop->config[u]);
    }
    loop->scratch = malloc((size_t)loop->state_at[PAM_LOOP_UNITS] * sizeof *loop->scratch);
    if (!loop->scratch) {
        fail(msg, msg_len, "out of memory");
        pam_loop_free(loop);
        return NULL;
    }
    read_all(loop);
    pass_on(loop);
    return loop;
}

static int set_inputs(pam_loop *loop, char *msg, size_t msg_len)
{
    char why[200];
    for (int i = 0; i < NPASS; ++i) {
        const int u = LINKS[i].into, row = loop->input_row[i];
        const double before = fmu_table_get(CLASSES[u], loop->config[u], row);
        if (fmu_table_set(CLASSES[u], loop->config[u], row, loop->passed[i], why, sizeof why))
            return fail(msg, msg_len, "t = %.17g: unit %d refuses its input: %s",
                        (double)loop->k * loop->step, u, why);
        if (before != loop->passed[i]) CLASSES[u]->input_changed(loop->unit[u], row);
    }
    return 0;
}

int pam_loop_set_input(pam_loop *loop, int unit, int row, double value, char *msg, size_t msg_len)
{
    if (!loop) return fail(msg, msg_len, "pam_loop_set_input needs a loop");
    if (unit < 0 || unit >= PAM_LOOP_UNITS)
        return fail(msg, msg_len, "unit %d is not 0 (pam), 1 (muscle) or 2 (controller)", unit);
    const fmu_unit_class *cls = CLASSES[unit];
    if (row < 0 || row >= cls->nvars || cls->vars[row].causality != FMU_INPUT)
        return fail(msg, msg_len, "row %d is not an input of unit %d", row, unit);
    for (int i = 0; i < NPASS; ++i)
        if (LINKS[i].into == unit && loop->input_row[i] == row)
            return fail(msg, msg_len, "unit %d's %s is fed by the loop: it cannot be set", unit,
                        cls->vars[row].name);
    char why[200];
    const double before = fmu_table_get(cls, loop->config[unit], row);
    if (fmu_table_set(cls, loop->config[unit], row, value, why, sizeof why))
        return fail(msg, msg_len, "unit %d refuses the value: %s", unit, why);
    if (before != value) cls->input_changed(loop->unit[unit], row);
    return 0;
}

void pam_loop_read(const pam_loop *loop, double *row)
{
    row[0] = (double)loop->k * loop->step;
    for (int i = 0; i < PAM_LOOP_TRACE - 1; ++i)
        row[i + 1] = loop->out[TRACE[i].unit][loop->trace_index[i]];
}

int pam_loop_advance(pam_loop *loop, long steps, double *rows, long *n_done, char *msg,
                     size_t msg_len)
{
    if (n_done) *n_done = 0;
    if (steps < 0) return fail(msg, msg_len, "steps = %ld is not accepted: it must be >= 0", steps);
    if (loop->failed)
        return fail(msg, msg_len,
                    "a step failed before, leaving the units at different times: restore a "
                    "state first");
    for (long s = 0; s < steps; ++s) {
        if (set_inputs(loop, msg, msg_len)) return -1;
        const double t_end = (double)loop->k * loop->step + loop->step;
        for (int u = 0; u < PAM_LOOP_UNITS; ++u) {
            loop->error[0] = '\0';
            const int refused = CLASSES[u]->advance(loop->unit[u], t_end);
            const double reached = CLASSES[u]->time(loop->unit[u]);
            if (refused || !(fabs(reached - t_end) <= ode_time_tol(t_end))) {
                loop->failed = u > 0 || reached != (double)loop->k * loop->step;
                return fail(msg, msg_len,
                            "unit %d failed in the step to t = %.17g (it is at %.17g): %s", u,
                            t_end, reached, refused ? loop->error : "it did not get there");
            }
        }
        read_all(loop);
        pass_on(loop);
        ++loop->k;
        if (rows) pam_loop_read(loop, rows + s * PAM_LOOP_TRACE);
        if (n_done) *n_done = s + 1;
    }
    return 0;
}

int pam_loop_state_size(const pam_loop *loop, int *offsets)
{
    if (offsets)
        for (int u = 0; u < PAM_LOOP_UNITS; ++u) offsets[u] = loop->state_at[u];
    return loop->state_at[PAM_LOOP_UNITS];
}

void pam_loop_save(const pam_loop *loop, double *state)
{
    state[STATE_K] = (double)loop->k;
    memcpy(state + STATE_PASSED, loop->passed, sizeof loop->passed);
    for (int u = 0; u < PAM_LOOP_UNITS; ++u)
        CLASSES[u]->save(loop->unit[u], state + loop->state_at[u]);
}

static int restore_units(pam_loop *loop, const double *state, char *msg, size_t msg_len)
{
    char why[200];
    for (int u = 0; u < PAM_LOOP_UNITS; ++u)
        if (CLASSES[u]->restore(loop->unit[u], state + loop->state_at[u], why, sizeof why))
            return fail(msg, msg_len, "unit %d: %s", u, why);
    return 0;
}

int pam_loop_restore(pam_loop *loop, const double *state, char *msg, size_t msg_len)
{
    const double k = state[STATE_K];
    if (!(k >= 0.0 && k <= 9007199254740992.0 && k == floor(k)))
        return fail(msg, msg_len, "its step index %.17g is not a whole number >= 0", k);
    for (int i = 0; i < NPASS; ++i)
        if (!isfinite(state[STATE_PASSED + i]))
            return fail(msg, msg_len, "its passed value %d (%s) is not finite", i, LINKS[i].input);
    /* every unit where the step index says the loop is: the first entry of each unit's
     * primary data is its time */
    const double t = k * loop->step;
    for (int u = 0; u < PAM_LOOP_UNITS; ++u) {
        const double t_unit = state[loop->state_at[u]];
        if (!(fabs(t_unit - t) <= ode_time_tol(t)))
            return fail(msg, msg_len, "unit %d is at t = %.17g, its step index %.17g at %.17g", u,
                        t_unit, k, t);
    }
    /* a unit's restore checks its own part and has no dry run: a refusal puts the units
     * that were restored before it back where they were */
    pam_loop_save(loop, loop->scratch);
    if (restore_units(loop, state, msg, msg_len)) {
        if (!loop->failed) restore_units(loop, loop->scratch, NULL, 0);
        return -1;
    }
    loop->k = (long long)k;
    loop->failed = 0;
    memcpy(loop->passed, state + STATE_PASSED, sizeof loop->passed);
    read_all(loop);
    return 0;
}
