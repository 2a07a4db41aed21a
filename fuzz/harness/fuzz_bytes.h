/*
 * fuzz_bytes.h - reading typed values from a fuzzer input, front to back (a small C version of
 * libFuzzer's FuzzedDataProvider). An exhausted input reads as zeros, so every input is a
 * complete, deterministic sequence.
 */
#ifndef FUZZ_BYTES_H
#define FUZZ_BYTES_H

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

typedef struct {
    const uint8_t *p;
    size_t n;
} fuzz_bytes_t;

static inline uint8_t fb_u8(fuzz_bytes_t *b)
{
    if (b->n == 0u) {
        return 0u;
    }
    const uint8_t v = b->p[0];
    b->p++;
    b->n--;
    return v;
}

static inline uint16_t fb_u16(fuzz_bytes_t *b) { return (uint16_t)(((unsigned)fb_u8(b) << 8) | fb_u8(b)); }
static inline uint32_t fb_u32(fuzz_bytes_t *b) { return ((uint32_t)fb_u16(b) << 16) | fb_u16(b); }
static inline uint64_t fb_u64(fuzz_bytes_t *b) { return ((uint64_t)fb_u32(b) << 32) | fb_u32(b); }
static inline int64_t fb_i64(fuzz_bytes_t *b)
{
    const uint64_t u = fb_u64(b);
    int64_t v;
    memcpy(&v, &u, sizeof v);
    return v;
}

/* A double: mostly `nominal` + a small offset, sometimes a special value (NaN, +-Inf, huge,
 * tiny, zero) or raw bits. */
static inline double fb_real(fuzz_bytes_t *b, double nominal, double spread)
{
    const uint8_t sel = fb_u8(b);
    switch (sel % 16u) {
    case 0: return NAN;
    case 1: return INFINITY;
    case 2: return -INFINITY;
    case 3: return 1e300;
    case 4: return -1e300;
    case 5: return 0.0;
    case 6: {
        const uint64_t u = fb_u64(b);
        double v;
        memcpy(&v, &u, sizeof v);
        return v;
    }
    case 7: return nominal + spread * 1e3 * ((double)(int16_t)fb_u16(b) / 32768.0);
    default: return nominal + spread * ((double)(int16_t)fb_u16(b) / 32768.0);
    }
}

#endif
