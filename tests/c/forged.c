/* Forged FMU states, for the C driver: real serialized states with fields rewritten and
 * the checksum sealed again, so that only the FMU's checks of the fields stand between
 * the bytes and its memory. Each forgery must be refused with fmi2Error; a state whose
 * configuration and length were rewritten together (other segment counts) is a valid
 * state and must run. Under ASan and UBSan (the sanitizer build) any access out of
 * bounds on the way fails the run. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "host.h"
#include "pam_vr.h"
#include "state_layout.h"

typedef struct {
    unsigned char *bytes;
    size_t size;
} blob;

static blob serialized_state(const fmi_api *f, fmi2Component c)
{
    blob b = {NULL, 0};
    fmi2FMUstate s = NULL;
    if (f->GetFMUstate(c, &s) != fmi2OK || f->SerializedFMUstateSize(c, s, &b.size) != fmi2OK) {
        fail("forged: no state to start from");
        return b;
    }
    b.bytes = malloc(b.size);
    if (!b.bytes || f->SerializeFMUstate(c, s, (fmi2Byte *)b.bytes, b.size) != fmi2OK)
        fail("forged: serialize failed");
    f->FreeFMUstate(c, &s);
    return b;
}

static double value_at(const blob *b, size_t k)
{
    double v;
    memcpy(&v, b->bytes + STATE_VALUES + 8 * k, sizeof v);
    return v;
}

static void put_value(blob *b, size_t k, double v)
{
    memcpy(b->bytes + STATE_VALUES + 8 * k, &v, sizeof v);
}

static void put_u32(blob *b, size_t at, uint32_t v) { memcpy(b->bytes + at, &v, sizeof v); }

static uint32_t u32_at(const blob *b, size_t at)
{
    uint32_t v;
    memcpy(&v, b->bytes + at, sizeof v);
    return v;
}

/* The configuration slot of a value reference: the one value that changes when only
 * that parameter is set, between states of two instantiated instances. */
static int slot_of(const fmi_api *f, const fmi2CallbackFunctions *cb, fmi2ValueReference vr,
                   int value)
{
    fmi2Component c0 =
        f->Instantiate("slot0", fmi2CoSimulation, fmi_guid(), NULL, cb, fmi2False, fmi2False);
    fmi2Component c1 =
        f->Instantiate("slot1", fmi2CoSimulation, fmi_guid(), NULL, cb, fmi2False, fmi2False);
    int slot = -1;
    if (c0 && c1 && f->SetInteger(c1, &vr, 1, &value) == fmi2OK) {
        blob a = serialized_state(f, c0), b = serialized_state(f, c1);
        const size_t n = a.size == b.size && a.bytes && b.bytes ? u32_at(&a, STATE_NCONFIG) : 0;
        for (size_t k = 0; k < n; ++k)
            if (value_at(&a, k) != value_at(&b, k)) slot = slot < 0 ? (int)k : -2;
        free(a.bytes);
        free(b.bytes);
    }
    f->FreeInstance(c0);
    f->FreeInstance(c1);
    CHECK(slot >= 0, "forged: no single configuration slot found for vr %u", vr);
    return slot;
}

/* Deserializes the forged bytes into a fresh instance: the status, and the message. */
static fmi2Status try_bytes(const fmi_api *f, const blob *b, log_sink *sink, fmi2FMUstate *out)
{
    fmi2CallbackFunctions cb = host_callbacks(sink);
    fmi2Component c =
        f->Instantiate("forged", fmi2CoSimulation, fmi_guid(), NULL, &cb, fmi2False, fmi2False);
    fmi2FMUstate s = NULL;
    fmi2Status st =
        c ? f->DeSerializeFMUstate(c, (const fmi2Byte *)b->bytes, b->size, &s) : fmi2Fatal;
    if (st == fmi2OK && out) {
        /* taken: it must also be set, and run or fail cleanly */
        st = f->SetFMUstate(c, s);
        fmi2Real t = 0.0;
        if (st == fmi2OK && f->GetRealStatus(c, fmi2LastSuccessfulTime, &t) == fmi2OK) {
            const fmi2Status step = f->DoStep(c, t, 1e-3, fmi2False);
            CHECK(step == fmi2OK || step == fmi2Discard, "forged: a taken state failed to step: %s",
                  sink->last);
        }
    }
    if (s) f->FreeFMUstate(c, &s);
    f->FreeInstance(c);
    return st;
}

/* One forgery of a copy of the good bytes, which must be refused naming why. */
typedef void (*forgery)(blob *b, const int *slots);

static void refused(const fmi_api *f, const blob *good, const int *slots, forgery forge,
                    const char *what, const char *why)
{
    blob b = {malloc(good->size), good->size};
    if (!b.bytes) return;
    memcpy(b.bytes, good->bytes, good->size);
    forge(&b, slots);
    state_reseal(b.bytes, b.size);
    log_sink sink = {0, 0, ""};
    const fmi2Status st = try_bytes(f, &b, &sink, NULL);
    CHECK(st == fmi2Error && strstr(sink.last, why), "forged %s: status %d, '%s'", what, (int)st,
          sink.last);
    free(b.bytes);
}

enum { SLOT_N_L, SLOT_N_0, SLOT_MODEL, NSLOTS };

static size_t nconfig(const blob *b) { return u32_at(b, STATE_NCONFIG); }
static void many_segments(blob *b, const int *s) { put_value(b, (size_t)s[SLOT_N_L], 256.0); }
static void half_segment(blob *b, const int *s) { put_value(b, (size_t)s[SLOT_N_L], 1.5); }
static void lumped_bladder_segments(blob *b, const int *s)
{
    put_value(b, (size_t)s[SLOT_MODEL], 2.0);
    put_value(b, (size_t)s[SLOT_N_0], 2.0);
}
static void nan_pressure(blob *b, const int *s)
{
    (void)s, put_value(b, nconfig(b) + UNIT_Y + 3, NAN);
}
static void duty_above_one(blob *b, const int *s)
{
    (void)s, put_value(b, nconfig(b) + UNIT_DUTY, 1.5);
}
static void opening_above_one(blob *b, const int *s)
{
    (void)s, put_value(b, nconfig(b) + UNIT_AREA, 1.5);
}
static void far_period(blob *b, const int *s)
{
    (void)s, put_value(b, nconfig(b) + UNIT_PERIOD, 1e6);
}
static void time_before_start(blob *b, const int *s)
{
    (void)s, put_value(b, nconfig(b) + UNIT_T, -1.0);
}
static void no_fmi_state(blob *b, const int *s) { (void)s, put_u32(b, STATE_FMI_STATE, 64); }
static void fewer_unit_values(blob *b, const int *s) { (void)s, put_u32(b, STATE_NUNIT, 2); }
static void more_config_values(blob *b, const int *s)
{
    (void)s, put_u32(b, STATE_NCONFIG, 1u << 30);
}
static void zero_tolerance(blob *b, const int *s)
{
    const double zero = 0.0;
    (void)s;
    memcpy(b->bytes + STATE_TIMES + 16, &zero, sizeof zero);
}

/* The attack a review found: the segment counts and the state's length rewritten
 * together, the checksum sealed again. The result is a consistent state of another
 * configuration: it is taken, and it must run inside its own bounds. */
static void rewritten_layout(const fmi_api *f, const blob *good, const int *slots)
{
    /* Model 1 with N_L = 4, N_0 = 2: m_in, 9 pipeline and 5 bladder states */
    const uint32_t nunit = UNIT_Y + 1 + (2 * 4 + 1) + (2 * 2 + 1);
    const uint32_t old_values = u32_at(good, STATE_NVALUES);
    const uint32_t nvalues = old_values - u32_at(good, STATE_NUNIT) + nunit;
    blob b = {calloc(1, good->size + 8 * (nvalues - old_values)),
              good->size + 8 * (nvalues - old_values)};
    if (!b.bytes) return;
    memcpy(b.bytes, good->bytes, good->size - 4);
    for (size_t k = old_values; k < nvalues; ++k) put_value(&b, k, 1e5);
    put_value(&b, (size_t)slots[SLOT_N_L], 4.0);
    put_value(&b, (size_t)slots[SLOT_N_0], 2.0);
    const uint64_t length = b.size;
    memcpy(b.bytes + STATE_LENGTH, &length, sizeof length);
    put_u32(&b, STATE_NVALUES, nvalues);
    put_u32(&b, STATE_NUNIT, nunit);
    state_reseal(b.bytes, b.size);
    log_sink sink = {0, 0, ""};
    fmi2FMUstate taken = NULL;
    CHECK(try_bytes(f, &b, &sink, &taken) == fmi2OK, "forged layout: refused: '%s'", sink.last);
    free(b.bytes);
}

void test_forged(const fmi_api *f)
{
    log_sink sink = {0, 0, ""};
    fmi2CallbackFunctions cb = host_callbacks(&sink);
    int slots[NSLOTS];
    slots[SLOT_N_L] = slot_of(f, &cb, VR_N_L, 7);
    slots[SLOT_N_0] = slot_of(f, &cb, VR_N_0, 7);
    slots[SLOT_MODEL] = slot_of(f, &cb, VR_MODEL, 2);
    run_plan p = plan_variant(0, 0); /* Model 1, one cell per line */
    fmi2Component c = host_start(f, &cb, &p);
    if (!c || slots[SLOT_N_L] < 0 || slots[SLOT_N_0] < 0 || slots[SLOT_MODEL] < 0) {
        f->FreeInstance(c);
        return;
    }
    CHECK(host_steps(f, c, 0.0, 1e-3, 20, NULL) == 20, "forged: steps before the state");
    blob good = serialized_state(f, c);
    f->FreeInstance(c);
    if (!good.bytes) return;
    log_sink ok = {0, 0, ""};
    CHECK(try_bytes(f, &good, &ok, NULL) == fmi2OK, "forged: the intact bytes are refused: %s",
          ok.last);
    refused(f, &good, slots, many_segments, "N_L = 256", "count of values");
    refused(f, &good, slots, half_segment, "N_L = 1.5", "whole number");
    refused(f, &good, slots, lumped_bladder_segments, "model 2 with N_0 = 2", "N_0 = 2");
    refused(f, &good, slots, nan_pressure, "a NaN pressure", "not finite");
    refused(f, &good, slots, duty_above_one, "latched duty 1.5", "latched duty");
    refused(f, &good, slots, far_period, "PWM period 1e6", "PWM period");
    refused(f, &good, slots, opening_above_one, "valve opening 1.5", "valve opening");
    refused(f, &good, slots, time_before_start, "t = -1", "before the start");
    refused(f, &good, slots, no_fmi_state, "FMI state 64", "no valid FMI state");
    refused(f, &good, slots, fewer_unit_values, "nunit = 2", "does not match its header");
    refused(f, &good, slots, more_config_values, "nconfig = 2^30", "does not match its header");
    refused(f, &good, slots, zero_tolerance, "rtol = 0", "time or tolerance");
    rewritten_layout(f, &good, slots);
    free(good.bytes);
    printf("forged: 12 resealed forgeries refused, a rewritten layout taken and run in bounds\n");
}
