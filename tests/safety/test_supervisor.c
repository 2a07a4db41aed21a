/* tests/safety/test_supervisor.c - the supervisor tick by tick on hand-built sequences:
 * stop on the first sample, exact release and caution dwells, the recovery ramp, every fault
 * cause and its priority, FAULT release with and without ack, hold policies, S_p radii,
 * configuration conversion and validation, and the um conversions.
 * All decisions are integer, so both builds check them exactly; the ramp values are checked
 * to 1e-12 (double) / 5e-6 (float). */
#include "test_support.h"

#include <string.h>

#include "safety.h"

typedef struct {
    safety_sup_cfg_t cfg;
    safety_sup_state_t st;
    safety_sup_out_t out;
    safety_sup_in_t in;
} fixture_t;

static void fx_init(fixture_t *f, safety_hold_policy_t policy, bool ack_required)
{
    safety_sup_params_t p;
    safety_sup_params_default(&p, FW_R(0.001));
    p.hold_policy = policy;
    p.fault_ack_required = ack_required;
    assert_int_equal(safety_sup_cfg_make(&p, &f->cfg), FW_OK);
    safety_sup_state_init(&f->st);
    memset(&f->in, 0, sizeof f->in);
    f->in.data_cause = SAFETY_CAUSE_NONE;
    f->in.target_valid = true;
    f->in.ik_ok = true;
}

/* one tick at distance d [um] */
static safety_mode_t tick(fixture_t *f, int32_t d)
{
    f->in.d_min_um = d;
    assert_int_equal(safety_sup_step(&f->cfg, &f->st, &f->in, &f->st, &f->out), FW_OK);
    return f->out.mode;
}

static void run(fixture_t *f, int32_t d, uint32_t n)
{
    for (uint32_t i = 0; i < n; i++) {
        (void)tick(f, d);
    }
}

#define FAR 1000000 /* 1 m */

/* from INIT to TRACK at 1 m: INIT -> HOLD -> (T_release) RECOVERY -> (T_rec) TRACK */
static void to_track(fixture_t *f)
{
    assert_int_equal(tick(f, FAR), SAFETY_MODE_HOLD);
    assert_int_equal(f->out.cause, SAFETY_CAUSE_INIT_DONE);
    run(f, FAR, f->cfg.t_release_ticks);
    assert_int_equal(f->out.mode, SAFETY_MODE_RECOVERY);
    run(f, FAR, f->cfg.t_rec_ticks);
    assert_int_equal(f->out.mode, SAFETY_MODE_TRACK);
}

static void test_default_config_converts_times_to_whole_ticks(void **state)
{
    (void)state;
    fixture_t f;
    fx_init(&f, SAFETY_HOLD_FREEZE, false);
    /* Table 4.1 / docs/DESIGN.md §8 at T_c = 1 ms */
    assert_int_equal(f.cfg.r_stop_um, 250000);
    assert_int_equal(f.cfg.r_release_um, 280000);
    assert_int_equal(f.cfg.r_caution_um, 400000);
    assert_int_equal(f.cfg.h_caution_um, 30000);
    assert_int_equal(f.cfg.t_release_ticks, 50u);
    assert_int_equal(f.cfg.t_caution_ticks, 100u);
    assert_int_equal(f.cfg.t_rec_ticks, 500u);
    assert_int_equal(f.cfg.t_fault_clear_ticks, 100u);
    /* the thesis' 5 ms period: 0.05 s is 10 ticks, not 11 */
    safety_sup_params_t p;
    safety_sup_params_default(&p, FW_R(0.005));
    safety_sup_cfg_t c;
    assert_int_equal(safety_sup_cfg_make(&p, &c), FW_OK);
    assert_int_equal(c.t_release_ticks, 10u);
    /* a time that is not a whole number of ticks rounds up (the longer dwell) */
    p.t_release = FW_R(0.0521);
    assert_int_equal(safety_sup_cfg_make(&p, &c), FW_OK);
    assert_int_equal(c.t_release_ticks, 11u);
}

static void test_inconsistent_or_non_finite_config_is_refused(void **state)
{
    (void)state;
    safety_sup_params_t p0, p;
    safety_sup_params_default(&p0, FW_R(0.001));
    safety_sup_cfg_t c;
    p = p0; p.r_release = p.r_stop;                 /* no hysteresis */
    assert_int_equal(safety_sup_cfg_make(&p, &c), FW_ERR_ARG);
    p = p0; p.r_caution = FW_R(0.27);               /* caution inside the release band */
    assert_int_equal(safety_sup_cfg_make(&p, &c), FW_ERR_ARG);
    p = p0; p.h_caution = FW_R(0.0);
    assert_int_equal(safety_sup_cfg_make(&p, &c), FW_ERR_ARG);
    p = p0; p.t_release = FW_R(0.0);
    assert_int_equal(safety_sup_cfg_make(&p, &c), FW_ERR_ARG);
    p = p0; p.dt = FW_R(0.0);
    assert_int_equal(safety_sup_cfg_make(&p, &c), FW_ERR_ARG);
    p = p0; p.r_stop = (fw_real)NAN;
    assert_int_equal(safety_sup_cfg_make(&p, &c), FW_ERR_ARG);
    p = p0; p.t_rec = (fw_real)INFINITY;
    assert_int_equal(safety_sup_cfg_make(&p, &c), FW_ERR_ARG);
    p = p0; p.gain_hold = FW_R(-1.0);
    assert_int_equal(safety_sup_cfg_make(&p, &c), FW_ERR_ARG);
    p = p0; p.caution_speed_min = FW_R(0.0);
    assert_int_equal(safety_sup_cfg_make(&p, &c), FW_ERR_ARG);
    p = p0; p.hold_policy = (safety_hold_policy_t)7;
    assert_int_equal(safety_sup_cfg_make(&p, &c), FW_ERR_ARG);
    /* a step with an invalid configuration: FAULT/CONFIG and nothing moves */
    fixture_t f;
    fx_init(&f, SAFETY_HOLD_FREEZE, false);
    f.cfg.t_release_ticks = 0u;
    f.in.d_min_um = FAR;
    assert_int_equal(safety_sup_step(&f.cfg, &f.st, &f.in, &f.st, &f.out), FW_ERR_ARG);
    assert_int_equal(f.out.mode, SAFETY_MODE_FAULT);
    assert_int_equal(f.out.cause, SAFETY_CAUSE_CONFIG);
    assert_false(f.out.task_enabled);
    assert_true(f.out.speed_scale == FW_R(0.0) && f.out.posture_gain == FW_R(0.0));
    assert_int_equal(safety_sup_step(NULL, &f.st, &f.in, &f.st, &f.out), FW_ERR_ARG);
    assert_int_equal(f.out.mode, SAFETY_MODE_FAULT);
}

static void test_corrupted_state_goes_to_fault_internal(void **state)
{
    (void)state;
    fixture_t f;
    fx_init(&f, SAFETY_HOLD_FREEZE, false);
    f.st.mode = (safety_mode_t)77;
    f.in.d_min_um = FAR;
    assert_int_equal(safety_sup_step(&f.cfg, &f.st, &f.in, &f.st, &f.out), FW_ERR_STATE);
    assert_int_equal(f.out.mode, SAFETY_MODE_FAULT);
    assert_int_equal(f.st.fault_cause, SAFETY_CAUSE_INTERNAL);
    assert_false(f.out.task_enabled);
}

static void test_first_tick_goes_to_hold_or_to_fault(void **state)
{
    (void)state;
    fixture_t f;
    fx_init(&f, SAFETY_HOLD_FREEZE, false);
    assert_int_equal(tick(&f, 200000), SAFETY_MODE_HOLD); /* inside the stop band */
    assert_int_equal(f.out.cause, SAFETY_CAUSE_STOP);
    fx_init(&f, SAFETY_HOLD_FREEZE, false);
    f.in.data_cause = SAFETY_CAUSE_NO_DATA;
    assert_int_equal(tick(&f, FAR), SAFETY_MODE_FAULT);
    assert_int_equal(f.out.cause, SAFETY_CAUSE_NO_DATA);
}

static void test_stop_is_entered_on_the_first_sample_at_the_stop_radius(void **state)
{
    (void)state;
    fixture_t f;
    fx_init(&f, SAFETY_HOLD_FREEZE, false);
    to_track(&f);
    assert_true(f.out.task_enabled);
    /* one tick from 1 m straight to r_stop + 1 um: caution (not stop), task still on */
    assert_int_equal(tick(&f, 250001), SAFETY_MODE_CAUTION);
    assert_true(f.out.task_enabled);
    /* the very first sample at r_stop: HOLD, task off, no dwell (docs/DESIGN.md §12.4) */
    assert_int_equal(tick(&f, 250000), SAFETY_MODE_HOLD);
    assert_int_equal(f.out.cause, SAFETY_CAUSE_STOP);
    assert_false(f.out.task_enabled);
    assert_true(f.out.speed_scale == FW_R(0.0));
    assert_true((f.out.flags & SAFETY_FLAG_STOP_BAND) != 0u);
    assert_true((f.out.flags & SAFETY_FLAG_FREEZE) != 0u);
    /* and from TRACK directly, in one step */
    fx_init(&f, SAFETY_HOLD_FREEZE, false);
    to_track(&f);
    assert_int_equal(tick(&f, 100), SAFETY_MODE_HOLD);
}

static void test_release_needs_exactly_t_release_ticks_at_or_above_r_release(void **state)
{
    (void)state;
    fixture_t f;
    fx_init(&f, SAFETY_HOLD_FREEZE, false);
    to_track(&f);
    assert_int_equal(tick(&f, 240000), SAFETY_MODE_HOLD);
    const uint32_t T = f.cfg.t_release_ticks;
    /* T - 1 ticks at r_release, then one tick 1 um below: the dwell restarts */
    run(&f, 280000, T - 1u);
    assert_int_equal(f.out.mode, SAFETY_MODE_HOLD);
    assert_int_equal(tick(&f, 279999), SAFETY_MODE_HOLD);
    run(&f, 280000, T - 1u);
    assert_int_equal(f.out.mode, SAFETY_MODE_HOLD);
    /* the T-th consecutive tick at (>=) r_release releases */
    assert_int_equal(tick(&f, 280000), SAFETY_MODE_RECOVERY);
    assert_int_equal(f.out.cause, SAFETY_CAUSE_RELEASE);
    assert_true(f.out.task_enabled);
    assert_true(f.out.speed_scale == FW_R(0.0)); /* the ramp starts at 0 */
}

static void test_recovery_ramp_is_a_septic_from_0_to_1_in_t_rec_ticks(void **state)
{
    (void)state;
    fixture_t f;
    fx_init(&f, SAFETY_HOLD_FREEZE, false);
    assert_int_equal(tick(&f, FAR), SAFETY_MODE_HOLD);
    run(&f, FAR, f.cfg.t_release_ticks);
    assert_int_equal(f.out.mode, SAFETY_MODE_RECOVERY);
    const uint32_t T = f.cfg.t_rec_ticks;
    double prev = 0.0, prev_step = 0.0, max_step = 0.0;
    for (uint32_t k = 1; k < T; k++) {
        assert_int_equal(tick(&f, FAR), SAFETY_MODE_RECOVERY);
        const double x = (double)k / (double)T;
        const double sep = x * x * x * x * (35.0 - 84.0 * x + 70.0 * x * x - 20.0 * x * x * x);
        assert_close(f.out.speed_scale, sep, TOL(1e-12, 5e-6)); /* float: cancellation in the polynomial */
        const double step = (double)f.out.speed_scale - prev;
        assert_true(step >= -TOL(1e-15, 1e-7)); /* monotone */
        max_step = fmax(max_step, step);
        if (k == 1u) {
            assert_le(step, 1e-6); /* zero slope at the start (septic: x^4) */
        }
        prev_step = step;
        prev = (double)f.out.speed_scale;
    }
    assert_le(prev_step, 1e-6); /* and at the end */
    assert_le(max_step, 2.1875 / (double)T + TOL(1e-9, 1e-6)); /* max slope of the septic: 35/16 per T */
    assert_int_equal(tick(&f, FAR), SAFETY_MODE_TRACK);
    assert_int_equal(f.out.cause, SAFETY_CAUSE_RECOVERY_DONE);
    assert_true(f.out.speed_scale == FW_R(1.0));
}

static void test_recovery_is_aborted_below_r_release_and_at_the_stop_radius(void **state)
{
    (void)state;
    fixture_t f;
    fx_init(&f, SAFETY_HOLD_RESHAPE, false);
    assert_int_equal(tick(&f, FAR), SAFETY_MODE_HOLD);
    run(&f, FAR, f.cfg.t_release_ticks + 10u);
    assert_int_equal(f.out.mode, SAFETY_MODE_RECOVERY);
    assert_int_equal(tick(&f, 279999), SAFETY_MODE_HOLD);
    assert_int_equal(f.out.cause, SAFETY_CAUSE_RECOVERY_ABORT);
    assert_false(f.out.task_enabled);
    run(&f, FAR, f.cfg.t_release_ticks);
    assert_int_equal(f.out.mode, SAFETY_MODE_RECOVERY);
    assert_int_equal(tick(&f, 250000), SAFETY_MODE_HOLD);
    assert_int_equal(f.out.cause, SAFETY_CAUSE_STOP);
}

static void test_caution_band_has_strict_thresholds_hysteresis_and_dwell(void **state)
{
    (void)state;
    fixture_t f;
    fx_init(&f, SAFETY_HOLD_FREEZE, false);
    to_track(&f);
    assert_int_equal(tick(&f, 400000), SAFETY_MODE_TRACK);   /* at r_caution: not below */
    assert_int_equal(tick(&f, 399999), SAFETY_MODE_CAUTION); /* below: caution */
    assert_int_equal(f.out.cause, SAFETY_CAUSE_CAUTION_ENTER);
    const uint32_t T = f.cfg.t_caution_ticks;
    run(&f, 430000, 3u * T); /* at r_caution + h: not above, never clears */
    assert_int_equal(f.out.mode, SAFETY_MODE_CAUTION);
    run(&f, 430001, T - 1u);
    assert_int_equal(f.out.mode, SAFETY_MODE_CAUTION);
    assert_int_equal(tick(&f, 430001), SAFETY_MODE_TRACK);
    assert_int_equal(f.out.cause, SAFETY_CAUSE_CAUTION_CLEAR);
}

static void test_caution_speed_falls_smoothly_from_1_to_the_minimum_at_the_stop_radius(void **state)
{
    (void)state;
    fixture_t f;
    fx_init(&f, SAFETY_HOLD_FREEZE, false);
    to_track(&f);
    assert_int_equal(tick(&f, 399999), SAFETY_MODE_CAUTION);
    assert_close(f.out.speed_scale, 1.0, 1e-4);
    double prev = 2.0;
    for (int32_t d = 399000; d > 250000; d -= 1000) {
        assert_int_equal(tick(&f, d), SAFETY_MODE_CAUTION);
        assert_true((double)f.out.speed_scale <= prev + 1e-12);
        prev = (double)f.out.speed_scale;
    }
    assert_int_equal(tick(&f, 250001), SAFETY_MODE_CAUTION);
    assert_close(f.out.speed_scale, (double)f.cfg.caution_speed_min, 1e-4);
    assert_close(f.out.posture_gain, (double)f.cfg.gain_caution, 1e-12);
}

static void test_every_fault_condition_gives_fault_with_its_cause_on_the_same_tick(void **state)
{
    (void)state;
    const safety_cause_t data[] = {SAFETY_CAUSE_STALE, SAFETY_CAUSE_NONFINITE,
                                   SAFETY_CAUSE_FRAME_INVALID, SAFETY_CAUSE_MISSING_JOINT,
                                   SAFETY_CAUSE_BONE_JUMP, SAFETY_CAUSE_BONE_RANGE,
                                   SAFETY_CAUSE_OUT_OF_ORDER, SAFETY_CAUSE_TIME_RANGE,
                                   SAFETY_CAUSE_ROBOT_STATE, SAFETY_CAUSE_NO_DATA};
    for (size_t i = 0; i < sizeof data / sizeof data[0]; i++) {
        fixture_t f;
        fx_init(&f, SAFETY_HOLD_FREEZE, false);
        to_track(&f);
        f.in.data_cause = data[i];
        assert_int_equal(tick(&f, FAR), SAFETY_MODE_FAULT);
        assert_int_equal(f.out.cause, data[i]);
        assert_false(f.out.task_enabled);
        assert_true(f.out.posture_gain == FW_R(0.0));
    }
    struct {
        int what;
        safety_cause_t cause;
    } other[] = {{0, SAFETY_CAUSE_LOST_TARGET}, {1, SAFETY_CAUSE_IK_FAIL},
                 {2, SAFETY_CAUSE_INTERNAL},    {3, SAFETY_CAUSE_INPUT_RANGE},
                 {4, SAFETY_CAUSE_INPUT_RANGE}, {5, SAFETY_CAUSE_INPUT_RANGE}};
    for (size_t i = 0; i < sizeof other / sizeof other[0]; i++) {
        fixture_t f;
        fx_init(&f, SAFETY_HOLD_FREEZE, false);
        to_track(&f);
        switch (other[i].what) {
        case 0: f.in.target_valid = false; break;
        case 1: f.in.ik_ok = false; break;
        case 2: f.in.internal_fault = true; break;
        case 3: f.in.r_stop_eff_um = -1; break;                         /* negative radius */
        case 4: f.in.data_cause = SAFETY_CAUSE_RELEASE; break;          /* not a fault cause */
        default: f.in.data_cause = (safety_cause_t)SAFETY_CAUSE_COUNT; break; /* out of the enum */
        }
        assert_int_equal(tick(&f, FAR), SAFETY_MODE_FAULT);
        assert_int_equal(f.out.cause, other[i].cause);
        assert_false(f.out.task_enabled);
    }
}

static void test_one_overrun_flags_and_two_consecutive_overruns_fault(void **state)
{
    (void)state;
    fixture_t f;
    fx_init(&f, SAFETY_HOLD_FREEZE, false);
    to_track(&f);
    f.in.overrun = true;
    assert_int_equal(tick(&f, FAR), SAFETY_MODE_TRACK);
    assert_true((f.out.flags & SAFETY_FLAG_OVERRUN) != 0u);
    f.in.overrun = false;
    assert_int_equal(tick(&f, FAR), SAFETY_MODE_TRACK);
    f.in.overrun = true;
    assert_int_equal(tick(&f, FAR), SAFETY_MODE_TRACK);
    assert_int_equal(tick(&f, FAR), SAFETY_MODE_FAULT);
    assert_int_equal(f.out.cause, SAFETY_CAUSE_OVERRUN);
}

static void test_fault_has_priority_over_the_stop_band(void **state)
{
    (void)state;
    fixture_t f;
    fx_init(&f, SAFETY_HOLD_FREEZE, false);
    to_track(&f);
    f.in.data_cause = SAFETY_CAUSE_STALE;
    assert_int_equal(tick(&f, 1000), SAFETY_MODE_FAULT);
    assert_int_equal(f.out.cause, SAFETY_CAUSE_STALE);
}

static void test_fault_clears_into_hold_after_t_fault_clear_clean_ticks(void **state)
{
    (void)state;
    fixture_t f;
    fx_init(&f, SAFETY_HOLD_FREEZE, false);
    to_track(&f);
    f.in.ik_ok = false;
    assert_int_equal(tick(&f, FAR), SAFETY_MODE_FAULT);
    f.in.ik_ok = true;
    const uint32_t T = f.cfg.t_fault_clear_ticks;
    run(&f, FAR, T - 1u);
    assert_int_equal(f.out.mode, SAFETY_MODE_FAULT);
    assert_int_equal(tick(&f, FAR), SAFETY_MODE_HOLD);
    assert_int_equal(f.out.cause, SAFETY_CAUSE_FAULT_CLEARED);
    assert_false(f.out.task_enabled);
    /* then the normal release: T_release in HOLD, not earlier */
    run(&f, FAR, f.cfg.t_release_ticks - 1u);
    assert_int_equal(f.out.mode, SAFETY_MODE_HOLD);
    assert_int_equal(tick(&f, FAR), SAFETY_MODE_RECOVERY);
}

static void test_fault_with_ack_required_needs_a_fresh_ack_on_a_clean_tick(void **state)
{
    (void)state;
    fixture_t f;
    fx_init(&f, SAFETY_HOLD_FREEZE, true);
    to_track(&f);
    f.in.target_valid = false;
    f.in.ack = true; /* pressed during the fault: does not count, and held down never counts */
    assert_int_equal(tick(&f, FAR), SAFETY_MODE_FAULT);
    f.in.target_valid = true;
    run(&f, FAR, 5u * f.cfg.t_fault_clear_ticks);
    assert_int_equal(f.out.mode, SAFETY_MODE_FAULT);
    f.in.ack = false;
    assert_int_equal(tick(&f, FAR), SAFETY_MODE_FAULT);
    f.in.ack = true; /* a rising edge on a clean tick, clean dwell long done: release */
    assert_int_equal(tick(&f, FAR), SAFETY_MODE_HOLD);
    assert_int_equal(f.out.cause, SAFETY_CAUSE_FAULT_CLEARED);
    /* an ack before the clean dwell is over is remembered until the dwell completes */
    f.in.ack = false;
    f.in.ik_ok = false;
    assert_int_equal(tick(&f, FAR), SAFETY_MODE_FAULT);
    f.in.ik_ok = true;
    f.in.ack = true;
    assert_int_equal(tick(&f, FAR), SAFETY_MODE_FAULT);
    f.in.ack = false;
    run(&f, FAR, f.cfg.t_fault_clear_ticks - 2u);
    assert_int_equal(f.out.mode, SAFETY_MODE_FAULT);
    assert_int_equal(tick(&f, FAR), SAFETY_MODE_HOLD);
}

static void test_hold_policies_set_posture_gain_and_flags(void **state)
{
    (void)state;
    fixture_t f;
    fx_init(&f, SAFETY_HOLD_RESHAPE, false);
    to_track(&f);
    assert_close(f.out.posture_gain, (double)f.cfg.gain_track, 1e-12);
    assert_int_equal(tick(&f, 200000), SAFETY_MODE_HOLD);
    assert_close(f.out.posture_gain, (double)f.cfg.gain_hold, 1e-12);
    assert_true((f.out.flags & SAFETY_FLAG_RESHAPE) != 0u);
    assert_true((f.out.flags & SAFETY_FLAG_FREEZE) == 0u);
    fx_init(&f, SAFETY_HOLD_FREEZE, false);
    to_track(&f);
    assert_int_equal(tick(&f, 200000), SAFETY_MODE_HOLD);
    assert_true(f.out.posture_gain == FW_R(0.0));
    assert_true((f.out.flags & SAFETY_FLAG_FREEZE) != 0u);
    assert_true((f.out.flags & SAFETY_FLAG_RESHAPE) == 0u);
}

static void test_protective_distance_raises_the_stop_and_release_radii_together(void **state)
{
    (void)state;
    fixture_t f;
    fx_init(&f, SAFETY_HOLD_FREEZE, false);
    to_track(&f);
    f.in.r_stop_eff_um = 350000; /* S_p = 0.35 m > r_stop */
    assert_int_equal(tick(&f, 350001), SAFETY_MODE_CAUTION);
    assert_true((f.out.flags & SAFETY_FLAG_SP_ACTIVE) != 0u);
    assert_int_equal(tick(&f, 350000), SAFETY_MODE_HOLD);
    assert_int_equal(f.out.r_stop_eff_um, 350000);
    assert_int_equal(f.out.r_release_eff_um, 380000); /* same 0.03 m hysteresis above it */
    run(&f, 379999, 3u * f.cfg.t_release_ticks);
    assert_int_equal(f.out.mode, SAFETY_MODE_HOLD);
    run(&f, 380000, f.cfg.t_release_ticks);
    assert_int_equal(f.out.mode, SAFETY_MODE_RECOVERY);
    /* an S_p below r_stop never lowers the stop radius */
    f.in.r_stop_eff_um = 100000;
    assert_int_equal(tick(&f, 250000), SAFETY_MODE_HOLD);
    assert_int_equal(f.out.r_stop_eff_um, 250000);
}

static void test_metre_to_micrometre_rounds_toward_safety_and_saturates(void **state)
{
    (void)state;
    int32_t um = 0;
    assert_int_equal(safety_dist_to_um(FW_R(0.2500004), &um), FW_OK);
    assert_int_equal(um, 250000);
    assert_int_equal(safety_dist_to_um(FW_R(-0.0000004), &um), FW_OK);
    assert_int_equal(um, -1); /* floor */
    assert_int_equal(safety_radius_to_um(FW_R(0.2500004), &um), FW_OK);
    assert_int_equal(um, 250001); /* ceil */
    assert_int_equal(safety_dist_to_um(FW_R(1e9), &um), FW_OK);
    assert_int_equal(um, INT32_MAX);
    assert_int_equal(safety_dist_to_um(FW_R(-1e9), &um), FW_OK);
    assert_int_equal(um, INT32_MIN + 1);
    assert_int_equal(safety_dist_to_um((fw_real)NAN, &um), FW_ERR_NANINF);
    assert_int_equal(um, INT32_MIN + 1); /* unknown distance reads as contact */
    assert_int_equal(safety_radius_to_um((fw_real)INFINITY, &um), FW_ERR_NANINF);
    assert_int_equal(um, INT32_MAX); /* unknown radius covers everything */
}

static void test_modes_and_causes_have_distinct_names(void **state)
{
    (void)state;
    for (int i = 0; i < SAFETY_CAUSE_COUNT; i++) {
        assert_string_not_equal(safety_cause_name((safety_cause_t)i), "?");
        for (int j = 0; j < i; j++) {
            assert_string_not_equal(safety_cause_name((safety_cause_t)i),
                                    safety_cause_name((safety_cause_t)j));
        }
        assert_int_equal(safety_cause_is_fault((safety_cause_t)i), i >= SAFETY_CAUSE_NO_DATA);
    }
    assert_string_equal(safety_cause_name((safety_cause_t)999), "?");
    assert_string_equal(safety_mode_name(SAFETY_MODE_RECOVERY), "RECOVERY");
    assert_string_equal(safety_mode_name((safety_mode_t)99), "?");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_default_config_converts_times_to_whole_ticks),
        cmocka_unit_test(test_inconsistent_or_non_finite_config_is_refused),
        cmocka_unit_test(test_corrupted_state_goes_to_fault_internal),
        cmocka_unit_test(test_first_tick_goes_to_hold_or_to_fault),
        cmocka_unit_test(test_stop_is_entered_on_the_first_sample_at_the_stop_radius),
        cmocka_unit_test(test_release_needs_exactly_t_release_ticks_at_or_above_r_release),
        cmocka_unit_test(test_recovery_ramp_is_a_septic_from_0_to_1_in_t_rec_ticks),
        cmocka_unit_test(test_recovery_is_aborted_below_r_release_and_at_the_stop_radius),
        cmocka_unit_test(test_caution_band_has_strict_thresholds_hysteresis_and_dwell),
        cmocka_unit_test(test_caution_speed_falls_smoothly_from_1_to_the_minimum_at_the_stop_radius),
        cmocka_unit_test(test_every_fault_condition_gives_fault_with_its_cause_on_the_same_tick),
        cmocka_unit_test(test_one_overrun_flags_and_two_consecutive_overruns_fault),
        cmocka_unit_test(test_fault_has_priority_over_the_stop_band),
        cmocka_unit_test(test_fault_clears_into_hold_after_t_fault_clear_clean_ticks),
        cmocka_unit_test(test_fault_with_ack_required_needs_a_fresh_ack_on_a_clean_tick),
        cmocka_unit_test(test_hold_policies_set_posture_gain_and_flags),
        cmocka_unit_test(test_protective_distance_raises_the_stop_and_release_radii_together),
        cmocka_unit_test(test_metre_to_micrometre_rounds_toward_safety_and_saturates),
        cmocka_unit_test(test_modes_and_causes_have_distinct_names),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
