/* tests/ctrl/test_ctrl_timing.c - the static tick budget, the overrun policy and the stream
 * timeouts, asserted on the mock clock in whole ticks (docs/DESIGN.md §3; never wall time). */
#include "ctrl_loop.h"

#define BUDGET_1MS 600000u /* beta T_c = 0.6 x 1 ms at the mock's 1e9 cycles/s */

/* Run S3 to the middle of its cruise so the arm is moving. */
static void move_until(loop_t *L, uint32_t ticks)
{
    for (uint32_t k = 0; k < ticks; k++) {
        (void)loop_tick(L);
        assert_int_equal(L->last_status, FW_OK);
    }
}

static void test_an_overrun_at_tick_k_holds_last_safe_at_k_plus_1(void **state)
{
    (void)state;
    static loop_t A, B; /* A gets the overrun, B is the twin without it */
    loop_setup(&A, 3u, FW_R(0.001));
    loop_init(&A);
    loop_setup(&B, 3u, FW_R(0.001));
    loop_init(&B);
    move_until(&A, 800u);
    move_until(&B, 800u);
    assert_int_equal(A.out.tel.mode, SAFETY_MODE_TRACK);
    fw_real dq_k[7];
    /* tick k overruns: 0.7 ms of compute against a 0.6 ms budget */
    g_mock_hal.step = 700000u;
    const fw_ctrl_telemetry_t *tk = loop_tick(&A);
    g_mock_hal.step = 1000u;
    assert_int_equal(tk->compute_cycles, 700000u);
    assert_int_equal(tk->budget_cycles, BUDGET_1MS);
    assert_true(tk->monitors & FW_CTRL_MON_TICK);
    assert_false(tk->monitors & FW_CTRL_MON_OVERRUN); /* tick k itself was commanded normally */
    memcpy(dq_k, tk->dq_cmd, sizeof dq_k);
    (void)loop_tick(&B);
    const fw_ctrl_telemetry_t *tk1 = loop_tick(&A);
    const fw_ctrl_telemetry_t *tb1 = loop_tick(&B);
    assert_true(tk1->monitors & FW_CTRL_MON_OVERRUN);
    assert_false(tk1->monitors & FW_CTRL_MON_TICK);
    assert_false(A.out.motion_allowed);
    /* hold-last-safe: the last command decelerated within the joint limits, same direction */
    double dot = 0.0, n0 = 0.0, n1 = 0.0;
    for (int i = 0; i < 7; i++) {
        const double step = (double)A.cfg.ddq_stop[i] * (double)A.cfg.dt;
        /* float: plus the rounding of (q_cmd - q_ref)/dt, ulp(q)/dt <= 2.4e-4 rad/s at 1 ms */
        assert_le(fabs((double)tk1->dq_cmd[i] - (double)dq_k[i]), step * (1.0 + 1e-9) + TOL(0.0, 5e-4));
        assert_le(fabs((double)tk1->dq_cmd[i]), fabs((double)dq_k[i]) + TOL(0.0, 5e-4));
        dot += (double)tk1->dq_cmd[i] * (double)dq_k[i];
        n0 += (double)dq_k[i] * (double)dq_k[i];
        n1 += (double)tk1->dq_cmd[i] * (double)tk1->dq_cmd[i];
    }
    assert_true(n0 > 1e-6); /* it was moving */
    assert_close(dot / sqrt(n0 * n1), 1.0, TOL(1e-12, 1e-4));
    /* the gain reduction: the task twist is pulled toward eta times the twin's */
    const double va = (double)fw_v3_norm(fw_v3(tk1->xdot[0], tk1->xdot[1], tk1->xdot[2]));
    const double vb = (double)fw_v3_norm(fw_v3(tb1->xdot[0], tb1->xdot[1], tb1->xdot[2]));
    assert_true(va < vb);
    assert_true(va >= (double)A.cfg.overrun_gain * vb - 1e-12);
    /* one overrun is not a fault; the next clean tick commands motion again */
    assert_int_equal(tk1->mode, SAFETY_MODE_TRACK);
    const fw_ctrl_telemetry_t *tk2 = loop_tick(&A);
    assert_false(tk2->monitors & (FW_CTRL_MON_OVERRUN | FW_CTRL_MON_TICK));
    assert_true(A.out.motion_allowed);
}

static void test_two_consecutive_overruns_fault_and_release_needs_clean_ticks(void **state)
{
    (void)state;
    static loop_t L;
    loop_setup(&L, 3u, FW_R(0.001));
    loop_init(&L);
    move_until(&L, 800u);
    g_mock_hal.step = 650000u;
    (void)loop_tick(&L);            /* k: overruns */
    const fw_ctrl_telemetry_t *t1 = loop_tick(&L); /* k+1: holds last safe, overruns again */
    g_mock_hal.step = 1000u;
    assert_int_equal(t1->mode, SAFETY_MODE_TRACK);
    assert_true(t1->monitors & FW_CTRL_MON_TICK);
    const fw_ctrl_telemetry_t *t2 = loop_tick(&L); /* k+2: the second overrun reaches the supervisor */
    assert_int_equal(t2->mode, SAFETY_MODE_FAULT);
    assert_int_equal(t2->cause, SAFETY_CAUSE_OVERRUN);
    assert_false(L.out.motion_allowed);
    /* release: t_fault_clear of clean ticks to HOLD, then t_release to RECOVERY */
    safety_sup_cfg_t sc;
    assert_int_equal(safety_sup_cfg_make(&L.cfg.safety.sup, &sc), FW_OK);
    uint32_t k_hold = 0, k_rec = 0;
    for (uint32_t k = 1; k <= 2000u && k_rec == 0; k++) {
        const fw_ctrl_telemetry_t *t = loop_tick(&L);
        if (t->mode == SAFETY_MODE_HOLD && k_hold == 0) {
            k_hold = k;
            assert_int_equal(t->cause, SAFETY_CAUSE_FAULT_CLEARED);
        }
        if (t->mode == SAFETY_MODE_RECOVERY && k_rec == 0) {
            k_rec = k;
        }
        /* a stop decelerates within the joint limits: never a jump */
        for (int i = 0; i < 7; i++) {
            assert_le(fabs((double)t->dq_cmd[i]), 1.0 + 1e-9);
        }
    }
    print_message("FAULT -> HOLD after %u clean ticks, HOLD -> RECOVERY after %u more\n", k_hold, k_rec - k_hold);
    assert_int_equal(k_hold, sc.t_fault_clear_ticks);
    assert_int_equal(k_rec - k_hold, sc.t_release_ticks);
}

static void check_startup_release_dwell(fw_real dt)
{
    static loop_t L;
    loop_setup(&L, 3u, dt);
    loop_init(&L);
    safety_sup_cfg_t sc;
    assert_int_equal(safety_sup_cfg_make(&L.cfg.safety.sup, &sc), FW_OK);
    const fw_ctrl_telemetry_t *t = loop_tick(&L);
    assert_int_equal(t->mode, SAFETY_MODE_HOLD); /* INIT -> HOLD on the first clean tick */
    uint32_t k = 1;
    while (loop_tick(&L)->mode == SAFETY_MODE_HOLD && k < 10000u) {
        k++;
    }
    assert_int_equal(L.out.tel.mode, SAFETY_MODE_RECOVERY);
    assert_int_equal(k, sc.t_release_ticks); /* exactly T_release of clearance, in ticks */
    assert_int_equal(sc.t_release_ticks, (uint32_t)lround(0.05 / (double)dt));
}

static void test_release_dwell_is_exact_to_the_tick_at_1ms(void **state) { (void)state; check_startup_release_dwell(FW_R(0.001)); }
static void test_release_dwell_is_exact_to_the_tick_at_5ms(void **state) { (void)state; check_startup_release_dwell(FW_R(0.005)); }

/* Stop delivering skeleton frames: FAULT (STALE) on the first tick whose age exceeds LAT_THR. */
static void check_stale_stream(fw_real dt)
{
    static loop_t L;
    loop_setup(&L, 4u, dt);
    loop_init(&L);
    const uint32_t k_cut = (uint32_t)lround(1.0 / (double)dt);
    int64_t last_frame_us = -1;
    uint32_t k_fault = 0;
    for (uint32_t k = 0; k < k_cut + (uint32_t)lround(1.0 / (double)dt) && k_fault == 0; k++) {
        if (k == k_cut) {
            L.human = false; /* the tracker goes silent */
        }
        const uint32_t seq_before = L.human_seq;
        const fw_ctrl_telemetry_t *t = loop_tick(&L);
        if (L.human && L.human_seq != seq_before) {
            last_frame_us = (int64_t)llround((double)L.human_seq / (double)L.human_cfg.rate_hz * 1e6);
        }
        if (k >= k_cut && t->mode == SAFETY_MODE_FAULT) {
            k_fault = k;
            assert_int_equal(t->cause, SAFETY_CAUSE_STALE);
        } else if (k >= k_cut) {
            assert_true(t->mode != SAFETY_MODE_FAULT);
        }
    }
    assert_true(k_fault > 0);
    const int64_t dt_us = (int64_t)llround((double)dt * 1e6);
    const int64_t age_at_fault = (int64_t)k_fault * dt_us - last_frame_us;
    const int64_t age_before = age_at_fault - dt_us;
    print_message("dt=%g: last frame at %lld us, FAULT at tick %u (age %lld us, LAT_THR %lld us)\n", (double)dt,
                  (long long)last_frame_us, k_fault, (long long)age_at_fault, (long long)L.cfg.safety.human.lat_thr_us);
    assert_true(age_at_fault > L.cfg.safety.human.lat_thr_us);
    assert_true(age_before <= L.cfg.safety.human.lat_thr_us);
}

static void test_a_stale_human_stream_faults_after_exactly_lat_thr_at_1ms(void **state) { (void)state; check_stale_stream(FW_R(0.001)); }
static void test_a_stale_human_stream_faults_after_exactly_lat_thr_at_5ms(void **state) { (void)state; check_stale_stream(FW_R(0.005)); }

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_an_overrun_at_tick_k_holds_last_safe_at_k_plus_1),
        cmocka_unit_test(test_two_consecutive_overruns_fault_and_release_needs_clean_ticks),
        cmocka_unit_test(test_release_dwell_is_exact_to_the_tick_at_1ms),
        cmocka_unit_test(test_release_dwell_is_exact_to_the_tick_at_5ms),
        cmocka_unit_test(test_a_stale_human_stream_faults_after_exactly_lat_thr_at_1ms),
        cmocka_unit_test(test_a_stale_human_stream_faults_after_exactly_lat_thr_at_5ms),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
