/* tests/port/test_trace_csv.c - the C reader of the trace format: values, invalid frames,
 * and malformed files refused with file:line; the committed traces load. */
#include <string.h>

#include "test_support.h"
#include "trace_csv.h"

#define HEADER "t,HC_x,HC_y,HC_z,SC_x,SC_y,SC_z,HEAD_x,HEAD_y,HEAD_z,LS_x,LS_y,LS_z,LE_x,LE_y,LE_z,LW_x,LW_y,LW_z,RS_x,RS_y,RS_z,RE_x,RE_y,RE_z,RW_x,RW_y,RW_z,ABD_x,ABD_y,ABD_z,SPINE_x,SPINE_y,SPINE_z,valid\n"
#define ROW(t, x, v) t "," x "," x "," x "," x "," x "," x "," x "," x "," x "," x "," x "," v "\n"

static void test_frames_and_invalid_frames_are_read(void **state)
{
    (void)state;
    trace_t tr;
    char err[256];
    const char *text = HEADER ROW("0.0", "1,2,3", "1") ROW("0.1", "1,2,3", "0") ROW("0.2", "1,,3", "1") ROW("0.3", "1,nan,3", "1");
    assert_int_equal(trace_parse("a.csv", text, &tr, err, sizeof err), 0);
    assert_int_equal(tr.n, 4);
    assert_true(tr.frames[0].valid && !tr.frames[1].valid && !tr.frames[2].valid && !tr.frames[3].valid);
    assert_close(tr.frames[0].p_W[10][2], 3.0, 0.0);
    safety_skeleton_t sk;
    trace_to_skeleton(&tr, 2, 1.5, &sk);
    assert_int_equal(sk.t_us, 1700000);
    assert_int_equal(sk.seq, 3u);
    assert_false(sk.valid);
    assert_int_equal(sk.joint_mask, 0u); /* every joint had an empty y cell */
    trace_free(&tr);
}

static void expect(const char *text, const char *needle)
{
    trace_t tr;
    char err[256] = "";
    assert_int_equal(trace_parse("b.csv", text, &tr, err, sizeof err), -1);
    if (strstr(err, needle) == NULL) {
        fail_msg("error \"%s\" lacks \"%s\"", err, needle);
    }
    assert_null(tr.frames);
}

static void test_malformed_files_are_refused_with_file_and_line(void **state)
{
    (void)state;
    expect("t,x\n", "b.csv:1: bad header");
    expect(HEADER ROW("0.0", "1,2,3", "1") ROW("0.0", "1,2,3", "1"), "b.csv:3: t = 0 does not increase");
    expect(HEADER ROW("0.0", "1,2,3", "1") "0.1,1,2\n", "b.csv:3: expected 35 columns");
    expect(HEADER ROW("0.0", "1,2,x3", "1"), "b.csv:2: HC_z is not a number");
    expect(HEADER ROW("0.0", "1,2,3", "2"), "b.csv:2: valid must be 1 or 0");
    expect(HEADER ROW("0.0", "1,2,3", "1") "\n" ROW("0.1", "1,2,3", "1"), "b.csv:3: empty line inside the trace");
    expect(HEADER, "no frames");
    /* found by the fuzzer: t = 5.6e86 was accepted and its stamp wrapped to INT64_MIN */
    expect(HEADER ROW("0.0", "1,2,3", "1") ROW("5.55556e+86", "1,2,3", "1"), "b.csv:3: t = 5.55556e+86 outside");
    expect(HEADER ROW("-1000001", "1,2,3", "1"), "b.csv:2: t = -1000001 outside +-1e+06 s");
}

static void test_the_committed_traces_load(void **state)
{
    (void)state;
    const char *files[] = {"data/traces/reach_withdraw.csv", "data/traces/walk_by.csv"};
    for (int i = 0; i < 2; i++) {
        trace_t tr;
        char err[256];
        if (trace_load(files[i], &tr, err, sizeof err) != 0) {
            fail_msg("%s", err);
        }
        assert_true(tr.n > 300);
        trace_free(&tr);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_frames_and_invalid_frames_are_read),
        cmocka_unit_test(test_malformed_files_are_refused_with_file_and_line),
        cmocka_unit_test(test_the_committed_traces_load),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
