/* tests/ctrl/test_ctrl_stop.c - the operator's STOP (hrc.lcmt_task_command COMMAND_STOP through
 * fw_ctrl_in_t.stop_task): a controlled stop within the joint acceleration limits to a
 * standstill that holds until a new goal; the new goal moves the arm again and completes. */
#include "ctrl_loop.h"

/* every joint slower than this: at rest [rad/s]; float: one ulp of q (1.2e-7 rad near 1 rad)
 * per 1 ms tick is already 1.2e-4 rad/s */
#ifdef FW_REAL_FLOAT
#define REST_RADPS FW_R(1e-3)
#else
#define REST_RADPS FW_R(1e-4)
#endif

/* One tick with the operator's inputs (stop, new goal). */
static const fw_ctrl_telemetry_t *tick_with(loop_t *L, bool stop, bool goal, fw_vec3_t goal_W)
{
    fw_ctrl_in_t in;
    safety_skeleton_t frame;
    sim_loop_input(&L->plant, L->human ? &L->human_cfg : NULL, &L->human_seq, L->ctrl.tick, L->cfg.dt, &frame, &in);
    in.stop_task = stop;
    in.new_goal = goal;
    in.new_goal_p_W = goal_W;
    L->last_status = fw_ctrl_tick(&L->ctrl, &L->cfg, &in, &L->out);
    (void)sim_plant_step(&L->plant, &L->plant_cfg, L->out.q_cmd, L->out.dq_cmd);
    return &L->out.tel;
}

static fw_real max_abs(const fw_real v[FW_CTRL_NJ])
{
    fw_real m = FW_R(0.0);
    for (unsigned i = 0; i < FW_CTRL_NJ; i++) {
        m = fw_max(m, fw_fabs(v[i]));
    }
    return m;
}

static void stop_then_new_goal(uint32_t scenario, fw_real dt)
{
    static loop_t L;
    loop_setup(&L, scenario, dt);
    loop_init(&L);
    const uint32_t n_move = (uint32_t)(FW_R(1.0) / dt); /* 1 s into the move */
    for (uint32_t k = 0; k < n_move; k++) {
        (void)loop_tick(&L);
    }
    assert_true(max_abs(L.out.dq_cmd) > FW_R(0.01)); /* moving when the STOP comes */
    const fw_vec3_t none = fw_v3(FW_R(0.0), FW_R(0.0), FW_R(0.0));
    fw_real dq_prev[FW_CTRL_NJ];
    memcpy(dq_prev, L.out.dq_cmd, sizeof dq_prev);
    (void)tick_with(&L, true, false, none);
    /* the stop: decelerations within the limits, standstill within 1 s, then 3 s of it */
    int64_t rest_at = 0;
    const uint32_t n_after = (uint32_t)(FW_R(4.0) / dt);
    for (uint32_t k = 0; k < n_after; k++) {
        const fw_ctrl_telemetry_t *t = loop_tick(&L);
        assert_true((t->monitors & FW_CTRL_MON_TASK_STOPPED) != 0u);
        for (unsigned i = 0; i < FW_CTRL_NJ; i++) {
            const fw_real ddq = (L.out.dq_cmd[i] - dq_prev[i]) / dt;
            assert_true(fw_fabs(ddq) <= PANDA_JOINT_LIMITS[i].ddq_max * FW_R(1.0001));
        }
        memcpy(dq_prev, L.out.dq_cmd, sizeof dq_prev);
        /* standstill: the LSPB holds its frozen reference pose through its position loop, so
         * the rate decays to (not exactly) zero; at rest from the tick after the last one above
         * REST_RADPS, and that must come within 1 s of the STOP */
        if (!(max_abs(L.out.dq_cmd) < REST_RADPS)) {
            rest_at = (int64_t)k + 1;
        }
        assert_false(t->completed);
    }
    assert_true((fw_real)rest_at * dt <= FW_R(1.0)); /* at rest within 1 s, and for the 3 s after */
    print_message("S%u at %g s: standstill %.3f s after the STOP\n", scenario, (double)dt, (double)rest_at * (double)dt);
    /* a new goal ends the stop: the arm moves again and reaches it */
    const fw_vec3_t goal = L.cfg.goal_p_W;
    (void)tick_with(&L, false, true, goal);
    assert_true((L.out.tel.monitors & FW_CTRL_MON_TASK_STOPPED) == 0u);
    bool moved = false, done = false;
    for (uint32_t k = 0; k < (uint32_t)(FW_R(12.0) / dt) && !done; k++) {
        const fw_ctrl_telemetry_t *t = loop_tick(&L);
        moved = moved || (max_abs(L.out.dq_cmd) > FW_R(0.01));
        done = t->completed;
        assert_int_not_equal(t->mode, SAFETY_MODE_FAULT);
    }
    assert_true(moved && done);
}

static void test_that_a_stop_of_the_lspb_comes_to_rest_within_the_limits_and_holds_until_a_new_goal(void **state)
{
    (void)state;
    stop_then_new_goal(3u, FW_R(0.001));
    stop_then_new_goal(3u, FW_R(0.005));
}

static void test_that_a_stop_of_the_vector_field_comes_to_rest_and_holds_until_a_new_goal(void **state)
{
    (void)state;
    stop_then_new_goal(1u, FW_R(0.001));
}

static void test_that_a_new_goal_during_an_lspb_move_pauses_it_and_then_reaches_the_new_goal(void **state)
{
    (void)state;
    static loop_t L;
    loop_setup(&L, 3u, FW_R(0.001));
    loop_init(&L);
    for (uint32_t k = 0; k < 1000u; k++) {
        (void)loop_tick(&L);
    }
    assert_true(max_abs(L.out.dq_cmd) > FW_R(0.01)); /* moving */
    const fw_vec3_t goal = fw_v3(FW_R(0.45), FW_R(-0.20), FW_R(1.15));
    (void)tick_with(&L, false, true, goal);
    bool done = false;
    for (uint32_t k = 0; k < 12000u && !done; k++) {
        const fw_ctrl_telemetry_t *t = loop_tick(&L);
        assert_int_not_equal(t->mode, SAFETY_MODE_FAULT); /* the goal is not a lost target */
        done = t->completed;
    }
    assert_true(done);
    const fw_vec3_t p = L.out.tel.p_W_tcp;
    assert_true(fw_v3_norm(fw_v3_sub(p, goal)) <= L.cfg.accept_radius);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_that_a_stop_of_the_lspb_comes_to_rest_within_the_limits_and_holds_until_a_new_goal),
        cmocka_unit_test(test_that_a_stop_of_the_vector_field_comes_to_rest_and_holds_until_a_new_goal),
        cmocka_unit_test(test_that_a_new_goal_during_an_lspb_move_pauses_it_and_then_reaches_the_new_goal),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
