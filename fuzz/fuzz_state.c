/* Structure-aware fuzzing of FMU states. Each input picks a configuration and a short
 * run, takes and serializes a state, rewrites fields of it (counts, FMI state, times,
 * configuration values, and the unit's time, PWM period, latched duty and state
 * vector) and seals the bytes again with a valid checksum, as a forger would, so that
 * the checks behind the checksum are what is tested. The FMU must refuse the bytes or,
 * having taken them, run from them: under ASan and UBSan every read or write out of
 * bounds is a finding. */
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"
#include "fuzz_common.h"
#include "pam_config.h"
#include "pam_vr.h"

/* one step after a restore: a forged yet valid configuration may be as stiff as the
 * FMU allows, and each step may then use its whole work budget of a few seconds */
enum { MAX_FORGERIES = 8, STEPS_AFTER = 1 };

static fmi2Component start(reader *r)
{
    static const int SEGMENTS[] = {1, 1, 2, 5};
    fmi2Component c = fmi2Instantiate("fuzz", fmi2CoSimulation, PAM_GUID, NULL, &FUZZ_CALLBACKS,
                                      fmi2False, fmi2False);
    if (!c) abort();
    const unsigned k = fuzz_byte(r);
    const fmi2ValueReference vr[] = {VR_MODEL, VR_WAVEFORM, VR_N_L, VR_N_0};
    const fmi2Integer v[] = {1 + (int)(k & 1), 1 + (int)((k >> 1) % 3), SEGMENTS[(k >> 3) & 3],
                             (k & 1) ? 1 : SEGMENTS[(k >> 5) & 3]};
    if (fmi2SetInteger(c, vr, 4, v) != fmi2OK) abort();
    return c;
}

/* Runs steps of 1 ms from t; 0 or -1 once a step is not fmi2OK. */
static int steps(fmi2Component c, double *t, int n)
{
    for (int i = 0; i < n; ++i) {
        if (fmi2DoStep(c, *t, 1e-3, fmi2False) != fmi2OK) return -1;
        *t += 1e-3;
    }
    return 0;
}

/* Grows or shrinks the values by up to 16 doubles and rewrites the length, the count
 * of values and the unit's count to match: with the segment counts forged too, this is
 * a consistent state of another layout. */
static fmi2Byte *resize(reader *r, fmi2Byte *bytes, size_t *n)
{
    const int delta = (int)(fuzz_byte(r) % 33) - 16;
    uint32_t nvalues, nunit;
    memcpy(&nvalues, bytes + STATE_NVALUES, 4);
    memcpy(&nunit, bytes + STATE_NUNIT, 4);
    if (delta < 0 && (uint32_t)-delta > nunit) return bytes;
    const size_t size = *n + (size_t)((long)delta * 8);
    fmi2Byte *b = realloc(bytes, size);
    if (!b) return bytes;
    if (delta > 0) memset(b + *n - 4, 0, (size_t)delta * 8 + 4);
    const uint64_t length = size;
    nvalues += (uint32_t)delta, nunit += (uint32_t)delta;
    memcpy(b + STATE_LENGTH, &length, 8);
    memcpy(b + STATE_NVALUES, &nvalues, 4);
    memcpy(b + STATE_NUNIT, &nunit, 4);
    state_reseal((unsigned char *)b, size);
    *n = size;
    return b;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    reader r = {data, size};
    fmi2Component a = start(&r);
    double t = 0.0;
    const unsigned phase = fuzz_byte(&r);
    if (phase % 4) { /* a running instance; else a state of the instantiated one */
        if (fmi2SetupExperiment(a, fmi2False, 0.0, 0.0, fmi2False, 0.0) != fmi2OK ||
            fmi2EnterInitializationMode(a) != fmi2OK || fmi2ExitInitializationMode(a) != fmi2OK)
            abort();
        if (steps(a, &t, (int)(phase >> 2) % 8)) abort();
    }
    fmi2FMUstate state = NULL;
    size_t n = 0;
    if (fmi2GetFMUstate(a, &state) != fmi2OK || fmi2SerializedFMUstateSize(a, state, &n) != fmi2OK)
        abort();
    fmi2Byte *bytes = malloc(n);
    if (!bytes || fmi2SerializeFMUstate(a, state, bytes, n) != fmi2OK) abort();
    fmi2FreeFMUstate(a, &state);
    if (fuzz_byte(&r) % 4 == 0) bytes = resize(&r, bytes, &n);
    for (int i = 0, forgeries = 1 + (int)fuzz_byte(&r) % MAX_FORGERIES; i < forgeries; ++i)
        fuzz_forge(&r, bytes, n);

    /* into the instance that made it, or a fresh one of another configuration */
    fmi2Component b = fuzz_byte(&r) % 2 ? a : start(&r);
    fmi2FMUstate forged = NULL;
    if (fmi2DeSerializeFMUstate(b, bytes, n, &forged) == fmi2OK) {
        if (fmi2SetFMUstate(b, forged) == fmi2OK) {
            fmi2Real now = 0.0, out[PAM_NOUT];
            fmi2ValueReference vr[PAM_NOUT];
            for (int k = 0; k < PAM_NOUT; ++k) vr[k] = VR_P2 + (fmi2ValueReference)k;
            fmi2GetReal(b, vr, PAM_NOUT, out);
            if (fmi2GetRealStatus(b, fmi2LastSuccessfulTime, &now) == fmi2OK)
                steps(b, &now, STEPS_AFTER);
            fmi2GetReal(b, vr, PAM_NOUT, out);
            fmi2FMUstate again = NULL;
            if (fmi2GetFMUstate(b, &again) == fmi2OK) fmi2FreeFMUstate(b, &again);
        }
        fmi2FreeFMUstate(b, &forged);
    }
    free(bytes);
    if (b != a) fmi2FreeInstance(b);
    fmi2FreeInstance(a);
    return 0;
}
