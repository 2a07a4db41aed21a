/* fw_real.c - scalar helpers that are not worth inlining (see fw_real.h). */
#include "fw_real.h"

bool fw_all_finite(const fw_real *v, uint32_t n)
{
    fw_real z = FW_R(0.0); /* stays +0 while every v_i - v_i is +0 (finite); NaN otherwise */
    for (uint32_t i = 0u; i < n; i++) {
        z += v[i] - v[i];
    }
    return z == FW_R(0.0);
}
