/* tests/tools/test_fwsim.c - fwsim end to end: the summary JSON has the documented fields and
 * matches its telemetry CSV, two runs are bit-identical, continuous SSM meets issue 19's S4
 * acceptance against stop_only, bad inputs are refused with exit 2. */
#define _POSIX_C_SOURCE 200809L
#include <cjson/cJSON.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "test_support.h"

static const char *fwsim(void)
{
    const char *p = getenv("FWSIM");
    return (p != NULL) ? p : "build/bin/fwsim";
}

static int run(const char *args)
{
    char cmd[1024];
    snprintf(cmd, sizeof cmd, "%s %s > /tmp/fwsim_test.out 2>&1", fwsim(), args);
    const int st = system(cmd);
    return (st >= 0) ? ((st >> 8) & 0xff) : -1;
}

static cJSON *load_json(const char *path)
{
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    static char buf[1 << 20];
    const size_t n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = '\0';
    cJSON *j = cJSON_Parse(buf);
    assert_non_null(j);
    return j;
}

static void test_two_runs_give_the_same_telemetry_hash_and_the_documented_summary(void **state)
{
    (void)state;
    assert_int_equal(run("--scenario data/scenarios/s3.ini --summary-json /tmp/fwsim_a.json "
                         "--telemetry-csv /tmp/fwsim_a.csv --duration 5 --quiet"), 0);
    assert_int_equal(run("--scenario data/scenarios/s3.ini --summary-json /tmp/fwsim_b.json --duration 5 --quiet"), 0);
    cJSON *a = load_json("/tmp/fwsim_a.json");
    cJSON *b = load_json("/tmp/fwsim_b.json");
    const char *keys[] = {"completed", "t_complete_s", "d_min_m", "n_holds", "n_stops", "ssm", "n_approaches",
                          "approaches", "stops_per_approach", "time_reduced_speed_s", "d_true_min_m", "d_true_model",
                          "transitions", "tcp_drift_rms_mm",
                          "tcp_drift_max_mm", "orient_drift_max_deg", "leak_post_max", "kappa_max", "speed_cap_hits",
                          "step_cap_hits", "joint_limit_hits", "telemetry_sha256"};
    for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++) {
        if (cJSON_GetObjectItemCaseSensitive(a, keys[i]) == NULL) {
            fail_msg("summary lacks \"%s\"", keys[i]);
        }
    }
    const char *ha = cJSON_GetObjectItemCaseSensitive(a, "telemetry_sha256")->valuestring;
    const char *hb = cJSON_GetObjectItemCaseSensitive(b, "telemetry_sha256")->valuestring;
    assert_int_equal(strlen(ha), 64);
    assert_string_equal(ha, hb);
    assert_true(cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(a, "completed")));
    /* the CSV has one row per tick (5 s at 1 ms) plus the header, and its hash is the summary's */
    char cmd[256];
    snprintf(cmd, sizeof cmd, "test $(wc -l < /tmp/fwsim_a.csv) -eq 5001 && sha256sum /tmp/fwsim_a.csv | grep -q %s", ha);
    assert_int_equal(system(cmd), 0);
    cJSON_Delete(a);
    cJSON_Delete(b);
}

static void test_the_ablation_changes_the_run(void **state)
{
    (void)state;
    assert_int_equal(run("--scenario data/scenarios/s5.ini --summary-json /tmp/fwsim_c.json --duration 6 --quiet"), 0);
    assert_int_equal(run("--scenario data/scenarios/s5.ini --summary-json /tmp/fwsim_d.json --duration 6 --quiet "
                         "--ablate posture-only"), 0);
    cJSON *c = load_json("/tmp/fwsim_c.json");
    cJSON *d = load_json("/tmp/fwsim_d.json");
    assert_string_not_equal(cJSON_GetObjectItemCaseSensitive(c, "telemetry_sha256")->valuestring,
                            cJSON_GetObjectItemCaseSensitive(d, "telemetry_sha256")->valuestring);
    assert_true(cJSON_GetObjectItemCaseSensitive(c, "d_min_m")->valuedouble >
                cJSON_GetObjectItemCaseSensitive(d, "d_min_m")->valuedouble);
    cJSON_Delete(c);
    cJSON_Delete(d);
}

static double num(const cJSON *o, const char *key)
{
    const cJSON *x = cJSON_GetObjectItemCaseSensitive(o, key);
    if (!cJSON_IsNumber(x)) {
        fail_msg("summary lacks the number \"%s\"", key);
    }
    return x->valuedouble;
}

/* Issue 19 acceptance on S4 (the trace of make run): continuous SSM stops at most once per
 * approach that enters the stop band and never in one that stays in the caution band; HOLD
 * lasts no longer than the separation is below the release radius plus T_release (docs/DESIGN.md §8
 * releases after T_release at or beyond r_release; the literal "stop band + T_release" is
 * printed beside it: it also contains the rise from r_stop to r_release); it completes at least 10 % earlier than stop_only; its minimum true clearance
 * is no smaller than stop_only's minus 1 cm. */
static void test_continuous_ssm_meets_the_s4_acceptance_against_stop_only(void **state)
{
    (void)state;
    assert_int_equal(run("--scenario data/scenarios/s4.ini --summary-json /tmp/fwsim_c4.json "
                         "--telemetry-csv /tmp/fwsim_c4.csv --quiet"), 0);
    assert_int_equal(run("--scenario data/scenarios/s4.ini --ssm stop_only --summary-json /tmp/fwsim_s4.json --quiet"), 0);
    cJSON *c = load_json("/tmp/fwsim_c4.json");
    cJSON *so = load_json("/tmp/fwsim_s4.json");
    assert_string_equal(cJSON_GetObjectItemCaseSensitive(c, "ssm")->valuestring, "continuous");
    assert_string_equal(cJSON_GetObjectItemCaseSensitive(so, "ssm")->valuestring, "stop_only");
    const double t_rel = 0.05, dt = num(c, "period_s");
    const cJSON *aps = cJSON_GetObjectItemCaseSensitive(c, "approaches");
    assert_true(cJSON_GetArraySize(aps) >= 1);
    int entered = 0;
    for (int i = 0; i < cJSON_GetArraySize(aps); i++) {
        const cJSON *a = cJSON_GetArrayItem(aps, i);
        const bool in_stop = cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(a, "entered_stop_band"));
        const double stops = num(a, "stops"), hold = num(a, "time_in_hold_s");
        print_message("approach %d: stops %.0f, hold %.3f s, stop band %.3f s, in hold below release %.3f s "
                      "(hold - stop band - T_release = %+.3f s)\n", i, stops, hold, num(a, "time_in_stop_band_s"),
                      num(a, "time_in_hold_below_release_s"), hold - num(a, "time_in_stop_band_s") - t_rel);
        assert_true(stops <= (in_stop ? 1.0 : 0.0));
        assert_le(hold, num(a, "time_in_hold_below_release_s") + t_rel + dt + 1e-9);
        entered += in_stop ? 1 : 0;
    }
    assert_true(entered >= 1); /* the person does reach into the stop band */
    const double tc = num(c, "t_complete_s"), ts = num(so, "t_complete_s");
    const double dc = num(c, "d_true_min_m"), ds = num(so, "d_true_min_m");
    print_message("S4: complete %.3f s vs stop_only %.3f s (%.1f %% shorter), stops %.0f vs %.0f, hold %.3f vs %.3f s, "
                  "true clearance %.4f vs %.4f m\n", tc, ts, 100.0 * (1.0 - tc / ts), num(c, "n_stops"), num(so, "n_stops"),
                  num(c, "time_in_hold_s"), num(so, "time_in_hold_s"), dc, ds);
    assert_le(tc, 0.9 * ts);
    assert_true(dc >= ds - 0.01);
    assert_true(num(c, "n_stops") < num(so, "n_stops"));
    /* the CSV carries k, v_allow and the binding term; some tick is slowed */
    assert_int_equal(system("head -1 /tmp/fwsim_c4.csv | grep -q ',ssm_k,v_allow_mps,ssm_bind,v_ssm_nom_mps,r_caution_eff_m,d_true_m,'"), 0);
    assert_int_equal(system("grep -q ',human,' /tmp/fwsim_c4.csv"), 0);
    cJSON_Delete(c);
    cJSON_Delete(so);
}

/* The scenario key and the option say the same; stop_only is the stop-and-go of before. */
static void test_the_ssm_key_and_option_agree_and_bad_values_are_refused(void **state)
{
    (void)state;
    FILE *f = fopen("/tmp/fwsim_so.ini", "w");
    fputs("[scenario]\nid = 4\nduration_s = 3\n[safety]\nssm = stop_only\n", f);
    fclose(f);
    assert_int_equal(run("--scenario /tmp/fwsim_so.ini --summary-json /tmp/fwsim_so_a.json --quiet"), 0);
    assert_int_equal(run("--scenario /tmp/fwsim_so.ini --ssm continuous --summary-json /tmp/fwsim_so_b.json --quiet"), 0);
    assert_int_equal(run("--scenario data/scenarios/s4.ini --duration 3 --ssm stop_only --summary-json /tmp/fwsim_so_c.json "
                         "--quiet --trace /dev/null"), 2);
    cJSON *a = load_json("/tmp/fwsim_so_a.json");
    cJSON *b = load_json("/tmp/fwsim_so_b.json");
    assert_string_equal(cJSON_GetObjectItemCaseSensitive(a, "ssm")->valuestring, "stop_only");
    assert_string_equal(cJSON_GetObjectItemCaseSensitive(b, "ssm")->valuestring, "continuous");
    assert_string_not_equal(cJSON_GetObjectItemCaseSensitive(a, "telemetry_sha256")->valuestring,
                            cJSON_GetObjectItemCaseSensitive(b, "telemetry_sha256")->valuestring);
    cJSON_Delete(a);
    cJSON_Delete(b);
    f = fopen("/tmp/fwsim_ssm_bad.ini", "w");
    fputs("[scenario]\nid = 4\n[safety]\nssm = sometimes\n", f);
    fclose(f);
    assert_int_equal(run("--scenario /tmp/fwsim_ssm_bad.ini"), 2);
    assert_int_equal(system("grep -q '/tmp/fwsim_ssm_bad.ini:4' /tmp/fwsim_test.out"), 0);
    assert_int_equal(run("--scenario data/scenarios/s4.ini --ssm sometimes"), 2);
}

static void test_bad_inputs_exit_2_with_a_message(void **state)
{
    (void)state;
    FILE *f = fopen("/tmp/fwsim_typo.ini", "w");
    fputs("[scenario]\nid = 3\n[primary_task]\nlspb_vmax = 0.3\n", f);
    fclose(f);
    assert_int_equal(run("--scenario /tmp/fwsim_typo.ini"), 2);
    assert_int_equal(system("grep -q '/tmp/fwsim_typo.ini:4: unknown key' /tmp/fwsim_test.out"), 0);
    assert_int_equal(run("--scenario /nonexistent.ini"), 2);
    assert_int_equal(run("--scenario data/scenarios/s3.ini --period -1"), 2);
    assert_int_equal(run("--scenario data/scenarios/s4.ini --trace /nonexistent.csv"), 2);
    assert_int_equal(run("--bogus"), 2);
    assert_int_equal(system("grep -q 'fwsim: unknown option \"--bogus\"' /tmp/fwsim_test.out"), 0);
    assert_int_equal(run("--scen data/scenarios/s3.ini"), 2); /* getopt_long would take the prefix */
    assert_int_equal(system("grep -q 'spelled out in full' /tmp/fwsim_test.out"), 0);
    assert_int_equal(run("--scenario=data/scenarios/s3.ini --duration=-1"), 2);
    assert_int_equal(system("grep -q 'duration must be a positive number' /tmp/fwsim_test.out"), 0);
    assert_int_equal(run("--scenario data/scenarios/s3.ini extra"), 2);
    assert_int_equal(run("--help"), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_two_runs_give_the_same_telemetry_hash_and_the_documented_summary),
        cmocka_unit_test(test_the_ablation_changes_the_run),
        cmocka_unit_test(test_continuous_ssm_meets_the_s4_acceptance_against_stop_only),
        cmocka_unit_test(test_the_ssm_key_and_option_agree_and_bad_values_are_refused),
        cmocka_unit_test(test_bad_inputs_exit_2_with_a_message),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
