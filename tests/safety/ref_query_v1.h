/*
 * tests/safety/ref_query_v1.h - the ORACLE for the distance query: a verbatim copy (functions
 * renamed ref_*, made static) of the query as it was before issue 15, i.e.
 * firmware/safety/safety_query.c and the capsule/segment routines of safety_distance.c at
 * commit 4e1d58c: every pair through the five-candidate segment routine, witnesses per pair,
 * streaming smooth minima with two exp per pair. Built only into the tests
 * (tests/safety/test_query_equiv.c); the firmware does not link it. Do not "fix" it: it is the
 * reference the optimised query must reproduce within 1e-12 m (double).
 */
#ifndef TESTS_SAFETY_REF_QUERY_V1_H
#define TESTS_SAFETY_REF_QUERY_V1_H

#include "fw_fault.h"
#include "safety.h"

/* Below this core separation [m] the direction between the cores is undefined; a fixed
 * fallback direction is used instead (the distance itself is still exact). */
#define REF_NORMAL_TINY FW_R(1e-15)

/* Parameter in [0,1] of the point of segment a + u d closest to p (0 for a zero-length d). */
static fw_real ref_project_param(fw_vec3_t p, fw_vec3_t a, fw_vec3_t d)
{
    const fw_real dd = fw_v3_dot(d, d);
    if (!(dd > FW_R(0.0))) {
        return FW_R(0.0);
    }
    return fw_clamp(fw_v3_dot(fw_v3_sub(p, a), d) / dd, FW_R(0.0), FW_R(1.0));
}

static fw_real ref_pair_dist2(fw_vec3_t a1, fw_vec3_t d1, fw_real s, fw_vec3_t a2, fw_vec3_t d2,
                          fw_real t)
{
    const fw_vec3_t w = fw_v3_sub(fw_v3_axpy(a1, s, d1), fw_v3_axpy(a2, t, d2));
    return fw_v3_dot(w, w);
}

static fw_status_t ref_segment_closest(fw_vec3_t a1, fw_vec3_t b1, fw_vec3_t a2, fw_vec3_t b2,
                                   fw_real *s, fw_real *t, fw_real *dist)
{
    FW_CHECK((s != NULL) && (t != NULL) && (dist != NULL), FW_ERR_ARG);
    *s = FW_R(0.0);
    *t = FW_R(0.0);
    *dist = FW_R(0.0);
    if (!fw_v3_isfinite(a1) || !fw_v3_isfinite(b1) || !fw_v3_isfinite(a2) ||
        !fw_v3_isfinite(b2)) {
        return FW_ERR_NANINF;
    }
    const fw_vec3_t d1 = fw_v3_sub(b1, a1);
    const fw_vec3_t d2 = fw_v3_sub(b2, a2);
    /* Candidates: the four edges of [0,1]^2 ... */
    fw_real cs[5];
    fw_real ct[5];
    cs[0] = FW_R(0.0);
    ct[0] = ref_project_param(a1, a2, d2);
    cs[1] = FW_R(1.0);
    ct[1] = ref_project_param(b1, a2, d2);
    cs[2] = ref_project_param(a2, a1, d1);
    ct[2] = FW_R(0.0);
    cs[3] = ref_project_param(b2, a1, d1);
    ct[3] = FW_R(1.0);
    uint32_t nc = 4u;
    /* ... and the stationary point when the lines are not parallel and it lies inside. */
    const fw_vec3_t n = fw_v3_cross(d1, d2);
    const fw_real nn = fw_v3_dot(n, n);
    if (nn > FW_R(0.0)) {
        const fw_vec3_t r = fw_v3_sub(a2, a1);
        const fw_real si = fw_v3_dot(fw_v3_cross(r, d2), n) / nn;
        const fw_real ti = fw_v3_dot(fw_v3_cross(r, d1), n) / nn;
        if ((si >= FW_R(0.0)) && (si <= FW_R(1.0)) && (ti >= FW_R(0.0)) && (ti <= FW_R(1.0))) {
            cs[4] = si;
            ct[4] = ti;
            nc = 5u;
        }
    }
    fw_real best = ref_pair_dist2(a1, d1, cs[0], a2, d2, ct[0]);
    uint32_t ib = 0u;
    for (uint32_t i = 1u; i < nc; i++) {
        const fw_real q = ref_pair_dist2(a1, d1, cs[i], a2, d2, ct[i]);
        if (q < best) {
            best = q;
            ib = i;
        }
    }
    *s = cs[ib];
    *t = ct[ib];
    *dist = fw_sqrt(best);
    return fw_isfinite(*dist) ? FW_OK : FW_ERR_NANINF;
}

/* A unit vector perpendicular to d (d != 0), or +z for d = 0: the direction used when the two
 * cores touch and the separation direction is undefined. Deterministic. */
static fw_vec3_t ref_fallback_normal(fw_vec3_t d1, fw_vec3_t d2)
{
    fw_vec3_t d = d1;
    if (!(fw_v3_dot(d, d) > FW_R(0.0))) {
        d = d2;
    }
    if (!(fw_v3_dot(d, d) > FW_R(0.0))) {
        return fw_v3(FW_R(0.0), FW_R(0.0), FW_R(1.0));
    }
    /* cross with the axis of the smallest |component| is far from parallel to d */
    uint32_t k = 0u;
    for (uint32_t i = 1u; i < 3u; i++) {
        if (fw_fabs(d.v[i]) < fw_fabs(d.v[k])) {
            k = i;
        }
    }
    fw_vec3_t e = fw_v3_zero();
    e.v[k] = FW_R(1.0);
    const fw_vec3_t n = fw_v3_normalize(fw_v3_cross(d, e), FW_R(0.0));
    return (fw_v3_dot(n, n) > FW_R(0.0)) ? n : fw_v3(FW_R(0.0), FW_R(0.0), FW_R(1.0));
}

static void ref_dist_zero(safety_dist_t *out)
{
    out->d = FW_R(0.0); /* contact: a caller that ignores the status stops */
    out->w1 = fw_v3_zero();
    out->w2 = fw_v3_zero();
    out->n = fw_v3_zero();
    out->s = FW_R(0.0);
    out->t = FW_R(0.0);
}

static fw_status_t ref_dist_capsule_capsule(fw_vec3_t a1, fw_vec3_t b1, fw_real r1, fw_vec3_t a2,
                                        fw_vec3_t b2, fw_real r2, safety_dist_t *out)
{
    FW_CHECK(out != NULL, FW_ERR_ARG);
    ref_dist_zero(out);
    if (!fw_isfinite(r1) || !fw_isfinite(r2)) {
        return FW_ERR_NANINF;
    }
    if ((r1 < FW_R(0.0)) || (r2 < FW_R(0.0))) {
        return FW_ERR_ARG;
    }
    fw_real s = FW_R(0.0);
    fw_real t = FW_R(0.0);
    fw_real core = FW_R(0.0);
    const fw_status_t st = ref_segment_closest(a1, b1, a2, b2, &s, &t, &core);
    if (st != FW_OK) {
        return st;
    }
    const fw_vec3_t d1 = fw_v3_sub(b1, a1);
    const fw_vec3_t d2 = fw_v3_sub(b2, a2);
    const fw_vec3_t c1 = fw_v3_axpy(a1, s, d1);
    const fw_vec3_t c2 = fw_v3_axpy(a2, t, d2);
    fw_vec3_t n = fw_v3_normalize(fw_v3_sub(c2, c1), REF_NORMAL_TINY);
    if (!(fw_v3_dot(n, n) > FW_R(0.0))) {
        n = ref_fallback_normal(d1, d2);
    }
    const fw_real d = core - r1 - r2; /* signed surface distance, < 0 when penetrating */
    const fw_vec3_t w1 = fw_v3_axpy(c1, r1, n);
    const fw_vec3_t w2 = fw_v3_axpy(c2, -r2, n);
    if (!fw_isfinite(d) || !fw_v3_isfinite(w1) || !fw_v3_isfinite(w2)) {
        return FW_ERR_NANINF; /* overflow of huge but finite inputs: out stays zeroed */
    }
    out->d = d;
    out->w1 = w1;
    out->w2 = w2;
    out->n = n;
    out->s = s;
    out->t = t;
    return FW_OK;
}

/* Streaming smooth minimum: m = running minimum, sum = sum_i exp(-(x_i - m) / tau), so that
 * smin = m - tau log(sum) (§4.2.5) with every exponent <= 0 (no overflow, no array). */
typedef struct {
    uint32_t n;
    fw_real m;
    fw_real sum;
} ref_smin_acc_t;

static void ref_smin_add(ref_smin_acc_t *a, fw_real x, fw_real tau)
{
    if (a->n == 0u) {
        a->m = x;
        a->sum = FW_R(1.0);
    } else if (x < a->m) {
        a->sum = a->sum * fw_exp(-(a->m - x) / tau) + FW_R(1.0);
        a->m = x;
    } else {
        a->sum += fw_exp(-(x - a->m) / tau);
    }
    a->n++;
}

static fw_real ref_smin_value(const ref_smin_acc_t *a, fw_real tau)
{
    return (a->n == 0u) ? SAFETY_D_FAR : (a->m - tau * fw_log(a->sum));
}

static void ref_pair_clear(safety_pair_t *p)
{
    p->valid = false;
    p->d = SAFETY_D_FAR;
    p->w_rob_W = fw_v3_zero();
    p->w_hum_W = fw_v3_zero();
    p->n_W = fw_v3_zero();
    p->proxy = 0u;
    p->link = 0u;
    p->capsule = 0u;
}

static void ref_out_clear(safety_dist_out_t *out)
{
    ref_pair_clear(&out->min);
    out->d_smooth = SAFETY_D_FAR;
    for (uint32_t g = 0u; g < SAFETY_NUM_GROUPS; g++) {
        ref_pair_clear(&out->group[g]);
        out->d_group_smooth[g] = SAFETY_D_FAR;
    }
    for (uint32_t c = 0u; c < SAFETY_NUM_HUMAN_CAPSULES; c++) {
        out->d_capsule[c] = SAFETY_D_FAR;
    }
    out->pairs = 0u;
}

/* The safe output on error: contact everywhere, no witnesses. */
static void ref_out_fail(safety_dist_out_t *out)
{
    ref_out_clear(out);
    out->min.d = FW_R(0.0);
    out->d_smooth = FW_R(0.0);
    for (uint32_t g = 0u; g < SAFETY_NUM_GROUPS; g++) {
        out->group[g].d = FW_R(0.0);
        out->d_group_smooth[g] = FW_R(0.0);
    }
}

static fw_status_t ref_dist_query(const safety_dist_cfg_t *cfg, const safety_robot_caps_t *robot,
                              const safety_capsule_t human[SAFETY_NUM_HUMAN_CAPSULES],
                              safety_dist_out_t *out)
{
    FW_CHECK((cfg != NULL) && (robot != NULL) && (human != NULL) && (out != NULL), FW_ERR_ARG);
    ref_out_clear(out);
    if (!fw_isfinite(cfg->rho_r) || !fw_isfinite(cfg->tau) || (cfg->rho_r < FW_R(0.0)) ||
        !(cfg->tau > FW_R(0.0)) || (robot->n > SAFETY_MAX_PROXIES)) {
        ref_out_fail(out);
        return FW_ERR_ARG;
    }
    ref_smin_acc_t all = {0u, FW_R(0.0), FW_R(0.0)};
    ref_smin_acc_t grp[SAFETY_NUM_GROUPS];
    for (uint32_t g = 0u; g < SAFETY_NUM_GROUPS; g++) {
        grp[g] = all;
    }
    for (uint32_t k = 0u; k < robot->n; k++) {
        const safety_capsule_t *rk = &robot->cap[k];
        const uint32_t g = robot->group[k];
        if (!rk->active) {
            continue;
        }
        if (g >= SAFETY_NUM_GROUPS) {
            ref_out_fail(out);
            return FW_ERR_ARG;
        }
        for (uint32_t c = 0u; c < SAFETY_NUM_HUMAN_CAPSULES; c++) {
            const safety_capsule_t *hc = &human[c];
            if (!hc->active) {
                continue;
            }
            safety_dist_t dd;
            /* body 1 = robot proxy (padded by rho_r, §4.2.3), body 2 = human volume */
            const fw_status_t st = ref_dist_capsule_capsule(rk->a, rk->b, rk->radius + cfg->rho_r,
                                                               hc->a, hc->b, hc->radius, &dd);
            if (st != FW_OK) {
                ref_out_fail(out);
                return st;
            }
            safety_pair_t p;
            p.valid = true;
            p.d = dd.d;
            p.w_rob_W = dd.w1;
            p.w_hum_W = dd.w2;
            p.n_W = fw_v3_scale(dd.n, FW_R(-1.0)); /* human -> robot: away from the person */
            p.proxy = (uint8_t)k;
            p.link = robot->link[k];
            p.capsule = (uint8_t)c;
            if (!out->min.valid || (p.d < out->min.d)) {
                out->min = p;
            }
            if (!out->group[g].valid || (p.d < out->group[g].d)) {
                out->group[g] = p;
            }
            out->d_capsule[c] = fw_min(out->d_capsule[c], p.d);
            ref_smin_add(&all, p.d, cfg->tau);
            ref_smin_add(&grp[g], p.d, cfg->tau);
        }
    }
    out->pairs = all.n;
    out->d_smooth = ref_smin_value(&all, cfg->tau);
    for (uint32_t g = 0u; g < SAFETY_NUM_GROUPS; g++) {
        out->d_group_smooth[g] = ref_smin_value(&grp[g], cfg->tau);
    }
    if (!fw_isfinite(out->d_smooth)) {
        ref_out_fail(out);
        return FW_ERR_NANINF;
    }
    return FW_OK;
}

#endif /* TESTS_SAFETY_REF_QUERY_V1_H */
