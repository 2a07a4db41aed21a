/* hal_virtual.c - fwsim's cycle counter: a virtual clock, so every run is deterministic
 * (docs/DESIGN.md §3: no wall-clock time enters the computation). Each read advances it by a
 * fixed amount, so every tick "takes" the same, in-budget time. */
#include "ctrl_hal.h"

static uint32_t g_virtual_cycles;

uint32_t fw_hal_cycles(void)
{
    g_virtual_cycles += 1000u; /* 1 us per read at 1 GHz */
    return g_virtual_cycles;
}

uint32_t fw_hal_cycles_per_second(void) { return 1000000000u; }
