/*
 * fw_real.h - the firmware's scalar type and its math entry points.
 *
 * fw_real is double on the host (default) and float on the target (-DFW_REAL_FLOAT).
 * Every math call in the firmware goes through the fw_* wrappers below so that a different
 * scalar (or a fixed-point type) can be dropped in without touching the algorithms, and so that
 * no double arithmetic leaks into the float build (-Wdouble-promotion -Werror).
 *
 * Literals: write FW_R(0.333), never a bare 0.333, in code that computes with fw_real.
 * The cast is folded at compile time, so FW_R() costs nothing at run time.
 */
#ifndef FW_REAL_H
#define FW_REAL_H

#include <math.h>
#include <stdbool.h>
#include <stdint.h>

#include "fw_mathf.h"

#ifdef __cplusplus
extern "C" {
#endif

#ifdef FW_REAL_FLOAT
typedef float fw_real;
#define FW_R(x) ((fw_real)(x))
#define FW_EPS FW_R(1.1920929e-07)      /* float machine epsilon, 2^-23 */
#define FW_REAL_MAX FW_R(3.40282347e+38)
#define FW_REAL_NAME "float"
static inline fw_real fw_sqrt(fw_real x) { return sqrtf(x); }
/* The float build's transcendental functions are the firmware's own (fw_mathf.h), so the host
 * float build and the Cortex-M target give bit-identical results; sqrt, fabs, floor and ceil
 * are exact IEEE operations everywhere. */
static inline fw_real fw_sin(fw_real x) { return fw_sinf(x); }
static inline fw_real fw_cos(fw_real x) { return fw_cosf(x); }
static inline fw_real fw_atan2(fw_real y, fw_real x) { return fw_atan2f(y, x); }
static inline fw_real fw_acos(fw_real x) { return fw_acosf(x); }
static inline fw_real fw_exp(fw_real x) { return fw_expf(x); }
static inline fw_real fw_log(fw_real x) { return fw_logf(x); }
static inline fw_real fw_fabs(fw_real x) { return fabsf(x); }
static inline fw_real fw_floor(fw_real x) { return floorf(x); }
static inline fw_real fw_ceil(fw_real x) { return ceilf(x); }
#else
typedef double fw_real;
#define FW_R(x) ((fw_real)(x))
#define FW_EPS FW_R(2.220446049250313e-16) /* double machine epsilon, 2^-52 */
#define FW_REAL_MAX FW_R(1.7976931348623157e+308)
#define FW_REAL_NAME "double"
static inline fw_real fw_sqrt(fw_real x) { return sqrt(x); }
static inline fw_real fw_sin(fw_real x) { return sin(x); }
static inline fw_real fw_cos(fw_real x) { return cos(x); }
static inline fw_real fw_atan2(fw_real y, fw_real x) { return atan2(y, x); }
static inline fw_real fw_acos(fw_real x) { return acos(x); }
static inline fw_real fw_exp(fw_real x) { return exp(x); }
static inline fw_real fw_log(fw_real x) { return log(x); }
static inline fw_real fw_fabs(fw_real x) { return fabs(x); }
static inline fw_real fw_floor(fw_real x) { return floor(x); }
static inline fw_real fw_ceil(fw_real x) { return ceil(x); }
#endif

#define FW_PI FW_R(3.14159265358979323846)

/* True when x is neither NaN nor +-Inf: x - x is +0 for every finite x and NaN for NaN and
 * +-Inf (IEEE 754), and NaN fails ==. One subtraction and one compare, no branch and no libm
 * call, so the compiler inlines it everywhere (the -Os target build too). The builds never use
 * -ffinite-math-only (under which no finiteness test survives). */
static inline bool fw_isfinite(fw_real x) { return (x - x) == FW_R(0.0); }

static inline fw_real fw_min(fw_real a, fw_real b) { return (a < b) ? a : b; }
static inline fw_real fw_max(fw_real a, fw_real b) { return (a > b) ? a : b; }
static inline fw_real fw_clamp(fw_real x, fw_real lo, fw_real hi)
{
    return (x < lo) ? lo : ((x > hi) ? hi : x);
}
static inline fw_real fw_sq(fw_real x) { return x * x; }
/* C1 smoothstep of x clamped to [0, 1]: s(t) = 3t^2 - 2t^3 = t^2 (3 - 2t), s(0) = 0, s(1) = 1,
 * s'(0) = s'(1) = 0 (thesis §3.3.3's s(.); also the supervisor's caution speed map and the
 * synthetic person's reach). Evaluated as (t t)(3 - 2t) in every build. */
static inline fw_real fw_smoothstep(fw_real x)
{
    const fw_real t = fw_clamp(x, FW_R(0.0), FW_R(1.0));
    return (t * t) * (FW_R(3.0) - (FW_R(2.0) * t));
}

/* True when all n entries of v are finite. n is bounded by the caller's array size.
 * Branch-free: sum of v_i - v_i is +0 exactly when every entry is finite. */
bool fw_all_finite(const fw_real *v, uint32_t n);

#ifdef __cplusplus
}
#endif

#endif /* FW_REAL_H */
