/*
 * safety_query.c - the robot-human minimum-distance query (§4.2.3-§4.2.8).
 *
 *   d~(k, c) = capsule distance(proxy k with radius r_k + rho_r, human volume c)      (§4.2.3)
 *   d_min = min_{k,c} d~(k, c),  d_g = min_{k in G_g, c} d~(k, c)                      (§4.2.4)
 *   smooth minima -tau log sum exp(-d~ / tau) over the same sets                       (§4.2.5)
 *   witnesses (p_rob, p_hum) of every minimum and n = (p_rob - p_hum)/|.| (§4.2.6; we take the
 *   direction between the capsule cores, which equals it whenever the bodies are apart and
 *   stays defined when they overlap).
 * Every active proxy is paired with every active human volume: a full scan, O(N_r N_c) with
 * N_r <= SAFETY_MAX_PROXIES and N_c <= SAFETY_NUM_HUMAN_CAPSULES (§4.2.7), no broad phase, so
 * the cost is the same whether the person is far away or wrapped around the arm. The hard
 * minimum gates the supervisor; the smooth minimum (always <= the hard one) is for shaping.
 *
 * How (issue 15), in three steps:
 *  1. Validation once per query: every active proxy and human capsule is checked (finite end
 *     points, finite non-negative radius, group in range) while it is packed into a structure
 *     of arrays (query_soa_t: the active human volumes in lanes 0..n-1), not inside every pair.
 *  2. Distances of every pair (dist_lanes: one proxy against the active human lanes, two lanes
 *     per iteration, no calls, no branches). Clamped closed form for the closest points of
 *     a1 + s d1 and a2 + t d2 with w = a1 - a2, a = d1.d1, b = d1.d2, e = d2.d2, c = d1.w,
 *     f = d2.w (Ericson, Real-Time Collision Detection, 5.1.9, with clamps instead of branches):
 *         s0 = clamp((b f - c e) / max(a e - b^2, QUERY_NN_MIN), 0, 1)   line-line point
 *         t  = clamp((f + s0 b) / e, 0, 1)                      (0 when e = 0: a sphere)
 *         s  = clamp((t b - c) / a, 0, 1)                       (0 when a = 0)
 *         core = |w + s d1 - t d2|,  d = core - r1 - r2.
 *     The one division is guarded: for (near-)parallel segments (a e - b^2 ~ 0) any s0 in
 *     [0, 1] will do, because t is then the best t for s0 and s the best s for that t, and for
 *     parallel lines that two-step projection reaches the minimum distance; the error of s0 for
 *     nearly parallel ones changes the distance only to second order (along the flat valley of
 *     |w + s d1 - t d2|). 1/a and 1/e are per capsule, not per pair. Only the distance is kept.
 *  3. Witnesses only for the minima: the pair that wins each group (first strictly smaller
 *     distance in pair order, as before) is re-evaluated with safety_dist_capsule_capsule
 *     (safety_distance.c, the five-candidate routine): its witnesses, normal and distance are
 *     exactly those of a pair-by-pair scan with that routine; the global minimum is the
 *     smallest of the group winners (the earliest pair on a tie).
 * Smooth minima without two exp per pair: one streaming sum per group,
 *     S_g = sum_{i in g} exp(-(x_i - m_g) / tau),   smin_g = m_g - tau log S_g,
 * and the global one from the group sums, S = sum_g S_g exp(-(m_g - m) / tau) with
 * m = min_g m_g (exact rewriting: at most one exp per pair plus one per group). Terms below
 * exp(-QUERY_SMIN_K) relative to the running minimum are dropped (bounded exact reformulation):
 * every dropped term is < e^-K while S >= 1, so with N <= 24 x 9 = 216 pairs the smooth minima
 * change by at most tau log(1 + N e^-K) <= tau N e^-K = 2.75e-12 tau (K = 32), i.e. 2.8e-14 m
 * at the default tau = 0.01 m. tests/safety/test_query_equiv.c checks all of it against the
 * previous query (tests/safety/ref_query_v1.h).
 */
/* The clamps of dist_lanes are selects, which GCC if-converts (and on the host vectorises over
 * the lanes: two doubles per SSE2 operation) only when it may assume that FP comparisons do
 * not trap. -fno-trapping-math changes no result: the same IEEE operations in the same order;
 * only the FP exception flags could differ, and the firmware never reads them. So the float
 * bits stay those of the target. For this file only (before the includes, so that the inline
 * helpers of the headers are compiled the same way and stay inlinable). */
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("no-trapping-math")
#endif
#include "safety.h"

#include "fw_fault.h"

/* Lanes of the human side: the 9 volumes padded to an even count, so the per-proxy loop has a
 * fixed trip count that SSE2 (2 doubles) and the compiler's cheap vectoriser handle without an
 * epilogue. The padding lane is a zero capsule at the origin and never read back. */
#define QUERY_LANES 10u
/* Guard of the one division per pair: |d1 x d2|^2 below this (parallel or zero-length
 * segments) divides by this instead (any s0 in [0, 1] then gives the same distance, above). */
#define QUERY_NN_MIN FW_R(1e-30)
/* Smooth-minimum cut-off: terms exp(-z) with z > K are dropped (bound in the header). */
#define QUERY_SMIN_K FW_R(32.0)

/* Human side as a structure of arrays [m, W]: segment start, direction b - a, 1/|b - a|^2
 * (0 for a sphere), radius. */
typedef struct {
    fw_real ax[QUERY_LANES];
    fw_real ay[QUERY_LANES];
    fw_real az[QUERY_LANES];
    fw_real dx[QUERY_LANES];
    fw_real dy[QUERY_LANES];
    fw_real dz[QUERY_LANES];
    fw_real e[QUERY_LANES];     /* |b - a|^2 [m^2] */
    fw_real inv_e[QUERY_LANES]; /* 1 / e, 0 for a sphere [1/m^2] */
    fw_real r[QUERY_LANES];
    uint8_t cap[QUERY_LANES];   /* human capsule index of lane l (active ones first, in order) */
    uint32_t n_active;          /* lanes 0..n_active-1 are the active capsules */
    uint32_t n_pairs;           /* lane pairs to compute: ceil(n_active / 2) */
} query_soa_t;

/* One robot proxy as the other body [m, W]: start, direction, 1/|d|^2 (0 for a sphere) and
 * the padded radius r_k + rho_r. */
typedef struct {
    fw_real ax;
    fw_real ay;
    fw_real az;
    fw_real dx;
    fw_real dy;
    fw_real dz;
    fw_real a;
    fw_real inv_a;
    fw_real r;
} query_proxy_t;

/* Streaming smooth-minimum sum of one group: m = running minimum, sum = sum exp(-(x - m)/tau),
 * every exponent <= 0 (no overflow), terms below e^-K dropped. */
typedef struct {
    uint32_t n;
    fw_real m;
    fw_real sum;
} smin_acc_t;

/* exp(-z) for 0 <= z <= QUERY_SMIN_K, the only arguments the smooth minima need:
 * exp(-z) = 2^-(k / 32) exp(r), k = nearest integer to 32 z / ln 2 (<= 1478), r = k ln2/32 - z
 * in [-ln2/64, ln2/64] (ln2/32 split in two so that k ln2_32_hi is exact),
 * 2^-(k/32) = 2^-(k >> 5) 2^-((k & 31) / 32) from two tables, exp(r) by its Taylor polynomial:
 * degree 6 in double (truncation < 4e-18 relative), 3 in float (< 6e-10), Horner. Only IEEE
 * +, -, *, the tables and one float-to-integer conversion, so the float build gives the
 * target's bits. Relative error a few ulps: in the smooth minimum at most tau x 1e-15. */
#define QUERY_EXP_TABLE 48u
static fw_real exp_neg(fw_real z)
{
    static const fw_real POW2_NEG[QUERY_EXP_TABLE] = {
        FW_R(0x1p-0),  FW_R(0x1p-1),  FW_R(0x1p-2),  FW_R(0x1p-3),  FW_R(0x1p-4),  FW_R(0x1p-5),
        FW_R(0x1p-6),  FW_R(0x1p-7),  FW_R(0x1p-8),  FW_R(0x1p-9),  FW_R(0x1p-10), FW_R(0x1p-11),
        FW_R(0x1p-12), FW_R(0x1p-13), FW_R(0x1p-14), FW_R(0x1p-15), FW_R(0x1p-16), FW_R(0x1p-17),
        FW_R(0x1p-18), FW_R(0x1p-19), FW_R(0x1p-20), FW_R(0x1p-21), FW_R(0x1p-22), FW_R(0x1p-23),
        FW_R(0x1p-24), FW_R(0x1p-25), FW_R(0x1p-26), FW_R(0x1p-27), FW_R(0x1p-28), FW_R(0x1p-29),
        FW_R(0x1p-30), FW_R(0x1p-31), FW_R(0x1p-32), FW_R(0x1p-33), FW_R(0x1p-34), FW_R(0x1p-35),
        FW_R(0x1p-36), FW_R(0x1p-37), FW_R(0x1p-38), FW_R(0x1p-39), FW_R(0x1p-40), FW_R(0x1p-41),
        FW_R(0x1p-42), FW_R(0x1p-43), FW_R(0x1p-44), FW_R(0x1p-45), FW_R(0x1p-46), FW_R(0x1p-47),
    };
    /* 2^(-j/32), j = 0..31, correctly rounded doubles (hex) */
    static const fw_real POW2_NEG32[32] = {
        FW_R(0x1.0000000000000p+0), FW_R(0x1.f50765b6e4540p-1), FW_R(0x1.ea4afa2a490dap-1), FW_R(0x1.dfc97337b9b5fp-1),
        FW_R(0x1.d5818dcfba487p-1), FW_R(0x1.cb720dcef9069p-1), FW_R(0x1.c199bdd85529cp-1), FW_R(0x1.b7f76f2fb5e47p-1),
        FW_R(0x1.ae89f995ad3adp-1), FW_R(0x1.a5503b23e255dp-1), FW_R(0x1.9c49182a3f090p-1), FW_R(0x1.93737b0cdc5e5p-1),
        FW_R(0x1.8ace5422aa0dbp-1), FW_R(0x1.82589994cce13p-1), FW_R(0x1.7a11473eb0187p-1), FW_R(0x1.71f75e8ec5f74p-1),
        FW_R(0x1.6a09e667f3bcdp-1), FW_R(0x1.6247eb03a5585p-1), FW_R(0x1.5ab07dd485429p-1), FW_R(0x1.5342b569d4f82p-1),
        FW_R(0x1.4bfdad5362a27p-1), FW_R(0x1.44e086061892dp-1), FW_R(0x1.3dea64c123422p-1), FW_R(0x1.371a7373aa9cbp-1),
        FW_R(0x1.306fe0a31b715p-1), FW_R(0x1.29e9df51fdee1p-1), FW_R(0x1.2387a6e756238p-1), FW_R(0x1.1d4873168b9aap-1),
        FW_R(0x1.172b83c7d517bp-1), FW_R(0x1.11301d0125b51p-1), FW_R(0x1.0b5586cf9890fp-1), FW_R(0x1.059b0d3158574p-1),
    };
    const fw_real INV_LN2_32 = FW_R(46.16624130844683); /* 32 / ln 2 */
#ifdef FW_REAL_FLOAT
    const fw_real LN2_32_HI = FW_R(0x1.62ep-6); /* 12 significant bits */
    const fw_real LN2_32_LO = FW_R(9.983182795409192e-07);
#else
    const fw_real LN2_32_HI = FW_R(0x1.62e42fefa38p-6); /* 42 significant bits */
    const fw_real LN2_32_LO = FW_R(1.718100943346366e-15);
#endif
    const uint32_t k0 = (uint32_t)((z * INV_LN2_32) + FW_R(0.5)); /* z >= 0: truncation = floor */
    const uint32_t k = (k0 < (32u * QUERY_EXP_TABLE)) ? k0 : ((32u * QUERY_EXP_TABLE) - 1u);
    const fw_real kf = (fw_real)k;
    const fw_real r = ((kf * LN2_32_HI) - z) + (kf * LN2_32_LO);
#ifdef FW_REAL_FLOAT
    fw_real p = FW_R(1.0) / FW_R(6.0);
#else
    fw_real p = FW_R(1.0) / FW_R(720.0);
    p = (p * r) + (FW_R(1.0) / FW_R(120.0));
    p = (p * r) + (FW_R(1.0) / FW_R(24.0));
    p = (p * r) + (FW_R(1.0) / FW_R(6.0));
#endif
    p = (p * r) + FW_R(0.5);
    p = (p * r) + FW_R(1.0);
    p = (p * r) + FW_R(1.0);
    return (p * POW2_NEG32[k & 31u]) * POW2_NEG[k >> 5u];
}

/* One term into a group's sum. The exp is evaluated for every pair, also when its term is dropped
 * (z > K, argument clamped to K): the same work whatever the distances, so the query's cost does
 * not depend on how many pairs are near the minimum (issue 15: a static budget and max/min per
 * tick); the value is that of skipping the term. */
static void smin_add(smin_acc_t *acc, fw_real x, fw_real inv_tau)
{
    if (acc->n == 0u) {
        acc->m = x;
        acc->sum = FW_R(1.0);
    } else if (x < acc->m) {
        const fw_real z = (acc->m - x) * inv_tau;
        const fw_real e = exp_neg(fw_min(z, QUERY_SMIN_K));
        acc->sum = (z > QUERY_SMIN_K) ? FW_R(1.0) : ((acc->sum * e) + FW_R(1.0));
        acc->m = x;
    } else {
        const fw_real z = (x - acc->m) * inv_tau;
        const fw_real e = exp_neg(fw_min(z, QUERY_SMIN_K));
        acc->sum += (z <= QUERY_SMIN_K) ? e : FW_R(0.0);
    }
    acc->n++;
}

void safety_dist_cfg_default(safety_dist_cfg_t *cfg)
{
    if (cfg == NULL) {
        return;
    }
    cfg->rho_r = FW_R(0.0);  /* the proxies already carry a 0.02 m margin over the envelope */
    cfg->tau = FW_R(0.01);   /* 1 cm: smin is within tau log(N) ~ 5 cm of min for N = 126 */
}

static void pair_clear(safety_pair_t *p)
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

static void query_out_clear(safety_dist_out_t *out)
{
    pair_clear(&out->min);
    out->d_smooth = SAFETY_D_FAR;
    for (uint32_t g = 0u; g < SAFETY_NUM_GROUPS; g++) {
        pair_clear(&out->group[g]);
        out->d_group_smooth[g] = SAFETY_D_FAR;
    }
    for (uint32_t c = 0u; c < SAFETY_NUM_HUMAN_CAPSULES; c++) {
        out->d_capsule[c] = SAFETY_D_FAR;
    }
    out->pairs = 0u;
}

/* The safe output on error: contact everywhere, no witnesses. */
static void out_fail(safety_dist_out_t *out)
{
    query_out_clear(out);
    out->min.d = FW_R(0.0);
    out->d_smooth = FW_R(0.0);
    for (uint32_t g = 0u; g < SAFETY_NUM_GROUPS; g++) {
        out->group[g].d = FW_R(0.0);
        out->d_group_smooth[g] = FW_R(0.0);
    }
}

/* FW_OK, FW_ERR_NANINF (non-finite point or radius) or FW_ERR_ARG (negative radius): the
 * checks safety_dist_capsule_capsule makes, once per capsule instead of once per pair. */
static fw_status_t capsule_check(const safety_capsule_t *c, fw_real radius)
{
    const fw_real z = (c->a.v[0] - c->a.v[0]) + (c->a.v[1] - c->a.v[1]) + (c->a.v[2] - c->a.v[2]) +
                      (c->b.v[0] - c->b.v[0]) + (c->b.v[1] - c->b.v[1]) + (c->b.v[2] - c->b.v[2]) +
                      (radius - radius);
    if (!(z == FW_R(0.0))) { /* x - x is NaN exactly when x is NaN or +-Inf */
        return FW_ERR_NANINF;
    }
    return (radius < FW_R(0.0)) ? FW_ERR_ARG : FW_OK;
}

static void lane_set(query_soa_t *h, uint32_t l, fw_vec3_t a, fw_vec3_t b, fw_real r)
{
    h->ax[l] = a.v[0];
    h->ay[l] = a.v[1];
    h->az[l] = a.v[2];
    h->dx[l] = b.v[0] - a.v[0];
    h->dy[l] = b.v[1] - a.v[1];
    h->dz[l] = b.v[2] - a.v[2];
    h->e[l] = (h->dx[l] * h->dx[l]) + (h->dy[l] * h->dy[l]) + (h->dz[l] * h->dz[l]);
    h->inv_e[l] = (h->e[l] > FW_R(0.0)) ? (FW_R(1.0) / h->e[l]) : FW_R(0.0);
    h->r[l] = r;
}

/* The active human capsules into lanes 0..n_active-1 (in capsule order), the other lanes a
 * zero capsule at the origin (computed in a pair's second lane, never read back). */
static fw_status_t pack_human(const safety_capsule_t human[SAFETY_NUM_HUMAN_CAPSULES], query_soa_t *h)
{
    fw_status_t st = FW_OK;
    uint32_t n = 0u;
    for (uint32_t c = 0u; c < SAFETY_NUM_HUMAN_CAPSULES; c++) {
        if (human[c].active) {
            const fw_status_t cs = capsule_check(&human[c], human[c].radius);
            st = (st == FW_OK) ? cs : st;
            if (cs == FW_OK) {
                lane_set(h, n, human[c].a, human[c].b, human[c].radius);
            } else {
                lane_set(h, n, fw_v3_zero(), fw_v3_zero(), FW_R(0.0));
            }
            h->cap[n] = (uint8_t)c;
            n++;
        }
    }
    h->n_active = n;
    h->n_pairs = (n + 1u) / 2u;
    for (uint32_t l = n; l < QUERY_LANES; l++) {
        lane_set(h, l, fw_v3_zero(), fw_v3_zero(), FW_R(0.0));
        h->cap[l] = 0u;
    }
    return st;
}

static query_proxy_t pack_proxy(const safety_capsule_t *rk, fw_real radius)
{
    query_proxy_t p;
    p.ax = rk->a.v[0];
    p.ay = rk->a.v[1];
    p.az = rk->a.v[2];
    p.dx = rk->b.v[0] - rk->a.v[0];
    p.dy = rk->b.v[1] - rk->a.v[1];
    p.dz = rk->b.v[2] - rk->a.v[2];
    p.a = (p.dx * p.dx) + (p.dy * p.dy) + (p.dz * p.dz);
    p.inv_a = (p.a > FW_R(0.0)) ? (FW_R(1.0) / p.a) : FW_R(0.0);
    p.r = radius;
    return p;
}

/* x clamped to [0, 1] as max then min: (x > 0 ? x : 0) and (y < 1 ? y : 1) are exactly the
 * x86 MAXSD/MINSD (and MAXPD/MINPD) operations, one instruction each; the same value as
 * fw_clamp(x, 0, 1) for every non-NaN x (-0 becomes +0, which no product below can tell). */
static fw_real clamp01(fw_real x) { return fw_min(fw_max(x, FW_R(0.0)), FW_R(1.0)); }

/* Distances of proxy p to the active lanes (step 2 of the header) [m], d[0..2 n_pairs - 1]: two
 * lanes per iteration (one SSE2 operation on the host). The proxy's values are copied into
 * locals first so that the stores to d cannot make the compiler reload them. */
static void dist_lanes(const query_proxy_t *prox, const query_soa_t *h, fw_real d[QUERY_LANES])
{
    const fw_real ax = prox->ax;
    const fw_real ay = prox->ay;
    const fw_real az = prox->az;
    const fw_real dx = prox->dx;
    const fw_real dy = prox->dy;
    const fw_real dz = prox->dz;
    const fw_real a = prox->a;
    const fw_real inv_a = prox->inv_a;
    const fw_real r1 = prox->r;
    for (uint32_t k = 0u; k < h->n_pairs; k++) {
        for (uint32_t l = 0u; l < 2u; l++) {
            const uint32_t c = (2u * k) + l;
            const fw_real wx = ax - h->ax[c];
            const fw_real wy = ay - h->ay[c];
            const fw_real wz = az - h->az[c];
            const fw_real ex = h->dx[c];
            const fw_real ey = h->dy[c];
            const fw_real ez = h->dz[c];
            const fw_real b = (dx * ex) + (dy * ey) + (dz * ez);
            const fw_real cw = (dx * wx) + (dy * wy) + (dz * wz);
            const fw_real f = (ex * wx) + (ey * wy) + (ez * wz);
            /* line-line stationary point s = (b f - c e) / (a e - b^2), a e - b^2 = |d1 x d2|^2 */
            const fw_real s_num = (b * f) - (cw * h->e[c]);
            const fw_real nn = (a * h->e[c]) - (b * b);
            const fw_real s0 = clamp01(s_num / fw_max(nn, QUERY_NN_MIN));
            const fw_real t = clamp01((f + (s0 * b)) * h->inv_e[c]);
            const fw_real s = clamp01(((t * b) - cw) * inv_a);
            const fw_real vx = (wx + (s * dx)) - (t * ex);
            const fw_real vy = (wy + (s * dy)) - (t * ey);
            const fw_real vz = (wz + (s * dz)) - (t * ez);
            d[c] = (fw_sqrt((vx * vx) + (vy * vy) + (vz * vz)) - r1) - h->r[c];
        }
    }
}

fw_status_t safety_dist_capsule_lanes(const safety_capsule_t *c1, fw_real pad1,
                                      const safety_capsule_t c2[SAFETY_NUM_HUMAN_CAPSULES], fw_real d[SAFETY_NUM_HUMAN_CAPSULES])
{
    FW_CHECK((c1 != NULL) && (c2 != NULL) && (d != NULL), FW_ERR_ARG);
    for (uint32_t c = 0u; c < SAFETY_NUM_HUMAN_CAPSULES; c++) {
        d[c] = FW_R(0.0);
    }
    query_soa_t h;
    fw_status_t st = pack_human(c2, &h);
    const fw_real r1 = c1->radius + pad1;
    const fw_status_t s1 = capsule_check(c1, r1);
    st = (s1 != FW_OK) ? s1 : st;
    if (st != FW_OK) {
        return st;
    }
    const query_proxy_t p = pack_proxy(c1, r1);
    fw_real dl[QUERY_LANES];
    dist_lanes(&p, &h, dl);
    fw_real bad = FW_R(0.0);
    for (uint32_t l = 0u; l < h.n_active; l++) {
        d[h.cap[l]] = dl[l];
        bad += dl[l] - dl[l];
    }
    if (!(bad == FW_R(0.0))) {
        for (uint32_t c = 0u; c < SAFETY_NUM_HUMAN_CAPSULES; c++) {
            d[c] = FW_R(0.0);
        }
        return FW_ERR_NANINF;
    }
    return FW_OK;
}

/* Step 3: the witnesses of the pair (k, c) from the five-candidate routine. */
static fw_status_t witness_pair(const safety_robot_caps_t *robot, fw_real rho_r,
                                const safety_capsule_t human[SAFETY_NUM_HUMAN_CAPSULES],
                                uint32_t k, uint32_t c, safety_pair_t *p)
{
    const safety_capsule_t *rk = &robot->cap[k];
    const safety_capsule_t *hc = &human[c];
    safety_dist_t dd;
    /* body 1 = robot proxy (padded by rho_r, §4.2.3), body 2 = human volume */
    const fw_status_t st =
        safety_dist_capsule_capsule(rk->a, rk->b, rk->radius + rho_r, hc->a, hc->b, hc->radius, &dd);
    if (st != FW_OK) {
        return st;
    }
    p->valid = true;
    p->d = dd.d;
    p->w_rob_W = dd.w1;
    p->w_hum_W = dd.w2;
    p->n_W = fw_v3_scale(dd.n, FW_R(-1.0)); /* human -> robot: away from the person */
    p->proxy = (uint8_t)k;
    p->link = robot->link[k];
    p->capsule = (uint8_t)c;
    return FW_OK;
}

static fw_real smin_value(const smin_acc_t *a, fw_real tau)
{
    return (a->n == 0u) ? SAFETY_D_FAR : (a->m - tau * fw_log(a->sum));
}

/* Global smooth minimum from the group sums: S = sum_g S_g exp(-(m_g - m) / tau), m = m_g* the
 * smallest group minimum (its own term is S_g* >= 1, so S >= 1). */
static fw_real smin_global(const smin_acc_t grp[SAFETY_NUM_GROUPS], fw_real tau, fw_real inv_tau)
{
    uint32_t gm = SAFETY_NUM_GROUPS;
    for (uint32_t g = 0u; g < SAFETY_NUM_GROUPS; g++) {
        if ((grp[g].n > 0u) && ((gm == SAFETY_NUM_GROUPS) || (grp[g].m < grp[gm].m))) {
            gm = g;
        }
    }
    if (gm == SAFETY_NUM_GROUPS) {
        return SAFETY_D_FAR;
    }
    const fw_real m = grp[gm].m;
    fw_real sum = grp[gm].sum;
    for (uint32_t g = 0u; g < SAFETY_NUM_GROUPS; g++) {
        if ((g != gm) && (grp[g].n > 0u)) {
            const fw_real z = (grp[g].m - m) * inv_tau;
            if (z <= QUERY_SMIN_K) {
                sum += (z > FW_R(0.0)) ? (grp[g].sum * exp_neg(z)) : grp[g].sum;
            }
        }
    }
    return m - tau * fw_log(sum);
}

fw_status_t safety_dist_query(const safety_dist_cfg_t *cfg, const safety_robot_caps_t *robot,
                              const safety_capsule_t human[SAFETY_NUM_HUMAN_CAPSULES],
                              safety_dist_out_t *out)
{
    FW_CHECK((cfg != NULL) && (robot != NULL) && (human != NULL) && (out != NULL), FW_ERR_ARG);
    query_out_clear(out);
    if (!fw_isfinite(cfg->rho_r) || !fw_isfinite(cfg->tau) || (cfg->rho_r < FW_R(0.0)) ||
        !(cfg->tau > FW_R(0.0)) || (robot->n > SAFETY_MAX_PROXIES)) {
        out_fail(out);
        return FW_ERR_ARG;
    }
    query_soa_t h;
    const fw_status_t hst = pack_human(human, &h);
    const fw_real inv_tau = FW_R(1.0) / cfg->tau;
    smin_acc_t grp[SAFETY_NUM_GROUPS];
    uint32_t win_k[SAFETY_NUM_GROUPS];
    uint32_t win_c[SAFETY_NUM_GROUPS];
    fw_real win_d[SAFETY_NUM_GROUPS];
    for (uint32_t g = 0u; g < SAFETY_NUM_GROUPS; g++) {
        grp[g].n = 0u;
        grp[g].m = FW_R(0.0);
        grp[g].sum = FW_R(0.0);
        win_k[g] = 0u;
        win_c[g] = 0u;
        win_d[g] = FW_R(0.0);
    }
    fw_real bad = FW_R(0.0); /* sum of d - d over every pair: NaN if any distance is not finite */
    for (uint32_t k = 0u; k < robot->n; k++) {
        const safety_capsule_t *rk = &robot->cap[k];
        const uint32_t g = robot->group[k];
        if (!rk->active) {
            continue;
        }
        if (g >= SAFETY_NUM_GROUPS) {
            out_fail(out);
            return FW_ERR_ARG;
        }
        if (h.n_active == 0u) {
            continue;
        }
        const fw_real radius = rk->radius + cfg->rho_r;
        fw_status_t st = capsule_check(rk, radius);
        st = (st == FW_OK) ? hst : st;
        if (st != FW_OK) {
            out_fail(out);
            return st;
        }
        const query_proxy_t p = pack_proxy(rk, radius);
        fw_real d[QUERY_LANES];
        dist_lanes(&p, &h, d);
        for (uint32_t l = 0u; l < h.n_active; l++) {
            const uint32_t c = h.cap[l];
            const fw_real x = d[l];
            bad += x - x;
            if ((grp[g].n == 0u) || (x < win_d[g])) {
                win_d[g] = x;
                win_k[g] = k;
                win_c[g] = c;
            }
            out->d_capsule[c] = fw_min(out->d_capsule[c], x);
            smin_add(&grp[g], x, inv_tau);
        }
    }
    if (!(bad == FW_R(0.0))) {
        out_fail(out);
        return FW_ERR_NANINF; /* overflow of huge but finite inputs */
    }
    uint32_t pairs = 0u;
    for (uint32_t g = 0u; g < SAFETY_NUM_GROUPS; g++) {
        pairs += grp[g].n;
        if (grp[g].n == 0u) {
            continue;
        }
        const fw_status_t st = witness_pair(robot, cfg->rho_r, human, win_k[g], win_c[g], &out->group[g]);
        if (st != FW_OK) {
            out_fail(out);
            return st;
        }
        const safety_pair_t *pg = &out->group[g];
        /* global: smallest distance, the earliest pair (proxy-major order) on a tie */
        if (!out->min.valid || (pg->d < out->min.d) ||
            ((pg->d == out->min.d) && ((pg->proxy < out->min.proxy) ||
                                       ((pg->proxy == out->min.proxy) && (pg->capsule < out->min.capsule))))) {
            out->min = *pg;
        }
        /* the sums are relative to the running minimum of step 2; referring them to the
         * winner's own distance (they differ by rounding only) keeps smin_g <= d_g exactly */
        grp[g].m = pg->d;
        out->d_group_smooth[g] = smin_value(&grp[g], cfg->tau);
    }
    out->pairs = pairs;
    out->d_smooth = smin_global(grp, cfg->tau, inv_tau);
    if (!fw_isfinite(out->d_smooth)) {
        out_fail(out);
        return FW_ERR_NANINF;
    }
    return FW_OK;
}
