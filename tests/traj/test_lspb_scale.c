/* tests/traj/test_lspb_scale.c - the LSPB on a time-scaled clock (docs/DESIGN.md §13, continuous SSM):
 * with any profile of k in [0, 1] the pose is the planned path's pose for the same s, bit for
 * bit; sddot and its change stay within the move's bounds; s never decreases; the move ends
 * exactly on the goal (s == 1, the unscaled end pose bits); k = 0 holds s bit for bit; a lower
 * k takes effect within the jerk-limited bound stated below; k = 1 is the nominal, bit for bit.
 *
 * k scales the planned rate: the plan's own peak rate sdot_ref (traj_lspb_rate_ref, <= sdot_max).
 * Bound for a lower k (the same form as the pause bound of test_lspb_pause.c, with the speed
 * excess in place of the speed): requested at (sdot0, sddot0), sdot is at or below the new cap
 * k_q sdot_ref (k_q = floor(64 k)/64) within
 *     (max(sdot0 - k_q sdot_ref, 0) + max(sddot0, 0)^2 / (2 J)) / A + (|sddot0| + 2 A) / J + 4 ticks,
 * unless a stop from that state would already pass s = 1: then the nominal deceleration to
 * s = 1 is finished (as for a pause) and the move is at rest at s = 1 within the pause bound.
 * Tolerances: those of lspb_check.h (relative 1e-9 double, 1e-5 float, plus the quantisation
 * of the sampled sdot); s, the poses and the hold are compared bit for bit in both builds. */
#include "lspb_check.h"

#include "fw_so3.h"

#define SLACK_TICKS 4.0
#define MAX_KSEG 12

/* A k profile: piecewise constant or linear segments, then k = 1 for good. */
typedef struct {
    int n;
    long t0[MAX_KSEG];   /* first tick of segment i */
    double k0[MAX_KSEG]; /* k at t0 */
    double k1[MAX_KSEG]; /* k at the segment's end (== k0: constant) */
    long end;            /* k = 1 from here on */
} kprof_t;

static double kprof_at(const kprof_t *p, long t)
{
    if (t >= p->end) {
        return 1.0;
    }
    for (int i = p->n - 1; i >= 0; i--) {
        if (t >= p->t0[i]) {
            const long t1 = (i + 1 < p->n) ? p->t0[i + 1] : p->end;
            const double x = (double)(t - p->t0[i]) / (double)(t1 - p->t0[i]);
            return p->k0[i] + (p->k1[i] - p->k0[i]) * x;
        }
    }
    return 1.0;
}

static double draw_k(test_rng_t *rng)
{
    const uint32_t c = test_rng_below(rng, 8u);
    if (c == 0u) {
        return 0.0;
    }
    if (c == 1u) {
        return 1.0;
    }
    if (c == 2u) {
        return test_rng_uniform(rng, 0.0, 0.05); /* creeping */
    }
    return test_rng_uniform(rng, 0.0, 1.0);
}

/* Segments over about twice the nominal duration n_nom; k = 0 segments are kept short so the
 * test ends. */
static void kprof_draw(test_rng_t *rng, long n_nom, kprof_t *p)
{
    p->n = 1 + (int)test_rng_below(rng, MAX_KSEG);
    long t = (long)test_rng_below(rng, (uint32_t)(n_nom / 2 + 2));
    for (int i = 0; i < p->n; i++) {
        p->t0[i] = t;
        p->k0[i] = draw_k(rng);
        p->k1[i] = (test_rng_below(rng, 4u) == 0u) ? draw_k(rng) : p->k0[i];
        const long len_max = (p->k0[i] == 0.0) ? 300 : (2 * n_nom) / p->n + 2;
        t += 1 + (long)test_rng_below(rng, (uint32_t)len_max);
    }
    p->end = t;
}

static uint32_t level_of(double k)
{
    return (k <= 0.0) ? 0u : ((k >= 1.0) ? TRAJ_SCALE_LEVELS : (uint32_t)floor(k * TRAJ_SCALE_LEVELS));
}

typedef struct {
    long done_tick;
    long ticks;
    double worst_lower_excess; /* max (ticks to reach a lower cap - bound) */
    long lower_checked;        /* lower-k requests whose effect was timed */
    fw_tf_t T_end;
    char msg[700];
} ks_result_t;

#define KS_FAIL(r, ...)                                                                     \
    do {                                                                                    \
        if ((r)->msg[0] == '\0') {                                                          \
            snprintf((r)->msg, sizeof (r)->msg, __VA_ARGS__);                               \
        }                                                                                   \
        return;                                                                             \
    } while (0)

typedef struct {
    long start;   /* tick of the request, -1: none pending */
    double cap;   /* the new cap k_q sdot_max [1/s] */
    double bound; /* [s] */
    uint32_t level;
} pending_t;

/* Run the move under profile p (pause windows of c too) and check every tick. */
static void ks_run(const lc_case_t *c, const kprof_t *p, long max_ticks, bool full, ks_result_t *r)
{
    memset(r, 0, sizeof *r);
    r->done_tick = -1;
    const lc_bounds_t b = lc_bounds(c);
    const traj_lspb_cfg_t cfg = lc_cfg(c);
    traj_lspb_t l, ref;
    fw_status_t st;
    if (c->use_goal) {
        const traj_goal_t goal = {c->T0, c->T1};
        st = traj_lspb_init(&l, &cfg, &goal);
        (void)traj_lspb_init(&ref, &cfg, &goal);
    } else {
        st = traj_lspb_init_line(&l, &cfg, (fw_real)c->D, (fw_real)c->theta);
        (void)traj_lspb_init_line(&ref, &cfg, (fw_real)c->D, (fw_real)c->theta);
    }
    if (st != FW_OK) {
        KS_FAIL(r, "init returned %s", fw_status_name(st));
    }
    const double dt = c->dt;
    const double rel = 1.0 + LC_REL;
    double s_prev = 0.0, v_prev = 0.0, a_prev = 0.0, peak = 0.0;
    fw_real s_prev_bits = FW_R(0.0);
    bool rest_prev = false;
    uint32_t level_prev = TRAJ_SCALE_LEVELS;
    pending_t pend = {-1, 0.0, 0.0, 0u};
    for (long k = 0; k < max_ticks; k++) {
        const bool pause = lc_paused(c, k);
        const double kk = kprof_at(p, k);
        const uint32_t level = level_of(kk);
        /* a lower cap (not a stop: that is the pause's bound) */
        if (level < level_prev && level > 0u && !pause) {
            const double ap = fmax(a_prev, 0.0);
            const double cap = (double)level / TRAJ_SCALE_LEVELS * (double)traj_lspb_rate_ref(&l);
            pend.start = k;
            pend.cap = cap;
            pend.level = level;
            pend.bound = (fmax(v_prev - cap, 0.0) + ap * ap / (2.0 * b.J)) / b.A + (fabs(a_prev) + 2.0 * b.A) / b.J;
        } else if (level > pend.level || pause || level == 0u) {
            pend.start = -1; /* the request changed before it was timed */
        }
        traj_lspb_sample_t o;
        fw_tf_t T_now = fw_tf_identity();
        if (full) {
            traj_lspb_out_t fo;
            st = traj_lspb_step_scaled(&l, pause, (fw_real)kk, &fo);
            o.s = fo.s;
            o.sdot = fo.sdot;
            o.sddot = fo.sddot;
            o.phase = fo.phase;
            T_now = fo.T_B_des;
            fw_tf_t T_path; /* the planned path (an unscaled LSPB of the same move) at this s */
            fw_vec3_t v_path, w_path;
            traj_path_pose(&ref.path, fo.s, &T_path);
            traj_path_twist(&ref.path, fo.sdot, &v_path, &w_path);
            if (memcmp(&T_path, &fo.T_B_des, sizeof T_path) != 0 || memcmp(&v_path, &fo.v_B, sizeof v_path) != 0 ||
                memcmp(&w_path, &fo.w_B, sizeof w_path) != 0) {
                KS_FAIL(r, "tick %ld: pose/twist differ from the planned path at s=%.17g", k, (double)fo.s);
            }
        } else {
            st = traj_lspb_advance_scaled(&l, pause, (fw_real)kk, &o);
        }
        if (st != FW_OK) {
            KS_FAIL(r, "tick %ld: step returned %s (k=%.17g)", k, fw_status_name(st), kk);
        }
        const double s = (double)o.s, v = (double)o.sdot;
        if (!(s >= 0.0 && s <= 1.0) || s < s_prev) {
            KS_FAIL(r, "tick %ld: s=%.17g outside [0,1] or below s_prev=%.17g", k, s, s_prev);
        }
        if (!(v >= 0.0) || v > b.V * rel) {
            KS_FAIL(r, "tick %ld: sdot=%.17g outside [0, %.17g]", k, v, b.V);
        }
        peak = fmax(peak, v);
        const double a = (v - v_prev) / dt;
        const double tol_a = b.A * LC_REL + 4.0 * LC_EPS * peak / dt;
        const double tol_j = b.J * dt * LC_REL + 8.0 * LC_EPS * peak / dt;
        if (fabs(a) > b.A + tol_a) {
            KS_FAIL(r, "tick %ld: |sddot|=%.17g > %.17g (k=%.6g)", k, fabs(a), b.A, kk);
        }
        if (fabs(a - a_prev) > b.J * dt + tol_j) {
            KS_FAIL(r, "tick %ld: |delta sddot|=%.17g > j dt=%.17g (k=%.6g)", k, fabs(a - a_prev), b.J * dt, kk);
        }
        if (fabs(s - s_prev - dt * v) > TOL(1e-12, 4e-6)) {
            KS_FAIL(r, "tick %ld: s - s_prev - dt sdot = %.3g", k, fabs(s - s_prev - dt * v));
        }
        /* k = 0 (or a pause) at rest: s bit for bit */
        const bool rest = (o.phase == TRAJ_LSPB_HOLD);
        if (rest && (v != 0.0)) {
            KS_FAIL(r, "tick %ld: HOLD with sdot=%.17g", k, v);
        }
        if (rest && rest_prev && memcmp(&o.s, &s_prev_bits, sizeof o.s) != 0) {
            KS_FAIL(r, "tick %ld: s changed while held: %.17g -> %.17g", k, (double)s_prev_bits, s);
        }
        if ((level == 0u || pause) && o.phase != TRAJ_LSPB_HOLD && o.phase != TRAJ_LSPB_DONE &&
            o.phase != TRAJ_LSPB_BRAKE) {
            KS_FAIL(r, "tick %ld: k=0/pause but phase %d", k, (int)o.phase);
        }
        /* the lower cap in force within the bound (or the nominal finishing at s = 1) */
        if (pend.start >= 0) {
            const long took = k - pend.start + 1;
            if (v <= pend.cap * rel + 4.0 * LC_EPS * peak) {
                r->worst_lower_excess = fmax(r->worst_lower_excess, (double)took - pend.bound / dt);
                r->lower_checked++;
                pend.start = -1;
            } else if ((double)took > pend.bound / dt + SLACK_TICKS && l.mode != TRAJ_MODE_FINISH) {
                KS_FAIL(r, "tick %ld: sdot=%.17g still above the cap %.17g requested at tick %ld (bound %.1f ticks)",
                        k, v, pend.cap, pend.start, pend.bound / dt);
            }
        }
        if (o.phase == TRAJ_LSPB_DONE) {
            if (memcmp(&o.s, &(fw_real){FW_R(1.0)}, sizeof o.s) != 0 || v != 0.0) {
                KS_FAIL(r, "tick %ld: DONE with s=%.17g sdot=%.17g", k, s, v);
            }
            if (r->done_tick < 0) {
                r->done_tick = k;
                if (!full) {
                    traj_path_pose(&l.path, o.s, &T_now);
                }
                r->T_end = T_now;
            }
        }
        if (r->done_tick >= 0 && k >= r->done_tick + 3 && k >= p->end) {
            r->ticks = k + 1;
            return;
        }
        s_prev = s;
        s_prev_bits = o.s;
        v_prev = v;
        a_prev = a;
        rest_prev = rest;
        level_prev = (pause ? 0u : level);
    }
    r->ticks = max_ticks;
    if (r->done_tick < 0) {
        KS_FAIL(r, "not DONE after %ld ticks", max_ticks);
    }
}

static void fail_case(const lc_case_t *c, const kprof_t *p, const char *msg, long idx)
{
    char buf[500];
    lc_case_str(c, buf, sizeof buf);
    char kb[700];
    int n = snprintf(kb, sizeof kb, "k profile (end %ld):", p->end);
    for (int i = 0; i < p->n && n > 0 && (size_t)n < sizeof kb; i++) {
        n += snprintf(kb + n, sizeof kb - (size_t)n, " [%ld: %.17g -> %.17g]", p->t0[i], p->k0[i], p->k1[i]);
    }
    fail_msg("case %ld (%s) %s | %s", idx, buf, kb, msg);
}

static void random_case(test_rng_t *rng, long i, lc_case_t *c)
{
    memset(c, 0, sizeof *c);
    c->v_max = pow(10.0, test_rng_uniform(rng, -1.3, 0.23));
    c->a_max = pow(10.0, test_rng_uniform(rng, -1.0, 1.11));
    c->j_max = pow(10.0, test_rng_uniform(rng, 0.0, 3.81));
    c->w_max = pow(10.0, test_rng_uniform(rng, -1.0, 0.4));
    c->alpha_max = pow(10.0, test_rng_uniform(rng, -0.3, 1.4));
    c->jw_max = pow(10.0, test_rng_uniform(rng, 0.7, 4.1));
    c->dt = (test_rng_below(rng, 2u) == 0u) ? 1e-3 : 5e-3;
    if ((i % 25) == 0) {
        c->use_goal = true;
        c->T0.p = fw_v3((fw_real)test_rng_uniform(rng, 0.2, 0.7), (fw_real)test_rng_uniform(rng, -0.4, 0.4),
                        (fw_real)test_rng_uniform(rng, 0.1, 0.8));
        c->T1.p = fw_v3((fw_real)test_rng_uniform(rng, 0.2, 0.7), (fw_real)test_rng_uniform(rng, -0.4, 0.4),
                        (fw_real)test_rng_uniform(rng, 0.1, 0.8));
        const fw_vec3_t w0 = fw_v3((fw_real)test_rng_normal(rng), (fw_real)test_rng_normal(rng),
                                   (fw_real)test_rng_normal(rng));
        const fw_vec3_t w1 = fw_v3((fw_real)test_rng_normal(rng), (fw_real)test_rng_normal(rng),
                                   (fw_real)test_rng_normal(rng));
        c->T0.R = fw_so3_exp(w0);
        c->T1.R = fw_so3_exp(w1);
        lc_derive_move(c);
    } else {
        c->D = (test_rng_below(rng, 10u) == 0u) ? 0.0 : pow(10.0, test_rng_uniform(rng, -4.0, 0.2));
        c->theta = (test_rng_below(rng, 10u) == 0u) ? 0.0 : pow(10.0, test_rng_uniform(rng, -3.0, 0.497));
    }
}

/* 10,000 seeded moves, each with a random k profile (constant and ramped pieces, k = 0, creeping
 * k near 0, k = 1) and, one case in 4, a pause window as well; one case in 25 between random
 * poses. Every tick of every move: the pose and twist bit for bit the planned path's at that s.
 * The end pose must be the unscaled run's end pose, bit for bit. */
static void test_random_k_profiles_keep_the_path_the_bounds_and_the_end_pose(void **state)
{
    (void)state;
    test_rng_t rng;
    test_rng_seed(&rng, 0x5C41Eu);
    long checked = 0, ticks = 0, lower = 0;
    double worst = -1e9;
    for (long i = 0; checked < 10000; i++) {
        lc_case_t c;
        random_case(&rng, i, &c);
        if (c.D <= 1e-9 && c.theta <= 1e-9) {
            continue;
        }
        checked++;
        const traj_lspb_cfg_t cfg = lc_cfg(&c);
        traj_lspb_t l;
        fw_tf_t T_goal;
        if (c.use_goal) {
            const traj_goal_t goal = {c.T0, c.T1};
            assert_int_equal(traj_lspb_init(&l, &cfg, &goal), FW_OK);
        } else {
            assert_int_equal(traj_lspb_init_line(&l, &cfg, (fw_real)c.D, (fw_real)c.theta), FW_OK);
        }
        traj_path_pose(&l.path, FW_R(1.0), &T_goal);
        const long n_nom = (long)l.sched.ticks;
        kprof_t p;
        kprof_draw(&rng, n_nom, &p);
        if ((i % 4) == 3) {
            c.nwin = 1;
            c.win[0][0] = (long)test_rng_below(&rng, (uint32_t)(2 * n_nom + 2));
            c.win[0][1] = c.win[0][0] + 1 + (long)test_rng_below(&rng, 200u);
        }
        ks_result_t r;
        ks_run(&c, &p, 64L * (n_nom + 2) + 4L * p.end + 100000L, true, &r);
        if (r.msg[0] != '\0') {
            fail_case(&c, &p, r.msg, i);
        }
        if (memcmp(&r.T_end, &T_goal, sizeof T_goal) != 0) {
            fail_case(&c, &p, "end pose differs from the planned goal pose", i);
        }
        worst = fmax(worst, r.worst_lower_excess);
        lower += r.lower_checked;
        ticks += r.ticks;
    }
    printf("random k profiles: %ld moves, %ld ticks, %ld lower-k requests timed, worst %.2f ticks beyond "
           "the bound\n", checked, ticks, lower, worst);
    assert_true(lower > 1000);
    assert_le(worst, SLACK_TICKS);
}

/* The sample fields, compared one by one (the struct has padding). */
static void assert_same_out(const traj_lspb_out_t *a, const traj_lspb_out_t *b)
{
    assert_memory_equal(&a->s, &b->s, sizeof a->s);
    assert_memory_equal(&a->sdot, &b->sdot, sizeof a->sdot);
    assert_memory_equal(&a->sddot, &b->sddot, sizeof a->sddot);
    assert_memory_equal(&a->T_B_des, &b->T_B_des, sizeof a->T_B_des);
    assert_memory_equal(&a->v_B, &b->v_B, sizeof a->v_B);
    assert_memory_equal(&a->w_B, &b->w_B, sizeof a->w_B);
    assert_int_equal(a->phase, b->phase);
    assert_int_equal(a->tick, b->tick);
    assert_int_equal(a->ticks_left, b->ticks_left);
}

static lc_case_t s4_like_case(double dt)
{
    lc_case_t c = {0};
    c.D = 0.72; /* S4: ready pose to the thesis target, 0.72 m */
    c.theta = 0.0;
    c.v_max = 0.35;
    c.a_max = 1.2;
    c.j_max = 12.0;
    c.w_max = 0.5;
    c.alpha_max = 2.5;
    c.jw_max = 25.0;
    c.dt = dt;
    return c;
}

/* k = 1 is the nominal: every sample bit for bit the unscaled step's. So is any k whose cap
 * is at or above the plan's peak rate. */
static void test_k_one_is_the_nominal_bit_for_bit(void **state)
{
    (void)state;
    const lc_case_t c = s4_like_case(1e-3);
    const traj_lspb_cfg_t cfg = lc_cfg(&c);
    traj_lspb_t a, b;
    assert_int_equal(traj_lspb_init_line(&a, &cfg, (fw_real)c.D, FW_R(0.0)), FW_OK);
    assert_int_equal(traj_lspb_init_line(&b, &cfg, (fw_real)c.D, FW_R(0.0)), FW_OK);
    long k = 0;
    for (; k < 100000; k++) {
        traj_lspb_out_t oa, ob;
        const bool pause = (k >= 700 && k < 900);
        assert_int_equal(traj_lspb_step(&a, pause, &oa), FW_OK);
        assert_int_equal(traj_lspb_step_scaled(&b, pause, FW_R(1.0), &ob), FW_OK);
        assert_same_out(&oa, &ob);
        if (oa.phase == TRAJ_LSPB_DONE) {
            break;
        }
    }
    assert_true(k < 100000);
}

/* k = 0 from the first tick holds s at exactly 0; k = 0 while moving stops like a pause and
 * then holds s bit for bit; raising k resumes. */
static void test_k_zero_holds_s_bit_for_bit(void **state)
{
    (void)state;
    const lc_case_t c = s4_like_case(1e-3);
    const traj_lspb_cfg_t cfg = lc_cfg(&c);
    traj_lspb_t l, q;
    assert_int_equal(traj_lspb_init_line(&l, &cfg, (fw_real)c.D, FW_R(0.0)), FW_OK);
    traj_lspb_out_t o;
    for (int k = 0; k < 50; k++) {
        assert_int_equal(traj_lspb_step_scaled(&l, false, FW_R(0.0), &o), FW_OK);
        assert_true(o.s == FW_R(0.0));
        assert_int_equal(o.phase, TRAJ_LSPB_HOLD);
    }
    /* move at k = 0.5 for a while, then k = 0: the stop of a pause, then s frozen */
    for (int k = 0; k < 1500; k++) {
        assert_int_equal(traj_lspb_step_scaled(&l, false, FW_R(0.5), &o), FW_OK);
    }
    assert_true(o.sdot > FW_R(0.0));
    q = l; /* the same state, paused instead */
    traj_lspb_out_t op;
    fw_real s_held = FW_R(-1.0);
    int held = 0;
    for (int k = 0; k < 2000; k++) {
        assert_int_equal(traj_lspb_step_scaled(&l, false, FW_R(0.0), &o), FW_OK);
        assert_int_equal(traj_lspb_step_scaled(&q, true, FW_R(0.5), &op), FW_OK);
        assert_same_out(&o, &op); /* k = 0 is exactly a pause */
        if (o.phase == TRAJ_LSPB_HOLD) {
            if (held++ == 0) {
                s_held = o.s;
            }
            assert_memory_equal(&o.s, &s_held, sizeof s_held);
            assert_true(o.sdot == FW_R(0.0));
        }
    }
    assert_true(held > 1000);
    assert_int_equal(traj_lspb_step_scaled(&l, false, FW_R(0.3), &o), FW_OK);
    assert_true(o.s > s_held); /* resumes on the tick k rises (one tick at rest has passed) */
}

/* At a constant k the move cruises at the cap floor(64 k)/64 sdot_ref (within one velocity
 * quantum of the scaled mode's units) and still lands exactly on s = 1; a lower k makes the
 * move take longer. */
static void test_constant_k_cruises_at_the_cap_and_lands_exactly(void **state)
{
    (void)state;
    const double ks[4] = {0.9, 0.5, 0.25, 0.03};
    long prev_done = 0;
    for (int j = 0; j < 4; j++) {
        const lc_case_t c = s4_like_case(1e-3);
        const lc_bounds_t b = lc_bounds(&c);
        const traj_lspb_cfg_t cfg = lc_cfg(&c);
        traj_lspb_t l;
        assert_int_equal(traj_lspb_init_line(&l, &cfg, (fw_real)c.D, FW_R(0.0)), FW_OK);
        const double ref = (double)traj_lspb_rate_ref(&l);
        assert_true(ref <= b.V * (1.0 + LC_REL) && ref >= 0.9 * b.V); /* the planned peak, near sdot_max */
        const double cap = floor(ks[j] * 64.0) / 64.0 * ref;
        double vmax = 0.0, q_v = 0.0;
        long k = 0;
        traj_lspb_out_t o;
        for (; k < 200000; k++) {
            assert_int_equal(traj_lspb_step_scaled(&l, false, (fw_real)ks[j], &o), FW_OK);
            vmax = fmax(vmax, (double)o.sdot);
            q_v = (l.mode == TRAJ_MODE_SCALE) ? (double)l.plan.q_v : q_v;
            if (o.phase == TRAJ_LSPB_DONE) {
                break;
            }
        }
        print_message("k=%.2f: sdot peak %.9g (cap %.9g), done at tick %ld\n", ks[j], vmax, cap, k);
        assert_true(o.phase == TRAJ_LSPB_DONE && o.s == FW_R(1.0));
        assert_le(vmax, cap * (1.0 + LC_REL));
        assert_true(q_v > 0.0);
        assert_le(cap - vmax, q_v * (1.0 + LC_REL) + 4.0 * LC_EPS * cap); /* + float sampling of sdot */
        assert_true(k > prev_done);
        prev_done = k;
    }
}

/* Non-finite or out-of-range k: an error status, and the tick runs as k = 0 (NaN) or clamped. */
static void test_bad_k_is_reported_and_treated_safely(void **state)
{
    (void)state;
    const lc_case_t c = s4_like_case(1e-3);
    const traj_lspb_cfg_t cfg = lc_cfg(&c);
    traj_lspb_t l;
    assert_int_equal(traj_lspb_init_line(&l, &cfg, (fw_real)c.D, FW_R(0.0)), FW_OK);
    traj_lspb_out_t o;
    assert_int_equal(traj_lspb_step_scaled(&l, false, (fw_real)NAN, &o), FW_ERR_NANINF);
    assert_int_equal(o.phase, TRAJ_LSPB_HOLD); /* NaN is a stop */
    assert_true(o.s == FW_R(0.0));
    assert_int_equal(traj_lspb_step_scaled(&l, false, FW_R(-0.5), &o), FW_ERR_ARG);
    assert_int_equal(o.phase, TRAJ_LSPB_HOLD);
    assert_int_equal(traj_lspb_step_scaled(&l, false, FW_R(7.0), &o), FW_ERR_ARG);
    assert_int_equal(o.phase, TRAJ_LSPB_ACCEL); /* clamped to 1: the nominal starts */
    assert_int_equal(traj_lspb_step_scaled(NULL, false, FW_R(1.0), &o), FW_ERR_ARG);
    assert_int_equal(traj_lspb_step_scaled(&l, false, FW_R(1.0), NULL), FW_ERR_ARG);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_random_k_profiles_keep_the_path_the_bounds_and_the_end_pose),
        cmocka_unit_test(test_k_one_is_the_nominal_bit_for_bit),
        cmocka_unit_test(test_k_zero_holds_s_bit_for_bit),
        cmocka_unit_test(test_constant_k_cruises_at_the_cap_and_lands_exactly),
        cmocka_unit_test(test_bad_k_is_reported_and_treated_safely),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
