/* tests/ctrl/test_ctrl_start.c - the controller's edges around start-up and the operator:
 *  - before the first robot state it commands nothing (FW_ERR_STATE, no motion, zero rates);
 *  - a new goal that is not finite is refused (ctrl_goal_check: FW_ERR_NANINF) and the task
 *    keeps its old goal;
 *  - a broken invariant (a fault in the firmware's fault log) holds the cell in FAULT until an
 *    operator ack: the ack clears the log and FAULT then clears by the normal rule
 *    (docs/DESIGN.md §8.8: FAULT -> HOLD after T_fault_clear of clean ticks).
 * verifies: REQ-SUP-007, REQ-DAT-003 */
#include "ctrl_internal.h"
#include "ctrl_loop.h"
#include "fw_fault.h"

static void test_no_command_before_the_first_robot_state(void **state)
{
    (void)state;
    static loop_t L;
    loop_setup(&L, 3u, FW_R(0.001));
    loop_init(&L);
    fw_ctrl_in_t in;
    memset(&in, 0, sizeof in);
    in.robot_fresh = false; /* no state measured yet */
    in.target_valid = true;
    for (int k = 0; k < 5; k++) {
        in.now_us = k * 1000;
        assert_int_equal(fw_ctrl_tick(&L.ctrl, &L.cfg, &in, &L.out), FW_ERR_STATE);
        assert_false(L.out.motion_allowed);
        for (uint32_t i = 0u; i < FW_CTRL_NJ; i++) {
            assert_true(L.out.dq_cmd[i] == FW_R(0.0));
        }
    }
    assert_false(L.ctrl.started);
}

static void test_a_goal_that_is_not_finite_is_refused_and_the_old_goal_kept(void **state)
{
    (void)state;
    static loop_t L;
    loop_setup(&L, 3u, FW_R(0.001));
    assert_int_equal(ctrl_goal_check(&L.cfg, fw_v3(FW_R(0.4), (fw_real)NAN, FW_R(1.0))), FW_ERR_NANINF);
    assert_int_equal(ctrl_goal_check(&L.cfg, fw_v3(FW_R(0.4), FW_R(0.0), (fw_real)INFINITY)), FW_ERR_NANINF);
    loop_init(&L);
    for (int k = 0; k < 50; k++) {
        (void)loop_tick(&L);
    }
    const fw_vec3_t goal = L.ctrl.T_B_goal.p;
    fw_ctrl_in_t in;
    safety_skeleton_t frame;
    sim_loop_input(&L.plant, NULL, &L.human_seq, L.ctrl.tick, L.cfg.dt, &frame, &in);
    in.new_goal = true;
    in.new_goal_p_W = fw_v3(FW_R(0.4), (fw_real)NAN, FW_R(1.0));
    (void)fw_ctrl_tick(&L.ctrl, &L.cfg, &in, &L.out);
    for (int i = 0; i < 3; i++) {
        assert_true(L.ctrl.T_B_goal.p.v[i] == goal.v[i]);
    }
}

static void test_an_ack_clears_a_broken_invariant_and_fault_then_clears(void **state)
{
    (void)state;
    static loop_t L;
    loop_setup(&L, 3u, FW_R(0.001));
    loop_init(&L);
    for (int k = 0; k < 20; k++) {
        (void)loop_tick(&L);
    }
    fw_fault_record(FW_ERR_STATE, __FILE__, (uint32_t)__LINE__); /* as a FW_CHECK would */
    const fw_ctrl_telemetry_t *t = loop_tick(&L);
    assert_int_equal(t->mode, SAFETY_MODE_FAULT);
    assert_int_equal(t->cause, SAFETY_CAUSE_INTERNAL);
    for (int k = 0; k < 500; k++) { /* no ack: the fault stays */
        t = loop_tick(&L);
        assert_int_equal(t->mode, SAFETY_MODE_FAULT);
        assert_false(L.out.motion_allowed);
    }
    fw_ctrl_in_t in;
    safety_skeleton_t frame;
    sim_loop_input(&L.plant, NULL, &L.human_seq, L.ctrl.tick, L.cfg.dt, &frame, &in);
    in.ack = true;
    (void)fw_ctrl_tick(&L.ctrl, &L.cfg, &in, &L.out);
    (void)sim_plant_step(&L.plant, &L.plant_cfg, L.out.q_cmd, L.out.dq_cmd);
    assert_int_equal(fw_fault_get().count, 0u);
    const uint32_t n_clear = L.ctrl.safety.sup_cfg.t_fault_clear_ticks;
    bool held = false;
    for (uint32_t k = 0; k < n_clear + 5u; k++) {
        t = loop_tick(&L);
        held = held || (t->mode == SAFETY_MODE_HOLD);
    }
    assert_true(held);
}

/* The configuration is passed on every tick: one whose task was corrupted after init (a task
 * value outside the enum) asks for no motion: from the first tick (an error status) and from the
 * middle of a run (MON_TASK_ERR on every tick, the commanded task twist brought to zero). */
static void test_a_task_corrupted_after_init_asks_for_no_motion(void **state)
{
    (void)state;
    static loop_t L;
    loop_setup(&L, 3u, FW_R(0.001));
    loop_init(&L);
    L.cfg.task = (fw_ctrl_task_t)99; /* before the first tick: the start of the task fails */
    for (int k = 0; k < 3; k++) {
        (void)loop_tick(&L);
        assert_true(L.last_status != FW_OK);
        for (uint32_t i = 0u; i < FW_CTRL_NJ; i++) {
            assert_true(L.out.dq_cmd[i] == FW_R(0.0));
        }
    }
    loop_setup(&L, 1u, FW_R(0.001));
    loop_init(&L);
    for (int k = 0; k < 200; k++) {
        (void)loop_tick(&L);
    }
    L.cfg.task = (fw_ctrl_task_t)99; /* in the middle of a vector-field run: the twist fails */
    const fw_ctrl_telemetry_t *t = NULL;
    fw_real x0 = FW_R(0.0);
    for (int k = 0; k < 400; k++) {
        t = loop_tick(&L);
        assert_true((t->monitors & FW_CTRL_MON_TASK_ERR) != 0u); /* the failed time law, flagged */
        if (k == 0) {
            x0 = fw_fabs(t->xdot[0]) + fw_fabs(t->xdot[1]) + fw_fabs(t->xdot[2]);
        }
    }
    fw_real x = FW_R(0.0);
    for (uint32_t i = 0u; i < 6u; i++) {
        x = fw_max(x, fw_fabs(t->xdot[i]));
    }
    print_message("task twist at the failure %.3g m/s, 0.4 s later %.3g\n", (double)x0, (double)x);
    assert_true(x == FW_R(0.0)); /* the commanded task twist has come down to zero and stays */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_no_command_before_the_first_robot_state),
        cmocka_unit_test(test_a_goal_that_is_not_finite_is_refused_and_the_old_goal_kept),
        cmocka_unit_test(test_an_ack_clears_a_broken_invariant_and_fault_then_clears),
        cmocka_unit_test(test_a_task_corrupted_after_init_asks_for_no_motion),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
