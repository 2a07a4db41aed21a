/*
 * ctrl_hal.h - the hardware abstraction the tick needs: a free-running cycle counter.
 *
 * The controller measures its own compute time (docs/DESIGN.md §3: the static tick budget and
 * the overrun policy) by reading the counter at the start and the end of every tick. The
 * counter is bound at link time, not through a function pointer (no indirect calls in the
 * safety path): each executable links exactly one implementation:
 *   firmware/port/cortex-m   DWT_CYCCNT at the core clock
 *   firmware/port/host       CLOCK_MONOTONIC in nanoseconds (rate 1e9)
 *   tests/support/mock_hal.c a mock clock the tests set and advance (timing assertions count
 *                            ticks, never wall time)
 *   fwsim                    a virtual clock (deterministic runs)
 * The counter may wrap: the tick uses modular differences (uint32_t), so any interval shorter
 * than 2^32 cycles is measured exactly.
 */
#ifndef CTRL_HAL_H
#define CTRL_HAL_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Current value of the cycle counter [cycles]. */
uint32_t fw_hal_cycles(void);
/* Counter rate [cycles/s], > 0. */
uint32_t fw_hal_cycles_per_second(void);

#ifdef __cplusplus
}
#endif

#endif /* CTRL_HAL_H */
