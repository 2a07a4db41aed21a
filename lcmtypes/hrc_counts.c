/* hrc_counts.c - array counts of the Drake wire types against the bytes (see hrc_counts.h). */
#include "hrc_counts.h"

#define HRC_HEAD 16u /* fingerprint 8 + utime 8 [bytes] */
/* the fixed fields after the arrays [bytes]: status control_command_success_rate 8, robot_mode 1,
 * robot_utime 8, control_mode 1; command control_mode_expected 1 */
#define HRC_STATUS_TAIL 18u
#define HRC_COMMAND_TAIL 1u

static int32_t be32_at(const uint8_t *b)
{
    const uint32_t u = ((uint32_t)b[0] << 24) | ((uint32_t)b[1] << 16) | ((uint32_t)b[2] << 8) | (uint32_t)b[3];
    return (int32_t)u;
}

int hrc_counts_fit_panda_status(const uint8_t *buf, size_t len)
{
    if ((buf == NULL) || (len < (HRC_HEAD + 4u))) {
        return 0;
    }
    const int32_t n = be32_at(buf + HRC_HEAD);
    /* 8 arrays of n doubles follow the count, then the fixed tail */
    return (n >= 0) && ((uint64_t)n * 64u + HRC_STATUS_TAIL <= (uint64_t)(len - HRC_HEAD - 4u));
}

int hrc_counts_fit_panda_command(const uint8_t *buf, size_t len)
{
    if (buf == NULL) {
        return 0;
    }
    size_t at = HRC_HEAD;
    for (unsigned k = 0u; k < 3u; k++) { /* position, velocity, torque: count, then its doubles */
        if (len < at + 4u) {
            return 0;
        }
        const int32_t n = be32_at(buf + at);
        if ((n < 0) || ((uint64_t)n * 8u > (uint64_t)(len - at - 4u))) {
            return 0;
        }
        at += 4u + (size_t)n * 8u;
    }
    return len >= at + HRC_COMMAND_TAIL;
}
