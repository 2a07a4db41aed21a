/* hal_virtual.c - fwsim's cycle counter: a virtual clock, so every run is deterministic
 * (docs/DESIGN.md §3: no wall-clock time enters the computation). Each read advances it by a
 * fixed amount, so every tick "takes" the same, in-budget time. */
#include <stdbool.h>

#include "campaign_run.h"
#include "ctrl_hal.h"

static uint32_t g_virtual_cycles;
static bool g_overrun; /* --campaign-seed: the episode's injected overrun (campaign_run.h) */

void campaign_hal_overrun(bool on) { g_overrun = on; }

uint32_t fw_hal_cycles(void)
{
    g_virtual_cycles += g_overrun ? 50000000u : 1000u; /* 1 us per read at 1 GHz; 50 ms armed */
    return g_virtual_cycles;
}

uint32_t fw_hal_cycles_per_second(void) { return 1000000000u; }
