/* Seals a forged FMU state again (state_layout.h): its CRC-32 over the new bytes. */
#include "state_layout.h"

#include <stdint.h>
#include <string.h>

void state_reseal(unsigned char *bytes, size_t size)
{
    if (size < 4) return;
    uint32_t crc = 0xffffffffu;
    for (size_t i = 0; i + 4 < size; ++i) {
        crc ^= bytes[i];
        for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
    }
    crc = ~crc;
    memcpy(bytes + size - 4, &crc, 4);
}
