/* tests/traj/test_lspb_profile.c - the LSPB time law without pauses (§3.4.2) against its
 * closed form (t_a, t_c, T, triangular case) and the jerk-limited (double-S) optimum, on the
 * 1 ms and 5 ms grids, plus 10,000 seeded random moves. Per-tick checks and tolerances are in
 * lspb_check.h. Duration bound stated and tested:
 *     T_lspb <= N dt <= T_dS + 6 dt <= T_lspb + 2 sddot_max/sdddot_max + 6 dt
 * (N = ticks to s == 1, T_dS the continuous time-optimal jerk-limited duration; the factor 2
 * is 1 when the LSPB cruises for at least sddot_max/sdddot_max). */
#include "lspb_check.h"

/* Continuous time-optimal rest-to-rest duration with bounds V, A, J over progress 1, written
 * in the accel-phase form (Ta = whole acceleration phase, Tv = cruise). */
static double T_double_s(const lc_bounds_t *b)
{
    const double V = b->V, A = b->A, J = b->J;
    const double Ta = (V * J >= A * A) ? (V / A + A / J) : (2.0 * sqrt(V / J));
    const double Tv = 1.0 / V - Ta;
    if (Tv >= 0.0) {
        return 2.0 * Ta + Tv;
    }
    if (1.0 >= 2.0 * A * A * A / (J * J)) {
        const double Tj = A / J;
        return 2.0 * 0.5 * (Tj + sqrt(Tj * Tj + 4.0 / A));
    }
    return 4.0 * cbrt(1.0 / (2.0 * J));
}

/* s of the closed-form LSPB at time t (§3.4.2 piecewise law). */
static double s_lspb(const lc_bounds_t *b, double t)
{
    double t_a, t_c;
    bool tri;
    const double T = lc_T_lspb(b, &t_a, &t_c, &tri);
    const double a = tri ? b->A : b->A;
    const double v = a * t_a;
    if (t <= 0.0) {
        return 0.0;
    }
    if (t < t_a) {
        return 0.5 * a * t * t;
    }
    if (t < t_a + t_c) {
        return 0.5 * a * t_a * t_a + v * (t - t_a);
    }
    if (t < T) {
        return 1.0 - 0.5 * a * (T - t) * (T - t);
    }
    return 1.0;
}

static void fail_case(const lc_case_t *c, const char *what, const lc_result_t *r, long idx)
{
    char buf[400];
    lc_case_str(c, buf, sizeof buf);
    fail_msg("case %ld (%s): %s | %s", idx, buf, what, r->msg);
}

/* Check the duration of a finished run against the closed forms; returns N. */
static long check_run_duration(const lc_case_t *c, const lc_result_t *rr, long idx)
{
    const lc_result_t r = *rr;
    const lc_bounds_t b = lc_bounds(c);
    double t_a, t_c;
    bool tri;
    const double T = lc_T_lspb(&b, &t_a, &t_c, &tri);
    const double T_ds = T_double_s(&b);
    const double N_dt = (double)(r.done_tick + 1) * c->dt;
    const double slack = TOL(1e-9, 1e-4) * T;
    /* Smoothing the LSPB velocity with a box of width tau keeps speed and acceleration and
     * bounds the jerk by (jump of sddot)/tau: the jump is A if the cruise lasts >= tau = A/J,
     * else up to 2A (tau = 2A/J). So T_dS <= T_lspb + A/J or + 2A/J. */
    const double k_tau = (t_c >= b.A / b.J) ? 1.0 : 2.0;
    if (N_dt < T - slack || N_dt > T_ds + 6.0 * c->dt + slack ||
        T_ds > T + k_tau * b.A / b.J + slack) {
        char buf[400];
        lc_case_str(c, buf, sizeof buf);
        fail_msg("case %ld (%s): N dt = %.9g not in [T_lspb = %.9g, T_dS + 6 dt = %.9g] "
                 "or T_dS = %.9g > T_lspb + %g A/J = %.9g",
                 idx, buf, N_dt, T, T_ds + 6.0 * c->dt, T_ds, k_tau, T + k_tau * b.A / b.J);
    }
    return r.done_tick + 1;
}

/* Run a case (full step with pose checks), check every sample and the duration; returns N. */
static long check_duration(const lc_case_t *c, long idx)
{
    lc_result_t r;
    lc_run(c, 4000000L, true, &r);
    if (r.msg[0] != '\0') {
        fail_case(c, "profile", &r, idx);
    }
    return check_run_duration(c, &r, idx);
}

static lc_case_t base_case(double dt)
{
    lc_case_t c = {0};
    c.D = 0.6;
    c.theta = 0.0;
    c.v_max = 0.3;
    c.a_max = 0.6;
    c.j_max = 6500.0; /* the Panda's translational jerk: blends ramp within one tick */
    c.w_max = 2.5;
    c.alpha_max = 25.0;
    c.jw_max = 12500.0;
    c.dt = dt;
    return c;
}

/* Trapezoid: V = 0.5/s, A = 1/s^2: t_a = 0.5 s, t_c = 1.5 s, T = 2.5 s. With the Panda's
 * jerk the discrete profile is the closed form to a few ticks: same phase boundaries and
 * |s_k - s(t_k)| <= 3 dt sdot_max (a shift of at most three ticks). */
static void test_trapezoid_matches_the_closed_form_on_both_grids(void **state)
{
    (void)state;
    const double dts[2] = {1e-3, 5e-3};
    for (int g = 0; g < 2; g++) {
        const lc_case_t c = base_case(dts[g]);
        const lc_bounds_t b = lc_bounds(&c);
        double t_a, t_c;
        bool tri;
        const double T = lc_T_lspb(&b, &t_a, &t_c, &tri);
        assert_false(tri);
        assert_close(t_a, 0.5, 1e-12);
        assert_close(t_c, 1.5, 1e-12);
        assert_close(T, 2.5, 1e-12);
        const long N = check_duration(&c, g);
        assert_le(fabs((double)N * c.dt - T), 4.0 * c.dt);
        traj_lspb_cfg_t cfg = lc_cfg(&c);
        traj_lspb_t l;
        assert_int_equal(traj_lspb_init_line(&l, &cfg, (fw_real)c.D, (fw_real)c.theta), FW_OK);
        double worst = 0.0, v_prev = 0.0;
        long accel_end = -1, decel_start = -1;
        for (long k = 0; k < N; k++) {
            traj_lspb_out_t o;
            assert_int_equal(traj_lspb_step(&l, false, &o), FW_OK);
            const double t = (double)(k + 1) * c.dt;
            worst = fmax(worst, fabs((double)o.s - s_lspb(&b, t)));
            const double a = ((double)o.sdot - v_prev) / c.dt;
            if (accel_end < 0 && a < 0.5 * b.A) {
                accel_end = k;
            }
            if (decel_start < 0 && a < -0.5 * b.A) {
                decel_start = k;
            }
            v_prev = (double)o.sdot;
        }
        assert_le(worst, 3.0 * c.dt * b.V);
        assert_le(fabs((double)accel_end * c.dt - t_a), 2.0 * c.dt);
        assert_le(fabs((double)decel_start * c.dt - (t_a + t_c)), 3.0 * c.dt);
    }
}

/* Triangle: D = 0.1 m with v = 1 m/s, a = 1 m/s^2: V = 10, A = 10, 2 s_a = 10 > 1, so the peak
 * is sqrt(A) = 3.162/s < sdot_max and T = 2/sqrt(A) = 0.632 s (the whole-tick rounding may
 * lower the peak by up to 8 dt/T); one tick at the peak (the
 * accel sign change), no cruise. */
static void test_triangular_case_peaks_at_sqrt_sddot_max_without_cruise(void **state)
{
    (void)state;
    const double dts[2] = {1e-3, 5e-3};
    for (int g = 0; g < 2; g++) {
        lc_case_t c = base_case(dts[g]);
        c.D = 0.1;
        c.v_max = 1.0;
        c.a_max = 1.0;
        const lc_bounds_t b = lc_bounds(&c);
        double t_a, t_c;
        bool tri;
        const double T = lc_T_lspb(&b, &t_a, &t_c, &tri);
        assert_true(tri);
        assert_close(T, 2.0 / sqrt(10.0), 1e-12);
        lc_result_t r;
        lc_run(&c, 100000L, true, &r);
        if (r.msg[0] != '\0') {
            fail_msg("%s", r.msg);
        }
        check_duration(&c, g);
        assert_le(r.sdot_peak, sqrt(b.A) * (1.0 + LC_REL) + b.A * c.dt);
        if (!(r.sdot_peak >= sqrt(b.A) * (1.0 - 8.0 * c.dt / T))) {
            fail_msg("peak %.9g below %.9g", r.sdot_peak, sqrt(b.A) * (1.0 - 8.0 * c.dt / T));
        }
        assert_true(r.sdot_peak < b.V);
        /* count ticks at zero acceleration while moving: exactly the one peak tick */
        traj_lspb_cfg_t cfg = lc_cfg(&c);
        traj_lspb_t l;
        assert_int_equal(traj_lspb_init_line(&l, &cfg, (fw_real)c.D, FW_R(0.0)), FW_OK);
        int zero_accel = 0;
        for (long k = 0; k <= r.done_tick; k++) {
            traj_lspb_out_t o;
            assert_int_equal(traj_lspb_step(&l, false, &o), FW_OK);
            zero_accel += (o.phase == TRAJ_LSPB_CRUISE) ? 1 : 0;
        }
        assert_int_equal(zero_accel, 1);
    }
}

/* Jerk-dominated move (j = 2 m/s^3 on 0.5 m): the blends are long ramps and the duration
 * follows the double-S optimum within 6 ticks, on both grids. */
static void test_jerk_limited_move_follows_the_double_s_duration(void **state)
{
    (void)state;
    const double dts[2] = {1e-3, 5e-3};
    const double jerks[3] = {0.5, 2.0, 20.0};
    for (int g = 0; g < 2; g++) {
        for (int j = 0; j < 3; j++) {
            lc_case_t c = base_case(dts[g]);
            c.D = 0.5;
            c.v_max = 0.8;
            c.a_max = 1.5;
            c.j_max = jerks[j];
            check_duration(&c, g * 3 + j);
        }
    }
}

/* Rotation tighter than translation: theta = 3 rad at w_max = 0.5 rad/s bounds sdot at
 * 1/6 while translation would allow 1.7/0.2 = 8.5; the feed-forward twist keeps both norms
 * within their caps on every tick. */
static void test_rotation_bounds_the_progress_when_it_is_tighter(void **state)
{
    (void)state;
    lc_case_t c = base_case(1e-3);
    c.D = 0.2;
    c.theta = 3.0;
    c.v_max = 1.7;
    c.a_max = 13.0;
    c.w_max = 0.5;
    c.alpha_max = 2.0;
    const lc_bounds_t b = lc_bounds(&c);
    assert_close(b.V, 0.5 / 3.0, 1e-15);
    check_duration(&c, 0);
    traj_lspb_cfg_t cfg = lc_cfg(&c);
    traj_lspb_t l;
    assert_int_equal(traj_lspb_init_line(&l, &cfg, (fw_real)c.D, (fw_real)c.theta), FW_OK);
    assert_close(l.lim.sdot_max, b.V, TOL(1e-15, 1e-7));
    double wpk = 0.0, vpk = 0.0;
    for (int k = 0; k < 100000; k++) {
        traj_lspb_out_t o;
        assert_int_equal(traj_lspb_step(&l, false, &o), FW_OK);
        wpk = fmax(wpk, (double)fw_v3_norm(o.w_B));
        vpk = fmax(vpk, (double)fw_v3_norm(o.v_B));
        if (o.phase == TRAJ_LSPB_DONE) {
            break;
        }
    }
    assert_le(wpk, c.w_max * (1.0 + LC_REL));
    assert_true(wpk >= 0.99 * c.w_max); /* the rotation really is the binding bound */
    assert_le(vpk, c.w_max / c.theta * c.D * (1.0 + LC_REL));
}

/* The plan's integers land exactly: W = n_r m (l + n_c) and the schedule's totals agree. */
static void test_plan_lands_on_whole_ticks_with_exact_integers(void **state)
{
    (void)state;
    lc_case_t c = base_case(1e-3);
    c.j_max = 3.0;
    traj_lspb_cfg_t cfg = lc_cfg(&c);
    traj_lspb_lim_t lim;
    assert_int_equal(traj_lspb_limits(&cfg, (fw_real)c.D, FW_R(0.0), &lim), FW_OK);
    traj_plan_t p;
    traj_sched_t sc;
    assert_int_equal(traj_plan_rest_to_rest(FW_R(0.0), FW_R(1.0), &lim, cfg.dt, &p, &sc), FW_OK);
    const int64_t m = (int64_t)p.n_r + p.n_h;
    const int64_t ell = 2 * (int64_t)p.n_r - 1 + p.n_h;
    assert_true(p.W == (int64_t)p.n_r * m * (ell + p.n_c));
    assert_true(sc.dw == p.W);
    assert_true(sc.du == 0);
    assert_int_equal(sc.ticks, (uint32_t)(2 * ell + p.n_c));
    assert_true(p.n_r > 1u); /* a real jerk ramp */
    assert_le((double)p.q_a, (double)lim.sdddot_max * c.dt * (1.0 + LC_REL));
    assert_le((double)p.q_a * p.n_r, (double)lim.sddot_max * (1.0 + LC_REL));
}

/* D and theta both zero: a defined no-motion result, DONE on the first tick at s = 1. */
static void test_zero_length_move_is_done_at_once(void **state)
{
    (void)state;
    lc_case_t c = base_case(1e-3);
    traj_lspb_cfg_t cfg = lc_cfg(&c);
    traj_lspb_t l;
    assert_int_equal(traj_lspb_init_line(&l, &cfg, FW_R(0.0), FW_R(0.0)), FW_OK);
    for (int k = 0; k < 5; k++) {
        traj_lspb_out_t o;
        assert_int_equal(traj_lspb_step(&l, k == 2, &o), FW_OK);
        assert_true(o.s == FW_R(1.0));
        assert_true(o.sdot == FW_R(0.0));
        assert_int_equal(o.phase, TRAJ_LSPB_DONE);
        assert_true(fw_v3_norm(o.v_B) == FW_R(0.0));
    }
}

/* Random moves: D and theta (each zero 10% of the time), all six bounds log-uniform over the
 * Panda's range and below, either grid. Every sample is checked (lspb_check.h) and the
 * duration bound above holds. Worst values are printed. */
static void test_random_moves_hold_every_bound_and_land_exactly(void **state)
{
    (void)state;
    test_rng_t rng;
    test_rng_seed(&rng, 0x15B5u);
    double worst_a = 0.0, worst_j = 0.0, worst_c = 0.0, worst_excess = 0.0;
    long ticks = 0;
    long checked = 0;
    for (long i = 0; checked < 10000; i++) {
        lc_case_t c = {0};
        c.D = (test_rng_below(&rng, 10u) == 0u) ? 0.0 : pow(10.0, test_rng_uniform(&rng, -4.0, 0.2));
        c.theta = (test_rng_below(&rng, 10u) == 0u) ? 0.0 : pow(10.0, test_rng_uniform(&rng, -3.0, 0.497));
        c.v_max = pow(10.0, test_rng_uniform(&rng, -1.3, 0.23));
        c.a_max = pow(10.0, test_rng_uniform(&rng, -1.0, 1.11));
        c.j_max = pow(10.0, test_rng_uniform(&rng, 0.0, 3.81));
        c.w_max = pow(10.0, test_rng_uniform(&rng, -1.0, 0.4));
        c.alpha_max = pow(10.0, test_rng_uniform(&rng, -0.3, 1.4));
        c.jw_max = pow(10.0, test_rng_uniform(&rng, 0.7, 4.1));
        c.dt = (test_rng_below(&rng, 2u) == 0u) ? 1e-3 : 5e-3;
        if (c.D == 0.0 && c.theta == 0.0) {
            continue; /* the zero-length move has its own test */
        }
        checked++;
        lc_result_t r;
        lc_run(&c, 4000000L, (i % 50) == 0, &r); /* every 50th case through the full step */
        if (r.msg[0] != '\0') {
            fail_case(&c, "profile", &r, i);
        }
        const long N = check_run_duration(&c, &r, i);
        const lc_bounds_t b = lc_bounds(&c);
        worst_excess = fmax(worst_excess, (double)N - T_double_s(&b) / c.dt);
        worst_a = fmax(worst_a, r.worst_a);
        worst_j = fmax(worst_j, r.worst_j);
        worst_c = fmax(worst_c, r.worst_consist);
        ticks += r.ticks;
    }
    printf("random moves: %ld cases, %ld ticks; worst |sddot|/sddot_max = %.12f, |dsddot|/(j dt) = %.12f, "
           "|ds - dt sdot| = %.3g, N - T_dS/dt = %.2f ticks\n",
           checked, ticks, worst_a, worst_j, worst_c, worst_excess);
}

/* The extremes of the integer arithmetic: a 450 000-tick crawl (near TRAJ_LSPB_MAX_TICKS),
 * a 79 s jerk ramp (n_r ~ 79 000, position quanta ~ 1e15), a 10 nm move (capped bounds,
 * three ticks) and a huge-jerk move, each also paused inside a ramp and in the cruise. */
static void test_extreme_moves_still_land_exactly_with_and_without_pauses(void **state)
{
    (void)state;
    lc_case_t cs[4];
    cs[0] = base_case(1e-3);
    cs[0].D = 0.45;
    cs[0].v_max = 0.001;
    cs[1] = base_case(1e-3);
    cs[1].D = 1.0;
    cs[1].v_max = 1.0;
    cs[1].a_max = 1.0;
    cs[1].j_max = 1e-6;
    cs[2] = base_case(5e-3);
    cs[2].D = 1e-8;
    cs[3] = base_case(1e-3);
    cs[3].D = 0.3;
    cs[3].j_max = 1e12;
    for (int i = 0; i < 4; i++) {
        lc_result_t r;
        lc_run(&cs[i], 4000000L, false, &r);
        if (r.msg[0] != '\0') {
            fail_case(&cs[i], "unpaused", &r, i);
        }
        check_run_duration(&cs[i], &r, i);
        const long N = r.done_tick + 1;
        lc_case_t c = cs[i];
        c.nwin = 3;
        c.win[0][0] = N / 50;
        c.win[0][1] = N / 50 + 100;
        c.win[1][0] = N / 2;
        c.win[1][1] = N / 2 + 7;
        c.win[2][0] = N - 3;
        c.win[2][1] = N + 50;
        lc_result_t rp;
        lc_run(&c, 8000000L, false, &rp);
        if (rp.msg[0] != '\0') {
            fail_case(&c, "paused", &rp, i);
        }
        assert_memory_equal(&rp.T_end, &r.T_end, sizeof r.T_end);
    }
}

/* Same inputs, same bits (docs/DESIGN.md §3, determinism). */
static void test_two_runs_give_bit_identical_samples(void **state)
{
    (void)state;
    lc_case_t c = base_case(5e-3);
    c.theta = 1.0;
    c.j_max = 4.0;
    traj_lspb_cfg_t cfg = lc_cfg(&c);
    traj_lspb_t a, b;
    assert_int_equal(traj_lspb_init_line(&a, &cfg, (fw_real)c.D, (fw_real)c.theta), FW_OK);
    assert_int_equal(traj_lspb_init_line(&b, &cfg, (fw_real)c.D, (fw_real)c.theta), FW_OK);
    for (int k = 0; k < 2000; k++) {
        traj_lspb_out_t oa, ob;
        memset(&oa, 0, sizeof oa); /* padding bytes too */
        memset(&ob, 0, sizeof ob);
        const bool p = (k >= 100 && k < 180);
        assert_int_equal(traj_lspb_step(&a, p, &oa), FW_OK);
        assert_int_equal(traj_lspb_step(&b, p, &ob), FW_OK);
        assert_memory_equal(&oa, &ob, sizeof oa);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_trapezoid_matches_the_closed_form_on_both_grids),
        cmocka_unit_test(test_triangular_case_peaks_at_sqrt_sddot_max_without_cruise),
        cmocka_unit_test(test_jerk_limited_move_follows_the_double_s_duration),
        cmocka_unit_test(test_rotation_bounds_the_progress_when_it_is_tighter),
        cmocka_unit_test(test_plan_lands_on_whole_ticks_with_exact_integers),
        cmocka_unit_test(test_zero_length_move_is_done_at_once),
        cmocka_unit_test(test_random_moves_hold_every_bound_and_land_exactly),
        cmocka_unit_test(test_extreme_moves_still_land_exactly_with_and_without_pauses),
        cmocka_unit_test(test_two_runs_give_bit_identical_samples),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
