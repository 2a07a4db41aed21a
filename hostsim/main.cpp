// hostsim/main.cpp - hostsim: load the inputs, then run the lockstep or free-run loop.
//
// Every state k is published as: the HUMAN_SKELETON frames due at t_k, PANDA_STATUS(k),
// SIM_TRUTH(k). Lockstep: wait for the PANDA_COMMAND with utime == utime_k (older ones are
// stale and dropped, newer ones are protocol errors and dropped), apply it, step. Until
// the first command arrives, PANDA_STATUS(0) is re-sent every 0.2 s (the controller may
// start later); after that a missing command for --timeout seconds is an error (exit 1).
// Free-run: steps are paced by CLOCK_MONOTONIC; every command that arrives before the end
// of a period is applied; the servo holds position once the latest is older than 0.1 s.
#include <signal.h>
#include <time.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "hrc_auth.h"
#include "lcm_io.h"
#include "messages.h"
#include "options.h"

using namespace hostsim;

namespace {

volatile sig_atomic_t g_stop = 0;

void on_signal(int) { g_stop = 1; }

int64_t now_us()
{
    timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<int64_t>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
}

struct Counters {
    int64_t stale = 0, future = 0, late_steps = 0, skeletons = 0;
};

bool publish_state(Simulator &sim, LcmIo &io, const Options &opt, Counters *c)
{
    std::vector<PlayedFrame> frames;
    sim.due_frames(&frames);
    bool ok = true;
    for (const PlayedFrame &f : frames) {
        hrc::lcmt_human_skeleton m;
        fill_skeleton(f, opt.source_id, opt.cell_id, sim.utime(), &m);
        ok = io.publish_skeleton(m) && ok;
        c->skeletons++;
    }
    drake::lcmt_panda_status st;
    fill_status(sim, &st);
    ok = io.publish_status(st) && ok;
    hrc::lcmt_sim_truth tr;
    fill_truth(sim, &tr);
    ok = io.publish_truth(tr) && ok;
    return ok;
}

void offer(Simulator &sim, const drake::lcmt_panda_command &m)
{
    std::string why;
    static int64_t reported = 0;
    if (!sim.apply_command(command_from_lcm(m), &why) && reported++ < 5) {
        std::fprintf(stderr, "hostsim: PANDA_COMMAND utime %lld rejected: %s\n", static_cast<long long>(m.utime),
                     why.c_str());
    }
}

// Lockstep: returns the exit status.
int run_lockstep(Simulator &sim, LcmIo &io, const Options &opt, int64_t n_steps, Counters *c)
{
    if (!publish_state(sim, io, opt, c)) {
        std::fprintf(stderr, "hostsim: LCM publish failed\n");
        return 1;
    }
    while (!g_stop && (n_steps == 0 || sim.step() < n_steps)) {
        const bool first = (sim.step() == 0);
        const int64_t t_start = now_us();
        const int64_t limit = static_cast<int64_t>((first ? opt.start_timeout : opt.timeout) * 1e6);
        int64_t last_resend = t_start;
        bool got = false;
        while (!got && !g_stop) {
            const int64_t now = now_us();
            if (now - t_start > limit) {
                std::fprintf(stderr,
                             "hostsim: lockstep: no PANDA_COMMAND with utime %lld (step %lld) within %.3g s; "
                             "is the controller running on the same LCM URL?\n",
                             static_cast<long long>(sim.utime()), static_cast<long long>(sim.step()),
                             first ? opt.start_timeout : opt.timeout);
                return 1;
            }
            if (io.handle(100000) < 0) {
                std::fprintf(stderr, "hostsim: LCM receive failed\n");
                return 1;
            }
            drake::lcmt_panda_command m;
            while (io.pop_command(&m)) {
                if (m.utime == sim.utime() && !got) {
                    offer(sim, m);
                    got = true;
                } else if (m.utime <= sim.utime()) {
                    c->stale++;
                } else {
                    c->future++;
                }
            }
            if (first && !got && now_us() - last_resend > 200000) {
                drake::lcmt_panda_status st;
                fill_status(sim, &st);
                io.publish_status(st);
                last_resend = now_us();
            }
        }
        if (!got) {
            break; // signal
        }
        sim.advance();
        if (!publish_state(sim, io, opt, c)) {
            std::fprintf(stderr, "hostsim: LCM publish failed\n");
            return 1;
        }
    }
    return 0;
}

int run_free(Simulator &sim, LcmIo &io, const Options &opt, int64_t n_steps, Counters *c)
{
    const int64_t period_us = static_cast<int64_t>(std::llround(opt.period * 1e6));
    const int64_t t0 = now_us();
    if (!publish_state(sim, io, opt, c)) {
        std::fprintf(stderr, "hostsim: LCM publish failed\n");
        return 1;
    }
    while (!g_stop && (n_steps == 0 || sim.step() < n_steps)) {
        const int64_t deadline = t0 + (sim.step() + 1) * period_us;
        for (;;) {
            const int64_t left = deadline - now_us();
            if (io.handle(left > 0 ? left : 0) < 0) {
                std::fprintf(stderr, "hostsim: LCM receive failed\n");
                return 1;
            }
            drake::lcmt_panda_command m;
            while (io.pop_command(&m)) {
                offer(sim, m);
            }
            if (left <= 0 || g_stop) {
                break;
            }
        }
        if (now_us() > deadline + period_us) {
            c->late_steps++;
        }
        sim.advance();
        if (!publish_state(sim, io, opt, c)) {
            std::fprintf(stderr, "hostsim: LCM publish failed\n");
            return 1;
        }
    }
    return 0;
}

// Load every input; false after printing the reason.
bool load_inputs(const Options &opt, RobotModel *model, CellConfig *cell, Trace *trace, bool *have_trace)
{
    std::string err;
    if (!load_robot_urdf(opt.urdf, model, &err)) {
        std::fprintf(stderr, "hostsim: %s\n", err.c_str());
        return false;
    }
    *cell = default_cell();
    if (!opt.cell.empty() && !load_cell_json(opt.cell, cell, &err)) {
        std::fprintf(stderr, "hostsim: %s\n", err.c_str());
        return false;
    }
    *have_trace = !opt.trace.empty();
    if (*have_trace && !trace->load(opt.trace, &err)) {
        std::fprintf(stderr, "hostsim: %s\n", err.c_str());
        return false;
    }
    for (size_t j = 0; j < static_cast<size_t>(kNumJoints); j++) {
        const JointModel &jm = model->joints[j];
        if (!(opt.q0[j] >= jm.q_min && opt.q0[j] <= jm.q_max)) {
            std::fprintf(stderr, "hostsim: --q0: joint %zu = %g rad is outside [%g, %g] (%s)\n", j + 1u, opt.q0[j],
                         jm.q_min, jm.q_max, opt.urdf.c_str());
            return false;
        }
    }
    return true;
}

} // namespace

int main(int argc, char **argv)
{
    Options opt;
    std::string err;
    if (!parse_options(argc, argv, &opt, &err)) {
        std::fprintf(stderr, "hostsim: %s\n", err.c_str());
        return 2;
    }
    if (opt.help) {
        print_usage(stdout);
        return 0;
    }
    RobotModel model;
    CellConfig cell;
    Trace trace;
    bool have_trace = false;
    if (!load_inputs(opt, &model, &cell, &trace, &have_trace)) {
        return 2;
    }
    SimConfig cfg;
    cfg.period_us = static_cast<int64_t>(std::llround(opt.period * 1e6));
    cfg.q0 = opt.q0;
    cfg.mode = opt.mode;
    cfg.player.rate_hz = opt.skeleton_rate;
    cfg.player.jitter_s = opt.jitter;
    cfg.player.dropout = opt.dropout;
    cfg.player.seed = opt.seed;
    cfg.player.phase_offset_s = opt.phase_offset;
    Simulator sim;
    if (!sim.init(model, cell, have_trace ? &trace : nullptr, cfg, &err)) {
        std::fprintf(stderr, "hostsim: %s\n", err.c_str());
        return 2;
    }
    LcmIo io;
    if (!opt.key_file.empty()) {
        uint8_t key[HRC_AUTH_KEY_SIZE];
        char why[300];
        if (hrc_auth_load_key(opt.key_file.c_str(), key, why, sizeof why) != 0) {
            std::fprintf(stderr, "hostsim: %s\n", why);
            return 2;
        }
        io.set_key(key);
    }
    if (!io.open(opt.lcm_url, &err)) {
        std::fprintf(stderr, "hostsim: %s\n", err.c_str());
        return 1;
    }
    struct sigaction sa = {};
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);

    const int64_t n_steps = static_cast<int64_t>(std::llround(opt.duration / opt.period));
    Counters c;
    const int64_t wall0 = now_us();
    const int rc = opt.lockstep ? run_lockstep(sim, io, opt, n_steps, &c) : run_free(sim, io, opt, n_steps, &c);
    const double wall = static_cast<double>(now_us() - wall0) * 1e-6;
    std::fprintf(stderr,
                 "hostsim: %s, %lld steps (%.3f s simulated) in %.3f s wall, real-time factor %.2f; commands "
                 "%lld accepted, %lld rejected, %lld stale, %lld early, %lld undecodable; skeleton frames %lld "
                 "published, %lld dropped; late steps %lld; %s\n",
                 opt.lockstep ? "lockstep" : "free-run", static_cast<long long>(sim.step()), sim.t(), wall,
                 wall > 0.0 ? sim.t() / wall : 0.0, static_cast<long long>(sim.commands_accepted()),
                 static_cast<long long>(sim.commands_rejected()), static_cast<long long>(c.stale),
                 static_cast<long long>(c.future), static_cast<long long>(io.decode_errors()),
                 static_cast<long long>(c.skeletons), static_cast<long long>(sim.player().frames_dropped()),
                 static_cast<long long>(c.late_steps),
                 rc != 0 ? "stopped on error" : (g_stop ? "stopped by signal" : "duration reached"));
    return rc;
}
