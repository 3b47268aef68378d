/* What the fuzz targets share (fuzz_common.h): the input read as choices, the logger,
 * the forger of serialized FMU states. */
#include "fuzz_common.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

unsigned fuzz_byte(reader *r)
{
    if (!r->n) return 0;
    r->n--;
    return *r->p++;
}

size_t fuzz_two_bytes(reader *r)
{
    const size_t hi = fuzz_byte(r);
    return hi << 8 | fuzz_byte(r);
}

double fuzz_raw_double(reader *r)
{
    uint8_t b[8] = {0};
    for (int i = 0; i < 8; ++i) b[i] = (uint8_t)fuzz_byte(r);
    double d;
    memcpy(&d, b, sizeof d);
    return d;
}

double fuzz_any_real(reader *r, double typical)
{
    const unsigned k = fuzz_byte(r);
    switch (k % 12) {
    case 0: return 0.0;
    case 1: return -1.0;
    case 2: return NAN;
    case 3: return INFINITY;
    case 4: return -INFINITY;
    case 5: return 1e-300;
    case 6: return 1e300;
    case 7: return -typical;
    case 8: return fuzz_raw_double(r);
    default: return typical * ldexp(1.0, (int)(fuzz_byte(r) % 17) - 8);
    }
}

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...)
{
    /* format it as a master would: a stray '%' in a message would read missing varargs */
    char text[4096];
    va_list ap;
    (void)env, (void)status;
    if (!name || !category || !message) abort();
    va_start(ap, message);
    vsnprintf(text, sizeof text, message, ap);
    va_end(ap);
}

const fmi2CallbackFunctions FUZZ_CALLBACKS = {logger, calloc, free, NULL, NULL};
const fmi2CallbackFunctions FUZZ_NO_LOGGER = {NULL, calloc, free, NULL, NULL};

void fuzz_forge(reader *r, fmi2Byte *bytes, size_t size)
{
    if (size < STATE_VALUES + 4) return;
    const size_t nvalues = (size - STATE_VALUES - 4) / 8;
    const unsigned what = fuzz_byte(r) % 8;
    if (what < 2) { /* a 32-bit field: nconfig, nunit, fmi_state or stop_defined */
        static const size_t AT[] = {STATE_NCONFIG, STATE_NUNIT, STATE_FMI_STATE,
                                    STATE_STOP_DEFINED};
        const unsigned k = fuzz_byte(r);
        uint32_t v = k < 128   ? k % 40
                     : k < 192 ? 1u << (k % 32)
                               : (uint32_t)fuzz_two_bytes(r) << 16;
        memcpy(bytes + AT[fuzz_byte(r) % 4], &v, sizeof v);
    } else if (what < 3) { /* t_start, t_stop, rtol or t_last_success */
        const double v = fuzz_any_real(r, 1.0);
        memcpy(bytes + STATE_TIMES + 8 * (fuzz_byte(r) % 4), &v, sizeof v);
    } else if (nvalues) { /* a configuration value or a value of the unit */
        const size_t k = fuzz_two_bytes(r) % nvalues;
        double old;
        memcpy(&old, bytes + STATE_VALUES + 8 * k, sizeof old);
        const double v = fuzz_byte(r) % 4 ? fuzz_any_real(r, old != 0.0 ? old : 1.0)
                                          : old + (double)((int)fuzz_byte(r) - 128);
        memcpy(bytes + STATE_VALUES + 8 * k, &v, sizeof v);
    }
    state_reseal((unsigned char *)bytes, size);
}
