/*
 * fuzz_hal.c - the link-time HAL (firmware/ctrl/ctrl_hal.h) of the harnesses: a deterministic
 * cycle counter the harness sets (fuzz_hal_set) and that advances by a step per read, like
 * tests/support/mock_hal.c. The tick harness takes both from its input (overruns, wrap-around).
 */
#include "fuzz_hal.h"

#include "ctrl_hal.h"

static uint32_t g_now = 0u;
static uint32_t g_step = 1000u; /* 1 us per read at 1e9 cycles/s: far inside any budget */

void fuzz_hal_set(uint32_t now, uint32_t step)
{
    g_now = now;
    g_step = step;
}

uint32_t fw_hal_cycles(void)
{
    const uint32_t t = g_now;
    g_now += g_step; /* wraps like a hardware counter */
    return t;
}

uint32_t fw_hal_cycles_per_second(void) { return 1000000000u; }
