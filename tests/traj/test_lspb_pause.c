/* tests/traj/test_lspb_pause.c - pause/resume of the LSPB (§3.4.2, §4.4.6): a pause at any
 * tick (blends included) stops within the acceleration and jerk bounds, holds s bit for bit,
 * resumes continuously, and ends exactly where the unpaused run ends (s == 1, same end pose
 * bits). A new goal during a pause restarts from the current pose. 10,000 seeded random
 * cases. Every sample is checked by lspb_check.h (tolerances stated there).
 *
 * Stop-time bound (stated and tested): from the request at (sdot0, sddot0) the profile is at
 * rest within
 *     (sdot0 + max(sddot0,0)^2 / (2 J)) / A + (|sddot0| + 2 A) / J     + 4 ticks,
 * the continuous ramp-hold-ramp stop at the bounds A = sddot_max, J = sdddot_max, plus the
 * whole-tick rounding of its three phases and the one repeated tick that lands sdot on 0. */
#include "lspb_check.h"

#include "fw_fault.h"
#include "fw_so3.h"

#define STOP_SLACK_TICKS 4.0

static void fail_case(const lc_case_t *c, const char *what, const char *msg, long idx)
{
    char buf[500];
    lc_case_str(c, buf, sizeof buf);
    fail_msg("case %ld (%s): %s | %s", idx, buf, what, msg);
}

/* The paused run must pass every per-tick check, stop in time and end on the unpaused end
 * pose, bit for bit. */
static long check_paused_against_unpaused(const lc_case_t *c, const lc_result_t *ref, bool full,
                                          long idx, double *worst_excess)
{
    lc_result_t r;
    lc_run(c, 8000000L, full, &r);
    if (r.msg[0] != '\0') {
        fail_case(c, "paused run", r.msg, idx);
    }
    if (memcmp(&r.T_end, &ref->T_end, sizeof r.T_end) != 0) {
        fail_case(c, "end pose differs from the unpaused run", "", idx);
    }
    if (r.done_tick < ref->done_tick) {
        fail_case(c, "paused run finished before the unpaused one", "", idx);
    }
    if (r.worst_stop_excess > STOP_SLACK_TICKS) {
        char m[120];
        snprintf(m, sizeof m, "stop took %.2f ticks beyond the bound", r.worst_stop_excess);
        fail_case(c, "stop too slow", m, idx);
    }
    *worst_excess = fmax(*worst_excess, r.worst_stop_excess);
    return r.ticks;
}

static lc_case_t short_case(double dt, double j_max)
{
    lc_case_t c = {0};
    c.D = 0.3;
    c.theta = 0.8;
    c.v_max = 0.5;
    c.a_max = 2.0;
    c.j_max = j_max;
    c.w_max = 1.5;
    c.alpha_max = 6.0;
    c.jw_max = 10.0 * j_max;
    c.dt = dt;
    return c;
}

/* Every tick of the move as the pause tick (inside the jerk ramps, the blends, the cruise and
 * the final deceleration), each with a long pause (released after rest) and a 2-tick pause
 * (released while still braking), on both grids and with a slow and a fast jerk. */
static void test_pause_at_every_tick_stops_holds_resumes_and_ends_on_the_same_pose(void **state)
{
    (void)state;
    const double dts[2] = {1e-3, 5e-3};
    const double jerks[2] = {3.0, 200.0};
    double worst = 0.0;
    long runs = 0;
    for (int g = 0; g < 2; g++) {
        for (int j = 0; j < 2; j++) {
            const lc_case_t base = short_case(dts[g], jerks[j]);
            lc_result_t ref;
            lc_run(&base, 1000000L, true, &ref);
            if (ref.msg[0] != '\0') {
                fail_case(&base, "unpaused run", ref.msg, 0);
            }
            for (long k0 = 0; k0 <= ref.done_tick + 1; k0++) {
                const long lens[2] = {2, 57};
                for (int q = 0; q < 2; q++) {
                    lc_case_t c = base;
                    c.nwin = 1;
                    c.win[0][0] = k0;
                    c.win[0][1] = k0 + lens[q];
                    check_paused_against_unpaused(&c, &ref, (k0 % 97) == 0, k0, &worst);
                    runs++;
                }
            }
        }
    }
    printf("pause at every tick: %ld runs, worst stop %.2f ticks beyond the bound\n", runs, worst);
}

/* Pausing from the first tick: s stays exactly 0 and the pose stays the start pose. */
static void test_pause_from_the_first_tick_holds_the_start_exactly(void **state)
{
    (void)state;
    lc_case_t c = short_case(1e-3, 50.0);
    traj_lspb_cfg_t cfg = lc_cfg(&c);
    traj_lspb_t l;
    assert_int_equal(traj_lspb_init_line(&l, &cfg, (fw_real)c.D, (fw_real)c.theta), FW_OK);
    for (int k = 0; k < 20; k++) {
        traj_lspb_out_t o;
        assert_int_equal(traj_lspb_step(&l, true, &o), FW_OK);
        assert_true(o.s == FW_R(0.0));
        assert_true(o.sdot == FW_R(0.0));
        assert_int_equal(o.phase, TRAJ_LSPB_HOLD);
        const fw_tf_t I = fw_tf_identity();
        assert_memory_equal(&o.T_B_des, &I, sizeof I);
    }
    traj_lspb_out_t o;
    assert_int_equal(traj_lspb_step(&l, false, &o), FW_OK);
    assert_int_equal(o.phase, TRAJ_LSPB_ACCEL); /* resumes on the tick the pause drops */
    assert_true(o.s > FW_R(0.0));
}

/* A 2-tick pause during the cruise: the stop runs to rest anyway, then exactly one tick at
 * rest with sddot = 0 (the jerk bound forbids -q_a -> +q_a in one tick), then the resume. */
static void test_pause_dropped_while_braking_finishes_the_stop_then_resumes(void **state)
{
    (void)state;
    lc_case_t c = short_case(1e-3, 20.0);
    traj_lspb_cfg_t cfg = lc_cfg(&c);
    traj_lspb_t l;
    assert_int_equal(traj_lspb_init_line(&l, &cfg, (fw_real)c.D, (fw_real)c.theta), FW_OK);
    long k = 0, k_rest = -1;
    traj_lspb_sample_t o;
    for (; k < 100000; k++) {
        assert_int_equal(traj_lspb_advance(&l, false, &o), FW_OK);
        if (o.phase == TRAJ_LSPB_CRUISE) {
            break;
        }
    }
    const long k0 = k + 1;
    double v_prev = (double)o.sdot;
    for (k = k0; k < k0 + 100000; k++) {
        assert_int_equal(traj_lspb_advance(&l, k < k0 + 2, &o), FW_OK);
        if (k_rest < 0) {
            assert_true((double)o.sdot <= v_prev || k < k0 + 1); /* braking */
            if (o.sdot == FW_R(0.0)) {
                k_rest = k;
                assert_int_equal(o.phase, TRAJ_LSPB_HOLD);
            }
        } else if (k == k_rest + 1) {
            assert_int_equal(o.phase, TRAJ_LSPB_HOLD);
            assert_true(o.sddot == FW_R(0.0));
        } else {
            assert_int_equal(o.phase, TRAJ_LSPB_ACCEL);
            assert_true(o.sdot > FW_R(0.0));
            break;
        }
        v_prev = (double)o.sdot;
    }
    assert_true(k_rest > k0 + 2);
}

/* Random moves and 1..3 random pause windows (1..150 ticks) anywhere in (and past) the move.
 * One case in 25 uses random start/goal poses and the full step (pose and twist checked every
 * tick);
 * the end pose is compared with the unpaused run's end pose, bit for bit. */
static void test_random_pause_windows_hold_every_bound_and_end_on_the_same_pose(void **state)
{
    (void)state;
    test_rng_t rng;
    test_rng_seed(&rng, 0xA5E5u);
    double worst = 0.0;
    long ticks = 0;
    long checked = 0;
    for (long i = 0; checked < 10000; i++) {
        lc_case_t c = {0};
        c.v_max = pow(10.0, test_rng_uniform(&rng, -1.3, 0.23));
        c.a_max = pow(10.0, test_rng_uniform(&rng, -1.0, 1.11));
        c.j_max = pow(10.0, test_rng_uniform(&rng, 0.0, 3.81));
        c.w_max = pow(10.0, test_rng_uniform(&rng, -1.0, 0.4));
        c.alpha_max = pow(10.0, test_rng_uniform(&rng, -0.3, 1.4));
        c.jw_max = pow(10.0, test_rng_uniform(&rng, 0.7, 4.1));
        c.dt = (test_rng_below(&rng, 2u) == 0u) ? 1e-3 : 5e-3;
        const bool poses = (i % 25) == 0;
        if (poses) {
            c.use_goal = true;
            c.T0.p = fw_v3((fw_real)test_rng_uniform(&rng, 0.2, 0.7),
                           (fw_real)test_rng_uniform(&rng, -0.4, 0.4),
                           (fw_real)test_rng_uniform(&rng, 0.1, 0.8));
            c.T1.p = fw_v3((fw_real)test_rng_uniform(&rng, 0.2, 0.7),
                           (fw_real)test_rng_uniform(&rng, -0.4, 0.4),
                           (fw_real)test_rng_uniform(&rng, 0.1, 0.8));
            const fw_vec3_t w0 = fw_v3((fw_real)test_rng_normal(&rng), (fw_real)test_rng_normal(&rng),
                                       (fw_real)test_rng_normal(&rng));
            const fw_vec3_t w1 = fw_v3((fw_real)test_rng_normal(&rng), (fw_real)test_rng_normal(&rng),
                                       (fw_real)test_rng_normal(&rng));
            c.T0.R = fw_so3_exp(w0);
            c.T1.R = fw_so3_exp(w1);
            lc_derive_move(&c);
        } else {
            c.D = (test_rng_below(&rng, 10u) == 0u) ? 0.0 : pow(10.0, test_rng_uniform(&rng, -4.0, 0.2));
            c.theta = (test_rng_below(&rng, 10u) == 0u) ? 0.0
                                                         : pow(10.0, test_rng_uniform(&rng, -3.0, 0.497));
        }
        if (c.D <= 1e-9 && c.theta <= 1e-9) {
            continue;
        }
        checked++;
        /* The unpaused reference: run it (1 case in 5, and every pose case); otherwise take
         * its tick count from the plan and its end pose from the path at s = 1, which the
         * profile tests show the unpaused run reaches. */
        lc_result_t ref;
        if (poses || (i % 5) == 1) {
            lc_run(&c, 4000000L, poses, &ref);
            if (ref.msg[0] != '\0') {
                fail_case(&c, "unpaused run", ref.msg, i);
            }
        } else {
            memset(&ref, 0, sizeof ref);
            const traj_lspb_cfg_t cfg = lc_cfg(&c);
            traj_lspb_t l;
            assert_int_equal(traj_lspb_init_line(&l, &cfg, (fw_real)c.D, (fw_real)c.theta), FW_OK);
            ref.done_tick = (long)l.sched.ticks - 1;
            traj_path_pose(&l.path, FW_R(1.0), &ref.T_end);
        }
        c.nwin = 1 + (int)test_rng_below(&rng, 3u);
        long k = 0;
        for (int w = 0; w < c.nwin; w++) {
            const long span = ref.done_tick + 10 - k;
            k += (span > 1) ? (long)test_rng_below(&rng, (uint32_t)(span / (c.nwin - w) + 1)) : 0;
            c.win[w][0] = k;
            c.win[w][1] = k + 1 + (long)test_rng_below(&rng, 150u);
            k = c.win[w][1];
        }
        ticks += ref.ticks + check_paused_against_unpaused(&c, &ref, poses, i, &worst);
    }
    printf("random pauses: %ld cases, %ld ticks, worst stop %.2f ticks beyond the bound\n", checked,
           ticks, worst);
}

/* §3.4.2 last paragraph: a new goal while held starts from the current reference pose. The
 * pose stays bit-identical through the switch and the rest of the pause; the resumed move
 * ends exactly on the new goal, within the bounds of the new segment. */
static void test_new_goal_during_pause_restarts_from_the_current_pose(void **state)
{
    (void)state;
    const double dts[2] = {1e-3, 5e-3};
    for (int g = 0; g < 2; g++) {
        lc_case_t c = short_case(dts[g], 30.0);
        c.use_goal = true;
        c.T0.R = fw_m3_rot_z(FW_R(0.3));
        c.T0.p = fw_v3(FW_R(0.4), FW_R(-0.2), FW_R(0.5));
        c.T1.R = fw_m3_rot_x(FW_R(1.1));
        c.T1.p = fw_v3(FW_R(0.6), FW_R(0.1), FW_R(0.3));
        const traj_lspb_cfg_t cfg = lc_cfg(&c);
        traj_lspb_t l;
        const traj_goal_t goal = {c.T0, c.T1};
        assert_int_equal(traj_lspb_init(&l, &cfg, &goal), FW_OK);
        traj_lspb_out_t o;
        long k = 0;
        for (; k < 150; k++) {
            assert_int_equal(traj_lspb_step(&l, false, &o), FW_OK);
        }
        fw_tf_t G2;
        G2.R = fw_m3_rot_z(FW_R(-0.9));
        G2.p = fw_v3(FW_R(0.3), FW_R(0.3), FW_R(0.6));
        assert_int_equal(traj_lspb_set_goal(&l, &G2), FW_ERR_STATE); /* not while moving */
        while (o.phase != TRAJ_LSPB_HOLD) {
            assert_int_equal(traj_lspb_step(&l, true, &o), FW_OK);
        }
        const fw_tf_t T_hold = o.T_B_des;
        const double s_hold = (double)o.s;
        assert_true(s_hold > 0.0 && s_hold < 1.0);
        assert_int_equal(traj_lspb_set_goal(&l, &G2), FW_OK);
        for (int q = 0; q < 10; q++) {
            assert_int_equal(traj_lspb_step(&l, true, &o), FW_OK);
            assert_memory_equal(&o.T_B_des, &T_hold, sizeof T_hold);
            assert_true(o.s == FW_R(0.0));
        }
        /* the rest is a fresh move from the hold pose to G2: check it like any move */
        lc_case_t c2 = c;
        c2.T0 = T_hold;
        c2.T1 = G2;
        lc_derive_move(&c2);
        const lc_bounds_t b = lc_bounds(&c2);
        double v_prev = 0.0, a_prev = 0.0;
        for (k = 0; k < 100000; k++) {
            assert_int_equal(traj_lspb_step(&l, false, &o), FW_OK);
            const double a = ((double)o.sdot - v_prev) / c.dt;
            assert_le(fabs(a), b.A * (1.0 + LC_REL) + 4.0 * LC_EPS * b.V / c.dt);
            assert_le(fabs(a - a_prev), b.J * c.dt * (1.0 + LC_REL) + 8.0 * LC_EPS * b.V / c.dt);
            assert_le((double)o.sdot, b.V * (1.0 + LC_REL));
            v_prev = (double)o.sdot;
            a_prev = a;
            if (o.phase == TRAJ_LSPB_DONE) {
                break;
            }
        }
        assert_int_equal(o.phase, TRAJ_LSPB_DONE);
        assert_memory_equal(&o.T_B_des, &G2, sizeof G2);
    }
}

/* Resume uses the bounds in force: halving v_max while held halves the resumed peak speed. */
static void test_resume_replans_with_the_bounds_in_force(void **state)
{
    (void)state;
    lc_case_t c = short_case(1e-3, 50.0);
    c.theta = 0.0;
    c.D = 1.0;
    traj_lspb_cfg_t cfg = lc_cfg(&c);
    traj_lspb_t l;
    assert_int_equal(traj_lspb_init_line(&l, &cfg, (fw_real)c.D, FW_R(0.0)), FW_OK);
    traj_lspb_sample_t o;
    double peak_before = 0.0, peak_after = 0.0;
    for (int k = 0; k < 1500; k++) {
        assert_int_equal(traj_lspb_advance(&l, false, &o), FW_OK);
        peak_before = fmax(peak_before, (double)o.sdot);
    }
    assert_close(peak_before, c.v_max / c.D, 1e-6);
    while (o.phase != TRAJ_LSPB_HOLD) {
        assert_int_equal(traj_lspb_advance(&l, true, &o), FW_OK);
    }
    traj_lspb_cfg_t slow = cfg;
    slow.v_max = cfg.v_max * FW_R(0.5);
    slow.dt = FW_R(0.005);
    assert_int_equal(traj_lspb_set_limits(&l, &slow), FW_ERR_ARG); /* the period is fixed */
    slow.dt = cfg.dt;
    assert_int_equal(traj_lspb_set_limits(&l, &slow), FW_OK);
    for (int k = 0; k < 100000 && o.phase != TRAJ_LSPB_DONE; k++) {
        assert_int_equal(traj_lspb_advance(&l, false, &o), FW_OK);
        peak_after = fmax(peak_after, (double)o.sdot);
    }
    assert_true(o.s == FW_R(1.0));
    assert_le(peak_after, 0.5 * c.v_max / c.D * (1.0 + LC_REL));
    assert_true(peak_after > 0.45 * c.v_max / c.D);
}

/* traj_lspb_halt (the controller's joint-space stop ended while the profile still moved): in
 * the cruise and in the middle of a pause's brake the profile stops where it is, s held bit for
 * bit at sdot = 0 while the pause lasts; the release re-plans the rest and lands on s = 1
 * exactly. A profile at rest, or one not yet moving, is left unchanged. */
static void test_halt_stops_the_profile_where_it_is_and_the_release_finishes_the_move(void **state)
{
    (void)state;
    lc_case_t c = short_case(1e-3, 20.0);
    traj_lspb_cfg_t cfg = lc_cfg(&c);
    for (int brake_ticks = 0; brake_ticks <= 3; brake_ticks += 3) {
        traj_lspb_t l;
        assert_int_equal(traj_lspb_init_line(&l, &cfg, (fw_real)c.D, (fw_real)c.theta), FW_OK);
        traj_lspb_t fresh = l;
        assert_int_equal(traj_lspb_halt(&l), FW_OK); /* not yet moving: unchanged */
        assert_memory_equal(&l, &fresh, sizeof l);
        traj_lspb_sample_t o;
        o.phase = TRAJ_LSPB_ACCEL;
        for (int k = 0; k < 100000 && o.phase != TRAJ_LSPB_CRUISE; k++) {
            assert_int_equal(traj_lspb_advance(&l, false, &o), FW_OK);
        }
        for (int k = 0; k < brake_ticks; k++) { /* 0: halt in the cruise; 3: in the brake */
            assert_int_equal(traj_lspb_advance(&l, true, &o), FW_OK);
            assert_int_equal(o.phase, TRAJ_LSPB_BRAKE);
        }
        assert_true(o.sdot > FW_R(0.0));
        const fw_real s_halt = o.s;
        assert_int_equal(traj_lspb_halt(&l), FW_OK);
        for (int k = 0; k < 50; k++) {
            assert_int_equal(traj_lspb_advance(&l, true, &o), FW_OK);
            assert_int_equal(o.phase, TRAJ_LSPB_HOLD);
            assert_true(o.s == s_halt);
            assert_true(o.sdot == FW_R(0.0));
        }
        traj_lspb_t held = l;
        assert_int_equal(traj_lspb_halt(&l), FW_OK); /* at rest: unchanged */
        assert_memory_equal(&l, &held, sizeof l);
        int k = 0;
        for (; k < 100000 && o.phase != TRAJ_LSPB_DONE; k++) {
            assert_int_equal(traj_lspb_advance(&l, false, &o), FW_OK);
            assert_true(o.s >= s_halt);
        }
        assert_true(o.s == FW_R(1.0));
        assert_true(o.sdot == FW_R(0.0));
    }
    assert_int_equal(traj_lspb_halt(NULL), FW_ERR_ARG);
    fw_fault_clear();
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_pause_at_every_tick_stops_holds_resumes_and_ends_on_the_same_pose),
        cmocka_unit_test(test_pause_from_the_first_tick_holds_the_start_exactly),
        cmocka_unit_test(test_pause_dropped_while_braking_finishes_the_stop_then_resumes),
        cmocka_unit_test(test_random_pause_windows_hold_every_bound_and_end_on_the_same_pose),
        cmocka_unit_test(test_new_goal_during_pause_restarts_from_the_current_pose),
        cmocka_unit_test(test_resume_replans_with_the_bounds_in_force),
        cmocka_unit_test(test_halt_stops_the_profile_where_it_is_and_the_release_finishes_the_move),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
