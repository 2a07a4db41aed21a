/* tests/sim/test_hostsim_cli.c - the hostsim binary refuses what it cannot run, with a
 * clear message and a non-zero exit status: a missing or malformed URDF, a missing or
 * malformed trace (file:line), a bad cell file, bad options (2); no controller in lockstep
 * within the start timeout (1, not a hang); and it stops cleanly on SIGTERM (0). */
#include "hostsim_proc.h"

/* Run with args; expect exit status `rc` and `what` in the output. */
static void expect_run(const char *const *args, int rc, const char *what)
{
    const char *out = NULL;
    const int got = hostsim_run(args, &out);
    if (got != rc || strstr(out, what) == NULL) {
        fail_msg("%s ...: exit %d (expected %d), output lacks \"%s\":\n%s", args[0], got, rc, what, out);
    }
}

static char *temp_file(const char *text, char *path, size_t cap)
{
    snprintf(path, cap, "/tmp/hostsim_cli_%d_XXXXXX", (int)getpid());
    const int fd = mkstemp(path);
    assert_true(fd >= 0);
    FILE *f = fdopen(fd, "w");
    fputs(text, f);
    fclose(f);
    return path;
}

static void test_help_prints_the_usage_and_exits_zero(void **state)
{
    (void)state;
    const char *args[] = {"--help", NULL};
    expect_run(args, 0, "usage: hostsim");
    expect_run(args, 0, "--lockstep");
}

static void test_a_missing_or_malformed_urdf_is_refused(void **state)
{
    (void)state;
    const char *missing[] = {"--urdf", "/nonexistent/robot.urdf", NULL};
    expect_run(missing, 2, "/nonexistent/robot.urdf: cannot open URDF file");
    char path[64];
    temp_file("<robot name=\"x\"><link name=\"a\"></robot>", path, sizeof path);
    const char *bad[] = {"--urdf", path, NULL};
    expect_run(bad, 2, "not a valid URDF");
    temp_file("<robot name=\"x\"><link name=\"a\"/></robot>", path, sizeof path);
    expect_run(bad, 2, "expected a serial chain of 7 revolute joints");
    remove(path);
}

static void test_a_missing_or_malformed_trace_is_refused_with_file_and_line(void **state)
{
    (void)state;
    const char *missing[] = {"--trace", "/nonexistent/trace.csv", NULL};
    expect_run(missing, 2, "/nonexistent/trace.csv: cannot open");
    char path[64], where[96];
    temp_file("t,HC_x,HC_y\n0,1,2\n", path, sizeof path);
    const char *bad[] = {"--trace", path, NULL};
    snprintf(where, sizeof where, "%s:1: bad header", path);
    expect_run(bad, 2, where);
    /* A good header and a row with junk on line 3. */
    FILE *src = fopen(hostsim_data("traces/sim/reach_right_arm.csv"), "r");
    assert_non_null(src);
    char line[4096], text[16384];
    text[0] = '\0';
    for (int i = 0; i < 3 && fgets(line, sizeof line, src) != NULL; i++) {
        if (i == 2) {
            line[strlen(line) - 2] = 'x'; /* the valid cell: "1" -> "x" */
        }
        strncat(text, line, sizeof text - strlen(text) - 1u);
    }
    fclose(src);
    temp_file(text, path, sizeof path);
    snprintf(where, sizeof where, "%s:3: valid must be 1 or 0", path);
    expect_run(bad, 2, where);
    remove(path);
}

static void test_a_bad_cell_file_is_refused(void **state)
{
    (void)state;
    char path[64];
    temp_file("{\"T_W_B\": 3}", path, sizeof path);
    const char *bad[] = {"--cell", path, NULL};
    expect_run(bad, 2, "cell: missing key \"gravity\"");
    /* The shipped cell with a head radius above the firmware's 0.12 m. */
    FILE *src = fopen(hostsim_data("cell.json"), "r");
    assert_non_null(src);
    char text[4096];
    const size_t n = fread(text, 1, sizeof text - 1u, src);
    fclose(src);
    text[n] = '\0';
    char *head = strstr(text, "\"head\": 0.10");
    assert_non_null(head);
    memcpy(head, "\"head\": 0.13", 12);
    temp_file(text, path, sizeof path);
    expect_run(bad, 2, "must be in (0, 0.12] (the firmware's conservative radius");
    remove(path);
}

static void test_bad_options_are_refused_naming_the_option(void **state)
{
    (void)state;
    const char *unknown[] = {"--speed", "3", NULL};
    expect_run(unknown, 2, "unknown option '--speed'");
    const char *period[] = {"--period", "abc", NULL};
    expect_run(period, 2, "--period: expected a number in (0, 0.1], got 'abc'");
    const char *sub_us[] = {"--period", "0.0000005", NULL};
    expect_run(sub_us, 2, "--period: must be a whole number of microseconds");
    const char *dropout[] = {"--dropout", "1.5", NULL};
    expect_run(dropout, 2, "--dropout: expected a number in [0, 1]");
    const char *q0_count[] = {"--q0", "0,0,0", NULL};
    expect_run(q0_count, 2, "--q0: expected 7 comma-separated numbers");
    const char *q0_range[] = {"--q0", "0,0,0,0,0,2,0", NULL}; /* q4 = 0 > q_max = -0.0698 */
    expect_run(q0_range, 2, "--q0: joint 4 = 0 rad is outside");
    const char *mode[] = {"--control-mode", "torque", NULL};
    expect_run(mode, 2, "--control-mode: expected 'position' or 'velocity'");
    const char *no_value[] = {"--trace", NULL};
    expect_run(no_value, 2, "--trace: missing value");
    const char *nan_value[] = {"--jitter", "nan", NULL};
    expect_run(nan_value, 2, "--jitter: expected a number");
    const char *with_equals[] = {"--period=abc", NULL}; /* getopt_long's --name=value form */
    expect_run(with_equals, 2, "--period: expected a number in (0, 0.1], got 'abc'");
    const char *abbreviated[] = {"--dur", "1", NULL}; /* getopt_long would take the prefix */
    expect_run(abbreviated, 2, "unknown option '--dur' (options are spelled out in full");
    const char *positional[] = {"data/panda.urdf", NULL};
    expect_run(positional, 2, "unexpected argument 'data/panda.urdf'");
}

static void test_lockstep_without_a_controller_exits_with_an_error_instead_of_hanging(void **state)
{
    (void)state;
    const double t0 = hostsim_now();
    const char *args[] = {"--lockstep", "--start-timeout", "0.3", "--lcm-url", hostsim_lcm_url(0), NULL};
    expect_run(args, 1, "lockstep: no PANDA_COMMAND with utime 0");
    assert_true(hostsim_now() - t0 < 5.0);
}

static void test_sigterm_stops_a_free_run_cleanly(void **state)
{
    (void)state;
    const char *args[] = {"--free-run", "--trace", hostsim_data("traces/sim/reach_right_arm.csv"), "--lcm-url",
                          hostsim_lcm_url(1), NULL};
    hostsim_proc_t p;
    hostsim_spawn(&p, args);
    hostsim_sleep(0.4);
    assert_int_equal(hostsim_poll(&p), -1); /* still running: duration 0 = until a signal */
    kill(p.pid, SIGTERM);
    const int rc = hostsim_wait(&p, 5.0);
    const char *out = hostsim_output(&p);
    if (rc != 0 || strstr(out, "stopped by signal") == NULL) {
        fail_msg("exit %d, output:\n%s", rc, out);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_help_prints_the_usage_and_exits_zero),
        cmocka_unit_test(test_a_missing_or_malformed_urdf_is_refused),
        cmocka_unit_test(test_a_missing_or_malformed_trace_is_refused_with_file_and_line),
        cmocka_unit_test(test_a_bad_cell_file_is_refused),
        cmocka_unit_test(test_bad_options_are_refused_naming_the_option),
        cmocka_unit_test(test_lockstep_without_a_controller_exits_with_an_error_instead_of_hanging),
        cmocka_unit_test(test_sigterm_stops_a_free_run_cleanly),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
