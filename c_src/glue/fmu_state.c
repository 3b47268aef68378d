/* FMU states for both FMI glues (get, set, free, size, serialize, deserialize). A state
 * holds primary data only: the FMI fields, every value of the configuration table, and
 * the unit's own primary data (for pam: time, PWM period and latched duty, valve
 * opening, state vector). Everything derived from them (geometry, layout, solver) is
 * rebuilt by the same code that ends initialization, and a state is accepted only if
 * every field passes the checks its value had to pass when it was made, so that no
 * sequence of bytes can make the FMU read or write out of bounds. CVODE's history is
 * deliberately not part of it: a restore starts a fresh solver at the stored point. The
 * FMI version shows in the state code a state holds and in the fingerprint of its
 * bytes, which covers the instantiation token: one FMU's bytes are refused by another. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "fmu_glue.h"

/* "PAMS": tells a state of ours from a stray pointer, and little- from big-endian. */
#define STATE_MAGIC 0x534d4150u
/* Bumped whenever the serialized layout changes: old bytes are then refused by name. */
#define FORMAT_VERSION 2u

typedef struct {
    uint32_t magic;
    uint32_t nconfig; /* configuration values: the table's rows */
    uint32_t nunit;   /* the unit's values; 0 while no unit runs */
    uint32_t fmi_state;
    int32_t stop_defined;
    int32_t unused; /* explicit, so that no padding byte is undefined */
    double t_start, t_stop, rtol, t_last_success;
    double values[]; /* nconfig configuration values, then nunit unit values */
} snapshot;

/* The serialized form: this header, the snapshot's bytes, a CRC-32 of all before it. */
typedef struct {
    uint32_t magic, version;
    uint64_t length;  /* of the whole serialized form, CRC included */
    uint32_t layout;  /* a fingerprint of the token and the variable table: the same FMU */
    uint32_t nvalues; /* nconfig + nunit */
} header;

static size_t snapshot_size(uint32_t nvalues)
{
    return sizeof(snapshot) + (size_t)nvalues * sizeof(double);
}

static size_t serialized_size(uint32_t nvalues)
{
    return sizeof(header) + snapshot_size(nvalues) + sizeof(uint32_t);
}

/* CRC-32 (IEEE 802.3, reflected): catches accidents such as truncation and bit rot.
 * Bitwise: a state is a few kilobytes at most. It is no defence against bytes made on
 * purpose; implausible() is. */
static uint32_t crc32(const unsigned char *p, size_t n)
{
    uint32_t crc = 0xffffffffu;
    for (size_t i = 0; i < n; ++i) {
        crc ^= p[i];
        for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
    }
    return ~crc;
}

static uint32_t fnv1a(uint32_t h, const void *data, size_t n)
{
    const unsigned char *p = data;
    for (size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 16777619u;
    return h;
}

/* The token and every variable's name and kind: bytes from an FMU with another table,
 * or of another FMI version, are refused before their values are read. */
static uint32_t layout_fingerprint(const fmu_instance *fi)
{
    uint32_t h = fnv1a(2166136261u, fi->token, strlen(fi->token));
    for (int i = 0; i < fi->cls->nvars; ++i) {
        h = fnv1a(h, fi->cls->vars[i].name, strlen(fi->cls->vars[i].name));
        h = fnv1a(h, &fi->cls->vars[i].kind, sizeof fi->cls->vars[i].kind);
    }
    return h;
}

static snapshot *as_snapshot(fmu_instance *fi, const char *fn, void *state)
{
    snapshot *s = state;
    if (!s) {
        fmu_fail(fi, "%s: FMUstate is NULL", fn);
        return NULL;
    }
    if (s->magic != STATE_MAGIC) {
        fmu_fail(fi, "%s: FMUstate is not a state of this FMU, or was freed", fn);
        return NULL;
    }
    return s;
}

int fmu_state_get(fmu_instance *fi, const char *fn, void **state)
{
    if (!state) return fmu_fail(fi, "%s: the FMUstate pointer is NULL", fn);
    const fmu_unit_class *cls = fi->cls;
    const uint32_t nconfig = (uint32_t)cls->nvars;
    const uint32_t nunit = fi->unit ? (uint32_t)cls->state_size(fi->config) : 0;
    snapshot *s = *state ? as_snapshot(fi, fn, *state) : NULL;
    if (*state && !s) return FMU_ERROR;
    if (s && s->nconfig + s->nunit != nconfig + nunit) { /* reused only if it fits */
        s->magic = 0;
        free(s);
        *state = s = NULL;
    }
    if (!s) s = malloc(snapshot_size(nconfig + nunit));
    if (!s)
        return fmu_fail(fi, "%s: out of memory for a state of %u values", fn,
                        (unsigned)(nconfig + nunit));
    memset(s, 0, snapshot_size(nconfig + nunit));
    s->magic = STATE_MAGIC;
    s->nconfig = nconfig;
    s->nunit = nunit;
    s->fmi_state = fi->state;
    s->stop_defined = fi->stop_defined;
    s->t_start = fi->t_start;
    s->t_stop = fi->t_stop;
    s->rtol = fi->rtol;
    s->t_last_success = fi->t_last_success;
    for (uint32_t i = 0; i < nconfig; ++i) s->values[i] = fmu_table_get(cls, fi->config, (int)i);
    if (nunit) cls->save(fi->unit, s->values + nconfig);
    *state = s;
    return FMU_OK;
}

/* The configuration a state holds, each value through the table's own checks. */
static const char *read_config(const fmu_unit_class *cls, const snapshot *s, void *config,
                               char *msg, size_t msg_len)
{
    fmu_table_defaults(cls, config);
    for (uint32_t i = 0; i < s->nconfig; ++i)
        if (fmu_table_set(cls, config, (int)i, s->values[i], msg, msg_len)) return msg;
    /* combinations are checked when initialization ends, so only a running state has them */
    if (s->nunit && cls->check(config, msg, msg_len)) return msg;
    return NULL;
}

/* Why the fields of a state cannot be one of this FMU's states, or NULL. The
 * configuration comes out in config. */
static const char *implausible(const fmu_instance *fi, const snapshot *s, void *config, char *msg,
                               size_t msg_len)
{
    const int holds = fi->glue->holds_unit(s->fmi_state);
    if (s->magic != STATE_MAGIC || s->nconfig != (uint32_t)fi->cls->nvars)
        return "its values do not match this FMU's variables";
    if (holds < 0) return "it holds no valid FMI state";
    if (s->stop_defined != 0 && s->stop_defined != 1) return "its stop-time flag is not a Boolean";
    if (!(s->rtol > 0.0 && s->rtol < 1.0) || !isfinite(s->t_start) || !(s->t_stop >= s->t_start) ||
        (s->stop_defined && !isfinite(s->t_stop)) || !isfinite(s->t_last_success))
        return "it holds an invalid time or tolerance";
    if (read_config(fi->cls, s, config, msg, msg_len)) return msg;
    const uint32_t running = (uint32_t)fi->cls->state_size(config);
    if (holds == 0   ? s->nunit != 0
        : holds == 1 ? s->nunit != running
                     : s->nunit != 0 && s->nunit != running)
        return "its FMI state and its count of values do not match its configuration";
    return NULL;
}

/* Why the unit's values of a state cannot be restored, or NULL: found by restoring them
 * into a scratch unit of the state's configuration, with the very checks a restore
 * makes. */
static const char *unit_values_rejected(fmu_instance *fi, const snapshot *s, const void *config,
                                        char *msg, size_t msg_len)
{
    if (!s->nunit) return NULL;
    void *unit = fi->cls->create(config, s->t_start, s->rtol, fmu_unit_message, fi);
    if (!unit) return "no solver could be created for it";
    const int rejected = fi->cls->restore(unit, s->values + s->nconfig, msg, msg_len);
    fi->cls->destroy(unit);
    return rejected ? msg : NULL;
}

/* Makes the instance what the state describes. The unit is built as at initialization
 * and then restored, which checks the unit's own values. */
static int apply(fmu_instance *fi, const char *fn, const snapshot *s)
{
    char msg[256];
    void *config = malloc(fi->cls->config_size);
    if (!config) return fmu_fail(fi, "%s: out of memory", fn);
    const char *why = implausible(fi, s, config, msg, sizeof msg);
    if (why) {
        free(config);
        return fmu_fail(fi, "%s: FMUstate is not a valid state: %s", fn, why);
    }
    fi->cls->destroy(fi->unit);
    fi->unit = NULL;
    memcpy(fi->config, config, fi->cls->config_size);
    free(config);
    fi->state = s->fmi_state;
    fi->stop_defined = s->stop_defined;
    fi->t_start = s->t_start;
    fi->t_stop = s->t_stop;
    fi->rtol = s->rtol;
    fi->t_last_success = s->t_last_success;
    if (!s->nunit) return FMU_OK;
    fi->unit = fi->cls->create(fi->config, fi->t_start, fi->rtol, fmu_unit_message, fi);
    if (!fi->unit) return fmu_fail(fi, "%s: the solver could not be created", fn);
    if (fi->cls->restore(fi->unit, s->values + s->nconfig, msg, sizeof msg)) {
        fi->cls->destroy(fi->unit);
        fi->unit = NULL;
        return fmu_fail(fi, "%s: FMUstate is not a valid state: %s", fn, msg);
    }
    return FMU_OK;
}

int fmu_state_set(fmu_instance *fi, const char *fn, void *state)
{
    const snapshot *s = as_snapshot(fi, fn, state);
    if (!s) return FMU_ERROR;
    /* a running instance takes states of its own shape only: another shape is more
     * likely a state of the wrong instance than a wish to reconfigure this one */
    const uint32_t own = fi->unit ? (uint32_t)fi->cls->state_size(fi->config) : 0;
    if (own && s->nunit && s->nunit != own)
        return fmu_fail(fi,
                        "%s: FMUstate holds %u state values, this instance %u: it comes from a "
                        "differently configured instance",
                        fn, (unsigned)s->nunit, (unsigned)own);
    const int status = apply(fi, fn, s);
    if (status == FMU_OK)
        fmu_logf(fi, FMU_OK, LOG_EVENTS, "%s: restored at t = %.17g, solver restarted", fn,
                 fi->unit ? fi->cls->time(fi->unit) : fi->t_start);
    return status;
}

int fmu_state_free(fmu_instance *fi, const char *fn, void **state)
{
    if (!state) return fmu_fail(fi, "%s: the FMUstate pointer is NULL", fn);
    if (!*state) return FMU_OK; /* a NULL state is ignored */
    snapshot *s = as_snapshot(fi, fn, *state);
    if (!s) return FMU_ERROR;
    /* a stale handle is the master's error; cleared, it at least fails as_snapshot
     * while the memory has not been handed out again */
    s->magic = 0;
    free(s);
    *state = NULL;
    return FMU_OK;
}

int fmu_state_size(fmu_instance *fi, const char *fn, void *state, size_t *size)
{
    const snapshot *s = as_snapshot(fi, fn, state);
    if (!s) return FMU_ERROR;
    if (!size) return fmu_fail(fi, "%s: size is NULL", fn);
    *size = serialized_size(s->nconfig + s->nunit);
    return FMU_OK;
}

int fmu_state_serialize(fmu_instance *fi, const char *fn, const char *size_fn, void *state,
                        unsigned char *bytes, size_t size)
{
    const snapshot *s = as_snapshot(fi, fn, state);
    if (!s) return FMU_ERROR;
    const uint32_t nvalues = s->nconfig + s->nunit;
    const size_t need = serialized_size(nvalues);
    if (!bytes) return fmu_fail(fi, "%s: serializedState is NULL", fn);
    if (size != need)
        return fmu_fail(fi, "%s: size = %zu, but this state takes %zu bytes (%s)", fn, size, need,
                        size_fn);
    header h;
    memset(&h, 0, sizeof h);
    h.magic = STATE_MAGIC;
    h.version = FORMAT_VERSION;
    h.length = need;
    h.layout = layout_fingerprint(fi);
    h.nvalues = nvalues;
    memcpy(bytes, &h, sizeof h);
    memcpy(bytes + sizeof h, s, snapshot_size(nvalues));
    const uint32_t crc = crc32(bytes, need - sizeof crc);
    memcpy(bytes + need - sizeof crc, &crc, sizeof crc);
    return FMU_OK;
}

int fmu_state_deserialize(fmu_instance *fi, const char *fn, const unsigned char *in, size_t size,
                          void **state)
{
    char msg[256];
    if (!state) return fmu_fail(fi, "%s: the FMUstate pointer is NULL", fn);
    if (!in) return fmu_fail(fi, "%s: serializedState is NULL", fn);
    header h;
    if (size < serialized_size(0))
        return fmu_fail(
            fi, "%s: size = %zu is too short for an FMU state of this FMU (at least %zu bytes)", fn,
            size, serialized_size(0));
    memcpy(&h, in, sizeof h);
    if (h.magic != STATE_MAGIC)
        return fmu_fail(fi, "%s: serializedState is not a serialized state of this FMU (bad magic)",
                        fn);
    if (h.version != FORMAT_VERSION)
        return fmu_fail(fi, "%s: serializedState has format version %u, this FMU reads version %u",
                        fn, (unsigned)h.version, FORMAT_VERSION);
    if (h.length != size)
        return fmu_fail(fi,
                        "%s: size = %zu, but serializedState's header says %llu bytes: the bytes "
                        "are truncated or padded",
                        fn, size, (unsigned long long)h.length);
    uint32_t crc;
    memcpy(&crc, in + size - sizeof crc, sizeof crc);
    if (crc != crc32(in, size - sizeof crc))
        return fmu_fail(fi, "%s: serializedState fails its checksum: the bytes are corrupt", fn);
    if (h.layout != layout_fingerprint(fi))
        return fmu_fail(fi, "%s: serializedState was written by an FMU with other variables", fn);
    if (serialized_size(h.nvalues) != size)
        return fmu_fail(fi, "%s: serializedState's length does not match its %u values", fn,
                        (unsigned)h.nvalues);
    snapshot *s = malloc(snapshot_size(h.nvalues));
    void *config = malloc(fi->cls->config_size);
    if (!s || !config) {
        free(s);
        free(config);
        return fmu_fail(fi, "%s: out of memory", fn);
    }
    memcpy(s, in + sizeof h, snapshot_size(h.nvalues));
    const char *why = (uint64_t)s->nconfig + s->nunit != h.nvalues
                          ? "its body does not match its header"
                          : implausible(fi, s, config, msg, sizeof msg);
    if (!why) why = unit_values_rejected(fi, s, config, msg, sizeof msg);
    free(config);
    if (why) {
        free(s);
        return fmu_fail(fi, "%s: serializedState is not a valid state: %s", fn, why);
    }
    *state = s;
    return FMU_OK;
}
