/* tests/safety/test_query.c - the robot-human query (§4.2): global, per-group and per-capsule
 * minima and witnesses agree with a pair-by-pair scan, the smooth minima with the array form,
 * the padding rho_r, and - with the default proxies - the reported distance is never larger
 * than the distance to the Panda's true envelope less the stated margin (conservative).
 * Bounds: 1e-12 m (double) / 1e-5 m (float). */
#include "test_support.h"

#include "panda_geometry.h"
#include "safety.h"

#define TOL_Q TOL(1e-12, 1e-5)

static fw_vec3_t rv(test_rng_t *r, double lo, double hi)
{
    return fw_v3((fw_real)test_rng_uniform(r, lo, hi), (fw_real)test_rng_uniform(r, lo, hi),
                 (fw_real)test_rng_uniform(r, lo, hi));
}

static void random_scene(test_rng_t *r, safety_robot_caps_t *rob, safety_capsule_t hum[SAFETY_NUM_HUMAN_CAPSULES])
{
    rob->n = 1u + test_rng_below(r, SAFETY_MAX_PROXIES);
    for (uint32_t k = 0; k < SAFETY_MAX_PROXIES; k++) {
        rob->cap[k].a = rv(r, -1.0, 1.0);
        rob->cap[k].b = test_rng_below(r, 4u) ? rv(r, -1.0, 1.0) : rob->cap[k].a;
        rob->cap[k].radius = (fw_real)test_rng_uniform(r, 0.01, 0.15);
        rob->cap[k].active = (k < rob->n);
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

static void test_minima_and_witnesses_agree_with_a_pair_by_pair_scan(void **state)
{
    (void)state;
    test_rng_t rng;
    test_rng_seed(&rng, 31u);
    safety_dist_cfg_t cfg;
    safety_dist_cfg_default(&cfg);
    for (int it = 0; it < 3000; it++) {
        safety_robot_caps_t rob;
        safety_capsule_t hum[SAFETY_NUM_HUMAN_CAPSULES];
        random_scene(&rng, &rob, hum);
        cfg.rho_r = (it % 3 == 0) ? FW_R(0.02) : FW_R(0.0);
        safety_dist_out_t o;
        assert_int_equal(safety_dist_query(&cfg, &rob, hum, &o), FW_OK);
        fw_real all[SAFETY_MAX_PROXIES * SAFETY_NUM_HUMAN_CAPSULES];
        fw_real grp[SAFETY_NUM_GROUPS][SAFETY_MAX_PROXIES * SAFETY_NUM_HUMAN_CAPSULES];
        uint32_t n = 0u, ng[SAFETY_NUM_GROUPS] = {0u, 0u, 0u};
        double dmin = 1e9, dg[SAFETY_NUM_GROUPS] = {1e9, 1e9, 1e9}, dc[SAFETY_NUM_HUMAN_CAPSULES];
        for (uint32_t c = 0; c < SAFETY_NUM_HUMAN_CAPSULES; c++) {
            dc[c] = (double)SAFETY_D_FAR;
        }
        for (uint32_t k = 0; k < rob.n; k++) {
            for (uint32_t c = 0; c < SAFETY_NUM_HUMAN_CAPSULES; c++) {
                if (!hum[c].active) {
                    continue;
                }
                safety_dist_t p;
                assert_int_equal(safety_dist_capsule_capsule(rob.cap[k].a, rob.cap[k].b,
                                                             rob.cap[k].radius + cfg.rho_r, hum[c].a,
                                                             hum[c].b, hum[c].radius, &p), FW_OK);
                all[n++] = p.d;
                grp[rob.group[k]][ng[rob.group[k]]++] = p.d;
                dmin = fmin(dmin, (double)p.d);
                dg[rob.group[k]] = fmin(dg[rob.group[k]], (double)p.d);
                dc[c] = fmin(dc[c], (double)p.d);
            }
        }
        assert_int_equal(o.pairs, n);
        if (n == 0u) {
            assert_false(o.min.valid);
            assert_true(o.min.d == SAFETY_D_FAR && o.d_smooth == SAFETY_D_FAR);
            continue;
        }
        assert_true(o.min.valid);
        assert_close(o.min.d, dmin, TOL_Q);
        /* witnesses: robot witness on the named proxy's (padded) surface, human on the capsule's;
         * w_rob - w_hum = d n with n pointing from the person to the robot */
        const safety_capsule_t *rk = &rob.cap[o.min.proxy];
        const safety_capsule_t *hc = &hum[o.min.capsule];
        assert_int_equal(o.min.link, rob.link[o.min.proxy]);
        const fw_vec3_t gap = fw_v3_sub(o.min.w_rob_W, o.min.w_hum_W);
        assert_le(fw_v3_norm(fw_v3_axpy(gap, -o.min.d, o.min.n_W)), TOL_Q);
        safety_dist_t chk;
        assert_int_equal(safety_dist_point_capsule(o.min.w_rob_W, rk->a, rk->b, rk->radius + cfg.rho_r, &chk), FW_OK);
        if (o.min.d > FW_R(1e-3)) {
            assert_close(chk.d, 0.0, TOL(1e-9, 1e-4));
            assert_int_equal(safety_dist_point_capsule(o.min.w_hum_W, hc->a, hc->b, hc->radius, &chk), FW_OK);
            assert_close(chk.d, 0.0, TOL(1e-9, 1e-4));
        }
        fw_real s;
        assert_int_equal(safety_smooth_min(all, n, cfg.tau, &s), FW_OK);
        assert_close(o.d_smooth, s, TOL(1e-12, 1e-5));
        assert_le(o.d_smooth, o.min.d);
        for (uint32_t g = 0; g < SAFETY_NUM_GROUPS; g++) {
            assert_int_equal(o.group[g].valid, ng[g] > 0u);
            if (ng[g] > 0u) {
                assert_close(o.group[g].d, dg[g], TOL_Q);
                assert_int_equal(safety_smooth_min(grp[g], ng[g], cfg.tau, &s), FW_OK);
                assert_close(o.d_group_smooth[g], s, TOL(1e-12, 1e-5));
                assert_true(o.group[g].d >= o.min.d);
            }
        }
        for (uint32_t c = 0; c < SAFETY_NUM_HUMAN_CAPSULES; c++) {
            assert_close(o.d_capsule[c], dc[c], TOL_Q);
        }
    }
}

static void test_proxy_distance_is_never_above_the_true_envelope_distance(void **state)
{
    (void)state;
    test_rng_t rng;
    test_rng_seed(&rng, 64u);
    safety_dist_cfg_t cfg;
    safety_dist_cfg_default(&cfg);
    safety_proxy_cfg_t pc;
    safety_proxy_cfg_default(&pc);
    fw_tf_t T = fw_tf_identity();
    T.p = fw_v3(FW_R(0.0), FW_R(0.0), FW_R(0.75));
    double worst_slack = 1e9;
    for (int it = 0; it < 2000; it++) {
        fw_real q[PANDA_NUM_JOINTS];
        for (uint32_t i = 0; i < PANDA_NUM_JOINTS; i++) {
            q[i] = (fw_real)test_rng_uniform(&rng, (double)PANDA_JOINT_LIMITS[i].q_min,
                                             (double)PANDA_JOINT_LIMITS[i].q_max);
        }
        const kin_cfg_t kc = kin_cfg_default();
        kin_frames_t f;
        assert_int_equal(kin_fk(&kc, q, &f), FW_OK);
        safety_robot_caps_t rob;
        assert_int_equal(safety_proxies_pose(&pc, &T, &f, &rob), FW_OK);
        /* one human limb somewhere around the robot */
        safety_capsule_t hum[SAFETY_NUM_HUMAN_CAPSULES];
        for (uint32_t c = 0; c < SAFETY_NUM_HUMAN_CAPSULES; c++) {
            hum[c].active = false;
        }
        hum[0].a = fw_v3_add(T.p, rv(&rng, -0.9, 0.9));
        hum[0].a.v[2] = fw_max(hum[0].a.v[2], FW_R(0.8));
        hum[0].b = fw_v3_add(hum[0].a, rv(&rng, -0.3, 0.3));
        hum[0].radius = FW_R(0.05);
        hum[0].active = true;
        safety_dist_out_t o;
        assert_int_equal(safety_dist_query(&cfg, &rob, hum, &o), FW_OK);
        double d_env = 1e9;
        for (uint32_t e = 0; e < PANDA_NUM_LINK_CAPSULES; e++) {
            const panda_capsule_t *ce = &PANDA_LINK_CAPSULES[e];
            const fw_tf_t TL = (ce->link == 0u) ? T : fw_tf_mul(&T, &f.T_B_L[ce->link - 1u]);
            safety_dist_t p;
            assert_int_equal(safety_dist_capsule_capsule(fw_tf_apply(&TL, ce->a_L), fw_tf_apply(&TL, ce->b_L),
                                                         ce->radius, hum[0].a, hum[0].b, hum[0].radius, &p), FW_OK);
            d_env = fmin(d_env, (double)p.d);
        }
        if (o.min.d > FW_R(0.0)) {
            /* the proxies contain the envelope grown by the margin */
            const double slack = d_env - (double)SAFETY_PROXY_ENVELOPE_MARGIN_M - (double)o.min.d;
            worst_slack = fmin(worst_slack, slack);
            if (!(slack >= -TOL_Q)) {
                fail_msg("config %d: proxy distance %.6f > envelope distance %.6f - margin", it,
                         (double)o.min.d, d_env);
            }
        } else {
            assert_true((double)o.min.d <= d_env);
        }
    }
    printf("    smallest (envelope distance - margin - proxy distance): %.4g m\n", worst_slack);
}

static void test_no_person_means_no_pair_and_the_far_distance(void **state)
{
    (void)state;
    test_rng_t rng;
    test_rng_seed(&rng, 5u);
    safety_robot_caps_t rob;
    safety_capsule_t hum[SAFETY_NUM_HUMAN_CAPSULES];
    random_scene(&rng, &rob, hum);
    for (uint32_t c = 0; c < SAFETY_NUM_HUMAN_CAPSULES; c++) {
        hum[c].active = false;
    }
    safety_dist_cfg_t cfg;
    safety_dist_cfg_default(&cfg);
    safety_dist_out_t o;
    assert_int_equal(safety_dist_query(&cfg, &rob, hum, &o), FW_OK);
    assert_false(o.min.valid);
    assert_true(o.min.d == SAFETY_D_FAR);
    assert_int_equal(o.pairs, 0u);
}

static void test_bad_geometry_or_config_gives_contact_and_an_error(void **state)
{
    (void)state;
    test_rng_t rng;
    test_rng_seed(&rng, 6u);
    safety_robot_caps_t rob;
    safety_capsule_t hum[SAFETY_NUM_HUMAN_CAPSULES];
    random_scene(&rng, &rob, hum);
    hum[0].active = true;
    safety_dist_cfg_t cfg;
    safety_dist_cfg_default(&cfg);
    safety_dist_out_t o;
    safety_capsule_t h2[SAFETY_NUM_HUMAN_CAPSULES];
    for (uint32_t c = 0; c < SAFETY_NUM_HUMAN_CAPSULES; c++) {
        h2[c] = hum[c];
    }
    h2[0].b.v[1] = (fw_real)NAN;
    assert_int_equal(safety_dist_query(&cfg, &rob, h2, &o), FW_ERR_NANINF);
    assert_true(o.min.d == FW_R(0.0) && !o.min.valid);
    safety_dist_cfg_t bad = cfg;
    bad.rho_r = FW_R(-0.01);
    assert_int_equal(safety_dist_query(&bad, &rob, hum, &o), FW_ERR_ARG);
    assert_true(o.min.d == FW_R(0.0));
    bad = cfg;
    bad.tau = FW_R(0.0);
    assert_int_equal(safety_dist_query(&bad, &rob, hum, &o), FW_ERR_ARG);
    rob.group[0] = 9u;
    assert_int_equal(safety_dist_query(&cfg, &rob, hum, &o), FW_ERR_ARG);
    assert_true(o.min.d == FW_R(0.0));
}

/* Huge but finite coordinates overflow inside the distance formulas: the query must notice the
 * non-finite result and report contact (every distance 0) with an error, never a far distance. */
static void test_overflowing_coordinates_give_contact_and_an_error(void **state)
{
    (void)state;
    test_rng_t rng;
    test_rng_seed(&rng, 7u);
    safety_robot_caps_t rob;
    safety_capsule_t hum[SAFETY_NUM_HUMAN_CAPSULES];
    random_scene(&rng, &rob, hum);
    const fw_real huge = FW_REAL_MAX / FW_R(4.0);
    for (uint32_t c = 0; c < SAFETY_NUM_HUMAN_CAPSULES; c++) {
        hum[c].active = true;
        hum[c].a = fw_v3(huge, -huge, huge);
        hum[c].b = fw_v3(-huge, huge, -huge);
    }
    safety_dist_cfg_t cfg;
    safety_dist_cfg_default(&cfg);
    safety_dist_out_t o;
    assert_int_equal(safety_dist_query(&cfg, &rob, hum, &o), FW_ERR_NANINF);
    assert_true(o.min.d == FW_R(0.0) && !o.min.valid);
    assert_true(o.d_smooth == FW_R(0.0));
    for (uint32_t g = 0; g < SAFETY_NUM_GROUPS; g++) {
        assert_true(o.group[g].d == FW_R(0.0));
    }
    fw_real d[SAFETY_NUM_HUMAN_CAPSULES];
    assert_int_equal(safety_dist_capsule_lanes(&rob.cap[0], FW_R(0.0), hum, d), FW_ERR_NANINF);
    for (uint32_t c = 0; c < SAFETY_NUM_HUMAN_CAPSULES; c++) {
        assert_true(d[c] == FW_R(0.0));
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_minima_and_witnesses_agree_with_a_pair_by_pair_scan),
        cmocka_unit_test(test_proxy_distance_is_never_above_the_true_envelope_distance),
        cmocka_unit_test(test_no_person_means_no_pair_and_the_far_distance),
        cmocka_unit_test(test_bad_geometry_or_config_gives_contact_and_an_error),
        cmocka_unit_test(test_overflowing_coordinates_give_contact_and_an_error),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
