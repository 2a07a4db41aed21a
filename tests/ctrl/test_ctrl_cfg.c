/* tests/ctrl/test_ctrl_cfg.c - fw_ctrl_cfg_check refuses every kind of bad configuration with
 * its own reason, and fw_ctrl_init then never starts (docs/DESIGN.md §8.8: an invalid
 * configuration never moves; bad input gets a clear error, never a crash).
 * Each case takes a valid default (S3: LSPB, or S5: fixed TCP), breaks one field, and expects
 * the status and a reason naming what is wrong.
 * verifies: REQ-SUP-009 */
#include "test_support.h"

#include <string.h>

#include "ctrl.h"
#include "fw_fault.h"

typedef enum {
    BREAK_DT_NAN, BREAK_DT_SMALL, BREAK_BUDGET_ZERO, BREAK_BUDGET_ABOVE_1, BREAK_ETA_ZERO,
    BREAK_ETA_ABOVE_1, BREAK_TASK, BREAK_GOAL_NAN, BREAK_BASE_NAN, BREAK_GAIN_NEGATIVE,
    BREAK_RADIUS_NAN, BREAK_DDQ_STOP_ZERO, BREAK_DDQ_STOP_ABOVE_LIMIT, BREAK_SAT_PERSIST,
    BREAK_ROBOT_TIMEOUT, BREAK_MODULE_DT, BREAK_FIXED_TCP_WITHOUT_FULL_IK,
    BREAK_FULL_IK_WITHOUT_FIXED_TCP, BREAK_RATE_N, BREAK_IK, BREAK_LSPB, BREAK_COUNT
} break_t;

static const struct {
    break_t what;
    uint32_t scenario;
    fw_status_t st;
    const char *reason; /* a substring of the reason */
} CASES[] = {
    {BREAK_DT_NAN, 3u, FW_ERR_ARG, "dt must be in"},
    {BREAK_DT_SMALL, 3u, FW_ERR_ARG, "dt must be in"},
    {BREAK_BUDGET_ZERO, 3u, FW_ERR_ARG, "budget_frac"},
    {BREAK_BUDGET_ABOVE_1, 3u, FW_ERR_ARG, "budget_frac"},
    {BREAK_ETA_ZERO, 3u, FW_ERR_ARG, "overrun_gain"},
    {BREAK_ETA_ABOVE_1, 3u, FW_ERR_ARG, "overrun_gain"},
    {BREAK_TASK, 3u, FW_ERR_ARG, "unknown task"},
    {BREAK_GOAL_NAN, 3u, FW_ERR_NANINF, "not finite"},
    {BREAK_BASE_NAN, 3u, FW_ERR_NANINF, "not finite"},
    {BREAK_GAIN_NEGATIVE, 3u, FW_ERR_ARG, "finite and >= 0"},
    {BREAK_RADIUS_NAN, 3u, FW_ERR_ARG, "finite and >= 0"},
    {BREAK_DDQ_STOP_ZERO, 3u, FW_ERR_ARG, "ddq_stop"},
    {BREAK_DDQ_STOP_ABOVE_LIMIT, 3u, FW_ERR_ARG, "ddq_stop"},
    {BREAK_SAT_PERSIST, 3u, FW_ERR_ARG, "n_sat_persist"},
    {BREAK_ROBOT_TIMEOUT, 3u, FW_ERR_ARG, "robot_timeout_ticks"},
    {BREAK_MODULE_DT, 3u, FW_ERR_ARG, "every module"},
    {BREAK_FIXED_TCP_WITHOUT_FULL_IK, 5u, FW_ERR_ARG, "fixed-TCP"},
    {BREAK_FULL_IK_WITHOUT_FIXED_TCP, 3u, FW_ERR_ARG, "fixed-TCP"},
    {BREAK_RATE_N, 3u, FW_ERR_ARG, "6 components"},
    {BREAK_IK, 3u, FW_ERR_ARG, ""},
    {BREAK_LSPB, 3u, FW_ERR_ARG, "lspb configuration"},
};

static void break_one(fw_ctrl_cfg_t *c, break_t what)
{
    switch (what) {
    case BREAK_DT_NAN: c->dt = (fw_real)NAN; break;
    case BREAK_DT_SMALL: c->dt = FW_R(1e-5); break;
    case BREAK_BUDGET_ZERO: c->budget_frac = FW_R(0.0); break;
    case BREAK_BUDGET_ABOVE_1: c->budget_frac = FW_R(1.5); break;
    case BREAK_ETA_ZERO: c->overrun_gain = FW_R(0.0); break;
    case BREAK_ETA_ABOVE_1: c->overrun_gain = FW_R(1.01); break;
    case BREAK_TASK: c->task = (fw_ctrl_task_t)99; break;
    case BREAK_GOAL_NAN: c->goal_p_W.v[2] = (fw_real)NAN; break;
    case BREAK_BASE_NAN: c->T_W_B.p.v[0] = (fw_real)INFINITY; break;
    case BREAK_GAIN_NEGATIVE: c->k_pos = FW_R(-0.1); break;
    case BREAK_RADIUS_NAN: c->accept_radius = (fw_real)NAN; break;
    case BREAK_DDQ_STOP_ZERO: c->ddq_stop[2] = FW_R(0.0); break;
    case BREAK_DDQ_STOP_ABOVE_LIMIT: c->ddq_stop[6] = FW_R(1e4); break;
    case BREAK_SAT_PERSIST: c->n_sat_persist = 0u; break;
    case BREAK_ROBOT_TIMEOUT: c->robot_timeout_ticks = 0u; break;
    case BREAK_MODULE_DT: c->vfield.dt = c->dt * FW_R(2.0); break;
    case BREAK_FIXED_TCP_WITHOUT_FULL_IK: c->ik.task = IK_TASK_TRANSLATION; break;
    case BREAK_FULL_IK_WITHOUT_FIXED_TCP: c->ik.task = IK_TASK_FULL; break;
    case BREAK_RATE_N: c->rate.n = 3u; break;
    case BREAK_IK: c->ik.task_w_p = FW_R(0.0); break;
    case BREAK_LSPB: c->lspb.v_max = FW_R(-1.0); break;
    case BREAK_COUNT:
    default: fail_msg("no such case %d", (int)what); break;
    }
}

static void test_every_broken_field_is_refused_with_its_reason_and_init_never_starts(void **state)
{
    (void)state;
    static fw_ctrl_cfg_t cfg;
    static fw_ctrl_t c;
    assert_int_equal((int)(sizeof CASES / sizeof CASES[0]), (int)BREAK_COUNT);
    for (size_t i = 0; i < sizeof CASES / sizeof CASES[0]; i++) {
        assert_int_equal(fw_ctrl_cfg_default(&cfg, CASES[i].scenario, FW_R(0.001)), FW_OK);
        const char *why = NULL;
        assert_int_equal(fw_ctrl_cfg_check(&cfg, &why), FW_OK); /* the default is valid */
        break_one(&cfg, CASES[i].what);
        why = NULL;
        const fw_status_t st = fw_ctrl_cfg_check(&cfg, &why);
        if (st != CASES[i].st || why == NULL || strstr(why, CASES[i].reason) == NULL) {
            fail_msg("case %zu: status %d (want %d), reason \"%s\" (want \"%s\")", i, (int)st,
                     (int)CASES[i].st, why ? why : "(none)", CASES[i].reason);
        }
        why = NULL;
        assert_true(fw_ctrl_init(&c, &cfg, &why) != FW_OK);
        assert_non_null(why);
        assert_false(c.ready);
        fw_fault_clear(); /* a FW_CHECK in a module's own check records a fault */
    }
}

/* A module whose own check refuses (the vector field, the safety chain) after the controller's
 * check passed: init fails with a reason naming the modules, and the controller never starts. */
static void test_a_module_that_refuses_its_configuration_stops_init_with_a_reason(void **state)
{
    (void)state;
    static fw_ctrl_cfg_t cfg;
    static fw_ctrl_t c;
    for (int k = 0; k < 2; k++) {
        assert_int_equal(fw_ctrl_cfg_default(&cfg, 1u, FW_R(0.001)), FW_OK);
        if (k == 0) {
            cfg.vfield.v_max = FW_R(-1.0);
        } else {
            cfg.safety.sup.r_release = cfg.safety.sup.r_stop; /* release not above the stop radius */
        }
        const char *why = NULL;
        assert_int_equal(fw_ctrl_cfg_check(&cfg, &why), FW_OK); /* not the controller's own field */
        why = NULL;
        assert_true(fw_ctrl_init(&c, &cfg, &why) != FW_OK);
        if (why == NULL || strstr(why, "module configuration refused") == NULL) {
            fail_msg("case %d: reason \"%s\"", k, why ? why : "(none)");
        }
        assert_false(c.ready);
        fw_fault_clear();
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_broken_field_is_refused_with_its_reason_and_init_never_starts),
        cmocka_unit_test(test_a_module_that_refuses_its_configuration_stops_init_with_a_reason),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
