/* tests/ctrl/test_ctrl_bad_input.c - bad input never moves the robot: NaN in the measured state
 * or in a skeleton frame, a missing robot stream, a target outside the workspace, a bad
 * configuration: a clear error or FAULT, and the command only decelerates. Plus determinism:
 * two runs of every scenario give bit-identical telemetry. */
#include "ctrl_loop.h"

/* FNV-1a over the telemetry bytes (the tick zeroes the struct first, so padding is 0 too) */
static uint64_t fnv(uint64_t h, const void *p, size_t n)
{
    const unsigned char *b = p;
    for (size_t i = 0; i < n; i++) {
        h = (h ^ b[i]) * 1099511628211ull;
    }
    return h;
}

static double speed(const fw_ctrl_telemetry_t *t)
{
    double m = 0.0;
    for (int i = 0; i < 7; i++) {
        m = fmax(m, fabs((double)t->dq_cmd[i]));
    }
    return m;
}

/* Run S4 to motion, then corrupt one input and check FAULT on that tick and a decelerating command. */
static void check_fault_without_motion(int which)
{
    static loop_t L;
    loop_setup(&L, 4u, FW_R(0.001));
    loop_init(&L);
    for (int k = 0; k < 800; k++) {
        (void)loop_tick(&L);
    }
    assert_true(speed(&L.out.tel) > 1e-3); /* moving */
    double prev = speed(&L.out.tel);
    for (int k = 0; k < 400; k++) {
        fw_ctrl_in_t in;
        safety_skeleton_t frame;
        sim_loop_input(&L.plant, &L.human_cfg, &L.human_seq, L.ctrl.tick, L.cfg.dt, &frame, &in);
        if (which == 0) {
            in.q[3] = (fw_real)NAN; /* the measured state */
        } else if (which == 1) {
            in.dq[5] = (fw_real)INFINITY;
        } else if (which == 2 && in.human != NULL) {
            frame.p_S[SAFETY_J_RW].v[1] = (fw_real)NAN; /* a skeleton frame */
        } else if (which == 3) {
            in.robot_fresh = false; /* the robot stream stops */
        }
        (void)fw_ctrl_tick(&L.ctrl, &L.cfg, &in, &L.out);
        (void)sim_plant_step(&L.plant, &L.plant_cfg, L.out.q_cmd, L.out.dq_cmd);
        const fw_ctrl_telemetry_t *t = &L.out.tel;
        if (which <= 1 && k == 0) {
            assert_int_equal(t->mode, SAFETY_MODE_FAULT); /* on the same tick */
            assert_int_equal(t->cause, SAFETY_CAUSE_ROBOT_STATE);
        }
        if (t->mode == SAFETY_MODE_FAULT) {
            assert_false(L.out.motion_allowed);
            assert_true(fw_all_finite(L.out.q_cmd, 7) && fw_all_finite(L.out.dq_cmd, 7));
            assert_le(speed(t), prev + 1e-12); /* only decelerates */
        }
        prev = speed(t);
    }
    assert_int_equal(L.out.tel.mode, SAFETY_MODE_FAULT);
    assert_true(speed(&L.out.tel) == 0.0); /* at rest */
    if (which == 3) {
        assert_true(L.out.tel.monitors & FW_CTRL_MON_ROBOT);
    }
}

/* verifies: REQ-DAT-003 */
static void test_nan_joint_position_faults_on_that_tick_and_stops(void **state) { (void)state; check_fault_without_motion(0); }
static void test_infinite_joint_velocity_faults_on_that_tick_and_stops(void **state) { (void)state; check_fault_without_motion(1); }
/* verifies: REQ-DAT-003 */
static void test_nan_in_a_skeleton_frame_faults_and_stops(void **state) { (void)state; check_fault_without_motion(2); }
/* verifies: REQ-DAT-003 */
static void test_a_missing_robot_stream_faults_and_stops(void **state) { (void)state; check_fault_without_motion(3); }

static void test_targets_outside_the_workspace_and_bad_configs_are_refused(void **state)
{
    (void)state;
    static fw_ctrl_cfg_t cfg;
    static fw_ctrl_t c;
    const char *why = NULL;
    assert_int_equal(fw_ctrl_cfg_default(&cfg, 3u, FW_R(0.001)), FW_OK);
    cfg.goal_p_W = fw_v3(FW_R(1.5), FW_R(0.0), FW_R(1.0)); /* beyond the reach */
    assert_int_equal(fw_ctrl_init(&c, &cfg, &why), FW_ERR_RANGE);
    assert_non_null(why);
    assert_false(c.ready);
    cfg.goal_p_W = fw_v3(FW_R(0.4), FW_R(0.0), (fw_real)NAN);
    assert_true(fw_ctrl_init(&c, &cfg, &why) != FW_OK);
    assert_int_equal(fw_ctrl_cfg_default(&cfg, 3u, FW_R(0.001)), FW_OK);
    cfg.ik.dt = FW_R(0.005); /* modules at another period */
    assert_int_equal(fw_ctrl_init(&c, &cfg, &why), FW_ERR_ARG);
    assert_int_equal(fw_ctrl_cfg_default(&cfg, 6u, FW_R(0.001)), FW_ERR_ARG);
    /* a controller that failed init never commands motion */
    fw_ctrl_in_t in;
    memset(&in, 0, sizeof in);
    in.robot_fresh = true;
    memcpy(in.q, LOOP_Q0, sizeof in.q);
    in.target_valid = true;
    fw_ctrl_out_t out;
    assert_true(fw_ctrl_tick(&c, &cfg, &in, &out) != FW_OK);
    assert_false(out.motion_allowed);
    for (int i = 0; i < 7; i++) {
        assert_true(out.dq_cmd[i] == FW_R(0.0));
    }
}

static uint64_t run_hash(uint32_t sc)
{
    static loop_t L;
    loop_setup(&L, sc, FW_R(0.001));
    loop_init(&L);
    uint64_t h = 1469598103934665603ull;
    for (int k = 0; k < 4000; k++) {
        const fw_ctrl_telemetry_t *t = loop_tick(&L);
        h = fnv(h, t, sizeof *t);
    }
    return h;
}

/* verifies: REQ-DET-001 */
static void test_two_runs_of_every_scenario_give_bit_identical_telemetry(void **state)
{
    (void)state;
    for (uint32_t sc = 1; sc <= 5; sc++) {
        const uint64_t a = run_hash(sc), b = run_hash(sc);
        print_message("S%u telemetry hash %016llx\n", sc, (unsigned long long)a);
        assert_true(a == b);
    }
    assert_true(run_hash(3) != run_hash(4)); /* the hash does see the run */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_nan_joint_position_faults_on_that_tick_and_stops),
        cmocka_unit_test(test_infinite_joint_velocity_faults_on_that_tick_and_stops),
        cmocka_unit_test(test_nan_in_a_skeleton_frame_faults_and_stops),
        cmocka_unit_test(test_a_missing_robot_stream_faults_and_stops),
        cmocka_unit_test(test_targets_outside_the_workspace_and_bad_configs_are_refused),
        cmocka_unit_test(test_two_runs_of_every_scenario_give_bit_identical_telemetry),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
