/* fw_vec3.c - 3x3 and rigid-transform operations (see fw_vec3.h). */
#include "fw_vec3.h"

fw_vec3_t fw_v3_normalize(fw_vec3_t a, fw_real tiny)
{
    const fw_real n = fw_v3_norm(a);
    return (n > tiny) ? fw_v3_scale(a, FW_R(1.0) / n) : fw_v3_zero();
}

fw_mat3_t fw_m3_identity(void)
{
    fw_mat3_t r = {{{FW_R(1.0), FW_R(0.0), FW_R(0.0)},
                    {FW_R(0.0), FW_R(1.0), FW_R(0.0)},
                    {FW_R(0.0), FW_R(0.0), FW_R(1.0)}}};
    return r;
}

/* r = a b into *r (r may not alias a or b): each entry a_i0 b_0j + a_i1 b_1j + a_i2 b_2j, summed
 * left to right as always (the same bits), written out so that the compiler keeps the nine
 * entries in registers instead of looping through memory (issue 15: two FKs and the proxies'
 * link frames per tick go through here). */
static void m3_mul_into(const fw_mat3_t *a, const fw_mat3_t *b, fw_mat3_t *r)
{
    const fw_real b00 = b->m[0][0];
    const fw_real b01 = b->m[0][1];
    const fw_real b02 = b->m[0][2];
    const fw_real b10 = b->m[1][0];
    const fw_real b11 = b->m[1][1];
    const fw_real b12 = b->m[1][2];
    const fw_real b20 = b->m[2][0];
    const fw_real b21 = b->m[2][1];
    const fw_real b22 = b->m[2][2];
    for (int i = 0; i < 3; i++) {
        const fw_real ai0 = a->m[i][0];
        const fw_real ai1 = a->m[i][1];
        const fw_real ai2 = a->m[i][2];
        r->m[i][0] = ai0 * b00 + ai1 * b10 + ai2 * b20;
        r->m[i][1] = ai0 * b01 + ai1 * b11 + ai2 * b21;
        r->m[i][2] = ai0 * b02 + ai1 * b12 + ai2 * b22;
    }
}

fw_mat3_t fw_m3_mul(const fw_mat3_t *a, const fw_mat3_t *b)
{
    fw_mat3_t r;
    m3_mul_into(a, b, &r);
    return r;
}

fw_mat3_t fw_m3_mul_t(const fw_mat3_t *a, const fw_mat3_t *b)
{
    fw_mat3_t r;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            r.m[i][j] = a->m[0][i] * b->m[0][j] + a->m[1][i] * b->m[1][j] + a->m[2][i] * b->m[2][j];
        }
    }
    return r;
}

fw_mat3_t fw_m3_transpose(const fw_mat3_t *a)
{
    fw_mat3_t r;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            r.m[i][j] = a->m[j][i];
        }
    }
    return r;
}

fw_vec3_t fw_m3_apply(const fw_mat3_t *a, fw_vec3_t x)
{
    return fw_v3(a->m[0][0] * x.v[0] + a->m[0][1] * x.v[1] + a->m[0][2] * x.v[2],
                 a->m[1][0] * x.v[0] + a->m[1][1] * x.v[1] + a->m[1][2] * x.v[2],
                 a->m[2][0] * x.v[0] + a->m[2][1] * x.v[1] + a->m[2][2] * x.v[2]);
}

fw_vec3_t fw_m3_apply_t(const fw_mat3_t *a, fw_vec3_t x)
{
    return fw_v3(a->m[0][0] * x.v[0] + a->m[1][0] * x.v[1] + a->m[2][0] * x.v[2],
                 a->m[0][1] * x.v[0] + a->m[1][1] * x.v[1] + a->m[2][1] * x.v[2],
                 a->m[0][2] * x.v[0] + a->m[1][2] * x.v[1] + a->m[2][2] * x.v[2]);
}

fw_mat3_t fw_m3_rot_x(fw_real angle_rad)
{
    const fw_real c = fw_cos(angle_rad);
    const fw_real s = fw_sin(angle_rad);
    fw_mat3_t r = {{{FW_R(1.0), FW_R(0.0), FW_R(0.0)}, {FW_R(0.0), c, -s}, {FW_R(0.0), s, c}}};
    return r;
}

fw_mat3_t fw_m3_rot_z(fw_real angle_rad)
{
    const fw_real c = fw_cos(angle_rad);
    const fw_real s = fw_sin(angle_rad);
    fw_mat3_t r = {{{c, -s, FW_R(0.0)}, {s, c, FW_R(0.0)}, {FW_R(0.0), FW_R(0.0), FW_R(1.0)}}};
    return r;
}

fw_mat3_t fw_m3_skew(fw_vec3_t w)
{
    fw_mat3_t r = {{{FW_R(0.0), -w.v[2], w.v[1]}, {w.v[2], FW_R(0.0), -w.v[0]}, {-w.v[1], w.v[0], FW_R(0.0)}}};
    return r;
}

fw_real fw_m3_trace(const fw_mat3_t *a) { return a->m[0][0] + a->m[1][1] + a->m[2][2]; }

bool fw_m3_isfinite(const fw_mat3_t *a)
{
    fw_real z = FW_R(0.0); /* +0 while every entry is finite (x - x), NaN otherwise */
    for (int i = 0; i < 3; i++) {
        z += ((a->m[i][0] - a->m[i][0]) + (a->m[i][1] - a->m[i][1])) + (a->m[i][2] - a->m[i][2]);
    }
    return z == FW_R(0.0);
}

fw_tf_t fw_tf_identity(void)
{
    fw_tf_t t;
    t.R = fw_m3_identity();
    t.p = fw_v3_zero();
    return t;
}

fw_tf_t fw_tf_mul(const fw_tf_t *a_b, const fw_tf_t *b_c)
{
    fw_tf_t a_c;
    m3_mul_into(&a_b->R, &b_c->R, &a_c.R);
    const fw_mat3_t *R = &a_b->R;
    const fw_vec3_t x = b_c->p;
    a_c.p = fw_v3((R->m[0][0] * x.v[0] + R->m[0][1] * x.v[1] + R->m[0][2] * x.v[2]) + a_b->p.v[0],
                  (R->m[1][0] * x.v[0] + R->m[1][1] * x.v[1] + R->m[1][2] * x.v[2]) + a_b->p.v[1],
                  (R->m[2][0] * x.v[0] + R->m[2][1] * x.v[1] + R->m[2][2] * x.v[2]) + a_b->p.v[2]);
    return a_c;
}

fw_tf_t fw_tf_inverse(const fw_tf_t *a_b)
{
    /* T_B_A = [R^T, -R^T p] */
    fw_tf_t b_a;
    b_a.R = fw_m3_transpose(&a_b->R);
    b_a.p = fw_v3_scale(fw_m3_apply(&b_a.R, a_b->p), FW_R(-1.0));
    return b_a;
}

fw_vec3_t fw_tf_apply(const fw_tf_t *a_b, fw_vec3_t x_b)
{
    return fw_v3_add(fw_m3_apply(&a_b->R, x_b), a_b->p);
}

void fw_tf_to_mat4(const fw_tf_t *t, fw_real out[4][4])
{
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            out[i][j] = t->R.m[i][j];
        }
        out[i][3] = t->p.v[i];
        out[3][i] = FW_R(0.0);
    }
    out[3][3] = FW_R(1.0);
}
