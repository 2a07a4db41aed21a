/* tests/ctrl/test_ctrl_ssm.c - continuous speed and separation monitoring (docs/DESIGN.md §13, issue 19):
 * the speed bound of ctrl_ssm.c in closed form, k as the tightest bound over the person's
 * volumes, and closed loop S4 / S2 with the synthetic person at 1 ms and 5 ms: the supervisor
 * and the bound agree (CAUTION exactly where k < 1, TRACK always k = 1), never motion in the
 * stop band, at most one stop per approach that enters the stop band and none for one that
 * stays in the caution band, HOLD
 * lasts no longer than the separation stays below the release radius plus T_release, and the
 * move finishes earlier than with stop_only (stop-and-go).
 *
 * Tolerances: the bound is checked to 1e-9 relative (double) / 2e-5 (float: the roots are
 * computed in float from coefficients of order 1); timing in whole ticks. */
#include "ctrl_internal.h"
#include "ctrl_loop.h"
#include "sim_metrics.h"

#define REL TOL(1e-9, 2e-5)

static double sp_of(const fw_ctrl_cfg_t *cfg, double v)
{
    const safety_sp_cfg_t *sp = &cfg->safety.sp;
    const double a = (double)sp->a_stop;
    return (double)sp->v_h * ((double)sp->T_r + (double)sp->T_s0 + v / a) + v * (double)sp->T_r + v * v / (2.0 * a) +
           (double)sp->C + (double)sp->Z_d + (double)sp->Z_r;
}

static double own_of(const fw_ctrl_cfg_t *cfg, double v)
{
    const safety_sp_cfg_t *sp = &cfg->safety.sp;
    return (double)cfg->safety.sup.r_stop + v * (double)sp->T_r + v * v / (2.0 * (double)sp->a_stop);
}

/* On a 1 mm grid of separations: v_allow is the largest speed with max(S_p(v), r_stop + v T_r
 * + S_s(v)) <= d - m (it fits, and one side is tight), non-decreasing in d, exactly 0 at or below
 * max(r_stop, S_p(0)) + m, and the caution radius is its inverse. Also with the scenario's
 * margins C, Z_d, Z_r and a slower reaction. */
static void check_bound_on_a_grid(const fw_ctrl_cfg_t *cfg, bool both_sides_bind)
{
    const double m = (double)(cfg->safety.sup.r_release - cfg->safety.sup.r_stop);
    const double d0 = fmax((double)cfg->safety.sup.r_stop, sp_of(cfg, 0.0)) + m;
    double v_prev = 0.0;
    uint32_t tight_sp = 0, tight_rs = 0;
    for (int i = 0; i <= 1500; i++) {
        const double d = 0.001 * i;
        uint8_t bind = 0xff;
        const double v = (double)ctrl_ssm_speed_bound(cfg, (fw_real)d, &bind);
        if (!(v >= 0.0) || !isfinite(v) || v < v_prev) {
            fail_msg("d=%.3f: v_allow=%.17g (previous %.17g): negative, non-finite or decreasing", d, v, v_prev);
        }
        v_prev = v;
        if (d <= d0 - 1e-6) {
            assert_true(v == 0.0);
            assert_int_equal(bind, FW_CTRL_SSM_BIND_NO_MOTION);
            continue;
        }
        if (d < d0 + 1e-6) {
            continue; /* the boundary itself, within rounding */
        }
        const double need = fmax(sp_of(cfg, v), own_of(cfg, v));
        if (need > (d - m) * (1.0 + REL) || need < (d - m) * (1.0 - REL)) {
            fail_msg("d=%.3f: max(S_p, r_stop side) at v_allow=%.17g is %.17g, not d - m = %.17g", d, v, need, d - m);
        }
        if (own_of(cfg, v) >= sp_of(cfg, v)) {
            assert_int_equal(bind, FW_CTRL_SSM_BIND_R_STOP);
            tight_rs++;
        } else {
            assert_true(bind >= FW_CTRL_SSM_BIND_HUMAN && bind <= FW_CTRL_SSM_BIND_MARGINS);
            tight_sp++;
        }
        const double r = (double)ctrl_ssm_caution_radius(cfg, (fw_real)v) - 1e-6;
        if (fabs(r - d) > TOL(1e-9, 1e-5)) {
            fail_msg("d=%.3f: the caution radius of v_allow=%.17g is %.17g, not d", d, v, r);
        }
    }
    print_message("bound grid: %u separations bound by S_p, %u by the r_stop side; v_allow(1.5 m) = %.4f m/s\n",
                  tight_sp, tight_rs, v_prev);
    assert_true(tight_sp > 100u);
    assert_true(!both_sides_bind || tight_rs > 0u); /* at the defaults the r_stop side binds too */
}

static void test_the_speed_bound_fits_S_p_and_the_stop_radius_with_the_margin(void **state)
{
    (void)state;
    fw_ctrl_cfg_t cfg;
    assert_int_equal(fw_ctrl_cfg_default(&cfg, 4u, FW_R(0.001)), FW_OK);
    check_bound_on_a_grid(&cfg, true);
    cfg.safety.sp.C = FW_R(0.05); /* a scenario with intrusion and uncertainty margins */
    cfg.safety.sp.Z_d = FW_R(0.03);
    cfg.safety.sp.T_r = FW_R(0.2);
    check_bound_on_a_grid(&cfg, false);
    uint8_t bind = 0u;
    assert_true(ctrl_ssm_speed_bound(&cfg, SAFETY_D_FAR, &bind) == FW_REAL_MAX); /* nobody there */
    assert_int_equal(bind, FW_CTRL_SSM_BIND_NONE);
    assert_true(ctrl_ssm_speed_bound(&cfg, (fw_real)NAN, &bind) == FW_R(0.0)); /* unknown: no motion */
    assert_int_equal(bind, FW_CTRL_SSM_BIND_NO_MOTION);
    assert_true(ctrl_ssm_caution_radius(&cfg, FW_R(0.0)) == FW_R(0.0));
}

/* k is the tightest of the per-volume bounds, each at its own separation (the closest volume at
 * d_cond, the others at d_cond plus their gap); a volume nothing moves toward, or one that is
 * not there, does not bind. */
static void test_k_is_the_tightest_bound_over_the_persons_volumes(void **state)
{
    (void)state;
    static fw_ctrl_cfg_t cfg;
    static fw_ctrl_t c;
    assert_int_equal(fw_ctrl_cfg_default(&cfg, 4u, FW_R(0.001)), FW_OK);
    memset(&c, 0, sizeof c);
    safety_out_t so;
    memset(&so, 0, sizeof so);
    for (uint32_t i = 0; i < SAFETY_NUM_HUMAN_CAPSULES; i++) {
        so.dist.d_capsule[i] = SAFETY_D_FAR;
    }
    so.d_cond = FW_R(0.40);
    so.dist.min.d = FW_R(0.41); /* raw: the conditioning holds the distance 1 cm lower */
    so.dist.d_capsule[SAFETY_HCAP_R_FORE] = FW_R(0.41);
    so.dist.d_capsule[SAFETY_HCAP_TORSO] = FW_R(0.61);
    so.dist.d_capsule[SAFETY_HCAP_HEAD] = FW_R(0.50);
    c.ssm.v_vol[SAFETY_HCAP_R_FORE] = FW_R(0.05);
    c.ssm.v_vol[SAFETY_HCAP_TORSO] = FW_R(0.60);
    c.ssm.v_vol[SAFETY_HCAP_L_FORE] = FW_R(5.0); /* not there: ignored */
    c.ssm.v_vol[SAFETY_HCAP_HEAD] = FW_R(0.0);   /* nothing moves toward it */
    fw_ctrl_telemetry_t tel;
    memset(&tel, 0, sizeof tel);
    const ctrl_ssm_out_t o = ctrl_ssm_bound(&c, &cfg, &so, &tel);
    uint8_t b = 0u;
    const double v_fore = (double)ctrl_ssm_speed_bound(&cfg, FW_R(0.40), &b);
    const double v_torso = (double)ctrl_ssm_speed_bound(&cfg, FW_R(0.60), &b);
    const double k_expect = fmin(1.0, fmin(v_fore / 0.05, v_torso / 0.60));
    print_message("k = %.6f: forearm alone %.6f, torso %.6f\n", (double)o.k, v_fore / 0.05, v_torso / 0.60);
    assert_true(v_torso / 0.60 < 1.0 && v_fore / 0.05 > 1.0); /* the farther volume binds here */
    assert_close(o.k, k_expect, 1e-6);
    assert_int_equal(o.bind, FW_CTRL_SSM_BIND_HUMAN);
    assert_close(tel.ssm_k, o.k, 0.0);
    assert_close(tel.v_allow, v_fore, 1e-9); /* v_allow reports the bound at d_cond */
    /* stop_only: k = 1 always, v_allow from S_p alone */
    cfg.safety.sup.ssm = SAFETY_SSM_STOP_ONLY;
    const ctrl_ssm_out_t s = ctrl_ssm_bound(&c, &cfg, &so, &tel);
    assert_true(s.k == FW_R(1.0));
    assert_close(s.v_allow, ctrl_ssm_speed_limit(&cfg, FW_R(0.40), cfg.safety.sup.r_release - cfg.safety.sup.r_stop), 0.0);
}

/* ---------------------------------------------------------------- closed loop */

typedef struct {
    sim_metrics_t m;
    uint32_t track_limited;    /* ticks in TRACK with k < 1 */
    uint32_t limited_not_caution; /* ticks with the task enabled, k < 1, and not CAUTION / RECOVERY */
    uint32_t late_caution;     /* k fell below 1 out of TRACK, but the mode is not CAUTION */
    uint32_t speed_stops;      /* stops (HOLD entries) at d_cond > r_stop: caused by the robot's speed */
    uint32_t stop_band_moving; /* ticks with d_cond <= r_stop_eff and the task enabled */
    double ddq_max_ratio;
    double d_true_min;
    uint32_t t_release_ticks;
} ssm_run_t;

static void run_s(uint32_t sc, fw_real dt, safety_ssm_t ssm, ssm_run_t *r)
{
    static loop_t L;
    loop_setup(&L, sc, dt);
    L.cfg.safety.sup.ssm = ssm;
    loop_init(&L);
    safety_sup_cfg_t sup;
    assert_int_equal(safety_sup_cfg_make(&L.cfg.safety.sup, &sup), FW_OK);
    memset(r, 0, sizeof *r);
    r->t_release_ticks = sup.t_release_ticks;
    sim_metrics_init(&r->m, dt);
    sim_body_radii_t radii;
    sim_truth_radii_default(&radii);
    r->d_true_min = 1e9;
    double dq_prev[7] = {0};
    uint8_t mode_prev = SAFETY_MODE_INIT;
    double k_prev = 1.0;
    const uint32_t n_max = (uint32_t)(30.0 / (double)dt);
    for (uint32_t k = 0; k < n_max; k++) {
        fw_vec3_t p_W[SAFETY_NUM_SKEL_JOINTS];
        sim_human_pose_W(&L.human_cfg, (fw_real)k * dt, p_W);
        fw_real d_true = SAFETY_D_FAR;
        assert_int_equal(sim_truth_clearance(&radii, &L.cfg.T_W_B, L.plant.q, p_W, &d_true), FW_OK);
        const fw_ctrl_telemetry_t *t = loop_tick(&L);
        sim_metrics_add(&r->m, &L.cfg, t);
        sim_metrics_add_truth(&r->m, d_true);
        r->d_true_min = fmin(r->d_true_min, (double)d_true);
        const double kk = (double)t->ssm_k;
        if (t->mode == SAFETY_MODE_TRACK && kk < 1.0) {
            r->track_limited++;
        }
        if (t->task_enabled && kk < 1.0 && t->mode != SAFETY_MODE_CAUTION && t->mode != SAFETY_MODE_RECOVERY) {
            r->limited_not_caution++;
        }
        if (mode_prev == SAFETY_MODE_TRACK && k_prev >= 1.0 && kk < 1.0 && t->mode != SAFETY_MODE_CAUTION &&
            t->mode != SAFETY_MODE_HOLD) {
            r->late_caution++;
        }
        if (t->mode == SAFETY_MODE_HOLD && t->mode_prev != SAFETY_MODE_HOLD && t->mode_prev != SAFETY_MODE_INIT &&
            t->d_min > L.cfg.safety.sup.r_stop) {
            r->speed_stops++;
            print_message("S%u: stop at tick %u with d_cond %.4f > r_stop (r_stop_eff %.4f)\n", sc, k, (double)t->d_min,
                          (double)t->r_stop_eff);
        }
        if (t->d_min <= t->r_stop_eff && t->task_enabled) {
            r->stop_band_moving++;
        }
        for (int i = 0; i < 7; i++) {
            const double a = fabs((double)t->dq_cmd[i] - dq_prev[i]) / (double)dt;
            r->ddq_max_ratio = fmax(r->ddq_max_ratio, a / (double)L.cfg.ddq_stop[i]);
            dq_prev[i] = (double)t->dq_cmd[i];
        }
        mode_prev = t->mode;
        k_prev = kk;
        if (t->completed) {
            break;
        }
    }
}

static void print_run(const char *what, uint32_t sc, fw_real dt, const ssm_run_t *r)
{
    print_message("S%u %s dt=%g: completed %d at %.3f s, stops %u, approaches %u, hold %.3f s, reduced speed "
                  "%.3f s, d_min %.4f m, true clearance %.4f m\n", sc, what, (double)dt, r->m.completed,
                  (double)r->m.t_complete, r->m.n_stops, r->m.n_approaches, r->m.ticks_hold * (double)dt,
                  r->m.ticks_reduced * (double)dt, (double)r->m.d_min, r->d_true_min);
    const uint32_t n = (r->m.n_approaches < SIM_MAX_APPROACHES) ? r->m.n_approaches : SIM_MAX_APPROACHES;
    for (uint32_t i = 0; i < n; i++) {
        const sim_approach_t *a = &r->m.approaches[i];
        print_message("   approach %u: %.3f..%.3f s stops %u, hold %u ticks, stop band %u, in hold below release %u\n", i,
                      (double)a->t_start, (double)a->t_end, a->n_stops, a->ticks_hold, a->ticks_stop_band,
                      a->ticks_hold_below_release);
    }
}

static void check_continuous(uint32_t sc, fw_real dt)
{
    ssm_run_t r, so;
    run_s(sc, dt, SAFETY_SSM_CONTINUOUS, &r);
    run_s(sc, dt, SAFETY_SSM_STOP_ONLY, &so);
    print_run("continuous", sc, dt, &r);
    print_run("stop_only ", sc, dt, &so);
    assert_true(r.m.completed);
    assert_int_equal(r.m.n_faults, 0u);
    /* the supervisor and the bound agree */
    assert_int_equal(r.track_limited, 0u);
    assert_int_equal(r.limited_not_caution, 0u);
    assert_int_equal(r.late_caution, 0u);
    assert_true(r.m.ticks_reduced > 0u); /* the bound did act */
    /* HOLD is the protective stop: never motion in the stop band. A stop above r_stop (S_p of
     * the robot's speed reached the separation: the person came in faster than the bound could
     * slow the robot) counts in the per-approach rule below, so it may only come once, in an
     * approach that then enters the stop band anyway. */
    assert_int_equal(r.stop_band_moving, 0u);
    assert_true(r.speed_stops <= r.m.n_stops);
    /* per approach: one stop at most, and only if the stop band was entered; the hold lasts no
     * longer than the separation is below the release radius plus T_release (and one tick) */
    const uint32_t n = (r.m.n_approaches < SIM_MAX_APPROACHES) ? r.m.n_approaches : SIM_MAX_APPROACHES;
    assert_true(n >= 1u);
    for (uint32_t i = 0; i < n; i++) {
        const sim_approach_t *a = &r.m.approaches[i];
        assert_true(a->n_stops <= ((a->ticks_stop_band > 0u) ? 1u : 0u));
        assert_true(a->ticks_hold <= a->ticks_hold_below_release + r.t_release_ticks + 1u);
    }
    /* stops and resumes within the joint limits (the float bound of test_ctrl_human.c) */
    assert_le(r.ddq_max_ratio, 1.0 + TOL(1e-9, 0.07));
    /* slower near the person, but no stop-and-go: it finishes first */
    assert_true(so.m.completed);
    assert_true(r.m.t_complete < so.m.t_complete);
    assert_true(r.m.n_stops <= so.m.n_stops);
}

static void test_s4_slows_instead_of_stopping_at_1ms(void **state) { (void)state; check_continuous(4u, FW_R(0.001)); }
static void test_s4_slows_instead_of_stopping_at_5ms(void **state) { (void)state; check_continuous(4u, FW_R(0.005)); }
static void test_s2_slows_instead_of_stopping_at_1ms(void **state) { (void)state; check_continuous(2u, FW_R(0.001)); }
static void test_s2_slows_instead_of_stopping_at_5ms(void **state) { (void)state; check_continuous(2u, FW_R(0.005)); }

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_the_speed_bound_fits_S_p_and_the_stop_radius_with_the_margin),
        cmocka_unit_test(test_k_is_the_tightest_bound_over_the_persons_volumes),
        cmocka_unit_test(test_s4_slows_instead_of_stopping_at_1ms),
        cmocka_unit_test(test_s4_slows_instead_of_stopping_at_5ms),
        cmocka_unit_test(test_s2_slows_instead_of_stopping_at_1ms),
        cmocka_unit_test(test_s2_slows_instead_of_stopping_at_5ms),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
