/* fw_crc32.c - bitwise CRC-32/IEEE (see fw_crc32.h). */
#include "fw_crc32.h"

uint32_t fw_crc32_update(uint32_t crc, const uint8_t *data, size_t len)
{
    uint32_t c = ~crc;
    for (size_t i = 0u; i < len; i++) {
        c ^= (uint32_t)data[i];
        for (uint32_t bit = 0u; bit < 8u; bit++) {
            const uint32_t mask = 0u - (c & 1u); /* all ones when the low bit is set */
            c = (c >> 1) ^ (0xEDB88320u & mask);
        }
    }
    return ~c;
}
