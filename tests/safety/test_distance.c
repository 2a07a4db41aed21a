/* tests/safety/test_distance.c - closed-form point/sphere/capsule distances against two
 * independent references on 100,000+ seeded cases (general, crossing, parallel, near-parallel,
 * collinear, degenerate, tiny, touching, penetrating), witness consistency, bad input, and the
 * smooth minimum.
 *
 * References (long double, independent of the firmware code):
 *  - brute force: g(s) = min_t |P(s) - Q(t)| (exact point-segment projection) sampled at 65
 *    points of s, then golden-section refinement (80 steps) in the bracket around the best
 *    sample; g is convex, so this converges to the global minimum;
 *  - analytic: the convex quadratic f(s,t) minimised over [0,1]^2 with all boundary cases
 *    (interior stationary point by Cramer's rule, four clamped edges, four corners).
 * Bounds: double build 1e-9 m (the brief's bound; measured worst about 1e-15), float build
 * 1e-5 m (inputs within +-2 m, so ~10 float ulps of the coordinates). */
#include "test_support.h"

#include <float.h>

#include "safety.h"

#define NCASES 100000
#define TOL_D TOL(1e-9, 1e-5)

typedef long double ld;
typedef struct {
    ld v[3];
} lv3;

static lv3 lv(fw_vec3_t a) { return (lv3){{(ld)a.v[0], (ld)a.v[1], (ld)a.v[2]}}; }
static lv3 lsub(lv3 a, lv3 b) { return (lv3){{a.v[0] - b.v[0], a.v[1] - b.v[1], a.v[2] - b.v[2]}}; }
static lv3 laxpy(lv3 a, ld s, lv3 d)
{
    return (lv3){{a.v[0] + s * d.v[0], a.v[1] + s * d.v[1], a.v[2] + s * d.v[2]}};
}
static ld ldot(lv3 a, lv3 b) { return a.v[0] * b.v[0] + a.v[1] * b.v[1] + a.v[2] * b.v[2]; }
static ld lnorm(lv3 a) { return sqrtl(ldot(a, a)); }

/* exact distance from p to segment a + u d, u in [0,1] */
static ld ref_point_seg(lv3 p, lv3 a, lv3 d)
{
    const ld dd = ldot(d, d);
    ld u = (dd > 0.0L) ? ldot(lsub(p, a), d) / dd : 0.0L;
    u = (u < 0.0L) ? 0.0L : ((u > 1.0L) ? 1.0L : u);
    return lnorm(lsub(p, laxpy(a, u, d)));
}

static ld ref_brute(lv3 a1, lv3 d1, lv3 a2, lv3 d2)
{
    enum { NS = 65 };
    ld best = INFINITY;
    int ib = 0;
    for (int i = 0; i < NS; i++) {
        const ld g = ref_point_seg(laxpy(a1, (ld)i / (NS - 1), d1), a2, d2);
        if (g < best) {
            best = g;
            ib = i;
        }
    }
    ld lo = (ld)(ib > 0 ? ib - 1 : 0) / (NS - 1);
    ld hi = (ld)(ib < NS - 1 ? ib + 1 : NS - 1) / (NS - 1);
    const ld phi = 0.6180339887498948482L;
    ld x1 = hi - phi * (hi - lo), x2 = lo + phi * (hi - lo);
    ld f1 = ref_point_seg(laxpy(a1, x1, d1), a2, d2), f2 = ref_point_seg(laxpy(a1, x2, d1), a2, d2);
    for (int k = 0; k < 80; k++) {
        if (f1 < f2) {
            hi = x2;
            x2 = x1;
            f2 = f1;
            x1 = hi - phi * (hi - lo);
            f1 = ref_point_seg(laxpy(a1, x1, d1), a2, d2);
        } else {
            lo = x1;
            x1 = x2;
            f1 = f2;
            x2 = lo + phi * (hi - lo);
            f2 = ref_point_seg(laxpy(a1, x2, d1), a2, d2);
        }
        best = fminl(best, fminl(f1, f2));
    }
    return best;
}

static ld clamp01(ld x) { return (x < 0.0L) ? 0.0L : ((x > 1.0L) ? 1.0L : x); }

static ld ref_analytic(lv3 a1, lv3 d1, lv3 a2, lv3 d2)
{
    /* f = |r + s d1 - t d2|^2, r = a1 - a2: a = d1.d1, b = d1.d2, e = d2.d2, c = d1.r, g = d2.r */
    const lv3 r = lsub(a1, a2);
    const ld a = ldot(d1, d1), b = ldot(d1, d2), e = ldot(d2, d2), c = ldot(d1, r), g = ldot(d2, r);
    ld cs[9], ct[9];
    int n = 0;
    const ld det = a * e - b * b;
    if (det > 0.0L) {
        cs[n] = (b * g - c * e) / det;
        ct[n] = (a * g - b * c) / det;
        if (cs[n] >= 0.0L && cs[n] <= 1.0L && ct[n] >= 0.0L && ct[n] <= 1.0L) {
            n++;
        }
    }
    /* edges: s fixed -> t* = (g + b s)/e ; t fixed -> s* = (b t - c)/a */
    for (int k = 0; k < 2; k++) {
        const ld s = (ld)k;
        cs[n] = s;
        ct[n] = (e > 0.0L) ? clamp01((g + b * s) / e) : 0.0L;
        n++;
        const ld t = (ld)k;
        ct[n] = t;
        cs[n] = (a > 0.0L) ? clamp01((b * t - c) / a) : 0.0L;
        n++;
    }
    for (int k = 0; k < 4; k++) { /* corners */
        cs[n] = (ld)(k & 1);
        ct[n] = (ld)(k >> 1);
        n++;
    }
    ld best = INFINITY;
    for (int i = 0; i < n; i++) {
        best = fminl(best, lnorm(lsub(laxpy(a1, cs[i], d1), laxpy(a2, ct[i], d2))));
    }
    return best;
}

static fw_vec3_t rnd_v(test_rng_t *rng, double lo, double hi)
{
    return fw_v3((fw_real)test_rng_uniform(rng, lo, hi), (fw_real)test_rng_uniform(rng, lo, hi),
                 (fw_real)test_rng_uniform(rng, lo, hi));
}

static fw_vec3_t rnd_unit(test_rng_t *rng)
{
    return fw_v3_normalize(fw_v3((fw_real)test_rng_normal(rng), (fw_real)test_rng_normal(rng),
                                 (fw_real)test_rng_normal(rng)),
                           FW_R(1e-6));
}

typedef struct {
    fw_vec3_t a1, b1, a2, b2;
} segs_t;

static const char *const KIND[] = {"general",    "crossing", "parallel", "near-parallel",
                                   "collinear",  "degenerate", "tiny",   "axis-parallel"};
#define NKIND 8

static segs_t make_case(test_rng_t *rng, int kind)
{
    segs_t c;
    c.a1 = rnd_v(rng, -1.0, 1.0);
    c.b1 = rnd_v(rng, -1.0, 1.0);
    c.a2 = rnd_v(rng, -1.0, 1.0);
    c.b2 = rnd_v(rng, -1.0, 1.0);
    const fw_vec3_t u1 = rnd_unit(rng), u2 = rnd_unit(rng);
    const fw_real L1 = (fw_real)test_rng_uniform(rng, 0.01, 1.0);
    const fw_real L2 = (fw_real)test_rng_uniform(rng, 0.01, 1.0);
    switch (kind) {
    case 1: { /* crossing: both through a common point */
        const fw_vec3_t p = rnd_v(rng, -0.5, 0.5);
        const fw_real s1 = (fw_real)test_rng_uniform(rng, 0.0, 1.0);
        const fw_real s2 = (fw_real)test_rng_uniform(rng, 0.0, 1.0);
        c.a1 = fw_v3_axpy(p, -s1 * L1, u1);
        c.b1 = fw_v3_axpy(p, (FW_R(1.0) - s1) * L1, u1);
        c.a2 = fw_v3_axpy(p, -s2 * L2, u2);
        c.b2 = fw_v3_axpy(p, (FW_R(1.0) - s2) * L2, u2);
        break;
    }
    case 2: /* parallel (up to rounding), random offset and overlap */
        c.b1 = fw_v3_axpy(c.a1, L1, u1);
        c.b2 = fw_v3_axpy(c.a2, (test_rng_below(rng, 2u) ? L2 : -L2), u1);
        break;
    case 3: { /* nearly parallel: angle 1e-12 .. 1e-2 rad, often nearly touching */
        const double ang = pow(10.0, test_rng_uniform(rng, -12.0, -2.0));
        const fw_vec3_t w = fw_v3_normalize(fw_v3_cross(u1, u2), FW_R(1e-9));
        const fw_vec3_t v = fw_v3_normalize(fw_v3_axpy(u1, (fw_real)ang, w), FW_R(1e-9));
        c.b1 = fw_v3_axpy(c.a1, L1, u1);
        const fw_real off = (fw_real)pow(10.0, test_rng_uniform(rng, -9.0, -1.0));
        c.a2 = fw_v3_axpy(fw_v3_axpy(c.a1, (fw_real)test_rng_uniform(rng, -0.5, 0.5), u1), off,
                          fw_v3_normalize(fw_v3_cross(u1, w), FW_R(1e-9)));
        c.b2 = fw_v3_axpy(c.a2, L2, v);
        break;
    }
    case 4: { /* collinear, overlapping or apart */
        c.b1 = fw_v3_axpy(c.a1, L1, u1);
        c.a2 = fw_v3_axpy(c.a1, (fw_real)test_rng_uniform(rng, -1.5, 1.5), u1);
        c.b2 = fw_v3_axpy(c.a2, (fw_real)test_rng_uniform(rng, -1.0, 1.0), u1);
        break;
    }
    case 5: /* zero-length: first, second or both */
        switch (test_rng_below(rng, 3u)) {
        case 0: c.b1 = c.a1; break;
        case 1: c.b2 = c.a2; break;
        default: c.b1 = c.a1; c.b2 = c.a2; break;
        }
        break;
    case 6: { /* tiny segments (1e-9 .. 1e-4 m) near each other */
        const fw_real t1 = (fw_real)pow(10.0, test_rng_uniform(rng, -9.0, -4.0));
        const fw_real t2 = (fw_real)pow(10.0, test_rng_uniform(rng, -9.0, -4.0));
        c.b1 = fw_v3_axpy(c.a1, t1, u1);
        c.a2 = fw_v3_axpy(c.a1, (fw_real)test_rng_uniform(rng, 0.0, 1e-3), u2);
        c.b2 = fw_v3_axpy(c.a2, t2, rnd_unit(rng));
        break;
    }
    case 7: { /* exactly axis-parallel, equal or opposite directions */
        const uint32_t ax = test_rng_below(rng, 3u);
        c.b1 = c.a1;
        c.b1.v[ax] += L1;
        c.b2 = c.a2;
        c.b2.v[ax] += test_rng_below(rng, 2u) ? L2 : -L2;
        break;
    }
    default:
        break;
    }
    return c;
}

static void check_case(const segs_t *c, int i, int kind, fw_real r1, fw_real r2, double *worst)
{
    safety_dist_t o;
    const fw_status_t st = safety_dist_capsule_capsule(c->a1, c->b1, r1, c->a2, c->b2, r2, &o);
    const lv3 a1 = lv(c->a1), d1 = lsub(lv(c->b1), a1), a2 = lv(c->a2), d2 = lsub(lv(c->b2), a2);
    const ld core_b = ref_brute(a1, d1, a2, d2);
    const ld core_a = ref_analytic(a1, d1, a2, d2);
    const double ref_b = (double)(core_b - (ld)r1 - (ld)r2);
    const double ref_a = (double)(core_a - (ld)r1 - (ld)r2);
    const double err = fmax(fabs((double)o.d - ref_b), fabs((double)o.d - ref_a));
    *worst = fmax(*worst, err);
    if (st != FW_OK || !(err <= TOL_D)) {
        fail_msg("case %d (%s): a1=(%.17g,%.17g,%.17g) b1=(%.17g,%.17g,%.17g) "
                 "a2=(%.17g,%.17g,%.17g) b2=(%.17g,%.17g,%.17g) r1=%.17g r2=%.17g: d=%.17g "
                 "brute=%.17g analytic=%.17g status=%d",
                 i, KIND[kind], (double)c->a1.v[0], (double)c->a1.v[1], (double)c->a1.v[2],
                 (double)c->b1.v[0], (double)c->b1.v[1], (double)c->b1.v[2], (double)c->a2.v[0],
                 (double)c->a2.v[1], (double)c->a2.v[2], (double)c->b2.v[0], (double)c->b2.v[1],
                 (double)c->b2.v[2], (double)r1, (double)r2, (double)o.d, ref_b, ref_a, (int)st);
    }
    /* witnesses: w2 - w1 = d n, n unit, both on their surfaces (when the cores are apart) */
    const fw_vec3_t gap = fw_v3_sub(o.w2, o.w1);
    assert_close(fw_v3_norm(o.n), 1.0, TOL(1e-12, 1e-6));
    assert_le(fw_v3_norm(fw_v3_axpy(gap, -o.d, o.n)), TOL_D);
    /* the direction between the cores is defined to about eps * |coordinates| / core: check
     * the surfaces when the cores are 1e-6 m (double) / 1e-3 m (float) apart or more */
    if (core_a > (ld)TOL(1e-6, 1e-3)) {
        const double s1 = (double)(ref_point_seg(lv(o.w1), a1, d1) - (ld)r1);
        const double s2 = (double)(ref_point_seg(lv(o.w2), a2, d2) - (ld)r2);
        if (!(fabs(s1) <= TOL_D && fabs(s2) <= TOL_D)) {
            fail_msg("case %d (%s): witness off its surface by %.3g / %.3g", i, KIND[kind], s1, s2);
        }
    }
    assert_true(o.s >= FW_R(0.0) && o.s <= FW_R(1.0) && o.t >= FW_R(0.0) && o.t <= FW_R(1.0));
}

static void test_capsule_distance_matches_brute_force_and_analytic_on_100k_cases(void **state)
{
    (void)state;
    test_rng_t rng;
    test_rng_seed(&rng, 0x5afe7d15u);
    double worst[NKIND] = {0};
    for (int i = 0; i < NCASES; i++) {
        const int kind = (int)test_rng_below(&rng, NKIND);
        const segs_t c = make_case(&rng, kind);
        /* radii: random, or chosen to touch exactly or to penetrate */
        fw_real r1 = (fw_real)test_rng_uniform(&rng, 0.0, 0.2);
        fw_real r2 = (fw_real)test_rng_uniform(&rng, 0.0, 0.2);
        const uint32_t mode = test_rng_below(&rng, 4u);
        if (mode == 1u || mode == 2u) {
            const double core = (double)ref_analytic(lv(c.a1), lsub(lv(c.b1), lv(c.a1)), lv(c.a2),
                                                     lsub(lv(c.b2), lv(c.a2)));
            const double share = test_rng_uniform(&rng, 0.0, 1.0);
            const double total = (mode == 1u) ? core : core + test_rng_uniform(&rng, 0.001, 0.3);
            r1 = (fw_real)(share * total);
            r2 = (fw_real)((1.0 - share) * total); /* touching (d ~ 0) or penetrating */
        }
        check_case(&c, i, kind, r1, r2, &worst[kind]);
    }
    for (int k = 0; k < NKIND; k++) {
        printf("    worst |d - ref| %-13s %.3g m\n", KIND[k], worst[k]);
    }
}

static void test_point_and_sphere_distance_match_the_reference(void **state)
{
    (void)state;
    test_rng_t rng;
    test_rng_seed(&rng, 99u);
    double worst = 0.0;
    for (int i = 0; i < 20000; i++) {
        const fw_vec3_t p = rnd_v(&rng, -1.0, 1.0), a = rnd_v(&rng, -1.0, 1.0);
        const fw_vec3_t b = (i % 10 == 0) ? a : rnd_v(&rng, -1.0, 1.0);
        const fw_real r = (fw_real)test_rng_uniform(&rng, 0.0, 0.5);
        const fw_real rs = (fw_real)test_rng_uniform(&rng, 0.0, 0.3);
        safety_dist_t op, os;
        assert_int_equal(safety_dist_point_capsule(p, a, b, r, &op), FW_OK);
        assert_int_equal(safety_dist_sphere_capsule(p, rs, a, b, r, &os), FW_OK);
        const ld core = ref_point_seg(lv(p), lv(a), lsub(lv(b), lv(a)));
        const double e1 = fabs((double)op.d - (double)(core - (ld)r));
        const double e2 = fabs((double)os.d - (double)(core - (ld)r - (ld)rs));
        worst = fmax(worst, fmax(e1, e2));
        if (!(e1 <= TOL_D && e2 <= TOL_D)) {
            fail_msg("case %d: point/sphere distance off by %.3g / %.3g", i, e1, e2);
        }
        /* the point's witness is the point itself */
        assert_le(fw_v3_norm(fw_v3_sub(op.w1, p)), TOL(1e-15, 1e-7));
    }
    printf("    worst point/sphere error %.3g m\n", worst);
}

static void test_known_configurations_give_the_hand_computed_distance(void **state)
{
    (void)state;
    safety_dist_t o;
    const fw_vec3_t O = fw_v3(FW_R(0.0), FW_R(0.0), FW_R(0.0));
    const fw_vec3_t X = fw_v3(FW_R(1.0), FW_R(0.0), FW_R(0.0));
    /* point 1 m above the middle of a unit segment with r 0.5: d = 0.5, w2 = (0.5, 0, 0.5) */
    assert_int_equal(safety_dist_point_capsule(fw_v3(FW_R(0.5), FW_R(0.0), FW_R(1.0)), O, X,
                                               FW_R(0.5), &o), FW_OK);
    assert_close(o.d, 0.5, TOL(1e-15, 1e-7));
    assert_close(o.w2.v[0], 0.5, TOL(1e-15, 1e-7));
    assert_close(o.w2.v[2], 0.5, TOL(1e-15, 1e-7));
    /* beyond the end: distance to the end point, sqrt(2^2 + 1^2) - 0.5 */
    assert_int_equal(safety_dist_point_capsule(fw_v3(FW_R(3.0), FW_R(1.0), FW_R(0.0)), O, X,
                                               FW_R(0.5), &o), FW_OK);
    assert_close(o.d, sqrt(5.0) - 0.5, TOL(1e-15, 1e-6));
    /* a point inside: negative, -(r - depth) */
    assert_int_equal(safety_dist_point_capsule(fw_v3(FW_R(0.5), FW_R(0.1), FW_R(0.0)), O, X,
                                               FW_R(0.3), &o), FW_OK);
    assert_close(o.d, -0.2, TOL(1e-15, 1e-7));
    /* crossing capsules (cores intersect): d = -(r1 + r2), normal still a unit vector */
    assert_int_equal(safety_dist_capsule_capsule(fw_v3(FW_R(-1.0), FW_R(0.0), FW_R(0.0)), X,
                                                 FW_R(0.1), fw_v3(FW_R(0.0), FW_R(-1.0), FW_R(0.0)),
                                                 fw_v3(FW_R(0.0), FW_R(1.0), FW_R(0.0)), FW_R(0.2),
                                                 &o), FW_OK);
    assert_close(o.d, -0.3, TOL(1e-15, 1e-7));
    assert_close(fw_v3_norm(o.n), 1.0, TOL(1e-15, 1e-7));
    assert_close(fw_v3_dot(o.n, X), 0.0, TOL(1e-15, 1e-7)); /* fallback normal is perpendicular */
    /* parallel capsules 0.5 apart, overlapping in x: d = 0.5 - 0.1 - 0.1 */
    assert_int_equal(safety_dist_capsule_capsule(O, X, FW_R(0.1), fw_v3(FW_R(0.5), FW_R(0.5), FW_R(0.0)),
                                                 fw_v3(FW_R(2.0), FW_R(0.5), FW_R(0.0)), FW_R(0.1), &o),
                     FW_OK);
    assert_close(o.d, 0.3, TOL(1e-15, 1e-7));
    assert_close(o.n.v[1], 1.0, TOL(1e-15, 1e-7)); /* from body 1 toward body 2 */
    /* two spheres (both zero-length) 1 m apart, radii 0.2 + 0.3 */
    assert_int_equal(safety_dist_capsule_capsule(O, O, FW_R(0.2), X, X, FW_R(0.3), &o), FW_OK);
    assert_close(o.d, 0.5, TOL(1e-15, 1e-7));
    assert_close(o.w1.v[0], 0.2, TOL(1e-15, 1e-7));
    assert_close(o.w2.v[0], 0.7, TOL(1e-15, 1e-7));
}

static void test_non_finite_or_negative_input_is_refused_with_contact_as_output(void **state)
{
    (void)state;
    const fw_real bad[3] = {(fw_real)NAN, (fw_real)INFINITY, (fw_real)-INFINITY};
    const fw_vec3_t O = fw_v3(FW_R(0.0), FW_R(0.0), FW_R(0.0));
    const fw_vec3_t X = fw_v3(FW_R(1.0), FW_R(0.0), FW_R(0.0));
    for (int k = 0; k < 3; k++) {
        for (int which = 0; which < 12; which++) {
            fw_vec3_t v[4] = {O, X, fw_v3(FW_R(0.0), FW_R(2.0), FW_R(0.0)), fw_v3(FW_R(1.0), FW_R(2.0), FW_R(0.0))};
            v[which / 3].v[which % 3] = bad[k];
            safety_dist_t o;
            assert_int_equal(safety_dist_capsule_capsule(v[0], v[1], FW_R(0.1), v[2], v[3], FW_R(0.1), &o),
                             FW_ERR_NANINF);
            assert_true(o.d == FW_R(0.0) && fw_v3_isfinite(o.w1) && fw_v3_isfinite(o.w2));
        }
        safety_dist_t o;
        assert_int_equal(safety_dist_point_capsule(O, O, X, bad[k], &o), FW_ERR_NANINF);
        assert_true(o.d == FW_R(0.0));
    }
    safety_dist_t o;
    assert_int_equal(safety_dist_point_capsule(O, O, X, FW_R(-0.1), &o), FW_ERR_ARG);
    assert_true(o.d == FW_R(0.0));
    assert_int_equal(safety_dist_capsule_capsule(O, X, FW_R(0.1), O, X, FW_R(0.1), NULL), FW_ERR_ARG);
    fw_real s, t, dist;
    assert_int_equal(safety_segment_closest(O, X, O, fw_v3(bad[0], FW_R(0.0), FW_R(0.0)), &s, &t, &dist),
                     FW_ERR_NANINF);
}

static void test_smooth_minimum_is_within_tau_log_n_below_the_minimum(void **state)
{
    (void)state;
    test_rng_t rng;
    test_rng_seed(&rng, 3u);
    fw_real x[100];
    for (int it = 0; it < 2000; it++) {
        const uint32_t n = 1u + test_rng_below(&rng, 100u);
        const fw_real tau = (fw_real)pow(10.0, test_rng_uniform(&rng, -4.0, 0.0));
        fw_real m = FW_R(1e9);
        for (uint32_t i = 0; i < n; i++) {
            x[i] = (fw_real)test_rng_uniform(&rng, -0.5, 5.0);
            m = fw_min(m, x[i]);
        }
        fw_real s;
        assert_int_equal(safety_smooth_min(x, n, tau, &s), FW_OK);
        assert_le(s, m + TOL(1e-12, 1e-6));
        assert_le(m - s, tau * log((double)n) + TOL(1e-12, 1e-5));
    }
    /* n equal values: exactly x - tau log n */
    fw_real eq[4] = {FW_R(0.3), FW_R(0.3), FW_R(0.3), FW_R(0.3)};
    fw_real s;
    assert_int_equal(safety_smooth_min(eq, 4u, FW_R(0.01), &s), FW_OK);
    assert_close(s, 0.3 - 0.01 * log(4.0), TOL(1e-15, 1e-6));
    /* large spread does not overflow (exponents are <= 0) */
    fw_real far[2] = {FW_R(1e3), FW_R(0.1)};
    assert_int_equal(safety_smooth_min(far, 2u, FW_R(1e-4), &s), FW_OK);
    assert_close(s, 0.1, TOL(1e-12, 1e-6));
    fw_real nan2[2] = {FW_R(0.1), (fw_real)NAN};
    assert_int_equal(safety_smooth_min(nan2, 2u, FW_R(0.01), &s), FW_ERR_NANINF);
    assert_int_equal(safety_smooth_min(eq, 0u, FW_R(0.01), &s), FW_ERR_ARG);
    assert_int_equal(safety_smooth_min(eq, 4u, FW_R(0.0), &s), FW_ERR_ARG);
}

/* Cores that touch have no separation direction: the normal is still a unit vector (+z for two
 * coincident points, perpendicular to the segment when one body is a segment), the depth is
 * r1 + r2; and a radius so large that a witness point overflows gives an error and contact. */
static void test_touching_cores_get_a_deterministic_unit_normal_and_overflow_is_refused(void **state)
{
    (void)state;
    safety_dist_t o;
    const fw_vec3_t p = fw_v3(FW_R(0.3), FW_R(-0.2), FW_R(1.1));
    assert_int_equal(safety_dist_capsule_capsule(p, p, FW_R(0.1), p, p, FW_R(0.05), &o), FW_OK);
    assert_close(o.d, -0.15, TOL(1e-15, 1e-7));
    assert_true(o.n.v[0] == FW_R(0.0) && o.n.v[1] == FW_R(0.0) && o.n.v[2] == FW_R(1.0));
    /* a point on a segment: the normal is a unit vector perpendicular to the segment */
    const fw_vec3_t a = fw_v3(FW_R(0.0), FW_R(0.0), FW_R(0.0));
    const fw_vec3_t b = fw_v3(FW_R(0.4), FW_R(0.2), FW_R(0.0));
    const fw_vec3_t mid = fw_v3(FW_R(0.2), FW_R(0.1), FW_R(0.0));
    assert_int_equal(safety_dist_capsule_capsule(mid, mid, FW_R(0.02), a, b, FW_R(0.03), &o), FW_OK);
    assert_close(o.d, -0.05, TOL(1e-15, 1e-7));
    assert_close(fw_v3_norm(o.n), 1.0, TOL(1e-15, 1e-6));
    assert_close(fw_v3_dot(o.n, fw_v3_sub(b, a)), 0.0, TOL(1e-15, 1e-6));
    /* two points 1 m apart with radii so large that d = 1 - r1 - r2 overflows to -inf */
    const fw_real big = FW_REAL_MAX;
    const fw_vec3_t c1 = fw_v3(FW_R(1.0), FW_R(0.0), FW_R(0.0));
    const fw_vec3_t c2 = fw_v3(FW_R(2.0), FW_R(0.0), FW_R(0.0));
    assert_int_equal(safety_dist_capsule_capsule(c1, c1, big, c2, c2, big, &o), FW_ERR_NANINF);
    assert_true(o.d == FW_R(0.0)); /* contact */
    /* and huge coordinates whose squared difference overflows: refused too */
    const fw_vec3_t h1 = fw_v3(big / FW_R(2.0), FW_R(0.0), FW_R(0.0));
    const fw_vec3_t h2 = fw_v3(-big / FW_R(2.0), FW_R(0.0), FW_R(0.0));
    assert_int_equal(safety_dist_capsule_capsule(h1, h1, FW_R(0.1), h2, h2, FW_R(0.1), &o), FW_ERR_NANINF);
    assert_true(o.d == FW_R(0.0));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_capsule_distance_matches_brute_force_and_analytic_on_100k_cases),
        cmocka_unit_test(test_point_and_sphere_distance_match_the_reference),
        cmocka_unit_test(test_known_configurations_give_the_hand_computed_distance),
        cmocka_unit_test(test_non_finite_or_negative_input_is_refused_with_contact_as_output),
        cmocka_unit_test(test_smooth_minimum_is_within_tau_log_n_below_the_minimum),
        cmocka_unit_test(test_touching_cores_get_a_deterministic_unit_normal_and_overflow_is_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
