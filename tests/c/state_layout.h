/* The serialized form of an FMU state (c_src/glue/fmu_state.c, format version 2), as a
 * forger sees it: the test driver and the fuzz targets change fields of real states and
 * seal them again, so that what they test is the FMU's checks of the fields and not
 * its checksum. A 24-byte header (magic, version, uint64 total length, layout
 * fingerprint, uint32 number of values), the state's own fields (magic, nconfig,
 * nunit, fmi_state, stop_defined, unused as 32-bit words; t_start, t_stop, rtol,
 * t_last_success as doubles), the values as doubles (nconfig configuration values in
 * table order, then the unit's: time, PWM period, latched duty, valve opening, state
 * vector), and a
 * CRC-32 of everything before it. */
#ifndef PAM_STATE_LAYOUT_H
#define PAM_STATE_LAYOUT_H

#include <stddef.h>

enum {
    STATE_LENGTH = 8,
    STATE_NVALUES = 20,
    STATE_BODY = 24,
    STATE_NCONFIG = STATE_BODY + 4,
    STATE_NUNIT = STATE_BODY + 8,
    STATE_FMI_STATE = STATE_BODY + 12,
    STATE_STOP_DEFINED = STATE_BODY + 16,
    STATE_TIMES = STATE_BODY + 24, /* t_start, t_stop, rtol, t_last_success */
    STATE_VALUES = STATE_TIMES + 4 * 8
};
/* the unit's values, after the configuration's */
enum { UNIT_T, UNIT_PERIOD, UNIT_DUTY, UNIT_AREA, UNIT_Y };

/* Writes a CRC-32 of bytes[0, size - 4) into the last 4 bytes. */
void state_reseal(unsigned char *bytes, size_t size);

#endif
