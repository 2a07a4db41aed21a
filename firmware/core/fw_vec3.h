/*
 * fw_vec3.h - 3-vectors, 3x3 matrices and rigid transforms (value semantics, all inline).
 *
 * Conventions: matrices are row-major, m[row][col]. A transform T_A_B = {R_A_B, p_A_B} maps
 * coordinates in frame B to frame A: x_A = R_A_B x_B + p_A_B (the 4x4 [R p; 0 1]).
 * Units are those of the caller's quantity (m for positions, rad/s for angular rates, ...).
 */
#ifndef FW_VEC3_H
#define FW_VEC3_H

#include "fw_real.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    fw_real v[3];
} fw_vec3_t;

typedef struct {
    fw_real m[3][3]; /* row-major */
} fw_mat3_t;

typedef struct {
    fw_mat3_t R; /* rotation of frame B expressed in frame A */
    fw_vec3_t p; /* origin of frame B expressed in frame A [m] */
} fw_tf_t;

static inline fw_vec3_t fw_v3(fw_real x, fw_real y, fw_real z)
{
    fw_vec3_t r = {{x, y, z}};
    return r;
}
static inline fw_vec3_t fw_v3_zero(void) { return fw_v3(FW_R(0.0), FW_R(0.0), FW_R(0.0)); }
static inline fw_vec3_t fw_v3_add(fw_vec3_t a, fw_vec3_t b)
{
    return fw_v3(a.v[0] + b.v[0], a.v[1] + b.v[1], a.v[2] + b.v[2]);
}
static inline fw_vec3_t fw_v3_sub(fw_vec3_t a, fw_vec3_t b)
{
    return fw_v3(a.v[0] - b.v[0], a.v[1] - b.v[1], a.v[2] - b.v[2]);
}
static inline fw_vec3_t fw_v3_scale(fw_vec3_t a, fw_real s)
{
    return fw_v3(a.v[0] * s, a.v[1] * s, a.v[2] * s);
}
/* a + s b */
static inline fw_vec3_t fw_v3_axpy(fw_vec3_t a, fw_real s, fw_vec3_t b)
{
    return fw_v3(a.v[0] + s * b.v[0], a.v[1] + s * b.v[1], a.v[2] + s * b.v[2]);
}
static inline fw_real fw_v3_dot(fw_vec3_t a, fw_vec3_t b)
{
    return a.v[0] * b.v[0] + a.v[1] * b.v[1] + a.v[2] * b.v[2];
}
static inline fw_vec3_t fw_v3_cross(fw_vec3_t a, fw_vec3_t b)
{
    return fw_v3(a.v[1] * b.v[2] - a.v[2] * b.v[1], a.v[2] * b.v[0] - a.v[0] * b.v[2],
                 a.v[0] * b.v[1] - a.v[1] * b.v[0]);
}
static inline fw_real fw_v3_norm(fw_vec3_t a) { return fw_sqrt(fw_v3_dot(a, a)); }
/* All three components finite (fw_isfinite's x - x test, summed: no call, no branch). */
static inline bool fw_v3_isfinite(fw_vec3_t a)
{
    return ((a.v[0] - a.v[0]) + (a.v[1] - a.v[1]) + (a.v[2] - a.v[2])) == FW_R(0.0);
}

/* a / |a|, or the zero vector when |a| <= tiny (no division by zero, no NaN). */
fw_vec3_t fw_v3_normalize(fw_vec3_t a, fw_real tiny);

fw_mat3_t fw_m3_identity(void);
fw_mat3_t fw_m3_mul(const fw_mat3_t *a, const fw_mat3_t *b);   /* a b */
fw_mat3_t fw_m3_mul_t(const fw_mat3_t *a, const fw_mat3_t *b); /* a^T b */
fw_mat3_t fw_m3_transpose(const fw_mat3_t *a);
fw_vec3_t fw_m3_apply(const fw_mat3_t *a, fw_vec3_t x);   /* a x */
fw_vec3_t fw_m3_apply_t(const fw_mat3_t *a, fw_vec3_t x); /* a^T x */
fw_mat3_t fw_m3_rot_x(fw_real angle_rad);
fw_mat3_t fw_m3_rot_z(fw_real angle_rad);
fw_mat3_t fw_m3_skew(fw_vec3_t w); /* [w]x, so [w]x v = w x v */
fw_real fw_m3_trace(const fw_mat3_t *a);
bool fw_m3_isfinite(const fw_mat3_t *a);

fw_tf_t fw_tf_identity(void);
fw_tf_t fw_tf_mul(const fw_tf_t *a_b, const fw_tf_t *b_c);   /* T_A_C = T_A_B T_B_C */
fw_tf_t fw_tf_inverse(const fw_tf_t *a_b);                   /* T_B_A */
fw_vec3_t fw_tf_apply(const fw_tf_t *a_b, fw_vec3_t x_b);    /* x_A = R x_B + p */
/* The 4x4 homogeneous matrix [R p; 0 0 0 1], row-major. */
void fw_tf_to_mat4(const fw_tf_t *t, fw_real out[4][4]);

#ifdef __cplusplus
}
#endif

#endif /* FW_VEC3_H */
