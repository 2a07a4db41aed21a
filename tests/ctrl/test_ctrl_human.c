/* tests/ctrl/test_ctrl_human.c - scenarios with a person, closed loop at 1 ms and 5 ms: the
 * synthetic person reaches into the cell and withdraws. S2 (vector field, RESHAPE hold),
 * S4 (LSPB, FREEZE hold: the phase is frozen and resumed), S5 (fixed TCP, null-space only). */
#include "ctrl_loop.h"
#include "sim_metrics.h"

typedef struct {
    sim_metrics_t m;
    uint32_t stop_band_violations;  /* ticks with d_min <= r_stop_eff but task enabled or not HOLD/FAULT */
    uint32_t early_releases;        /* HOLD -> RECOVERY without T_release of d >= r_release before */
    uint32_t s_moved_in_hold;       /* ticks at rest in HOLD whose s changed */
    double ddq_max_ratio;           /* max |d dq_i / dt| / ddq_stop_i */
    uint32_t holds_after_start;
} human_run_t;

static void run_with_person(uint32_t sc, fw_real dt, bool repulsion, human_run_t *r)
{
    static loop_t L;
    loop_setup(&L, sc, dt);
    L.cfg.repulsion_enabled = repulsion;
    loop_init(&L);
    safety_sup_cfg_t sup;
    assert_int_equal(safety_sup_cfg_make(&L.cfg.safety.sup, &sup), FW_OK);
    memset(r, 0, sizeof *r);
    sim_metrics_init(&r->m, dt);
    const uint32_t n_max = (uint32_t)((sc == 5u ? 12.0 : 30.0) / (double)dt);
    uint32_t clear_run = 0;    /* consecutive ticks with d_min >= release radius */
    double s_prev = 0.0, dq_prev[7] = {0};
    for (uint32_t k = 0; k < n_max; k++) {
        const fw_ctrl_telemetry_t *t = loop_tick(&L);
        sim_metrics_add(&r->m, &L.cfg, t);
        /* the stop: on the very tick the conditioned distance reaches the stop radius */
        if (t->d_min <= t->r_stop_eff) {
            if (t->task_enabled || (t->mode != SAFETY_MODE_HOLD && t->mode != SAFETY_MODE_FAULT)) {
                r->stop_band_violations++;
                print_message("S%u dt=%g tick %u: d_min %.4f <= r_eff %.4f but mode %s task %d\n", sc, (double)dt, k,
                              (double)t->d_min, (double)t->r_stop_eff, safety_mode_name(t->mode), t->task_enabled);
            }
        }
        /* release only after T_release of continuous clearance (this tick's counts) */
        clear_run = (t->d_min >= t->r_release_eff - FW_R(1e-6)) ? clear_run + 1 : 0;
        if (t->mode_prev == SAFETY_MODE_HOLD && t->mode == SAFETY_MODE_RECOVERY && clear_run < sup.t_release_ticks) {
            r->early_releases++;
        }
        /* during HOLD at rest, no progress: s bit-frozen */
        if (t->mode == SAFETY_MODE_HOLD && t->mode_prev == SAFETY_MODE_HOLD && t->sdot == 0 && (double)t->s != s_prev &&
            sc == 4u) {
            r->s_moved_in_hold++;
        }
        s_prev = (double)t->s;
        for (int i = 0; i < 7; i++) {
            const double a = fabs((double)t->dq_cmd[i] - dq_prev[i]) / (double)dt;
            r->ddq_max_ratio = fmax(r->ddq_max_ratio, a / (double)L.cfg.ddq_stop[i]);
            dq_prev[i] = (double)t->dq_cmd[i];
        }
        if (t->mode == SAFETY_MODE_HOLD && t->mode_prev != SAFETY_MODE_HOLD && t->mode_prev != SAFETY_MODE_INIT) {
            r->holds_after_start++;
        }
        if (t->completed && sc != 5u) {
            break;
        }
    }
}

static void check_stop_and_release(uint32_t sc, fw_real dt)
{
    human_run_t r;
    run_with_person(sc, dt, true, &r);
    print_message("S%u dt=%g: completed %d at %.3f s, d_min %.3f m, holds %u (first stop %.3f s, release %.3f s), "
                  "faults %u, ddq/ddq_stop max %.3f\n", sc, (double)dt, r.m.completed, (double)r.m.t_complete,
                  (double)r.m.d_min, r.holds_after_start, (double)r.m.t_first_stop, (double)r.m.t_first_release,
                  r.m.n_faults, r.ddq_max_ratio);
    assert_true(r.holds_after_start >= 1u);    /* the person did reach into the stop band */
    assert_int_equal(r.stop_band_violations, 0u);
    assert_int_equal(r.early_releases, 0u);
    assert_int_equal(r.s_moved_in_hold, 0u);
    /* stops and resumes within the joint limits. Float build (stated bound): the command rate is
     * (q_cmd - q_ref)/dt of float positions, so it carries up to ulp(q)/dt ~ 2.4e-4 rad/s of
     * rounding at 1 ms, 6 % of one tick's allowed change ddq_stop dt; measured 0.14 %. */
    assert_le(r.ddq_max_ratio, 1.0 + TOL(1e-9, 0.07));
    assert_int_equal(r.m.n_faults, 0u);
    assert_true(r.m.completed);                 /* the resumed motion reaches the target */
}

static void test_s4_stops_on_the_tick_and_resumes_to_the_target_at_1ms(void **state) { (void)state; check_stop_and_release(4u, FW_R(0.001)); }
static void test_s4_stops_on_the_tick_and_resumes_to_the_target_at_5ms(void **state) { (void)state; check_stop_and_release(4u, FW_R(0.005)); }
static void test_s2_stops_on_the_tick_and_resumes_to_the_target_at_1ms(void **state) { (void)state; check_stop_and_release(2u, FW_R(0.001)); }
static void test_s2_stops_on_the_tick_and_resumes_to_the_target_at_5ms(void **state) { (void)state; check_stop_and_release(2u, FW_R(0.005)); }

static void check_s5(fw_real dt)
{
    human_run_t r, ablation;
    run_with_person(5u, dt, true, &r);
    run_with_person(5u, dt, false, &ablation);
    const double n = (double)r.m.ticks;
    const double rms_mm = 1e3 * sqrt((double)r.m.drift_sq / n);
    print_message("S5 dt=%g: drift rms %.4f mm max %.4f mm, orient %.5f deg, leak max %.3g, binds %u/%u/%u, "
                  "d_min %.4f m vs posture-only %.4f m\n", (double)dt, rms_mm, 1e3 * (double)r.m.drift_max,
                  (double)r.m.orient_drift_max * 180.0 / TEST_PI, (double)r.m.leak_post_max, r.m.speed_cap_hits,
                  r.m.step_cap_hits, r.m.joint_limit_hits, (double)r.m.d_min, (double)ablation.m.d_min);
    assert_le(rms_mm, 0.05);
    assert_le(1e3 * (double)r.m.drift_max, 0.2);
    assert_le((double)r.m.orient_drift_max * 180.0 / TEST_PI, 0.01);
    assert_le(r.m.leak_post_max, 1e-6);
    assert_int_equal(r.m.speed_cap_hits, 0u);
    assert_int_equal(r.m.step_cap_hits, 0u);
    assert_int_equal(r.m.joint_limit_hits, 0u);
    assert_int_equal(r.stop_band_violations, 0u);
    assert_true(r.m.d_min > ablation.m.d_min); /* the repulsion buys clearance */
}

static void test_s5_keeps_the_tcp_fixed_and_moves_away_at_1ms(void **state) { (void)state; check_s5(FW_R(0.001)); }
static void test_s5_keeps_the_tcp_fixed_and_moves_away_at_5ms(void **state) { (void)state; check_s5(FW_R(0.005)); }

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_s4_stops_on_the_tick_and_resumes_to_the_target_at_1ms),
        cmocka_unit_test(test_s4_stops_on_the_tick_and_resumes_to_the_target_at_5ms),
        cmocka_unit_test(test_s2_stops_on_the_tick_and_resumes_to_the_target_at_1ms),
        cmocka_unit_test(test_s2_stops_on_the_tick_and_resumes_to_the_target_at_5ms),
        cmocka_unit_test(test_s5_keeps_the_tcp_fixed_and_moves_away_at_1ms),
        cmocka_unit_test(test_s5_keeps_the_tcp_fixed_and_moves_away_at_5ms),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
