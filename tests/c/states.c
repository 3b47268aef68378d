/* FMU states and abuse, for the C driver: round trips must be bit-exact, every
 * damaged byte string must be refused, and no NULL pointer may crash the FMU. Run
 * under ASan/UBSan and valgrind these also prove the paths free what they allocate. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "host.h"
#include "pam_vr.h"

enum { BEFORE = 100, AFTER = 50 };

static int same(const double *a, const double *b, int nsteps)
{
    return memcmp(a, b, (size_t)nsteps * NOUT * sizeof(double)) == 0;
}

/* Expects fmi2Error from a call, then puts the instance back with fmi2Reset. */
#define REFUSED(f, c, call, ...)                                      \
    do {                                                              \
        CHECK((call) == fmi2Error, __VA_ARGS__);                      \
        CHECK((f)->Reset(c) == fmi2OK, "reset after a refused call"); \
    } while (0)

static fmi2Byte *serialize(const fmi_api *f, fmi2Component c, fmi2FMUstate s, size_t *size)
{
    *size = 0;
    if (f->SerializedFMUstateSize(c, s, size) != fmi2OK) return NULL;
    fmi2Byte *bytes = malloc(*size + 1);
    if (bytes && f->SerializeFMUstate(c, s, bytes, *size) != fmi2OK) {
        free(bytes);
        bytes = NULL;
    }
    return bytes;
}

/* Every single-bit flip, a truncation and a padding byte are refused. */
static void corrupt_bytes(const fmi_api *f, const fmi2Byte *bytes, size_t size)
{
    log_sink sink = {0, 0, ""};
    fmi2CallbackFunctions cb = host_callbacks(&sink);
    fmi2Component c =
        f->Instantiate("corrupt", fmi2CoSimulation, fmi_guid(), NULL, &cb, fmi2False, fmi2False);
    fmi2Byte *copy = malloc(size + 1);
    fmi2FMUstate s = NULL;
    if (!c || !copy) {
        fail("corrupt: set-up failed");
        free(copy);
        return;
    }
    int refused = 0;
    for (size_t i = 0; i < size; ++i) {
        memcpy(copy, bytes, size);
        copy[i] ^= (fmi2Byte)(1u << (i % 8));
        const fmi2Status st = f->DeSerializeFMUstate(c, copy, size, &s);
        CHECK(st == fmi2Error && !s, "a flip of bit %zu of byte %zu was accepted", i % 8, i);
        refused += st == fmi2Error;
        f->Reset(c);
    }
    memcpy(copy, bytes, size);
    copy[size] = 0;
    REFUSED(f, c, f->DeSerializeFMUstate(c, copy, size - 1, &s), "truncated bytes accepted");
    REFUSED(f, c, f->DeSerializeFMUstate(c, copy, size + 1, &s), "padded bytes accepted");
    REFUSED(f, c, f->DeSerializeFMUstate(c, copy, 3, &s), "3 bytes accepted");
    CHECK(f->DeSerializeFMUstate(c, copy, size, &s) == fmi2OK && s, "intact bytes refused");
    f->FreeFMUstate(c, &s);
    printf("states: %d of %zu single-bit flips refused, and truncated and padded bytes\n", refused,
           size);
    free(copy);
    f->FreeInstance(c);
}

/* A state of a Model 2 instance (6 states) is refused by a Model 1 one (8). */
static void foreign_state(const fmi_api *f, fmi2FMUstate lumped)
{
    log_sink sink = {0, 0, ""};
    fmi2CallbackFunctions cb = host_callbacks(&sink);
    run_plan p = plan_variant(0, 0); /* model 1 */
    fmi2Component c = host_start(f, &cb, &p);
    if (!c) return;
    CHECK(f->SetFMUstate(c, lumped) == fmi2Error &&
              strstr(sink.last, "differently configured instance"),
          "a state of another state count was accepted: %s", sink.last);
    f->FreeInstance(c);
}

int test_states(const fmi_api *f)
{
    double *a = calloc((size_t)3 * AFTER * NOUT, sizeof(double)), *b = a + AFTER * NOUT;
    double *d = b + AFTER * NOUT;
    log_sink sink = {0, 0, ""};
    fmi2CallbackFunctions cb = host_callbacks(&sink);
    run_plan p = plan_variant(1, 0); /* model 2: its state is also the foreign one */
    fmi2Component c = a ? host_start(f, &cb, &p) : NULL;
    fmi2FMUstate s = NULL, again = NULL;
    if (!c) {
        free(a);
        return -1;
    }
    const double t = BEFORE * 1e-3;
    CHECK(host_steps(f, c, 0.0, 1e-3, BEFORE, NULL) == BEFORE, "steps before the state");
    CHECK(f->GetFMUstate(c, &s) == fmi2OK, "get state: %s", sink.last);
    fmi2FMUstate first = s;
    CHECK(f->GetFMUstate(c, &s) == fmi2OK && s == first, "a state handed back is not reused");
    for (int k = 0; k < 2; ++k) { /* restored twice: the same bits */
        CHECK(f->SetFMUstate(c, s) == fmi2OK, "set state: %s", sink.last);
        CHECK(host_steps(f, c, t, 1e-3, AFTER, k ? b : a) == AFTER, "steps after restore %d", k);
    }
    CHECK(same(a, b, AFTER), "two restores of one state, stepped alike, differ");
    size_t size = 0;
    fmi2Byte *bytes = serialize(f, c, s, &size);
    CHECK(bytes != NULL, "serialize: %s", sink.last);
    if (bytes) { /* restored in a fresh instance that never initialized */
        fmi2Component c2 =
            f->Instantiate("second", fmi2CoSimulation, fmi_guid(), NULL, &cb, fmi2False, fmi2False);
        CHECK(c2 && f->DeSerializeFMUstate(c2, bytes, size, &again) == fmi2OK, "deserialize: %s",
              sink.last);
        CHECK(c2 && f->SetFMUstate(c2, again) == fmi2OK, "set a deserialized state: %s", sink.last);
        CHECK(c2 && host_steps(f, c2, t, 1e-3, AFTER, d) == AFTER, "steps in the second instance");
        CHECK(same(a, d, AFTER), "a state restored in another instance runs differently");
        f->FreeFMUstate(c2, &again);
        f->FreeInstance(c2);
        corrupt_bytes(f, bytes, size);
    }
    foreign_state(f, s);
    CHECK(f->FreeFMUstate(c, &s) == fmi2OK && !s, "free state");
    CHECK(f->FreeFMUstate(c, &s) == fmi2OK, "freeing a NULL state is not ignored");
    free(bytes);
    f->FreeInstance(c);
    free(a);
    printf("states: restored twice bit-identical, also in a second instance\n");
    return 0;
}

void test_abuse(const fmi_api *f)
{
    log_sink sink = {0, 0, ""};
    fmi2CallbackFunctions cb = host_callbacks(&sink);
    const fmi2CallbackFunctions no_logger = {NULL, calloc, free, NULL, NULL};
    fmi2ValueReference vr = VR_P2;
    fmi2Real x = 0.0;
    fmi2Boolean yes = fmi2False;
    fmi2FMUstate s = NULL;
    size_t size = 0;
    fmi2Byte byte = 0;
    /* no instance: nothing to log to, fmi2Error, no crash */
    CHECK(f->SetupExperiment(NULL, fmi2False, 0, 0, fmi2False, 0) == fmi2Error, "NULL: setup");
    CHECK(f->EnterInitializationMode(NULL) == fmi2Error, "NULL: enter");
    CHECK(f->ExitInitializationMode(NULL) == fmi2Error, "NULL: exit");
    CHECK(f->Terminate(NULL) == fmi2Error && f->Reset(NULL) == fmi2Error, "NULL: terminate/reset");
    CHECK(f->DoStep(NULL, 0, 1e-3, fmi2True) == fmi2Error, "NULL: step");
    CHECK(f->GetReal(NULL, &vr, 1, &x) == fmi2Error && f->SetReal(NULL, &vr, 1, &x) == fmi2Error,
          "NULL: get/set");
    CHECK(f->GetRealStatus(NULL, fmi2LastSuccessfulTime, &x) == fmi2Error, "NULL: status");
    CHECK(f->GetFMUstate(NULL, &s) == fmi2Error && f->SetFMUstate(NULL, s) == fmi2Error,
          "NULL: states");
    CHECK(f->FreeFMUstate(NULL, &s) == fmi2Error &&
              f->SerializedFMUstateSize(NULL, s, &size) == fmi2Error,
          "NULL: free/size");
    CHECK(f->DeSerializeFMUstate(NULL, &byte, 1, &s) == fmi2Error, "NULL: deserialize");
    CHECK(f->SetDebugLogging(NULL, fmi2True, 0, NULL) == fmi2Error, "NULL: logging");
    f->FreeInstance(NULL);
    CHECK(!f->Instantiate("x", fmi2CoSimulation, fmi_guid(), NULL, NULL, fmi2False, fmi2False),
          "no callbacks");
    CHECK(
        !f->Instantiate("x", fmi2CoSimulation, fmi_guid(), NULL, &no_logger, fmi2False, fmi2False),
        "no logger");
    CHECK(!f->Instantiate("x", fmi2CoSimulation, NULL, NULL, &cb, fmi2False, fmi2False),
          "NULL GUID");
    CHECK(!f->Instantiate(NULL, fmi2CoSimulation, fmi_guid(), NULL, &cb, fmi2False, fmi2False),
          "NULL name");
    run_plan p = plan_variant(2, 0);
    fmi2Component c = host_start(f, &cb, &p);
    if (!c) return;
    REFUSED(f, c, f->GetReal(c, NULL, 1, &x), "GetReal vr NULL");
    REFUSED(f, c, f->GetReal(c, &vr, 1, NULL), "GetReal value NULL");
    REFUSED(f, c, f->GetFMUstate(c, NULL), "GetFMUstate NULL");
    REFUSED(f, c, f->SetFMUstate(c, NULL), "SetFMUstate NULL");
    REFUSED(f, c, f->FreeFMUstate(c, NULL), "FreeFMUstate NULL");
    REFUSED(f, c, f->SerializedFMUstateSize(c, NULL, &size), "size of a NULL state");
    REFUSED(f, c, f->DeSerializeFMUstate(c, NULL, 8, &s), "deserialize NULL bytes");
    REFUSED(f, c, f->DeSerializeFMUstate(c, &byte, 1, NULL), "deserialize into NULL");
    REFUSED(f, c, f->DeSerializeFMUstate(c, &byte, 0, &s), "deserialize 0 bytes");
    REFUSED(f, c, f->GetBooleanStatus(c, fmi2Terminated, NULL), "status into NULL");
    CHECK(f->GetBooleanStatus(c, fmi2Terminated, &yes) == fmi2Error,
          "status in instantiated state");
    CHECK(f->Reset(c) == fmi2OK, "reset after errors");
    f->FreeInstance(c);
    CHECK(sink.errors > 0, "errors were not logged");
    printf("abuse: NULL instances and pointers refused with fmi2Error\n");
}
