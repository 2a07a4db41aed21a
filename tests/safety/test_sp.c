/* tests/safety/test_sp.c - ISO/TS 15066 protective separation distance
 *   S_p = v_h (T_r + T_s) + v_r T_r + S_s + C + Z_d + Z_r,  T_s = T_s0 + v_r / a_stop,
 *   S_s = v_r^2 / (2 a_stop), r_eff = max(r_stop, S_p)
 * on examples worked by hand, the robot speed toward the person from the point Jacobian
 * (against central differences of FK), the maximum over witnesses, and bad input.
 * Bounds: 1e-12 m (double) / 2e-6 m (float) on S_p; 1e-6 m/s (double) / 1e-3 m/s (float) on
 * v_r against the finite differences (h = 1e-6 / 1e-3 rad). */
#include "test_support.h"

#include <string.h>

#include "safety.h"

#define TOL_S TOL(1e-12, 2e-6)

static void test_defaults_at_rest_give_v_h_t_r_below_r_stop(void **state)
{
    (void)state;
    safety_sp_cfg_t c;
    safety_sp_cfg_default(&c);
    safety_sp_out_t o;
    assert_int_equal(safety_sp_eval(&c, FW_R(0.0), &o), FW_OK);
    /* v_h T_r = 1.6 m/s * 0.12 s = 0.192 m; T_s = 0, S_s = 0, C = Z_d = Z_r = 0 */
    assert_close(o.S_p, 0.192, TOL_S);
    assert_close(o.T_s, 0.0, TOL_S);
    assert_close(o.r_eff, 0.25, TOL_S); /* r_stop dominates */
}

/* verifies: REQ-SP-001 */
static void test_defaults_at_half_a_metre_per_second_worked_by_hand(void **state)
{
    (void)state;
    safety_sp_cfg_t c;
    safety_sp_cfg_default(&c);
    safety_sp_out_t o;
    assert_int_equal(safety_sp_eval(&c, FW_R(0.5), &o), FW_OK);
    /* T_s = 0.5 / 1.2 = 0.416667 s
     * v_h (T_r + T_s) = 1.6 * (0.12 + 0.416667) = 0.858667 m
     * v_r T_r = 0.5 * 0.12 = 0.06 m
     * S_s = 0.5^2 / (2 * 1.2) = 0.104167 m
     * S_p = 0.858667 + 0.06 + 0.104167 = 1.022833 m = r_eff */
    assert_close(o.T_s, 0.5 / 1.2, TOL_S);
    assert_close(o.S_s, 0.25 / 2.4, TOL_S);
    assert_close(o.S_p, 1.6 * (0.12 + 0.5 / 1.2) + 0.06 + 0.25 / 2.4, TOL_S);
    assert_close(o.S_p, 1.0228333333333333, 1e-6);
    assert_close(o.r_eff, o.S_p, 0.0);
}

/* verifies: REQ-SP-001 */
static void test_every_term_counts_worked_by_hand(void **state)
{
    (void)state;
    safety_sp_cfg_t c = {FW_R(1.6), FW_R(0.1), FW_R(0.05), FW_R(2.0), FW_R(0.1), FW_R(0.05),
                         FW_R(0.02), FW_R(0.25)};
    safety_sp_out_t o;
    assert_int_equal(safety_sp_eval(&c, FW_R(1.0), &o), FW_OK);
    /* T_s = 0.05 + 1.0 / 2.0 = 0.55 s; v_h (T_r + T_s) = 1.6 * 0.65 = 1.04 m;
     * v_r T_r = 0.1 m; S_s = 1 / 4 = 0.25 m; C + Z_d + Z_r = 0.17 m  ->  S_p = 1.56 m */
    assert_close(o.T_s, 0.55, TOL_S);
    assert_close(o.S_s, 0.25, TOL_S);
    assert_close(o.S_p, 1.56, TOL_S);
    /* v_h = 0 and v_r = 0: only the constant terms remain, 0.17 m < r_stop */
    c.v_h = FW_R(0.0);
    assert_int_equal(safety_sp_eval(&c, FW_R(0.0), &o), FW_OK);
    assert_close(o.S_p, 0.17, TOL_S);
    assert_close(o.r_eff, 0.25, TOL_S);
}

static void test_s_p_takes_over_from_r_stop_near_0_04_metres_per_second(void **state)
{
    (void)state;
    safety_sp_cfg_t c;
    safety_sp_cfg_default(&c);
    safety_sp_out_t o;
    /* 0.192 + 1.45333 v + 0.41667 v^2 = 0.25  ->  v = 0.0395 m/s */
    assert_int_equal(safety_sp_eval(&c, FW_R(0.039), &o), FW_OK);
    assert_true(o.S_p < FW_R(0.25));
    assert_int_equal(safety_sp_eval(&c, FW_R(0.040), &o), FW_OK);
    assert_true(o.S_p > FW_R(0.25));
    assert_close(o.r_eff, o.S_p, 0.0);
    /* and S_p grows monotonically with v_r */
    fw_real prev = FW_R(0.0);
    for (int i = 0; i <= 100; i++) {
        assert_int_equal(safety_sp_eval(&c, FW_R(0.02) * (fw_real)i, &o), FW_OK);
        assert_true(o.S_p > prev);
        prev = o.S_p;
    }
}

static fw_vec3_t point_W(const fw_real q[PANDA_NUM_JOINTS], const fw_tf_t *T_W_B, uint32_t link,
                         fw_vec3_t p_L)
{
    const kin_cfg_t kc = kin_cfg_default();
    kin_frames_t f;
    (void)kin_fk(&kc, q, &f);
    const fw_tf_t T = fw_tf_mul(T_W_B, &f.T_B_L[link - 1u]);
    return fw_tf_apply(&T, p_L);
}

static void test_robot_speed_toward_the_person_matches_finite_differences(void **state)
{
    (void)state;
    test_rng_t rng;
    test_rng_seed(&rng, 515u);
    fw_tf_t T_W_B = fw_tf_identity();
    T_W_B.R = fw_m3_rot_z(FW_R(0.7));
    T_W_B.p = fw_v3(FW_R(0.2), FW_R(0.1), FW_R(0.75));
    const fw_real h = TOL(FW_R(1e-6), FW_R(1e-3));
    double worst = 0.0;
    for (int it = 0; it < 500; it++) {
        fw_real q[PANDA_NUM_JOINTS], dq[PANDA_NUM_JOINTS], qp[PANDA_NUM_JOINTS], qm[PANDA_NUM_JOINTS];
        for (uint32_t i = 0; i < PANDA_NUM_JOINTS; i++) {
            q[i] = (fw_real)test_rng_uniform(&rng, (double)PANDA_JOINT_LIMITS[i].q_min,
                                             (double)PANDA_JOINT_LIMITS[i].q_max);
            dq[i] = (fw_real)test_rng_uniform(&rng, -1.0, 1.0);
        }
        const uint32_t link = 1u + test_rng_below(&rng, PANDA_NUM_JOINTS);
        const fw_vec3_t p_L = fw_v3((fw_real)test_rng_uniform(&rng, -0.1, 0.1),
                                    (fw_real)test_rng_uniform(&rng, -0.1, 0.1),
                                    (fw_real)test_rng_uniform(&rng, -0.1, 0.1));
        safety_pair_t pair = {0};
        pair.valid = true;
        pair.link = (uint8_t)link;
        pair.w_rob_W = point_W(q, &T_W_B, link, p_L);
        pair.n_W = fw_v3_normalize(fw_v3((fw_real)test_rng_normal(&rng), (fw_real)test_rng_normal(&rng),
                                         (fw_real)test_rng_normal(&rng)), FW_R(1e-9));
        const kin_cfg_t kc = kin_cfg_default();
        kin_frames_t f;
        assert_int_equal(kin_fk(&kc, q, &f), FW_OK);
        fw_real v_r = FW_R(-1.0);
        assert_int_equal(safety_sp_pair_speed(&f, &T_W_B, dq, &pair, &v_r), FW_OK);
        /* reference: velocity of the same body point by central differences along dq */
        for (uint32_t i = 0; i < PANDA_NUM_JOINTS; i++) {
            qp[i] = q[i] + h * dq[i];
            qm[i] = q[i] - h * dq[i];
        }
        const fw_vec3_t v = fw_v3_scale(fw_v3_sub(point_W(qp, &T_W_B, link, p_L),
                                                  point_W(qm, &T_W_B, link, p_L)), FW_R(0.5) / h);
        const double ref = fmax(0.0, -(double)fw_v3_dot(pair.n_W, v));
        worst = fmax(worst, fabs((double)v_r - ref));
        assert_close(v_r, ref, TOL(1e-6, 1e-3));
        assert_true(v_r >= FW_R(0.0));
    }
    printf("    worst |v_r - finite difference| = %.3g m/s\n", worst);
}

static void test_the_fastest_witness_sets_s_p_and_static_or_missing_witnesses_do_not_move(void **state)
{
    (void)state;
    const fw_real q[PANDA_NUM_JOINTS] = {FW_R(0.0), FW_R(-0.3), FW_R(0.0), FW_R(-2.2),
                                         FW_R(0.0), FW_R(2.0), FW_R(0.785)};
    fw_real dq[PANDA_NUM_JOINTS] = {FW_R(0.5), FW_R(0.0), FW_R(0.0), FW_R(0.0),
                                    FW_R(0.0), FW_R(0.0), FW_R(0.0)};
    const kin_cfg_t kc = kin_cfg_default();
    kin_frames_t f;
    assert_int_equal(kin_fk(&kc, q, &f), FW_OK);
    const fw_tf_t T = fw_tf_identity();
    /* joint 1 at 0.5 rad/s: the flange (0.4737, 0, 0.5155) moves along +y at 0.5 * 0.4737 */
    safety_dist_out_t d;
    memset(&d, 0, sizeof d);
    d.min.valid = true;
    d.min.link = 1u;
    d.min.w_rob_W = fw_v3(FW_R(0.0), FW_R(0.0), FW_R(0.2)); /* on the axis: does not move */
    d.min.n_W = fw_v3(FW_R(0.0), FW_R(-1.0), FW_R(0.0));
    d.group[2] = d.min;
    d.group[2].link = 7u;
    d.group[2].w_rob_W = f.T_B_F.p;
    d.group[2].n_W = fw_v3(FW_R(0.0), FW_R(-1.0), FW_R(0.0)); /* person on +y: n points to -y */
    d.group[0] = d.min;
    d.group[0].link = 0u; /* a base witness never moves */
    d.group[0].w_rob_W = f.T_B_F.p;
    safety_sp_cfg_t c;
    safety_sp_cfg_default(&c);
    safety_sp_out_t o;
    assert_int_equal(safety_sp_compute(&c, &f, &T, dq, &d, &o), FW_OK);
    assert_close(o.v_r, 0.5 * (double)f.T_B_F.p.v[0], TOL(1e-12, 1e-6));
    /* moving away from that person: v_r = 0 */
    dq[0] = FW_R(-0.5);
    assert_int_equal(safety_sp_compute(&c, &f, &T, dq, &d, &o), FW_OK);
    assert_true(o.v_r == FW_R(0.0));
    d.group[2].valid = false;
    dq[0] = FW_R(0.5);
    assert_int_equal(safety_sp_compute(&c, &f, &T, dq, &d, &o), FW_OK);
    assert_true(o.v_r == FW_R(0.0));
}

/* verifies: REQ-SP-003 */
static void test_bad_input_gives_an_error_and_a_stop_everything_radius(void **state)
{
    (void)state;
    safety_sp_cfg_t c;
    safety_sp_cfg_default(&c);
    safety_sp_out_t o;
    assert_int_equal(safety_sp_eval(&c, (fw_real)NAN, &o), FW_ERR_NANINF);
    assert_true(o.r_eff == SAFETY_D_FAR);
    assert_int_equal(safety_sp_eval(&c, FW_R(-0.1), &o), FW_ERR_ARG);
    assert_true(o.r_eff == SAFETY_D_FAR);
    safety_sp_cfg_t bad = c;
    bad.a_stop = FW_R(0.0);
    assert_int_equal(safety_sp_eval(&bad, FW_R(0.1), &o), FW_ERR_ARG);
    assert_true(o.r_eff == SAFETY_D_FAR);
    bad = c;
    bad.Z_d = FW_R(-0.01);
    assert_int_equal(safety_sp_cfg_check(&bad), FW_ERR_ARG);
    bad = c;
    bad.T_r = (fw_real)INFINITY;
    assert_int_equal(safety_sp_cfg_check(&bad), FW_ERR_ARG);
    const fw_real q[PANDA_NUM_JOINTS] = {FW_R(0.0), FW_R(-0.3), FW_R(0.0), FW_R(-2.2),
                                         FW_R(0.0), FW_R(2.0), FW_R(0.785)};
    fw_real dq[PANDA_NUM_JOINTS] = {FW_R(0.0)};
    dq[3] = (fw_real)NAN;
    const kin_cfg_t kc = kin_cfg_default();
    kin_frames_t f;
    assert_int_equal(kin_fk(&kc, q, &f), FW_OK);
    safety_dist_out_t d;
    memset(&d, 0, sizeof d);
    const fw_tf_t T = fw_tf_identity();
    assert_int_equal(safety_sp_compute(&c, &f, &T, dq, &d, &o), FW_ERR_NANINF);
    assert_true(o.r_eff == SAFETY_D_FAR);
}

/* verifies: REQ-SP-003 */
static void test_an_overflowing_speed_or_an_unusable_witness_gives_an_error_and_no_speed(void **state)
{
    (void)state;
    safety_sp_cfg_t c;
    safety_sp_cfg_default(&c);
    safety_sp_out_t o;
    /* finite but so large that v_r^2 overflows: S_p is not finite, the radius is "stop now" */
    assert_int_equal(safety_sp_eval(&c, FW_REAL_MAX, &o), FW_ERR_NANINF);
    assert_true(o.r_eff == SAFETY_D_FAR);
    const fw_real q[PANDA_NUM_JOINTS] = {FW_R(0.0), FW_R(-0.3), FW_R(0.0), FW_R(-2.2),
                                         FW_R(0.0), FW_R(2.0), FW_R(0.785)};
    fw_real dq[PANDA_NUM_JOINTS] = {FW_R(0.0)};
    dq[0] = FW_R(0.5);
    const kin_cfg_t kc = kin_cfg_default();
    kin_frames_t f;
    assert_int_equal(kin_fk(&kc, q, &f), FW_OK);
    const fw_tf_t T = fw_tf_identity();
    safety_pair_t pair;
    memset(&pair, 0, sizeof pair);
    pair.valid = true;
    pair.link = 4u;
    pair.w_rob_W = fw_v3(FW_R(0.4), FW_R(0.1), FW_R(0.5));
    pair.n_W = fw_v3(FW_R(0.0), FW_R(-1.0), FW_R(0.0));
    fw_real v_r = FW_R(-1.0);
    assert_int_equal(safety_sp_pair_speed(&f, &T, dq, &pair, &v_r), FW_OK); /* the valid pair */
    assert_true(v_r > FW_R(0.0)); /* joint 1 turning moves the witness toward -n */
    safety_pair_t bad = pair;
    bad.link = PANDA_NUM_JOINTS + 1u; /* no such link */
    v_r = FW_R(-1.0);
    assert_int_equal(safety_sp_pair_speed(&f, &T, dq, &bad, &v_r), FW_ERR_ARG);
    assert_true(v_r == FW_R(0.0));
    bad = pair;
    bad.w_rob_W.v[1] = (fw_real)INFINITY; /* a witness the Jacobian cannot use */
    v_r = FW_R(-1.0);
    assert_int_equal(safety_sp_pair_speed(&f, &T, dq, &bad, &v_r), FW_ERR_NANINF);
    assert_true(v_r == FW_R(0.0));
    bad = pair;
    bad.n_W = fw_v3(FW_R(0.0), (fw_real)INFINITY, FW_R(0.0)); /* a direction that is not one */
    v_r = FW_R(-1.0);
    assert_int_equal(safety_sp_pair_speed(&f, &T, dq, &bad, &v_r), FW_ERR_NANINF);
    assert_true(v_r == FW_R(0.0));
    /* through safety_sp_compute: the error reaches S_p, which then says "stop now" */
    safety_dist_out_t d;
    memset(&d, 0, sizeof d);
    d.min = bad;
    assert_int_equal(safety_sp_compute(&c, &f, &T, dq, &d, &o), FW_ERR_NANINF);
    assert_true(o.r_eff == SAFETY_D_FAR);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_defaults_at_rest_give_v_h_t_r_below_r_stop),
        cmocka_unit_test(test_defaults_at_half_a_metre_per_second_worked_by_hand),
        cmocka_unit_test(test_every_term_counts_worked_by_hand),
        cmocka_unit_test(test_s_p_takes_over_from_r_stop_near_0_04_metres_per_second),
        cmocka_unit_test(test_robot_speed_toward_the_person_matches_finite_differences),
        cmocka_unit_test(test_the_fastest_witness_sets_s_p_and_static_or_missing_witnesses_do_not_move),
        cmocka_unit_test(test_bad_input_gives_an_error_and_a_stop_everything_radius),
        cmocka_unit_test(test_an_overflowing_speed_or_an_unusable_witness_gives_an_error_and_no_speed),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
