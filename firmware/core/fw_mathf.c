/* fw_mathf.c - single-precision elementary functions from IEEE basic operations only
 * (see fw_mathf.h for the method and accuracy of each). */
#include "fw_mathf.h"

#include <math.h> /* INFINITY and NAN only: no libm function is called */
#include <stdint.h>
#include <string.h>

/* the bit copies below (memcpy between float and uint32_t) need equal sizes */
_Static_assert(sizeof(float) == sizeof(uint32_t), "float is not 32 bits");

/* pi/2 = PIO2_1 + PIO2_2 + PIO2_3: the first two have 11 significant bits, so k * PIO2_1 and
 * k * PIO2_2 are exact for |k| < 2^13. */
#define PIO2_1 1.5703125f
#define PIO2_2 4.837512969970703125e-4f
#define PIO2_3 7.549790126404332e-08f
#define TWO_OVER_PI 0.636619746685028076f
#define PI_F 3.14159274101257324f
#define PI_2_F 1.57079637050628662f
#define PI_6_F 0.523598790168762207f
#define SQRT3_F 1.73205077648162842f
#define TAN_PI_12_F 0.267949193716049194f

static float round_to_int_f(float x, int32_t *k)
{
    /* nearest integer, ties away from zero; |x| is small enough here for int32 */
    const float r = (x >= 0.0f) ? (float)(int32_t)(x + 0.5f) : (float)(int32_t)(x - 0.5f);
    *k = (int32_t)r;
    return r;
}

/* r = x - k pi/2 with |r| <= ~pi/4, and the quadrant k mod 4. */
static float reduce_pio2(float x, uint32_t *quadrant)
{
    int32_t k = 0;
    const float kf = round_to_int_f(x * TWO_OVER_PI, &k);
    *quadrant = (uint32_t)k & 3u;
    return ((x - kf * PIO2_1) - kf * PIO2_2) - kf * PIO2_3;
}

/* sin r, cos r for |r| <= pi/4 (Taylor: the first dropped terms are below 2e-9). */
static float sin_poly(float r)
{
    const float z = r * r;
    return r + r * z * (-1.0f / 6.0f + z * (1.0f / 120.0f + z * (-1.0f / 5040.0f + z * (1.0f / 362880.0f))));
}

static float cos_poly(float r)
{
    const float z = r * r;
    return 1.0f + z * (-0.5f + z * (1.0f / 24.0f + z * (-1.0f / 720.0f + z * (1.0f / 40320.0f +
                                                                               z * (-1.0f / 3628800.0f)))));
}

float fw_sinf(float x)
{
    if (x != x) {
        return x;
    }
    uint32_t q = 0u;
    const float r = reduce_pio2(x, &q);
    switch (q) {
    case 0u: return sin_poly(r);
    case 1u: return cos_poly(r);
    case 2u: return -sin_poly(r);
    default: return -cos_poly(r);
    }
}

float fw_cosf(float x)
{
    if (x != x) {
        return x;
    }
    uint32_t q = 0u;
    const float r = reduce_pio2(x, &q);
    switch (q) {
    case 0u: return cos_poly(r);
    case 1u: return -sin_poly(r);
    case 2u: return -cos_poly(r);
    default: return sin_poly(r);
    }
}

/* atan t for 0 <= t <= 1. */
static float atan_unit(float t)
{
    float offset = 0.0f;
    float u = t;
    if (t > TAN_PI_12_F) {
        /* atan t = pi/6 + atan((sqrt3 t - 1) / (t + sqrt3)), |u| <= tan(pi/12) */
        offset = PI_6_F;
        u = (SQRT3_F * t - 1.0f) / (t + SQRT3_F);
    }
    const float z = u * u;
    const float p = u + u * z * (-1.0f / 3.0f + z * (1.0f / 5.0f + z * (-1.0f / 7.0f + z * (1.0f / 9.0f +
                                                                                           z * (-1.0f / 11.0f)))));
    return offset + p;
}

float fw_atan2f(float y, float x)
{
    if ((x != x) || (y != y)) {
        return x + y;
    }
    const float ax = (x < 0.0f) ? -x : x;
    const float ay = (y < 0.0f) ? -y : y;
    if ((ax == 0.0f) && (ay == 0.0f)) {
        return (x < 0.0f) ? ((y < 0.0f) ? -PI_F : PI_F) : y; /* keeps the sign of a zero y */
    }
    float a;
    if (ay <= ax) {
        a = atan_unit(ay / ax); /* ax > 0 here; an infinite ax gives ay/ax = 0 or NaN (inf/inf) */
    } else {
        a = PI_2_F - atan_unit(ax / ay);
    }
    if (x < 0.0f) {
        a = PI_F - a;
    }
    return (y < 0.0f) ? -a : a;
}

float fw_acosf(float x)
{
    if ((x != x) || (x > 1.0f) || (x < -1.0f)) {
        return NAN; /* outside the domain */
    }
    const float s = (1.0f - x) * (1.0f + x);
    float root = 0.0f;
    if (s > 0.0f) {
        root = __builtin_sqrtf(s); /* correctly rounded by the FPU on both targets */
    }
    return fw_atan2f(root, x);
}

/* 2^k as a float for -126 <= k <= 127. */
static float pow2i(int32_t k)
{
    const int32_t biased = k + 127;
    const uint32_t bits = (uint32_t)biased << 23;
    float f;
    (void)memcpy(&f, &bits, sizeof f);
    return f;
}

float fw_expf(float x)
{
    if (x != x) {
        return x;
    }
    if (x > 88.72f) {
        return INFINITY;
    }
    if (x < -87.33f) {
        return 0.0f;
    }
    /* ln2 = LN2_1 + LN2_2, LN2_1 with 11 significant bits: k * LN2_1 exact for |k| <= 128 */
    const float LN2_1 = 0.69287109375f;
    const float LN2_2 = 2.76086822850629687e-4f;
    int32_t k = 0;
    const float kf = round_to_int_f(x * 1.44269502162933350f, &k);
    const float r = (x - kf * LN2_1) - kf * LN2_2; /* |r| <= ~ln2/2 */
    const float p = 1.0f + r * (1.0f + r * (0.5f + r * (1.0f / 6.0f + r * (1.0f / 24.0f + r * (1.0f / 120.0f +
                                  r * (1.0f / 720.0f + r * (1.0f / 5040.0f)))))));
    /* k in [-126, 128]: split the scaling so 2^k never overflows the exponent field */
    if (k > 127) {
        return p * pow2i(k - 1) * 2.0f;
    }
    if (k < -125) {
        return p * pow2i(k + 2) * 0.25f;
    }
    return p * pow2i(k);
}

float fw_logf(float x)
{
    if ((x != x) || (x < 0.0f)) {
        return NAN;
    }
    if (x == 0.0f) {
        return -INFINITY;
    }
    if (x > 3.40282347e+38f) {
        return x; /* +inf */
    }
    uint32_t bits;
    (void)memcpy(&bits, &x, sizeof bits);
    uint32_t field = (bits >> 23) & 0xFFu; /* the biased exponent */
    int32_t e = (int32_t)field - 127;
    if (e == -127) {
        /* subnormal: scale into the normal range first */
        const float xs = x * 16777216.0f; /* 2^24 */
        (void)memcpy(&bits, &xs, sizeof bits);
        field = (bits >> 23) & 0xFFu;
        e = (int32_t)field - 127 - 24;
    }
    bits = (bits & 0x007FFFFFu) | 0x3F800000u; /* mantissa in [1, 2) */
    float m;
    (void)memcpy(&m, &bits, sizeof m);
    if (m > 1.41421356f) {
        m *= 0.5f;
        e += 1;
    }
    const float u = (m - 1.0f) / (m + 1.0f); /* |u| <= 0.1716 */
    const float z = u * u;
    const float lm = 2.0f * (u + u * z * (1.0f / 3.0f + z * (1.0f / 5.0f + z * (1.0f / 7.0f + z * (1.0f / 9.0f)))));
    const float ef = (float)e;
    return ef * 2.76086822850629687e-4f + lm + ef * 0.69287109375f;
}
