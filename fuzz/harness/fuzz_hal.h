/* fuzz_hal.h - the harnesses' cycle counter (fuzz_hal.c): value now, step per read [cycles]. */
#ifndef FUZZ_HAL_H
#define FUZZ_HAL_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

void fuzz_hal_set(uint32_t now, uint32_t step);

#ifdef __cplusplus
}
#endif

#endif
