/* tests/traj/test_lspb_bad_input.c - bad input to the LSPB gives an error status and a
 * defined no-motion result, never NaN (docs/DESIGN.md §4, house rules):
 *   zero / negative bound, dt out of range, negative D or theta  -> FW_ERR_ARG, INVALID
 *   NaN / Inf bound, D, theta or goal pose                       -> FW_ERR_NANINF, INVALID
 *   goal rotation not orthonormal                                 -> FW_ERR_ARG, INVALID
 *   move longer than TRAJ_LSPB_MAX_TICKS                          -> FW_ERR_RANGE, INVALID
 *   D and theta both zero                                         -> FW_OK, DONE at s = 1
 *   pause windows empty, out of order or overlapping             -> FW_ERR_ARG
 *   new goal while moving                                         -> FW_ERR_STATE, move kept
 * An INVALID object answers every step with FW_ERR_STATE and s = 0, sdot = 0, identity
 * pose, zero twist. */
#include "test_support.h"

#include <string.h>

#include "traj.h"

static traj_lspb_cfg_t good_cfg(void)
{
    traj_lspb_cfg_t c;
    c.dt = FW_R(0.001);
    c.v_max = FW_R(0.5);
    c.a_max = FW_R(2.0);
    c.j_max = FW_R(50.0);
    c.w_max = FW_R(1.0);
    c.alpha_max = FW_R(4.0);
    c.jw_max = FW_R(100.0);
    return c;
}

static fw_real *field(traj_lspb_cfg_t *c, int i)
{
    fw_real *f[7] = {&c->dt, &c->v_max, &c->a_max, &c->j_max, &c->w_max, &c->alpha_max, &c->jw_max};
    return f[i];
}

static const char *const FIELD_NAMES[7] = {"dt", "v_max", "a_max", "j_max", "w_max", "alpha_max", "jw_max"};

/* The object refuses to move: every step says FW_ERR_STATE with a finite rest output. */
static void assert_no_motion(traj_lspb_t *l, const char *what)
{
    for (int k = 0; k < 3; k++) {
        traj_lspb_out_t o;
        memset(&o, 0xff, sizeof o); /* NaN patterns: the step must overwrite everything */
        const fw_status_t st = traj_lspb_step(l, k == 1, &o);
        if (st != FW_ERR_STATE || o.phase != TRAJ_LSPB_INVALID || o.s != FW_R(0.0) ||
            o.sdot != FW_R(0.0) || o.sddot != FW_R(0.0) || fw_v3_norm(o.v_B) != FW_R(0.0) ||
            fw_v3_norm(o.w_B) != FW_R(0.0) || !fw_m3_isfinite(&o.T_B_des.R) ||
            !fw_v3_isfinite(o.T_B_des.p)) {
            fail_msg("%s: step %d gave status %s phase %d s=%g sdot=%g", what, k,
                     fw_status_name(st), (int)o.phase, (double)o.s, (double)o.sdot);
        }
    }
}

static void test_zero_or_negative_bounds_are_refused_without_motion(void **state)
{
    (void)state;
    const double bad[3] = {0.0, -1.0, -1e-30};
    for (int i = 0; i < 7; i++) {
        for (int b = 0; b < 3; b++) {
            traj_lspb_cfg_t c = good_cfg();
            *field(&c, i) = (fw_real)bad[b];
            traj_lspb_t l;
            const fw_status_t st = traj_lspb_init_line(&l, &c, FW_R(0.3), FW_R(0.5));
            if (st != FW_ERR_ARG) {
                fail_msg("%s = %g: init returned %s, expected bad_arg", FIELD_NAMES[i], bad[b],
                         fw_status_name(st));
            }
            assert_no_motion(&l, FIELD_NAMES[i]);
            assert_int_equal(traj_lspb_cfg_check(&c), FW_ERR_ARG);
        }
    }
}

static void test_nan_or_inf_bounds_are_refused_without_motion(void **state)
{
    (void)state;
    const fw_real bad[3] = {(fw_real)NAN, (fw_real)INFINITY, (fw_real)-INFINITY};
    for (int i = 0; i < 7; i++) {
        for (int b = 0; b < 3; b++) {
            traj_lspb_cfg_t c = good_cfg();
            *field(&c, i) = bad[b];
            traj_lspb_t l;
            assert_int_equal(traj_lspb_init_line(&l, &c, FW_R(0.3), FW_R(0.5)), FW_ERR_NANINF);
            assert_no_motion(&l, FIELD_NAMES[i]);
        }
    }
}

static void test_control_period_outside_its_range_is_refused(void **state)
{
    (void)state;
    const double bad[4] = {1e-7, 0.2, 1.0, 9e-6};
    for (int b = 0; b < 4; b++) {
        traj_lspb_cfg_t c = good_cfg();
        c.dt = (fw_real)bad[b];
        traj_lspb_t l;
        assert_int_equal(traj_lspb_init_line(&l, &c, FW_R(0.3), FW_R(0.0)), FW_ERR_ARG);
        assert_no_motion(&l, "dt");
    }
}

static void test_bad_move_size_is_refused(void **state)
{
    (void)state;
    const traj_lspb_cfg_t c = good_cfg();
    traj_lspb_t l;
    assert_int_equal(traj_lspb_init_line(&l, &c, FW_R(-0.1), FW_R(0.0)), FW_ERR_ARG);
    assert_no_motion(&l, "negative D");
    assert_int_equal(traj_lspb_init_line(&l, &c, FW_R(0.1), FW_R(-0.2)), FW_ERR_ARG);
    assert_no_motion(&l, "negative theta");
    assert_int_equal(traj_lspb_init_line(&l, &c, (fw_real)NAN, FW_R(0.0)), FW_ERR_NANINF);
    assert_no_motion(&l, "NaN D");
    assert_int_equal(traj_lspb_init_line(&l, &c, FW_R(0.0), (fw_real)INFINITY), FW_ERR_NANINF);
    assert_no_motion(&l, "Inf theta");
}

static traj_goal_t good_goal(void)
{
    traj_goal_t g;
    g.T_B_start.R = fw_m3_rot_z(FW_R(0.2));
    g.T_B_start.p = fw_v3(FW_R(0.4), FW_R(0.0), FW_R(0.5));
    g.T_B_goal.R = fw_m3_rot_x(FW_R(0.7));
    g.T_B_goal.p = fw_v3(FW_R(0.5), FW_R(0.2), FW_R(0.4));
    return g;
}

static void test_nan_goal_or_broken_rotation_is_refused_without_motion(void **state)
{
    (void)state;
    const traj_lspb_cfg_t c = good_cfg();
    traj_lspb_t l;
    for (int i = 0; i < 3; i++) {
        traj_goal_t g = good_goal();
        g.T_B_goal.p.v[i] = (fw_real)NAN;
        assert_int_equal(traj_lspb_init(&l, &c, &g), FW_ERR_NANINF);
        assert_no_motion(&l, "NaN goal position");
        g = good_goal();
        g.T_B_start.R.m[i][(i + 1) % 3] = (fw_real)INFINITY;
        assert_int_equal(traj_lspb_init(&l, &c, &g), FW_ERR_NANINF);
        assert_no_motion(&l, "Inf start rotation");
    }
    traj_goal_t g = good_goal();
    g.T_B_goal.R.m[0][0] *= FW_R(1.01); /* not orthonormal */
    assert_int_equal(traj_lspb_init(&l, &c, &g), FW_ERR_ARG);
    assert_no_motion(&l, "non-orthonormal goal");
    g = good_goal();
    for (int j = 0; j < 3; j++) {
        g.T_B_goal.R.m[j][2] = -g.T_B_goal.R.m[j][2]; /* a reflection, det = -1 */
    }
    assert_int_equal(traj_lspb_init(&l, &c, &g), FW_ERR_ARG);
    assert_no_motion(&l, "reflection");
    assert_int_equal(traj_lspb_init(&l, &c, NULL), FW_ERR_ARG);
    assert_no_motion(&l, "NULL goal");
    assert_int_equal(traj_lspb_init(NULL, &c, &g), FW_ERR_ARG);
}

/* D and theta both zero (identical poses): no motion, done at s = 1 on the first tick, the
 * pose is the goal. */
static void test_identical_start_and_goal_is_done_at_once(void **state)
{
    (void)state;
    const traj_lspb_cfg_t c = good_cfg();
    traj_goal_t g = good_goal();
    g.T_B_goal = g.T_B_start;
    traj_lspb_t l;
    assert_int_equal(traj_lspb_init(&l, &c, &g), FW_OK);
    for (int k = 0; k < 4; k++) {
        traj_lspb_out_t o;
        assert_int_equal(traj_lspb_step(&l, false, &o), FW_OK);
        assert_int_equal(o.phase, TRAJ_LSPB_DONE);
        assert_true(o.s == FW_R(1.0) && o.sdot == FW_R(0.0));
        assert_memory_equal(&o.T_B_des, &g.T_B_goal, sizeof g.T_B_goal);
    }
}

static void test_move_longer_than_the_plan_limit_is_refused(void **state)
{
    (void)state;
    traj_lspb_cfg_t c = good_cfg();
    c.v_max = FW_R(1e-4); /* 1 m at 0.1 mm/s: 10^4 s > 500 s */
    traj_lspb_t l;
    assert_int_equal(traj_lspb_init_line(&l, &c, FW_R(1.0), FW_R(0.0)), FW_ERR_RANGE);
    assert_no_motion(&l, "too long");
    c.v_max = FW_R(0.5);
    c.j_max = FW_R(1e-9); /* jerk so small the ramps alone last ~10^3 s */
    assert_int_equal(traj_lspb_init_line(&l, &c, FW_R(1.0), FW_R(0.0)), FW_ERR_RANGE);
    assert_no_motion(&l, "tiny jerk");
}

static void test_new_goal_while_moving_is_refused_and_the_move_goes_on(void **state)
{
    (void)state;
    const traj_lspb_cfg_t c = good_cfg();
    const traj_goal_t g = good_goal();
    traj_lspb_t a, b;
    assert_int_equal(traj_lspb_init(&a, &c, &g), FW_OK);
    assert_int_equal(traj_lspb_init(&b, &c, &g), FW_OK);
    fw_tf_t other = g.T_B_start;
    other.p.v[2] = FW_R(0.9);
    for (int k = 0; k < 3000; k++) {
        traj_lspb_out_t oa, ob;
        memset(&oa, 0, sizeof oa);
        memset(&ob, 0, sizeof ob);
        if (k == 200) {
            assert_int_equal(traj_lspb_set_goal(&a, &other), FW_ERR_STATE);
        }
        assert_int_equal(traj_lspb_step(&a, false, &oa), FW_OK);
        assert_int_equal(traj_lspb_step(&b, false, &ob), FW_OK);
        assert_memory_equal(&oa, &ob, sizeof oa);
    }
}

/* A bad new goal while held: refused, the old move is kept and resumes to the old goal. */
static void test_bad_new_goal_while_held_keeps_the_old_move(void **state)
{
    (void)state;
    const traj_lspb_cfg_t c = good_cfg();
    const traj_goal_t g = good_goal();
    traj_lspb_t l;
    assert_int_equal(traj_lspb_init(&l, &c, &g), FW_OK);
    traj_lspb_out_t o;
    for (int k = 0; k < 300; k++) {
        assert_int_equal(traj_lspb_step(&l, k >= 100, &o), FW_OK);
    }
    assert_int_equal(o.phase, TRAJ_LSPB_HOLD);
    const fw_real s_hold = o.s;
    fw_tf_t bad = g.T_B_goal;
    bad.p.v[0] = (fw_real)NAN;
    assert_int_equal(traj_lspb_set_goal(&l, &bad), FW_ERR_NANINF);
    assert_int_equal(traj_lspb_set_goal(&l, NULL), FW_ERR_ARG);
    traj_lspb_cfg_t badc = c;
    badc.a_max = FW_R(-1.0);
    assert_int_equal(traj_lspb_set_limits(&l, &badc), FW_ERR_ARG);
    assert_int_equal(traj_lspb_step(&l, true, &o), FW_OK);
    assert_true(o.s == s_hold);
    for (int k = 0; k < 20000 && o.phase != TRAJ_LSPB_DONE; k++) {
        assert_int_equal(traj_lspb_step(&l, false, &o), FW_OK);
        assert_true(fw_isfinite(o.s) && fw_isfinite(o.sdot));
    }
    assert_int_equal(o.phase, TRAJ_LSPB_DONE);
    assert_memory_equal(&o.T_B_des, &g.T_B_goal, sizeof g.T_B_goal);
}

static void test_pause_windows_out_of_order_are_refused(void **state)
{
    (void)state;
    const traj_window_t ok[3] = {{10u, 20u}, {20u, 25u}, {40u, 41u}};
    assert_int_equal(traj_windows_check(ok, 3u), FW_OK);
    assert_int_equal(traj_windows_check(NULL, 0u), FW_OK);
    const traj_window_t reversed[1] = {{20u, 10u}};
    assert_int_equal(traj_windows_check(reversed, 1u), FW_ERR_ARG);
    const traj_window_t empty[1] = {{7u, 7u}};
    assert_int_equal(traj_windows_check(empty, 1u), FW_ERR_ARG);
    const traj_window_t unordered[2] = {{30u, 40u}, {10u, 20u}};
    assert_int_equal(traj_windows_check(unordered, 2u), FW_ERR_ARG);
    const traj_window_t overlap[2] = {{10u, 30u}, {20u, 40u}};
    assert_int_equal(traj_windows_check(overlap, 2u), FW_ERR_ARG);
    assert_int_equal(traj_windows_check(ok, TRAJ_MAX_WINDOWS + 1u), FW_ERR_SIZE);
    assert_int_equal(traj_windows_check(NULL, 2u), FW_ERR_ARG);
    /* the active test: [k0, k1) */
    assert_false(traj_windows_active(ok, 3u, 9u));
    assert_true(traj_windows_active(ok, 3u, 10u));
    assert_true(traj_windows_active(ok, 3u, 24u));
    assert_false(traj_windows_active(ok, 3u, 25u));
    assert_true(traj_windows_active(ok, 3u, 40u));
    assert_false(traj_windows_active(ok, 3u, 41u));
}

static void test_null_pointers_are_refused(void **state)
{
    (void)state;
    const traj_lspb_cfg_t c = good_cfg();
    traj_lspb_t l;
    traj_lspb_out_t o;
    traj_lspb_sample_t smp;
    assert_int_equal(traj_lspb_init_line(&l, &c, FW_R(0.3), FW_R(0.0)), FW_OK);
    assert_int_equal(traj_lspb_step(&l, false, NULL), FW_ERR_ARG);
    assert_int_equal(traj_lspb_step(NULL, false, &o), FW_ERR_ARG);
    assert_int_equal(traj_lspb_advance(NULL, false, &smp), FW_ERR_ARG);
    assert_int_equal(traj_lspb_init_line(&l, NULL, FW_R(0.3), FW_R(0.0)), FW_ERR_ARG);
    assert_no_motion(&l, "NULL cfg");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_zero_or_negative_bounds_are_refused_without_motion),
        cmocka_unit_test(test_nan_or_inf_bounds_are_refused_without_motion),
        cmocka_unit_test(test_control_period_outside_its_range_is_refused),
        cmocka_unit_test(test_bad_move_size_is_refused),
        cmocka_unit_test(test_nan_goal_or_broken_rotation_is_refused_without_motion),
        cmocka_unit_test(test_identical_start_and_goal_is_done_at_once),
        cmocka_unit_test(test_move_longer_than_the_plan_limit_is_refused),
        cmocka_unit_test(test_new_goal_while_moving_is_refused_and_the_move_goes_on),
        cmocka_unit_test(test_bad_new_goal_while_held_keeps_the_old_move),
        cmocka_unit_test(test_pause_windows_out_of_order_are_refused),
        cmocka_unit_test(test_null_pointers_are_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
