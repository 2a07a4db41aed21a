/* tests/ctrl/test_ctrl_status.c - every module status of the tick lands in a monitor bit:
 * a safety chain that refuses to run (MON_SAFETY_ERR), a time law or a task-twist stage that
 * fails (MON_TASK_ERR); in each case the command only decelerates. And the monitor list itself:
 * distinct bits, names of the wire's form. */
#include "ctrl_loop.h"
#include "fw_fault.h"

static double twist_norm(const fw_ctrl_telemetry_t *t)
{
    double s = 0.0;
    for (int i = 0; i < 6; i++) {
        s += (double)t->xdot[i] * (double)t->xdot[i];
    }
    return sqrt(s);
}

static double joint_speed(const fw_ctrl_telemetry_t *t)
{
    double m = 0.0;
    for (int i = 0; i < 7; i++) {
        m = fmax(m, fabs((double)t->dq_cmd[i]));
    }
    return m;
}

/* S3 (LSPB, no person) run until the arm moves. */
static void run_to_motion(loop_t *L)
{
    fw_fault_clear(); /* a test before may have left a broken invariant in the log */
    loop_setup(L, 3u, FW_R(0.001));
    loop_init(L);
    for (int k = 0; k < 600; k++) {
        const fw_ctrl_telemetry_t *t = loop_tick(L);
        assert_false(t->monitors & (FW_CTRL_MON_SAFETY_ERR | FW_CTRL_MON_TASK_ERR)); /* a clean run */
    }
    assert_true(twist_norm(&L->out.tel) > 1e-3);
}

static void test_a_safety_chain_that_refuses_to_run_raises_safety_err_and_stops(void **state)
{
    (void)state;
    static loop_t L;
    run_to_motion(&L);
    L.ctrl.safety.ok = false; /* a corrupted safety state: safety_step refuses (FW_ERR_ARG) */
    double prev = joint_speed(&L.out.tel);
    for (int k = 0; k < 300; k++) {
        const fw_ctrl_telemetry_t *t = loop_tick(&L);
        if (!(t->monitors & FW_CTRL_MON_SAFETY_ERR)) {
            fail_msg("tick %d after the corruption: monitors 0x%x lack MON_SAFETY_ERR", k, t->monitors);
        }
        assert_int_equal(t->mode, SAFETY_MODE_FAULT);
        assert_int_equal(t->fault_cause, SAFETY_CAUSE_CONFIG);
        assert_false(L.out.motion_allowed);
        assert_le(joint_speed(t), prev + 1e-12); /* hold-last-safe: only decelerates */
        prev = joint_speed(t);
    }
    assert_true(joint_speed(&L.out.tel) == 0.0);
}

static void test_a_failing_task_twist_stage_raises_task_err_and_the_twist_decays_to_zero(void **state)
{
    (void)state;
    static loop_t L;
    run_to_motion(&L);
    L.cfg.caps.v_max = (fw_real)NAN; /* the norm caps refuse: stage 6 fails, zero twist asked */
    double prev = twist_norm(&L.out.tel);
    for (int k = 0; k < 1000; k++) {
        const fw_ctrl_telemetry_t *t = loop_tick(&L);
        if (!(t->monitors & FW_CTRL_MON_TASK_ERR)) {
            fail_msg("tick %d: monitors 0x%x lack MON_TASK_ERR", k, t->monitors);
        }
        assert_true(fw_all_finite(t->xdot, 6) && fw_all_finite(L.out.q_cmd, 7));
        assert_le(twist_norm(t), prev + 1e-9); /* the rate limiter brings it down, never up */
        prev = twist_norm(t);
    }
    assert_true(twist_norm(&L.out.tel) < 1e-9);
}

static void test_a_failing_time_law_raises_task_err_and_stops(void **state)
{
    (void)state;
    static loop_t L;
    run_to_motion(&L);
    L.ctrl.lspb.mode = TRAJ_MODE_INVALID; /* a corrupted time law: stage 5 fails */
    const fw_ctrl_telemetry_t *t = loop_tick(&L);
    assert_true(t->monitors & FW_CTRL_MON_TASK_ERR);
    double prev = joint_speed(t);
    for (int k = 0; k < 600; k++) {
        t = loop_tick(&L);
        assert_true(t->monitors & FW_CTRL_MON_TASK_ERR);
        if (t->mode == SAFETY_MODE_FAULT) { /* the broken invariant is in the fault log */
            assert_false(L.out.motion_allowed);
            assert_le(joint_speed(t), prev + 1e-12);
        }
        prev = joint_speed(t);
    }
    assert_int_equal(t->mode, SAFETY_MODE_FAULT);
    assert_int_equal(t->fault_cause, SAFETY_CAUSE_INTERNAL);
    assert_true(joint_speed(t) == 0.0);
}

static void test_a_refused_speed_bound_on_resume_raises_task_err_and_asks_for_no_twist(void **state)
{
    (void)state;
    static loop_t L;
    fw_fault_clear();
    loop_setup(&L, 4u, FW_R(0.001)); /* S4: the person stops the LSPB, then releases it */
    /* stop-and-go: its resume re-plans with v_max bounded by the separation (continuous SSM
     * re-plans with the bounds in force and slows through k instead: no bound to refuse) */
    L.cfg.safety.sup.ssm = SAFETY_SSM_STOP_ONLY;
    loop_init(&L);
    bool held = false;
    int resumes = 0;
    for (int k = 0; k < 12000 && resumes == 0; k++) {
        const fw_ctrl_telemetry_t *t = loop_tick(&L);
        if (!held && (t->mode == SAFETY_MODE_HOLD) && (t->mode_prev != SAFETY_MODE_INIT)) {
            held = true;
            L.cfg.lspb.j_max = (fw_real)NAN; /* the resume's re-plan bound is refused */
        }
        const bool resume = (t->mode_prev == SAFETY_MODE_HOLD) && (t->mode == SAFETY_MODE_RECOVERY);
        if (resume) {
            resumes++;
            assert_true(t->monitors & FW_CTRL_MON_TASK_ERR);
            assert_true(fw_all_finite(t->xdot, 6));
        } else if (!held) {
            assert_false(t->monitors & FW_CTRL_MON_TASK_ERR);
        }
    }
    assert_true(held);
    assert_int_equal(resumes, 1);
}

static void test_the_monitor_list_is_distinct_bits_named_like_the_wire(void **state)
{
    (void)state;
    uint32_t seen = 0u;
    int n = 0;
    for (int b = 0; b < 32; b++) {
        const uint32_t bit = 1u << b;
        const char *name = fw_ctrl_monitor_name(bit);
        if ((FW_CTRL_MON_ALL & bit) != 0u) {
            assert_true(strncmp(name, "MON_", 4) == 0);
            seen |= bit;
            n++;
        } else {
            assert_string_equal(name, "?");
        }
    }
    assert_int_equal(seen, FW_CTRL_MON_ALL);
    assert_int_equal(n, FW_CTRL_MON_COUNT);
    assert_string_equal(fw_ctrl_monitor_name(FW_CTRL_MON_TICK), "MON_TICK");
    assert_string_equal(fw_ctrl_monitor_name(FW_CTRL_MON_SAFETY_ERR), "MON_SAFETY_ERR");
    assert_string_equal(fw_ctrl_monitor_name(FW_CTRL_MON_TICK | FW_CTRL_MON_ROBOT), "?");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_a_safety_chain_that_refuses_to_run_raises_safety_err_and_stops),
        cmocka_unit_test(test_a_failing_task_twist_stage_raises_task_err_and_the_twist_decays_to_zero),
        cmocka_unit_test(test_a_failing_time_law_raises_task_err_and_stops),
        cmocka_unit_test(test_a_refused_speed_bound_on_resume_raises_task_err_and_asks_for_no_twist),
        cmocka_unit_test(test_the_monitor_list_is_distinct_bits_named_like_the_wire),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
