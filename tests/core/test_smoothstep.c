/* tests/core/test_smoothstep.c - the one C1 smoothstep (fw_real.h) that the IK damping, the
 * joint-limit barrier, the supervisor's caution speed map and the synthetic person share. */
#include "fw_real.h"
#include "test_support.h"

static void test_smoothstep_is_zero_below_and_one_above_the_unit_interval(void **state)
{
    (void)state;
    assert_true(fw_smoothstep(FW_R(-3.0)) == FW_R(0.0));
    assert_true(fw_smoothstep(FW_R(0.0)) == FW_R(0.0));
    assert_true(fw_smoothstep(FW_R(1.0)) == FW_R(1.0));
    assert_true(fw_smoothstep(FW_R(7.5)) == FW_R(1.0));
    assert_true(fw_smoothstep(FW_R(0.5)) == FW_R(0.5)); /* point symmetric about (1/2, 1/2) */
}

static void test_smoothstep_is_the_cubic_3x2_minus_2x3_and_monotone(void **state)
{
    (void)state;
    fw_real prev = FW_R(0.0);
    for (int k = 0; k <= 1000; k++) {
        const fw_real x = FW_R(0.001) * (fw_real)k;
        const fw_real s = fw_smoothstep(x);
        const double xd = (double)x;
        assert_close((double)s, 3.0 * xd * xd - 2.0 * xd * xd * xd, 1e-6);
        if (s < prev) {
            fail_msg("not monotone at x = %.6f: %.9g < %.9g", xd, (double)s, (double)prev);
        }
        prev = s;
    }
}

static void test_smoothstep_has_zero_slope_at_both_ends(void **state)
{
    (void)state;
    const fw_real h = FW_R(1e-3);
    /* s(h) = 3h^2 - 2h^3: a slope of 0 at 0 leaves s(h) / h = O(h) */
    assert_true((double)(fw_smoothstep(h) / h) < 4e-3);
    assert_true((double)((FW_R(1.0) - fw_smoothstep(FW_R(1.0) - h)) / h) < 4e-3);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_smoothstep_is_zero_below_and_one_above_the_unit_interval),
        cmocka_unit_test(test_smoothstep_is_the_cubic_3x2_minus_2x3_and_monotone),
        cmocka_unit_test(test_smoothstep_has_zero_slope_at_both_ends),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
