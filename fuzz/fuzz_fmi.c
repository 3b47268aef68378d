/* libFuzzer harness: each input is a program of FMI calls with their arguments, run
 * against the FMU's sources linked in (so that coverage guides the search through
 * them). Two instances, three FMU-state slots and one byte buffer for serialized states
 * let the fuzzer interleave life cycles, roll back, and corrupt states. The harness
 * itself keeps to the FMI contract where breaking it is undefined behaviour in any
 * FMU (dangling pointers, arrays shorter than nvr); everything else is fair game. */
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"
#include "fuzz_common.h"
#include "pam_config.h"
#include "pam_vr.h"

enum { NINST = 2, NSTATES = 3, MAXV = 4, MAX_OPS = 96 };

/* PWM frequencies above this make every doStep integrate ~1e6 PWM intervals per
 * millisecond (the event grid falls below the 1e-9 s drift allowance): minutes per
 * step, reported as a finding. Kept out so that the campaign explores the rest. */
static const double MAX_FUZZ_PWM_HZ = 1e5;

static double step_size(reader *r)
{
    static const double TABLE[] = {-1e-3, 0.0,  NAN,  INFINITY, -INFINITY, 1e-300,
                                   1e-12, 1e-6, 1e-4, 1e-3,     1e-2,      5e-2};
    const unsigned k = fuzz_byte(r);
    if (k < 200) return TABLE[k % (sizeof TABLE / sizeof TABLE[0])];
    return 5e-2 * (double)(fuzz_byte(r) + 1) / 256.0;
}

typedef struct {
    fmi2Component inst[NINST];
    fmi2FMUstate state[NSTATES];
    fmi2Byte *bytes;
    size_t nbytes;
} world;

/* The value references worth trying: every variable, its neighbours, and nonsense. */
static fmi2ValueReference any_vr(reader *r)
{
    const unsigned k = fuzz_byte(r);
    if (k < 128) return PAM_VARIABLES[k % PAM_NVARIABLES].vr;
    if (k < 200) return PAM_UNIT.first_output_vr + k % PAM_NOUT;
    if (k < 250) return (fmi2ValueReference)(k - 200 + 95); /* around the blocks */
    return 0xffffffffu - (k - 250);
}

/* A variable's start value (1 for the computed ones), to scale random values by. */
static double typical(fmi2ValueReference vr)
{
    for (int i = 0; i < PAM_NVARIABLES; ++i)
        if (PAM_VARIABLES[i].vr == vr && PAM_VARIABLES[i].start != 0.0)
            return PAM_VARIABLES[i].start;
    return 1.0;
}

static fmi2Status set_reals(reader *r, fmi2Component c)
{
    fmi2ValueReference vr[MAXV];
    fmi2Real v[MAXV];
    const size_t n = fuzz_byte(r) % (MAXV + 1);
    for (size_t i = 0; i < n; ++i) {
        vr[i] = any_vr(r);
        v[i] = fuzz_any_real(r, typical(vr[i]));
        if (vr[i] == VR_N && v[i] > MAX_FUZZ_PWM_HZ) v[i] = MAX_FUZZ_PWM_HZ;
    }
    switch (fuzz_byte(r) % 8) {
    case 0: return fmi2SetReal(c, NULL, n, v);
    case 1: return fmi2SetReal(c, vr, n, NULL);
    default: return fmi2SetReal(c, vr, n, v);
    }
}

static fmi2Status set_wholes(reader *r, fmi2Component c, int boolean)
{
    fmi2ValueReference vr[MAXV];
    int v[MAXV];
    const size_t n = fuzz_byte(r) % (MAXV + 1);
    for (size_t i = 0; i < n; ++i) {
        vr[i] = any_vr(r);
        const unsigned k = fuzz_byte(r);
        v[i] = k < 240 ? (int)(k % 5) - 1 : (k & 1 ? INT32_MAX : INT32_MIN);
    }
    const int *values = fuzz_byte(r) % 8 ? v : NULL;
    return boolean ? fmi2SetBoolean(c, vr, n, values) : fmi2SetInteger(c, vr, n, values);
}

static void get_all(reader *r, fmi2Component c)
{
    fmi2ValueReference vr[MAXV];
    fmi2Real x[MAXV];
    fmi2Integer i4[MAXV];
    fmi2Boolean b4[MAXV];
    fmi2String s4[MAXV];
    const size_t n = fuzz_byte(r) % (MAXV + 1);
    for (size_t i = 0; i < n; ++i) vr[i] = any_vr(r);
    const int null_values = fuzz_byte(r) % 8 == 0;
    switch (fuzz_byte(r) % 5) {
    case 0: fmi2GetReal(c, vr, n, null_values ? NULL : x); break;
    case 1: fmi2GetInteger(c, vr, n, null_values ? NULL : i4); break;
    case 2: fmi2GetBoolean(c, vr, n, null_values ? NULL : b4); break;
    case 3: fmi2GetString(c, vr, n, null_values ? NULL : s4); break;
    default: fmi2SetString(c, vr, n, null_values ? NULL : s4); break;
    }
}

static void statuses(reader *r, fmi2Component c)
{
    fmi2Status st;
    fmi2Real t;
    fmi2Integer i;
    fmi2Boolean b;
    fmi2String s;
    const fmi2StatusKind kind = (fmi2StatusKind)(fuzz_byte(r) % 5);
    const int null_value = fuzz_byte(r) % 4 == 0;
    switch (fuzz_byte(r) % 5) {
    case 0: fmi2GetStatus(c, kind, null_value ? NULL : &st); break;
    case 1: fmi2GetRealStatus(c, kind, null_value ? NULL : &t); break;
    case 2: fmi2GetIntegerStatus(c, kind, null_value ? NULL : &i); break;
    case 3: fmi2GetBooleanStatus(c, kind, null_value ? NULL : &b); break;
    default: fmi2GetStringStatus(c, kind, null_value ? NULL : &s); break;
    }
}

static void instantiate(reader *r, world *w, int k)
{
    if (w->inst[k]) fmi2FreeInstance(w->inst[k]);
    const unsigned opt = fuzz_byte(r);
    const char *guid = PAM_GUID;
    if (opt % 7 == 1) guid = "{00000000-0000-0000-0000-000000000000}";
    if (opt % 7 == 2) guid = NULL;
    const char *name = opt % 11 == 3 ? "" : opt % 11 == 4 ? NULL : "fuzz";
    const fmi2CallbackFunctions *cb = opt % 13 == 5   ? NULL
                                      : opt % 13 == 6 ? &FUZZ_NO_LOGGER
                                                      : &FUZZ_CALLBACKS;
    const fmi2Type type = opt % 17 == 7 ? fmi2ModelExchange : fmi2CoSimulation;
    w->inst[k] = fmi2Instantiate(name, type, guid, NULL, cb, fmi2False, (fmi2Boolean)(opt >> 7));
}

static void do_step(reader *r, fmi2Component c)
{
    fmi2Real now = 0.0;
    if (fmi2GetRealStatus(c, fmi2LastSuccessfulTime, &now) != fmi2OK) now = 0.0;
    const unsigned k = fuzz_byte(r);
    double t = now;
    if (k % 8 == 1) t = now + 1e-3;
    if (k % 8 == 2) t = fuzz_any_real(r, 1.0);
    fmi2DoStep(c, t, step_size(r), (fmi2Boolean)(k >> 7));
}

static void fmu_states(reader *r, world *w, fmi2Component c)
{
    const unsigned op = fuzz_byte(r) % 8, k = fuzz_byte(r) % NSTATES;
    switch (op) {
    case 0: fmi2GetFMUstate(c, fuzz_byte(r) % 16 ? &w->state[k] : NULL); break;
    case 1: fmi2SetFMUstate(c, w->state[k]); break;
    case 2: fmi2FreeFMUstate(c, fuzz_byte(r) % 16 ? &w->state[k] : NULL); break;
    case 3: {
        size_t size = 0;
        if (fmi2SerializedFMUstateSize(c, w->state[k], &size) != fmi2OK || size > (1u << 20)) break;
        const unsigned how = fuzz_byte(r);
        const size_t got = how % 8 == 1 ? size - 1 : how % 8 == 2 ? size + 1 : size;
        fmi2Byte *b = realloc(w->bytes, got ? got : 1);
        if (!b) break;
        w->bytes = b;
        w->nbytes = got;
        fmi2SerializeFMUstate(c, w->state[k], how % 8 == 3 ? NULL : b, got);
        break;
    }
    case 4: /* damage the stored bytes: one byte, the length, or a field with the
             * checksum sealed again, as a forger would */
        if (!w->nbytes) break;
        switch (fuzz_byte(r) % 3) {
        case 0: w->bytes[fuzz_two_bytes(r) % w->nbytes] ^= (fmi2Byte)(fuzz_byte(r) | 1); break;
        case 1: w->nbytes = fuzz_two_bytes(r) % (w->nbytes + 1); break;
        default: fuzz_forge(r, w->bytes, w->nbytes); break;
        }
        break;
    case 5:
        if (w->state[k]) fmi2FreeFMUstate(c, &w->state[k]);
        if (!w->state[k])
            fmi2DeSerializeFMUstate(c, w->nbytes ? w->bytes : NULL, w->nbytes, &w->state[k]);
        break;
    case 6: fmi2SerializedFMUstateSize(c, w->state[k], NULL); break;
    default: fmi2DeSerializeFMUstate(c, w->bytes, w->nbytes, NULL); break;
    }
}

static void other(reader *r, fmi2Component c)
{
    static const fmi2String CATEGORIES[] = {"logEvents", "logSolver", "nonsense", NULL};
    fmi2ValueReference vr[1] = {VR_P2};
    fmi2Integer order[1] = {1};
    fmi2Real value[1] = {0.0};
    const unsigned k = fuzz_byte(r);
    switch (k % 6) {
    case 0: {
        const size_t n = fuzz_byte(r) % 4;
        fmi2SetDebugLogging(c, (fmi2Boolean)(k >> 7), n, CATEGORIES + (4 - n) * (fuzz_byte(r) % 2));
        break;
    }
    case 1: fmi2SetDebugLogging(c, fmi2True, 1, NULL); break;
    case 2: fmi2CancelStep(c); break;
    case 3: fmi2SetRealInputDerivatives(c, vr, 1, order, value); break;
    case 4: fmi2GetRealOutputDerivatives(c, vr, 1, order, value); break;
    default: fmi2GetDirectionalDerivative(c, vr, 1, vr, 1, value, value); break;
    }
}

static void run_op(reader *r, world *w)
{
    const unsigned op = fuzz_byte(r), k = fuzz_byte(r) % NINST;
    /* a NULL instance now and then: every function must refuse it */
    fmi2Component c = (op & 0xe0) == 0xe0 ? NULL : w->inst[k];
    switch (op % 16) {
    case 0: instantiate(r, w, (int)k); break;
    case 1: fmi2FreeInstance(w->inst[k]), w->inst[k] = NULL; break;
    case 2: {
        const double tol = fuzz_any_real(r, 1e-6),
                     start = fuzz_byte(r) % 4 ? 0.0 : fuzz_any_real(r, 1.0);
        const double stop = fuzz_any_real(r, 0.5);
        const fmi2Boolean tol_defined = (fmi2Boolean)(fuzz_byte(r) & 1);
        const fmi2Boolean stop_defined = (fmi2Boolean)(fuzz_byte(r) & 1);
        fmi2SetupExperiment(c, tol_defined, tol, start, stop_defined, stop);
        break;
    }
    case 3: fmi2EnterInitializationMode(c); break;
    case 4: fmi2ExitInitializationMode(c); break;
    case 5: fmi2Terminate(c); break;
    case 6: fmi2Reset(c); break;
    case 7:
    case 8: do_step(r, c); break;
    case 9: set_reals(r, c); break;
    case 10: set_wholes(r, c, (int)(fuzz_byte(r) & 1)); break;
    case 11: get_all(r, c); break;
    case 12: statuses(r, c); break;
    case 13:
    case 14: fmu_states(r, w, c); break;
    default: other(r, c); break;
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    world w;
    memset(&w, 0, sizeof w);
    reader r = {data, size};
    if (!fmi2GetVersion() || !fmi2GetTypesPlatform()) abort();
    for (int ops = 0; r.n && ops < MAX_OPS; ++ops) run_op(&r, &w);
    /* states outlive their instance in FMI 2.0: free them through a live one */
    fmi2Component any = fmi2Instantiate("cleanup", fmi2CoSimulation, PAM_GUID, NULL,
                                        &FUZZ_CALLBACKS, fmi2False, fmi2False);
    for (int k = 0; k < NSTATES; ++k)
        if (w.state[k] && fmi2FreeFMUstate(any, &w.state[k]) != fmi2OK) abort();
    fmi2FreeInstance(any);
    for (int k = 0; k < NINST; ++k) fmi2FreeInstance(w.inst[k]);
    free(w.bytes);
    return 0;
}
