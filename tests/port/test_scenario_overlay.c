/* tests/port/test_scenario_overlay.c - scenario overlays (issue 14): an ini fragment read after
 * the scenario replaces the keys it names and nothing else; an unknown key or a bad value in
 * it is refused with overlay:line and nothing is half-loaded; the flat text of a loaded
 * scenario parses back to the same configuration. */
#define _XOPEN_SOURCE 700
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "scenario.h"
#include "test_support.h"

static char g_dir[64];

static const char *write_file(const char *name, const char *text)
{
    static char paths[4][128];
    static unsigned next = 0u;
    char *p = paths[next++ % 4u];
    snprintf(p, 128, "%s/%s", g_dir, name);
    FILE *f = fopen(p, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
    return p;
}

static int setup(void **state)
{
    (void)state;
    snprintf(g_dir, sizeof g_dir, "/tmp/fw_overlay_XXXXXX");
    return (mkdtemp(g_dir) != NULL) ? 0 : -1;
}

static void test_an_overlay_replaces_the_keys_it_names_and_keeps_the_rest(void **state)
{
    (void)state;
    static fw_scenario_t base, s;
    char err[CFG_ERR_LEN];
    assert_int_equal(fw_scenario_load("data/scenarios/s4.ini", FW_R(0.0), &base, err), 0);
    const char *ov = write_file("ov.ini", "# a calibrated cell\n[timing]\nperiod_s = 0.002\n[safety]\n"
                                          "r_stop_m = 0.20\nr_release_m = 0.24\n");
    const char *const one[] = {ov};
    if (fw_scenario_load_overlays("data/scenarios/s4.ini", one, 1u, FW_R(0.0), &s, err) != 0) {
        fail_msg("%s", err);
    }
    assert_close(s.ctrl.safety.sup.r_stop, 0.20, 0.0);
    assert_close(s.ctrl.safety.sp.r_stop, 0.20, 0.0); /* the fan-out follows the overlay */
    assert_close(s.ctrl.safety.sup.r_release, 0.24, 0.0);
    assert_close(s.ctrl.dt, 0.002, 0.0);
    assert_close(s.ctrl.lspb.dt, 0.002, 0.0); /* the period picks every module's defaults */
    assert_close(s.ctrl.safety.sup.t_release, base.ctrl.safety.sup.t_release, 0.0);
    assert_close(s.ctrl.goal_p_W.v[0], base.ctrl.goal_p_W.v[0], 0.0);
    assert_string_equal(s.trace, base.trace); /* the trace still resolves next to the scenario */
    /* a later overlay wins over an earlier one */
    const char *ov2 = write_file("ov2.ini", "[safety]\nr_release_m = 0.30\n");
    const char *const two[] = {ov, ov2};
    assert_int_equal(fw_scenario_load_overlays("data/scenarios/s4.ini", two, 2u, FW_R(0.0), &s, err), 0);
    assert_close(s.ctrl.safety.sup.r_release, 0.30, 0.0);
    assert_close(s.ctrl.safety.sup.r_stop, 0.20, 0.0);
    /* no overlay: exactly fw_scenario_load (every key the same; struct padding is not compared) */
    static char t1[16384], t2[16384];
    assert_int_equal(fw_scenario_load_overlays("data/scenarios/s4.ini", NULL, 0u, FW_R(0.0), &s, err), 0);
    assert_int_equal(fw_scenario_write(&s, t1, sizeof t1), 0);
    assert_int_equal(fw_scenario_write(&base, t2, sizeof t2), 0);
    assert_string_equal(t1, t2);
}

static void expect_refused(const char *overlay_text, const char *needle)
{
    static fw_scenario_t s;
    memset(&s, 0x5a, sizeof s);
    const fw_scenario_t before = s;
    char err[CFG_ERR_LEN] = "";
    const char *ov = write_file("bad.ini", overlay_text);
    const char *const one[] = {ov};
    assert_int_equal(fw_scenario_load_overlays("data/scenarios/s4.ini", one, 1u, FW_R(0.0), &s, err), -1);
    if (strstr(err, needle) == NULL) {
        fail_msg("error \"%s\" lacks \"%s\"", err, needle);
    }
    assert_memory_equal(&s, &before, sizeof s); /* nothing half-loaded */
}

static void test_an_unknown_key_in_an_overlay_is_refused_with_its_file_and_line(void **state)
{
    (void)state;
    char want[160];
    snprintf(want, sizeof want, "%s/bad.ini:3: unknown key \"r_stpo_m\" in [safety]", g_dir);
    expect_refused("# typo\n[safety]\nr_stpo_m = 0.2\n", want);
    snprintf(want, sizeof want, "%s/bad.ini:1: unknown section [saftey]", g_dir);
    expect_refused("[saftey]\nr_stop_m = 0.2\n", "unknown section");
}

static void test_a_bad_value_in_an_overlay_is_refused(void **state)
{
    (void)state;
    char want[160];
    snprintf(want, sizeof want, "%s/bad.ini:2: safety.r_stop_m = 99 is out of range", g_dir);
    expect_refused("[safety]\nr_stop_m = 99\n", want);
    expect_refused("[safety]\nt_release_s = soon\n", "bad.ini:2: safety.t_release_s: \"soon\" is not a finite number");
    expect_refused("[safety]\nr_stop_m = 0.2\nr_stop_m = 0.3\n", "bad.ini:3");           /* duplicate */
    expect_refused("[safety]\nt_release_s = 0\n", "invalid scenario");                   /* dwell 0: refused */
    expect_refused("[safety]\nr_stop_m = 0.5\n", "invalid scenario");                    /* above r_release */
    /* a missing overlay file */
    static fw_scenario_t s;
    char err[CFG_ERR_LEN];
    const char *const none[] = {"/nonexistent/ov.ini"};
    assert_int_equal(fw_scenario_load_overlays("data/scenarios/s4.ini", none, 1u, FW_R(0.0), &s, err), -1);
    assert_non_null(strstr(err, "/nonexistent/ov.ini: cannot open"));
    /* more overlays than the bound */
    const char *many[SCENARIO_OVERLAYS_MAX + 1u];
    for (unsigned i = 0u; i <= SCENARIO_OVERLAYS_MAX; i++) {
        many[i] = "data/scenarios/s4.ini";
    }
    assert_int_equal(fw_scenario_load_overlays("data/scenarios/s4.ini", many, SCENARIO_OVERLAYS_MAX + 1u, FW_R(0.0), &s,
                                               err), -1);
    assert_non_null(strstr(err, "at most 8 overlays"));
}

static void test_the_flat_text_of_a_layered_scenario_parses_back_to_the_same_configuration(void **state)
{
    (void)state;
    static fw_scenario_t s, back;
    static char text[16384], again[16384];
    char err[CFG_ERR_LEN];
    const char *ov = write_file("flat.ini", "[safety]\nr_stop_m = 0.1234567\nv_human_mps = 1.9\n[solver]\n"
                                            "joint_cap_radps = 0.8\n");
    const char *const one[] = {ov};
    for (unsigned id = 1u; id <= 5u; id++) {
        char path[64];
        snprintf(path, sizeof path, "data/scenarios/s%u.ini", id);
        assert_int_equal(fw_scenario_load_overlays(path, one, 1u, FW_R(0.0), &s, err), 0);
        assert_int_equal(fw_scenario_write(&s, text, sizeof text), 0);
        if (fw_scenario_parse("flat", text, FW_R(0.0), &back, err) != 0) {
            fail_msg("s%u: %s\n%s", id, err, text);
        }
        /* every key survives (17 digits round-trip a double exactly), and what fans out of them */
        assert_int_equal(fw_scenario_write(&back, again, sizeof again), 0);
        assert_string_equal(again, text);
        assert_memory_equal(back.ctrl.ik.dq_cap, s.ctrl.ik.dq_cap, sizeof s.ctrl.ik.dq_cap);
        assert_memory_equal(back.ctrl.ik.k_post, s.ctrl.ik.k_post, sizeof s.ctrl.ik.k_post);
        assert_close(back.ctrl.safety.sp.r_stop, s.ctrl.safety.sp.r_stop, 0.0);
        assert_close(back.ctrl.lspb.dt, s.ctrl.lspb.dt, 0.0);
        assert_close(back.ctrl.safety.sup.r_stop, 0.1234567, 0.0);
        assert_close(back.ctrl.ik.dq_cap[0], 0.8, 0.0);
        assert_string_equal(back.trace, s.trace);
        assert_close(back.duration_s, s.duration_s, 0.0);
        assert_memory_equal(back.q0, s.q0, sizeof s.q0);
    }
    assert_non_null(strstr(text, "r_stop_m = 0.1234567"));
    assert_int_equal(fw_scenario_write(&s, text, 100u), -1); /* does not fit: refused, not cut */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_an_overlay_replaces_the_keys_it_names_and_keeps_the_rest),
        cmocka_unit_test(test_an_unknown_key_in_an_overlay_is_refused_with_its_file_and_line),
        cmocka_unit_test(test_a_bad_value_in_an_overlay_is_refused),
        cmocka_unit_test(test_the_flat_text_of_a_layered_scenario_parses_back_to_the_same_configuration),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
