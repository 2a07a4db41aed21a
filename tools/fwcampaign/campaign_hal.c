/* campaign_hal.c - fwcampaign's cycle counter: a virtual clock (runs are deterministic,
 * docs/DESIGN.md §3) with the overrun injection of campaign_run.h: while armed, each read advances
 * the counter by 50 ms of cycles, so the armed tick exceeds any budget (beta T_c <= 6 ms). */
#include <stdbool.h>

#include "campaign_run.h"
#include "ctrl_hal.h"

static uint32_t g_cycles;
static bool g_overrun;

void campaign_hal_overrun(bool on) { g_overrun = on; }

uint32_t fw_hal_cycles(void)
{
    g_cycles += g_overrun ? 50000000u : 1000u; /* 1 GHz: 50 ms or 1 us per read */
    return g_cycles;
}

uint32_t fw_hal_cycles_per_second(void) { return 1000000000u; }
