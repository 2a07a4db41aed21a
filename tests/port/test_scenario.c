/* tests/port/test_scenario.c - the scenario files in data/scenarios load; typos, bad values and
 * unreachable targets are refused with file:line or a reason, never half-loaded. */
#define _XOPEN_SOURCE 700
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "scenario.h"
#include "test_support.h"

static void test_every_committed_scenario_loads_with_its_defaults(void **state)
{
    (void)state;
    static fw_scenario_t s;
    char err[CFG_ERR_LEN];
    for (unsigned id = 1; id <= 5; id++) {
        char path[64];
        snprintf(path, sizeof path, "data/scenarios/s%u.ini", id);
        if (fw_scenario_load(path, FW_R(0.0), &s, err) != 0) {
            fail_msg("%s", err);
        }
        assert_int_equal(s.ctrl.scenario, id);
        assert_close(s.ctrl.dt, 0.001, 0.0);
        assert_int_equal(s.ctrl.task, (id <= 2) ? FW_CTRL_TASK_VFIELD : (id <= 4 ? FW_CTRL_TASK_LSPB : FW_CTRL_TASK_FIXED_TCP));
        assert_int_equal(s.ctrl.safety.human.tracking_enabled, (id == 2 || id == 4 || id == 5));
        assert_close(s.ctrl.safety.sup.r_stop, 0.25, 1e-15);
        assert_close(s.ctrl.ik.dq_cap[3], 1.0, 1e-15);
        assert_close(s.ctrl.ik.step_max, 6.0 * TEST_PI / 180.0, 1e-12);
    }
    /* --period overrides the file, and every module follows */
    assert_int_equal(fw_scenario_load("data/scenarios/s4.ini", FW_R(0.005), &s, err), 0);
    assert_close(s.ctrl.dt, 0.005, 0.0);
    assert_close(s.ctrl.ik.dt, 0.005, 0.0);
    assert_close(s.ctrl.safety.dt, 0.005, 0.0);
    assert_close(s.ctrl.lspb.dt, 0.005, 0.0);
}

static void expect(const char *text, const char *needle)
{
    static fw_scenario_t s;
    memset(&s, 0x5a, sizeof s);
    const fw_scenario_t before = s;
    char err[CFG_ERR_LEN] = "";
    assert_int_equal(fw_scenario_parse("x.ini", text, FW_R(0.0), &s, err), -1);
    if (strstr(err, needle) == NULL) {
        fail_msg("error \"%s\" lacks \"%s\"", err, needle);
    }
    assert_memory_equal(&s, &before, sizeof s);
}

static void test_mistakes_are_refused_with_a_clear_reason(void **state)
{
    (void)state;
    expect("[scenario]\nid = 3\n[primary_task]\nlspb_vmax_mps = 0.3\n", "x.ini:4: unknown key \"lspb_vmax_mps\" in [primary_task]");
    expect("[scenario]\nid = 6\n", "x.ini:2: scenario.id = 6 is out of range [1, 5]");
    expect("[scenario]\nid = 3\n[safety]\nr_stop_m = -1\n", "x.ini:4: safety.r_stop_m = -1 is out of range");
    expect("[scenario]\nid = 3\n[primary_task]\ngoal_W_m = 2.5, 0, 1.0\n", "target outside the workspace");
    expect("[scenario]\nid = 3\n[primary_task]\ngoal_W_m = 0.4, 0, 0.6\n", "target outside the workspace"); /* below the table */
    expect("[scenario]\nid = 3\n[scene]\nq0_rad = 0, 0, 0, 0, 0, 0, 0\n", "q0_rad is outside the joint limits");
    expect("[scenario]\nid = 3\n[human]\nsource = trace\n",
           "human.source = trace needs human.trace");
    expect("[scenario]\nid = 5\n[solver]\ntask = translation\n", "fixed-TCP task needs the full 6x7 IK task");
    expect("[scenario]\nid = 2\n[safety]\nhold_policy = pause\n", "is not one of: freeze, reshape");
    expect("[timing]\nperiod_s = 0.5\n", "timing.period_s = 0.5 is out of range");
}

static void test_a_relative_trace_resolves_next_to_the_scenario_not_in_the_callers_directory(void **state)
{
    (void)state;
    static fw_scenario_t s;
    char err[CFG_ERR_LEN], cwd[4096], abs_sc[4200], want[4200];
    assert_non_null(getcwd(cwd, sizeof cwd));
    snprintf(abs_sc, sizeof abs_sc, "%s/data/scenarios/s5.ini", cwd); /* names data/traces/reach_elbow.csv */
    snprintf(want, sizeof want, "%s/data/traces/reach_elbow.csv", cwd);
    assert_int_equal(chdir("/tmp"), 0);
    const int rc = fw_scenario_load(abs_sc, FW_R(0.0), &s, err);
    assert_int_equal(chdir(cwd), 0);
    if (rc != 0) {
        fail_msg("%s", err);
    }
    char *real_want = realpath(want, NULL), *real_got = realpath(s.trace, NULL);
    assert_non_null(real_got);
    assert_string_equal(real_got, real_want);
    free(real_want);
    free(real_got);
    /* a trace that exists nowhere is refused with what was looked for */
    FILE *f = fopen("/tmp/fw_test_missing_trace.ini", "w");
    assert_non_null(f);
    fputs("[scenario]\nid = 4\n[human]\nsource = trace\ntrace = data/traces/nope.csv\n", f);
    fclose(f);
    assert_int_equal(fw_scenario_load("/tmp/fw_test_missing_trace.ini", FW_R(0.0), &s, err), -1);
    assert_non_null(strstr(err, "data/traces/nope.csv: no such file next to the scenario or in a parent directory"));
    remove("/tmp/fw_test_missing_trace.ini");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_committed_scenario_loads_with_its_defaults),
        cmocka_unit_test(test_mistakes_are_refused_with_a_clear_reason),
        cmocka_unit_test(test_a_relative_trace_resolves_next_to_the_scenario_not_in_the_callers_directory),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
