/*
 * cm_tick.h - the work of one control tick on the target, in one function (cm_tick_body) so
 * that switching the target to the real controller is a one-line change there.
 *
 * The body is the whole controller, fw_ctrl_tick for scenario S4 at 1 ms, closed loop on the
 * kinematic plant with the synthetic person of firmware/sim (cm_tick.c); its cycle counter,
 * fw_hal_cycles, is cm_hal.c. The stack analysis of make target starts at cm_tick_body
 * (TARGET_TICK_FN in mk/target.mk), and the instruction count of make target-run covers
 * whatever runs inside it (the plant and the person generator included).
 */
#ifndef CM_TICK_H
#define CM_TICK_H

#include <stdint.h>

#include "fw_status.h"

/* Control rate: T_c = 1 ms (docs/DESIGN.md §3, Franka FCI); -DCM_CONTROL_RATE_HZ=200 gives the
 * thesis' 5 ms. Must divide MPS2_SYSCLK_HZ (cm_systick_init refuses it otherwise). */
#ifndef CM_CONTROL_RATE_HZ
#define CM_CONTROL_RATE_HZ 1000u
#endif

/* One-time set-up of the tick's state (S4 configuration, plant at the ready pose). */
fw_status_t cm_tick_init(void);
/* Tick number `tick` (0, 1, 2, ... since start): the status of the tick's work. */
fw_status_t cm_tick_body(uint32_t tick);

#endif /* CM_TICK_H */
