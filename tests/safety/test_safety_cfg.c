/* tests/safety/test_safety_cfg.c - the safety modules' configuration edges: a duration too long
 * to count in ticks is refused; the repulsion law refuses a broken configuration with zero speed;
 * and every "fill this with the defaults" or "reset this" function ignores a NULL destination
 * without recording a fault (bad input never crashes, and a NULL is not a broken invariant of
 * the firmware).
 * verifies: REQ-SUP-009 */
#include "test_support.h"

#include "fw_fault.h"
#include "safety.h"

static void test_a_duration_too_long_for_the_tick_counter_is_refused(void **state)
{
    (void)state;
    safety_sup_params_t p;
    safety_sup_params_default(&p, FW_R(0.001));
    safety_sup_cfg_t c;
    assert_int_equal(safety_sup_cfg_make(&p, &c), FW_OK);
    p.t_release = FW_R(1e7); /* 1e10 ticks at 1 ms: beyond the 1e9 the conversion accepts */
    assert_int_equal(safety_sup_cfg_make(&p, &c), FW_ERR_ARG);
    safety_sup_params_default(&p, FW_R(0.001));
    p.t_rec = FW_R(9e5); /* 9e8 ticks: still counted */
    assert_int_equal(safety_sup_cfg_make(&p, &c), FW_OK);
    assert_close((double)c.t_rec_ticks, 9e8, TOL(1.0, 200.0)); /* float: 0.001 is not exact */
}

static void test_the_repulsion_law_refuses_a_broken_configuration_with_zero_speed(void **state)
{
    (void)state;
    safety_rep_cfg_t c;
    safety_rep_cfg_default(&c, FW_R(0.001));
    fw_real nu = FW_R(-1.0);
    assert_int_equal(safety_rep_law(&c, FW_R(0.2), &nu), FW_OK);
    assert_true(nu > FW_R(0.0)); /* the valid law pushes at 0.2 m */
    c.v_max = FW_R(-0.5);
    nu = FW_R(-1.0);
    assert_int_equal(safety_rep_law(&c, FW_R(0.2), &nu), FW_ERR_ARG);
    assert_true(nu == FW_R(0.0));
}

static void test_defaults_and_resets_ignore_a_null_destination_without_a_fault(void **state)
{
    (void)state;
    fw_fault_clear();
    safety_cfg_default(NULL, FW_R(0.001));
    safety_sup_params_default(NULL, FW_R(0.001));
    safety_sup_state_init(NULL);
    safety_human_cfg_default(NULL);
    safety_proxy_cfg_default(NULL);
    safety_dist_cfg_default(NULL);
    safety_cond_cfg_default(NULL, FW_R(0.001));
    safety_sp_cfg_default(NULL);
    safety_rep_cfg_default(NULL, FW_R(0.001));
    safety_rep_init(NULL);
    safety_human_cfg_t hc;
    safety_human_cfg_default(&hc);
    safety_capsule_t cap[SAFETY_NUM_HUMAN_CAPSULES];
    safety_human_capsules(&hc, NULL, cap);
    safety_human_capsules(NULL, NULL, NULL);
    assert_int_equal(fw_fault_get().count, 0u);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_a_duration_too_long_for_the_tick_counter_is_refused),
        cmocka_unit_test(test_the_repulsion_law_refuses_a_broken_configuration_with_zero_speed),
        cmocka_unit_test(test_defaults_and_resets_ignore_a_null_destination_without_a_fault),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
