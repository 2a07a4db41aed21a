// tests/sim/test_trace.cpp - hostsim's traces through the shared C reader
// (firmware/port/host/trace_csv.c, hostsim::Trace on top) and the skeleton player: valid and
// invalid frames and per-joint validity, refusal of malformed files with file:line,
// linear interpolation (sensor view and ground truth), the 30 Hz capture schedule, and
// seeded jitter / dropouts.
#include <filesystem>
#include <sstream>

#include "sim_test_util.h"
#include "hostsim/skeleton_player.h"
#include "test_support.h"
#include "hostsim/trace.h"

using namespace hostsim;
using simtest::linear_person;
using simtest::trace_header;
using simtest::trace_row;

namespace {

bool parse(const std::string &text, Trace *tr, std::string *err) { return tr->parse(text, "mem.csv", err); }

// Expect refusal with "mem.csv:<line>:" and `what` in the message.
void expect_refused(const std::string &text, int line, const char *what)
{
    Trace tr;
    std::string err;
    if (parse(text, &tr, &err)) {
        fail_msg("accepted a malformed trace (expected line %d: %s)", line, what);
    }
    const std::string where = "mem.csv:" + std::to_string(line) + ":";
    if (err.find(where) == std::string::npos || err.find(what) == std::string::npos) {
        fail_msg("message \"%s\" lacks \"%s\" or \"%s\"", err.c_str(), where.c_str(), what);
    }
}

void test_a_well_formed_trace_parses_with_its_valid_and_invalid_frames(void **)
{
    const auto nan_lw = [](int j, int a) { return (j == kLW && a == 1) ? NAN : 0.5 + 0.1 * j + 0.01 * a; };
    const std::string text = trace_header() + trace_row(0.0, linear_person(0.0, 1.0)) +
                             trace_row(0.1, linear_person(0.1, 1.0), "0") + trace_row(0.2, nan_lw) +
                             trace_row(0.3, linear_person(0.3, 1.0)) + "0.4" + std::string(33, ',') + "nan,1\n";
    Trace tr;
    std::string err;
    if (!parse(text, &tr, &err)) {
        fail_msg("%s", err.c_str());
    }
    assert_int_equal(tr.size(), 5);
    assert_true(tr.row(0).valid);
    assert_false(tr.row(1).valid);          // valid = 0
    assert_true(tr.row(1).joint_valid[kHC]); // its joints were still measured
    assert_false(tr.row(2).valid);          // an empty cell
    assert_false(tr.row(2).joint_valid[kLW]);
    assert_true(std::isnan(tr.row(2).p_W[kLW].y()));
    assert_true(tr.row(2).joint_valid[kRW]);
    assert_true(tr.row(3).valid);
    assert_close(tr.row(0).p_W[kSPINE].z(), 1.0 + 0.02, 1e-15);
    assert_close(tr.row(3).t, 0.3, 0.0);
    assert_false(tr.row(4).valid); // every cell empty or nan, valid = 1
    for (int j = 0; j < kNumSkelJoints; j++) {
        assert_false(tr.row(4).joint_valid[static_cast<size_t>(j)]);
    }
    assert_true(tr.has_valid_row());
}

// The shared reader's refusals, as hostsim reports them (the file name and line first).
void test_malformed_traces_are_refused_with_file_and_line(void **)
{
    const std::string h = trace_header();
    const std::string r0 = trace_row(0.0, linear_person(0.0, 0.0));
    expect_refused("t,HC_x\n", 1, "bad header");
    expect_refused("# a comment\n" + h + r0, 1, "bad header"); // the header is line 1
    expect_refused(h.substr(0, h.size() - 7) + "\n" + r0, 1, "bad header"); // no valid column
    expect_refused(h + r0 + "0.1,1,2\n", 3, "expected 35 columns");
    expect_refused(h + r0 + r0, 3, "does not increase");                                  // t repeats
    expect_refused(h + trace_row(0.2, linear_person(0, 0)) + r0, 3, "does not increase"); // t decreases
    std::string junk = r0;
    junk.replace(junk.find(',') + 1, 1, "abc");
    expect_refused(h + junk, 2, "HC_x is not a number");
    expect_refused(h + trace_row(0.0, [](int j, int) { return j == kHEAD ? INFINITY : 0.0; }), 2, "HEAD_x is not a number");
    expect_refused(h + trace_row(0.0, linear_person(0, 0), "2"), 2, "valid must be 1 or 0");
    expect_refused(h + trace_row(0.0, linear_person(0, 0), ""), 2, "valid must be 1 or 0");
    expect_refused(h + trace_row(NAN, linear_person(0, 0)), 2, "t is not a finite number");
    expect_refused(h + r0 + "\n" + trace_row(0.1, linear_person(0, 0)), 3, "empty line inside the trace");
    expect_refused(h, 1, "no frames");
    expect_refused("", 1, "empty file");
    Trace tr;
    std::string err;
    assert_false(tr.load("/nonexistent/trace.csv", &err));
    assert_true(err.find("/nonexistent/trace.csv: cannot open") == 0u);
}

void test_sampling_interpolates_linearly_between_rows(void **)
{
    Trace tr;
    std::string err;
    assert_true(parse(trace_header() + trace_row(1.0, linear_person(1.0, 2.0)) + trace_row(1.5, linear_person(1.5, 2.0)) +
                          trace_row(2.0, linear_person(2.0, -1.0)),
                      &tr, &err));
    // Between rows 0 and 1: coordinate = 0.1 j + 0.01 a + 2 t exactly (linear person).
    for (double t : {1.0, 1.1, 1.25, 1.4999}) {
        const SkeletonFrame f = tr.sample(t);
        assert_true(f.valid);
        for (int j = 0; j < kNumSkelJoints; j++) {
            assert_close(f.p_W[static_cast<size_t>(j)].y(), 0.1 * j + 0.01 + 2.0 * t, 1e-12);
        }
    }
    // Between rows 1 (value 2*1.5) and 2 (value -1*2): at 1.75 the mean of the two.
    const SkeletonFrame m = tr.sample(1.75);
    assert_close(m.p_W[kHC].x(), 0.5 * (3.0 + -2.0), 1e-12);
    // Outside the trace: held at the ends.
    assert_close(tr.sample(0.0).p_W[kHC].x(), 2.0, 1e-12);
    assert_close(tr.sample(9.0).p_W[kHC].x(), -2.0, 1e-12);
}

void test_an_invalid_row_makes_the_samples_next_to_it_invalid_but_not_the_truth(void **)
{
    Trace tr;
    std::string err;
    assert_true(parse(trace_header() + trace_row(0.0, linear_person(0.0, 1.0)) + trace_row(0.1, linear_person(0.1, 1.0), "0") +
                          trace_row(0.2, linear_person(0.2, 1.0)),
                      &tr, &err));
    assert_false(tr.sample(0.05).valid); // uses the invalid row
    assert_false(tr.sample(0.1).valid);
    assert_false(tr.sample(0.15).valid);
    assert_true(tr.sample(0.0).valid);   // exactly on a valid row
    assert_true(tr.sample(0.2).valid);
    // Truth skips the invalid row: interpolation between rows 0 and 2.
    SkeletonFrame f;
    assert_true(tr.sample_truth(0.05, &f));
    assert_true(f.valid);
    assert_close(f.p_W[kHC].x(), 0.05, 1e-12);
    assert_true(tr.sample_truth(0.15, &f));
    assert_close(f.p_W[kHC].x(), 0.15, 1e-12);
}

void test_a_missing_joint_is_invalid_only_for_that_joint(void **)
{
    Trace tr;
    std::string err;
    const auto no_re = [](int j, int a) { return j == kRE ? NAN : 0.1 * a; };
    assert_true(parse(trace_header() + trace_row(0.0, no_re) + trace_row(1.0, no_re), &tr, &err));
    const SkeletonFrame f = tr.sample(0.5);
    assert_false(f.valid);
    assert_false(f.joint_valid[kRE]);
    assert_true(std::isnan(f.p_W[kRE].x()));
    assert_true(f.joint_valid[kRW]);
    assert_close(f.p_W[kRW].z(), 0.2, 1e-15);
    SkeletonFrame truth;
    assert_false(tr.sample_truth(0.5, &truth)); // no valid row at all: no person
}

Trace smooth_trace(double t_end)
{
    std::string text = trace_header();
    for (int k = 0; k * 0.01 <= t_end + 1e-9; k++) {
        text += trace_row(0.01 * k, linear_person(0.01 * k, 1.0));
    }
    Trace tr;
    std::string err;
    if (!parse(text, &tr, &err)) {
        fail_msg("%s", err.c_str());
    }
    return tr;
}

void test_the_player_captures_at_the_rate_and_shows_the_phase_shifted_trace(void **)
{
    const Trace tr = smooth_trace(3.0);
    SkeletonPlayer p;
    PlayerConfig cfg;
    cfg.rate_hz = 30.0;
    cfg.phase_offset_s = 0.5;
    p.init(&tr, cfg);
    std::vector<PlayedFrame> out, all;
    for (int64_t us = 0; us <= 1000000; us += 1000) { // 1 s at 1 kHz
        p.poll(us, &out);
        all.insert(all.end(), out.begin(), out.end());
        for (const PlayedFrame &f : out) {
            assert_true(f.arrival_utime <= us && us - f.arrival_utime < 1000); // published at its step
        }
    }
    assert_int_equal(all.size(), 31); // t = 0, 1/30, ..., 30/30
    for (size_t k = 0; k < all.size(); k++) {
        assert_int_equal(all[k].seq, static_cast<int64_t>(k));
        assert_int_equal(all[k].capture_utime, std::llround(static_cast<double>(k) * 1e6 / 30.0));
        assert_close(all[k].frame.p_W[kHC].x(), static_cast<double>(all[k].capture_utime) * 1e-6 + 0.5, 1e-9);
    }
}

void test_jitter_and_dropouts_follow_the_seed(void **)
{
    const Trace tr = smooth_trace(3.0);
    PlayerConfig cfg;
    cfg.rate_hz = 60.0;
    cfg.jitter_s = 0.05; // 3 periods: frames may be reordered
    cfg.dropout = 0.2;
    cfg.seed = 77u;
    const auto run = [&tr](const PlayerConfig &c) {
        SkeletonPlayer p;
        p.init(&tr, c);
        std::vector<PlayedFrame> out, all;
        for (int64_t us = 0; us <= 2000000; us += 1000) {
            p.poll(us, &out);
            all.insert(all.end(), out.begin(), out.end());
        }
        return std::make_pair(all, p.frames_dropped());
    };
    const auto [a, dropped_a] = run(cfg);
    const auto [b, dropped_b] = run(cfg);
    assert_int_equal(a.size(), b.size());
    for (size_t k = 0; k < a.size(); k++) {
        assert_int_equal(a[k].seq, b[k].seq);
        assert_int_equal(a[k].arrival_utime, b[k].arrival_utime);
    }
    assert_int_equal(dropped_a, dropped_b);
    // 121 frames captured by 2 s (the last may still be in flight); p = 0.2 -> ~24 lost.
    print_message("60 Hz, 2 s, dropout 0.2, jitter 50 ms: %zu published, %lld dropped\n", a.size(),
                  static_cast<long long>(dropped_a));
    assert_true(dropped_a >= 10 && dropped_a <= 40);
    bool reordered = false, delayed = false;
    for (size_t k = 0; k < a.size(); k++) {
        const int64_t delay = a[k].arrival_utime - a[k].capture_utime;
        assert_true(delay >= 0 && delay <= 50000);
        delayed = delayed || delay > 20000;
        reordered = reordered || (k > 0 && a[k].seq < a[k - 1].seq);
    }
    assert_true(delayed && reordered);
    PlayerConfig other = cfg;
    other.seed = 78u;
    const auto c = run(other).first;
    bool differs = c.size() != a.size();
    for (size_t k = 0; !differs && k < a.size(); k++) {
        differs = c[k].seq != a[k].seq || c[k].arrival_utime != a[k].arrival_utime;
    }
    assert_true(differs);
}

// Every trace shipped in data/traces (whoever wrote it) must be readable by hostsim; the
// simulator's own test traces must be there.
void test_every_shipped_trace_parses(void **)
{
    const char *dir = std::getenv("FW_DATA_DIR");
    const std::filesystem::path d = std::filesystem::path(dir != nullptr ? dir : "data") / "traces";
    int n = 0;
    bool have_own = false;
    for (const auto &sub : {d, d / "sim"}) {
        for (const auto &e : std::filesystem::directory_iterator(sub)) {
            if (e.path().extension() != ".csv") {
                continue;
            }
            Trace tr;
            std::string err;
            if (!tr.load(e.path().string(), &err)) {
                fail_msg("%s", err.c_str());
            }
            assert_true(tr.size() >= 30u);
            assert_true(tr.has_valid_row());
            have_own = have_own || e.path().filename() == "reach_with_dropouts.csv";
            n++;
        }
    }
    print_message("%d traces parsed\n", n);
    assert_true(have_own);
}

} // namespace

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_a_well_formed_trace_parses_with_its_valid_and_invalid_frames),
        cmocka_unit_test(test_malformed_traces_are_refused_with_file_and_line),
        cmocka_unit_test(test_sampling_interpolates_linearly_between_rows),
        cmocka_unit_test(test_an_invalid_row_makes_the_samples_next_to_it_invalid_but_not_the_truth),
        cmocka_unit_test(test_a_missing_joint_is_invalid_only_for_that_joint),
        cmocka_unit_test(test_the_player_captures_at_the_rate_and_shows_the_phase_shifted_trace),
        cmocka_unit_test(test_jitter_and_dropouts_follow_the_seed),
        cmocka_unit_test(test_every_shipped_trace_parses),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
