/* tests/safety/test_query_equiv.c - the optimised distance query (issue 15) against the query
 * as it was before (tests/safety/ref_query_v1.h, a verbatim copy kept only here as the oracle):
 * every distance, witness, normal, group minimum, per-capsule minimum and smooth minimum equal
 * within 1e-12 m in the double build, the same pair indices and status, on
 *   - 10^6 seeded random configurations (double build; 10^5 under the sanitizers, 2 x 10^5 in
 *     float with the float bound 2e-5 m): one third random postures with a random person
 *     around the arm, one third random capsule sets (spheres, inactive slots, padding rho_r),
 *     one third the adversarial set (every proxy within 5 cm of a human volume);
 *   - the committed scenarios S1-S5 run closed loop (kinematic plant, synthetic person): the
 *     query of every tick's posed proxies and human capsules;
 * and the bound of the smooth minimum's cut-off (tau N e^-32) on sets built to sit at it. */
#include "test_support.h"

#include <string.h>

#include "ctrl.h"
#include "person.h"
#include "ref_query_v1.h"
#include "safety.h"
#include "sim.h"

#define TOL_EQ TOL(1e-12, 2e-5)
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_UNDEFINED__)
#define N_CONFIGS 100000
#elif defined(FW_REAL_FLOAT)
#define N_CONFIGS 200000
#else
#define N_CONFIGS 1000000
#endif

typedef struct {
    double d, w, n, smooth, cap; /* largest differences seen [m] (n: [-]) */
    uint32_t pairs;
    uint32_t ties; /* float build: winners taken from a tie at float resolution */
} worst_t;

static fw_vec3_t rv(test_rng_t *r, double lo, double hi)
{
    return fw_v3((fw_real)test_rng_uniform(r, lo, hi), (fw_real)test_rng_uniform(r, lo, hi),
                 (fw_real)test_rng_uniform(r, lo, hi));
}

static double vdiff(fw_vec3_t a, fw_vec3_t b) { return (double)fw_v3_norm(fw_v3_sub(a, b)); }

/* Pair equality. In the float build two pairs within the float bound of each other are a tie
 * at float resolution (the step-2 distances and the five-candidate routine round differently),
 * so there the winner may be the other pair of the tie: its distance must then be within the
 * bound and its witnesses those of the reference routine on that same pair. In the double
 * build the same pair must win. */
static void pair_equal(const char *what, int it, const safety_dist_cfg_t *cfg, const safety_robot_caps_t *rob,
                       const safety_capsule_t hum[SAFETY_NUM_HUMAN_CAPSULES], const safety_pair_t *a,
                       const safety_pair_t *b, worst_t *w)
{
    safety_pair_t tie;
    if (IS_FLOAT_BUILD && a->valid && b->valid && ((a->proxy != b->proxy) || (a->capsule != b->capsule)) &&
        (fabs((double)a->d - (double)b->d) <= TOL_EQ)) {
        safety_dist_t dd;
        const safety_capsule_t *rk = &rob->cap[a->proxy];
        const safety_capsule_t *hc = &hum[a->capsule];
        assert_int_equal(ref_dist_capsule_capsule(rk->a, rk->b, rk->radius + cfg->rho_r, hc->a, hc->b,
                                                  hc->radius, &dd), FW_OK);
        tie = *a;
        tie.d = dd.d;
        tie.w_rob_W = dd.w1;
        tie.w_hum_W = dd.w2;
        tie.n_W = fw_v3_scale(dd.n, FW_R(-1.0));
        tie.link = rob->link[a->proxy];
        b = &tie;
        w->ties++;
    }
    if ((a->valid != b->valid) || (a->proxy != b->proxy) || (a->capsule != b->capsule) ||
        (a->link != b->link)) {
        fail_msg("config %d %s: pair (valid %d proxy %u capsule %u link %u) vs reference (%d %u %u %u), "
                 "d %.17g vs %.17g", it, what, a->valid, a->proxy, a->capsule, a->link, b->valid,
                 b->proxy, b->capsule, b->link, (double)a->d, (double)b->d);
    }
    const double dd = fabs((double)a->d - (double)b->d);
    const double dw = fmax(vdiff(a->w_rob_W, b->w_rob_W), vdiff(a->w_hum_W, b->w_hum_W));
    const double dn = vdiff(a->n_W, b->n_W);
    w->d = fmax(w->d, dd);
    w->w = fmax(w->w, dw);
    w->n = fmax(w->n, dn);
    if (!(dd <= TOL_EQ) || !(dw <= TOL_EQ) || !(dn <= TOL_EQ)) {
        fail_msg("config %d %s: |d - d_ref| %.3g, witnesses %.3g, normal %.3g > %.3g", it, what, dd,
                 dw, dn, (double)TOL_EQ);
    }
}

/* Both queries on the same input: same status, every output within TOL_EQ. */
static void compare(int it, const safety_dist_cfg_t *cfg, const safety_robot_caps_t *rob,
                    const safety_capsule_t hum[SAFETY_NUM_HUMAN_CAPSULES], worst_t *w)
{
    safety_dist_out_t o;
    safety_dist_out_t r;
    const fw_status_t so = safety_dist_query(cfg, rob, hum, &o);
    const fw_status_t sr = ref_dist_query(cfg, rob, hum, &r);
    if (so != sr) {
        fail_msg("config %d: status %d, reference %d", it, (int)so, (int)sr);
    }
    if (o.pairs != r.pairs) {
        fail_msg("config %d: %u pairs, reference %u", it, o.pairs, r.pairs);
    }
    w->pairs += o.pairs;
    pair_equal("min", it, cfg, rob, hum, &o.min, &r.min, w);
    double ds = fabs((double)o.d_smooth - (double)r.d_smooth);
    for (uint32_t g = 0; g < SAFETY_NUM_GROUPS; g++) {
        pair_equal("group", it, cfg, rob, hum, &o.group[g], &r.group[g], w);
        ds = fmax(ds, fabs((double)o.d_group_smooth[g] - (double)r.d_group_smooth[g]));
    }
    double dc = 0.0;
    for (uint32_t c = 0; c < SAFETY_NUM_HUMAN_CAPSULES; c++) {
        dc = fmax(dc, fabs((double)o.d_capsule[c] - (double)r.d_capsule[c]));
    }
    w->smooth = fmax(w->smooth, ds);
    w->cap = fmax(w->cap, dc);
    if (!(ds <= TOL_EQ) || !(dc <= TOL_EQ)) {
        fail_msg("config %d: smooth minima differ by %.3g, per-capsule minima by %.3g (> %.3g)", it, ds,
                 dc, (double)TOL_EQ);
    }
}

static void posed_robot(test_rng_t *r, safety_robot_caps_t *rob)
{
    static safety_proxy_cfg_t pc;
    static bool init = false;
    if (!init) {
        safety_proxy_cfg_default(&pc);
        init = true;
    }
    fw_real q[PANDA_NUM_JOINTS];
    for (uint32_t i = 0; i < PANDA_NUM_JOINTS; i++) {
        q[i] = (fw_real)test_rng_uniform(r, (double)PANDA_JOINT_LIMITS[i].q_min,
                                         (double)PANDA_JOINT_LIMITS[i].q_max);
    }
    const kin_cfg_t kc = kin_cfg_default();
    kin_frames_t f;
    assert_int_equal(kin_fk(&kc, q, &f), FW_OK);
    fw_tf_t T = fw_tf_identity();
    T.p = fw_v3(FW_R(0.0), FW_R(0.0), FW_R(0.75));
    assert_int_equal(safety_proxies_pose(&pc, &T, &f, rob), FW_OK);
}

/* A standing person within reach of the arm, arms moved at random. */
static void random_person(test_rng_t *r, safety_capsule_t hum[SAFETY_NUM_HUMAN_CAPSULES])
{
    safety_human_cfg_t hc;
    safety_human_cfg_default(&hc);
    hc.keepout = test_rng_below(r, 2u) != 0u;
    fw_vec3_t p[SAFETY_NUM_SKEL_JOINTS];
    person_W((fw_real)test_rng_uniform(r, -1.0, 1.0), (fw_real)test_rng_uniform(r, -1.0, 1.0), p);
    const uint32_t moved[] = {SAFETY_J_LE, SAFETY_J_LW, SAFETY_J_RE, SAFETY_J_RW, SAFETY_J_HEAD};
    for (uint32_t i = 0; i < 5u; i++) {
        p[moved[i]] = fw_v3_add(p[moved[i]], rv(r, -0.3, 0.3));
    }
    safety_human_capsules(&hc, p, hum);
}

static void random_scene(test_rng_t *r, safety_robot_caps_t *rob, safety_capsule_t hum[SAFETY_NUM_HUMAN_CAPSULES])
{
    rob->n = 1u + test_rng_below(r, SAFETY_MAX_PROXIES);
    for (uint32_t k = 0; k < SAFETY_MAX_PROXIES; k++) {
        rob->cap[k].a = rv(r, -1.0, 1.0);
        rob->cap[k].b = test_rng_below(r, 4u) ? rv(r, -1.0, 1.0) : rob->cap[k].a;
        rob->cap[k].radius = (fw_real)test_rng_uniform(r, 0.01, 0.15);
        rob->cap[k].active = (k < rob->n) && (test_rng_below(r, 8u) != 0u);
        rob->group[k] = (uint8_t)test_rng_below(r, SAFETY_NUM_GROUPS);
        rob->link[k] = (uint8_t)test_rng_below(r, 8u);
    }
    for (uint32_t c = 0; c < SAFETY_NUM_HUMAN_CAPSULES; c++) {
        hum[c].a = rv(r, -1.0, 1.0);
        hum[c].b = test_rng_below(r, 3u) ? rv(r, -1.0, 1.0) : hum[c].a;
        hum[c].radius = (fw_real)test_rng_uniform(r, 0.03, 0.2);
        hum[c].active = test_rng_below(r, 5u) != 0u;
    }
}

/* The adversarial set of issue 15: every proxy within 5 cm of a human volume, all nine human
 * volumes active (keep-out included: 14 x 9 = 126 pairs). Each human volume c has its start
 * next to proxy c and, for the five limb/torso capsules, its end next to proxy c + 9 (the head
 * and hand spheres and the keep-out sit at proxy c alone), offset from a random point of the
 * proxy's axis by r_k + r_c + gap, gap in [-0.02, 0.05] m (slight overlap included). */
static void adversarial_person(test_rng_t *r, const safety_robot_caps_t *rob,
                               safety_capsule_t hum[SAFETY_NUM_HUMAN_CAPSULES])
{
    static const fw_real radius[SAFETY_NUM_HUMAN_CAPSULES] = {
        FW_R(0.06), FW_R(0.05), FW_R(0.06), FW_R(0.05), FW_R(0.17), FW_R(0.12), FW_R(0.12), FW_R(0.12), FW_R(0.2)};
    for (uint32_t c = 0; c < SAFETY_NUM_HUMAN_CAPSULES; c++) {
        const uint32_t k0 = c;
        const uint32_t k1 = (c < 5u) ? (c + 9u) : c;
        fw_vec3_t end[2];
        const uint32_t ks[2] = {k0, k1};
        for (uint32_t e = 0; e < 2u; e++) {
            const safety_capsule_t *pk = &rob->cap[ks[e]];
            const fw_real u = (fw_real)test_rng_uniform(r, 0.0, 1.0);
            const fw_vec3_t x = fw_v3_axpy(pk->a, u, fw_v3_sub(pk->b, pk->a));
            fw_vec3_t dir = fw_v3_normalize(fw_v3_cross(fw_v3_sub(pk->b, pk->a), rv(r, -1.0, 1.0)), FW_R(1e-9));
            if (!(fw_v3_dot(dir, dir) > FW_R(0.5))) {
                dir = fw_v3(FW_R(1.0), FW_R(0.0), FW_R(0.0));
            }
            const fw_real off = pk->radius + radius[c] + (fw_real)test_rng_uniform(r, -0.02, 0.05);
            end[e] = fw_v3_axpy(x, off, dir);
        }
        hum[c].a = end[0];
        hum[c].b = ((c >= 5u) && (c < 8u)) ? end[0] : end[1]; /* head and hands: spheres */
        hum[c].radius = radius[c];
        hum[c].active = true;
    }
}

static void report(const char *what, const worst_t *w, int n)
{
    printf("    %s: %d configurations, %u pairs; largest differences: d %.3g m, witnesses %.3g m, "
           "normal %.3g, smooth minima %.3g m, per-capsule minima %.3g m; float ties %u\n",
           what, n, w->pairs, w->d, w->w, w->n, w->smooth, w->cap, w->ties);
}

static void test_random_configurations_match_the_previous_query(void **state)
{
    (void)state;
    test_rng_t rng;
    test_rng_seed(&rng, 1515u);
    worst_t w[3];
    memset(w, 0, sizeof w);
    int count[3] = {0, 0, 0};
    safety_dist_cfg_t cfg;
    safety_dist_cfg_default(&cfg);
    for (int it = 0; it < N_CONFIGS; it++) {
        safety_robot_caps_t rob;
        safety_capsule_t hum[SAFETY_NUM_HUMAN_CAPSULES];
        const int kind = it % 3;
        cfg.rho_r = (test_rng_below(&rng, 4u) == 0u) ? (fw_real)test_rng_uniform(&rng, 0.0, 0.05) : FW_R(0.0);
        cfg.tau = (test_rng_below(&rng, 4u) == 0u) ? (fw_real)test_rng_uniform(&rng, 0.001, 0.1) : FW_R(0.01);
        if (kind == 0) {
            posed_robot(&rng, &rob);
            random_person(&rng, hum);
        } else if (kind == 1) {
            random_scene(&rng, &rob, hum);
        } else {
            posed_robot(&rng, &rob);
            adversarial_person(&rng, &rob, hum);
        }
        compare(it, &cfg, &rob, hum, &w[kind]);
        count[kind]++;
    }
    report("random postures, person around the arm", &w[0], count[0]);
    report("random capsule sets", &w[1], count[1]);
    report("adversarial (every proxy within 5 cm)", &w[2], count[2]);
}

/* The adversarial generator does what it claims: every proxy has a human volume within 5 cm. */
static void test_the_adversarial_set_puts_every_proxy_within_5_cm(void **state)
{
    (void)state;
    test_rng_t rng;
    test_rng_seed(&rng, 77u);
    for (int it = 0; it < 2000; it++) {
        safety_robot_caps_t rob;
        safety_capsule_t hum[SAFETY_NUM_HUMAN_CAPSULES];
        posed_robot(&rng, &rob);
        adversarial_person(&rng, &rob, hum);
        for (uint32_t k = 0; k < rob.n; k++) {
            double best = 1e9;
            for (uint32_t c = 0; c < SAFETY_NUM_HUMAN_CAPSULES; c++) {
                safety_dist_t d;
                if (!hum[c].active) {
                    continue;
                }
                assert_int_equal(safety_dist_capsule_capsule(rob.cap[k].a, rob.cap[k].b, rob.cap[k].radius,
                                                             hum[c].a, hum[c].b, hum[c].radius, &d), FW_OK);
                best = fmin(best, (double)d.d);
            }
            if (!(best <= 0.05 + TOL(1e-12, 1e-5))) {
                fail_msg("config %d: proxy %u is %.4f m from the nearest human volume", it, k, best);
            }
        }
    }
}

/* S1-S5 closed loop: the query of every tick's geometry equals the reference. */
static void test_committed_scenarios_match_the_previous_query(void **state)
{
    (void)state;
    worst_t w;
    memset(&w, 0, sizeof w);
    int n = 0;
    static fw_ctrl_cfg_t cfg;
    static fw_ctrl_t ctrl;
    static fw_ctrl_out_t out;
    for (uint32_t sc = 1u; sc <= 5u; sc++) {
        assert_int_equal(fw_ctrl_cfg_default(&cfg, sc, FW_R(0.001)), FW_OK);
        sim_human_cfg_t person;
        sim_human_cfg_default(&person);
        cfg.safety.human.T_W_S = person.T_W_S;
        assert_int_equal(fw_ctrl_init(&ctrl, &cfg, NULL), FW_OK);
        sim_plant_cfg_t pcfg;
        pcfg.dt = cfg.dt;
        pcfg.tau = FW_R(0.0);
        sim_plant_t plant;
        const fw_real q0[PANDA_NUM_JOINTS] = {FW_R(0.0), FW_R(-0.785398163), FW_R(0.0), FW_R(-2.35619449),
                                              FW_R(0.0), FW_R(1.57079633), FW_R(0.785398163)};
        sim_plant_init(&plant, q0);
        uint32_t seq = UINT32_MAX;
        for (uint32_t k = 0u; k < 12000u; k++) {
            safety_skeleton_t frame;
            fw_ctrl_in_t in;
            sim_loop_input(&plant, &person, &seq, k, cfg.dt, &frame, &in);
            (void)fw_ctrl_tick(&ctrl, &cfg, &in, &out);
            (void)sim_plant_step(&plant, &pcfg, out.q_cmd, out.dq_cmd);
            compare((int)(sc * 100000u + k), &cfg.safety.dist, &ctrl.safety.robot, ctrl.safety.human.cap, &w);
            n++;
        }
    }
    report("S1-S5 closed loop, every tick", &w, n);
    assert_true(w.pairs > 0u); /* the person is in the cell in some of them */
}

/* The cut-off: terms more than K = 32 tau above the running minimum are dropped; the bound
 * tau N e^-32 holds on sets with every other term just beyond and just inside the cut-off. */
static void test_the_smooth_minimum_cutoff_stays_within_its_bound(void **state)
{
    (void)state;
    test_rng_t rng;
    test_rng_seed(&rng, 32u);
    const fw_real tau = FW_R(0.01);
    double worst = 0.0, bound_used = 0.0;
    for (int it = 0; it < 2000; it++) {
        safety_robot_caps_t rob;
        safety_capsule_t hum[SAFETY_NUM_HUMAN_CAPSULES];
        /* 24 spheres on a line, one human sphere: d_k = base + z_k tau exactly controllable */
        rob.n = SAFETY_MAX_PROXIES;
        const double base = test_rng_uniform(&rng, 0.0, 0.5);
        for (uint32_t k = 0; k < SAFETY_MAX_PROXIES; k++) {
            const double z = (k == 0u) ? 0.0 : ((k % 2u) ? test_rng_uniform(&rng, 31.0, 33.0) : test_rng_uniform(&rng, 0.0, 40.0));
            const fw_vec3_t c = fw_v3((fw_real)(1.0 + base + z * (double)tau), FW_R(0.0), FW_R(0.0));
            rob.cap[k].a = c;
            rob.cap[k].b = c;
            rob.cap[k].radius = FW_R(0.5);
            rob.cap[k].active = true;
            rob.group[k] = (uint8_t)(k % SAFETY_NUM_GROUPS);
            rob.link[k] = 0u;
        }
        for (uint32_t c = 0; c < SAFETY_NUM_HUMAN_CAPSULES; c++) {
            hum[c].a = fw_v3(FW_R(0.0), FW_R(0.0), FW_R(0.0));
            hum[c].b = hum[c].a;
            hum[c].radius = FW_R(0.5);
            hum[c].active = (c == 0u);
        }
        safety_dist_cfg_t cfg;
        safety_dist_cfg_default(&cfg);
        cfg.tau = tau;
        safety_dist_out_t o;
        assert_int_equal(safety_dist_query(&cfg, &rob, hum, &o), FW_OK);
        fw_real x[SAFETY_MAX_PROXIES];
        for (uint32_t k = 0; k < SAFETY_MAX_PROXIES; k++) {
            x[k] = fw_v3_norm(rob.cap[k].a) - FW_R(1.0);
        }
        fw_real full;
        assert_int_equal(safety_smooth_min(x, SAFETY_MAX_PROXIES, tau, &full), FW_OK);
        const double bound = (double)tau * (double)SAFETY_MAX_PROXIES * exp(-32.0) + TOL(1e-15, 2e-6);
        bound_used = bound;
        const double diff = fabs((double)o.d_smooth - (double)full);
        worst = fmax(worst, diff);
        if (!(diff <= bound)) {
            fail_msg("set %d: smooth minimum %.17g, full sum %.17g: |diff| %.3g > bound %.3g", it,
                     (double)o.d_smooth, (double)full, diff, bound);
        }
    }
    printf("    cut-off: largest |smin - full sum| %.3g m (bound %.3g m)\n", worst, bound_used);
}

/* The public per-pair kernel equals the previous five-candidate routine's distance, and refuses
 * bad input like it (NaN: FW_ERR_NANINF, negative radius: FW_ERR_ARG, d = 0). */
static void test_the_lane_kernel_matches_the_pair_routine(void **state)
{
    (void)state;
    test_rng_t rng;
    test_rng_seed(&rng, 99u);
    double worst = 0.0;
    for (int it = 0; it < 100000; it++) {
        safety_robot_caps_t rob;
        safety_capsule_t hum[SAFETY_NUM_HUMAN_CAPSULES];
        random_scene(&rng, &rob, hum);
        const fw_real pad = (it % 2) ? FW_R(0.02) : FW_R(0.0);
        fw_real d[SAFETY_NUM_HUMAN_CAPSULES];
        assert_int_equal(safety_dist_capsule_lanes(&rob.cap[0], pad, hum, d), FW_OK);
        for (uint32_t c = 0; c < SAFETY_NUM_HUMAN_CAPSULES; c++) {
            if (!hum[c].active) {
                assert_true(d[c] == FW_R(0.0));
                continue;
            }
            safety_dist_t r;
            assert_int_equal(ref_dist_capsule_capsule(rob.cap[0].a, rob.cap[0].b, rob.cap[0].radius + pad, hum[c].a,
                                                      hum[c].b, hum[c].radius, &r), FW_OK);
            const double diff = fabs((double)d[c] - (double)r.d);
            worst = fmax(worst, diff);
            if (!(diff <= TOL_EQ)) {
                fail_msg("scene %d capsule %u: lanes %.17g, reference %.17g", it, c, (double)d[c], (double)r.d);
            }
        }
    }
    printf("    lane kernel vs the five-candidate routine: largest |diff| %.3g m\n", worst);
    safety_capsule_t one = {fw_v3(FW_R(0.0), FW_R(0.0), FW_R(0.0)), fw_v3(FW_R(0.1), FW_R(0.0), FW_R(0.0)), FW_R(0.1), true};
    safety_capsule_t hum[SAFETY_NUM_HUMAN_CAPSULES];
    for (uint32_t c = 0; c < SAFETY_NUM_HUMAN_CAPSULES; c++) {
        hum[c] = one;
        hum[c].a.v[2] = FW_R(1.0);
        hum[c].b.v[2] = FW_R(1.0);
    }
    fw_real d[SAFETY_NUM_HUMAN_CAPSULES];
    hum[4].b.v[1] = (fw_real)NAN;
    assert_int_equal(safety_dist_capsule_lanes(&one, FW_R(0.0), hum, d), FW_ERR_NANINF);
    assert_true(d[0] == FW_R(0.0) && d[8] == FW_R(0.0));
    hum[4].b.v[1] = FW_R(0.0);
    hum[4].radius = FW_R(-0.1);
    assert_int_equal(safety_dist_capsule_lanes(&one, FW_R(0.0), hum, d), FW_ERR_ARG);
    hum[4].radius = FW_R(0.1);
    assert_int_equal(safety_dist_capsule_lanes(&one, FW_R(0.0), hum, d), FW_OK);
    assert_close(d[0], 1.0 - 0.2, TOL(1e-15, 1e-6));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_random_configurations_match_the_previous_query),
        cmocka_unit_test(test_the_adversarial_set_puts_every_proxy_within_5_cm),
        cmocka_unit_test(test_committed_scenarios_match_the_previous_query),
        cmocka_unit_test(test_the_smooth_minimum_cutoff_stays_within_its_bound),
        cmocka_unit_test(test_the_lane_kernel_matches_the_pair_routine),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
