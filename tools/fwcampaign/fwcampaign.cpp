// fwcampaign - the safety campaign's batch runner (issue 13): seeded closed-loop episodes of
// the firmware core on firmware/sim's kinematic plant, in-process, one after another, judged by
// the oracles O1-O7 on independent ground truth (campaign_oracles.h). One JSON line per
// episode on stdout (fields: campaign/README.md).
//
//   fwcampaign --seeds A:B [--set KEY=VALUE]... [--overlay FILE]... [--break KEY=VALUE]...
//              [--urdf data/panda.urdf] [--cell data/cell.json]
//
// --set and --overlay change the scenario of every episode (firmware and oracles alike);
// --break changes the firmware's configuration only (the oracles keep the reference): the
// deliberately broken configurations of the oracle tests. Exit: 0 every episode ran (with
// or without violations), 2 usage or input error.
#include <cerrno>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>
#include <vector>

#include "campaign_oracles.h"
#include "campaign_truth.h"

extern "C" {
#include "campaign_episode.h"
#include "campaign_run.h"
#include "campaign_settings.h"
}

namespace {

void usage(FILE *f)
{
    std::fprintf(f, "usage: fwcampaign --seeds A:B [--set KEY=VALUE]... [--overlay FILE]... [--break KEY=VALUE]...\n"
                    "                  [--urdf FILE] [--cell FILE]\n"
                    "Runs episodes A .. B-1 and writes one JSON line per episode (campaign/README.md).\n"
                    "KEY: a scenario key, section.key or a bare key naming one (r_stop_m, period_s, ...).\n");
}

bool read_file(const char *path, std::string *out)
{
    FILE *f = std::fopen(path, "rb");
    if (f == nullptr) {
        return false;
    }
    char b[4096];
    size_t n;
    while ((n = std::fread(b, 1, sizeof b, f)) > 0) {
        out->append(b, n);
    }
    std::fclose(f);
    return true;
}

bool parse_seeds(const char *s, uint64_t *a, uint64_t *b)
{
    char *end = nullptr;
    errno = 0;
    const unsigned long long x = std::strtoull(s, &end, 10);
    if (end == s || *end != ':' || errno != 0 || s[0] == '-') {
        return false;
    }
    const char *s2 = end + 1;
    const unsigned long long y = std::strtoull(s2, &end, 10);
    if (end == s2 || *end != '\0' || errno != 0 || s2[0] == '-' || y < x) {
        return false;
    }
    *a = x;
    *b = y;
    return true;
}

// JSON number: finite with %.6g, else null.
std::string num(double x)
{
    if (!std::isfinite(x)) {
        return "null";
    }
    char b[40];
    std::snprintf(b, sizeof b, "%.6g", x);
    return b;
}

std::string jstr(const std::string &s)
{
    std::string o = "\"";
    for (char c : s) {
        if (c == '"' || c == '\\') {
            o += '\\';
            o += c;
        } else if (static_cast<unsigned char>(c) < 0x20) {
            o += ' ';
        } else {
            o += c;
        }
    }
    return o + "\"";
}

std::string num_list(const std::vector<double> &v)
{
    std::string o = "[";
    for (size_t i = 0; i < v.size(); i++) {
        o += (i ? "," : "") + num(v[i]);
    }
    return o + "]";
}

std::string bool_list(const std::vector<bool> &v)
{
    std::string o = "[";
    for (size_t i = 0; i < v.size(); i++) {
        o += std::string(i ? "," : "") + (v[i] ? "true" : "false");
    }
    return o + "]";
}

Eigen::Isometry3d to_iso(const fw_tf_t &T)
{
    Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
    for (int r = 0; r < 3; r++) {
        for (int c = 0; c < 3; c++) {
            I.linear()(r, c) = static_cast<double>(T.R.m[r][c]);
        }
        I.translation()(r) = static_cast<double>(T.p.v[r]);
    }
    return I;
}

campaign::OracleParams oracle_params(const fw_scenario_t &sc)
{
    campaign::OracleParams p;
    p.dt = static_cast<double>(sc.ctrl.dt);
    p.T_r = static_cast<double>(sc.ctrl.safety.sp.T_r);
    p.T_s0 = static_cast<double>(sc.ctrl.safety.sp.T_s0);
    p.a_stop = static_cast<double>(sc.ctrl.safety.sp.a_stop);
    p.C = static_cast<double>(sc.ctrl.safety.sp.C);
    p.Z_d = static_cast<double>(sc.ctrl.safety.sp.Z_d);
    p.Z_r = static_cast<double>(sc.ctrl.safety.sp.Z_r);
    p.r_release = static_cast<double>(sc.ctrl.safety.sup.r_release);
    p.T_release = static_cast<double>(sc.ctrl.safety.sup.t_release);
    p.robot_timeout = 0.1;  // docs/DESIGN.md §10: the driver's command expiry
    p.t_fault_clear = static_cast<double>(sc.ctrl.safety.sup.t_fault_clear);
    p.scenario = sc.ctrl.scenario;
    return p;
}

campaign_run_t g_run, g_ref; // large: static storage

// --check-truth N: N seeded configurations (joints uniform inside the URDF limits, the person
// of a random episode at a random time, moved toward the robot), the broad phase's result at
// several cutoffs against the brute-force minimum over every pair. One JSON line; exit 1 on
// a mismatch.
int check_truth_main(const std::string &urdf, const std::string &cell, int n)
{
    campaign::Truth truth;
    std::string e;
    Eigen::Isometry3d T_W_B = Eigen::Isometry3d::Identity();
    T_W_B.translation() = Eigen::Vector3d(0.0, 0.0, 0.75);
    if (!truth.init(urdf, cell, T_W_B, Eigen::Isometry3d::Identity(), &e)) {
        std::fprintf(stderr, "fwcampaign: ground truth: %s\n", e.c_str());
        return 2;
    }
    campaign_rng_t rng = {UINT64_C(0xC0FFEE)};
    int mismatches = 0, exact = 0, contacts = 0;
    double max_diff = 0.0;
    const double cutoffs[4] = {0.0, 0.2, 0.5, 1e9};
    for (int i = 0; i < n; i++) {
        std::array<double, campaign::kJoints> q{};
        for (int j = 0; j < campaign::kJoints; j++) {
            const hostsim::JointModel &jm = truth.model().joints[static_cast<size_t>(j)];
            q[static_cast<size_t>(j)] = campaign_rng_uniform(&rng, jm.q_min, jm.q_max);
        }
        episode_t ep;
        episode_generate(campaign_rng_next(&rng), &ep);
        ep.stand_W[0] = campaign_rng_uniform(&rng, -0.3, 0.8);
        ep.stand_W[1] = campaign_rng_uniform(&rng, -0.8, -0.2);
        double p[campaign::kPersonJoints][3];
        person_pose_W(&ep, campaign_rng_uniform(&rng, 0.0, ep.duration_s), p);
        truth.begin_episode();
        truth.pose_robot(q);
        truth.pose_person(p);
        const campaign::Clearance bf = truth.brute_force();
        contacts += (bf.d <= 0.0) ? 1 : 0;
        for (double cut : cutoffs) {
            const campaign::Clearance c = truth.clearance(cut);
            // below the cutoff: exact and equal bit for bit; else: not exact and a lower bound (to the
            // 1e-9 m the closed-form bound and FCL may differ by in rounding) of at least the cutoff
            const bool ok = (bf.d < cut) ? (c.exact && c.d == bf.d) : (!c.exact && c.d <= bf.d + 1e-9 && c.d >= std::min(cut, bf.d) - 1e-9);
            if (c.exact) {
                exact++;
                max_diff = std::max(max_diff, std::fabs(c.d - bf.d));
            }
            if (!ok) {
                if (mismatches++ < 5) {
                    std::fprintf(stderr, "fwcampaign: check-truth config %d cutoff %g: broad phase %.17g (exact %d), brute force %.17g\n",
                                 i, cut, c.d, c.exact ? 1 : 0, bf.d);
                }
            }
        }
    }
    std::printf("{\"configs\":%d,\"exact_results\":%d,\"contacts\":%d,\"max_abs_diff_m\":%.3g,\"mismatches\":%d}\n", n, exact,
                contacts, max_diff, mismatches);
    return mismatches == 0 ? 0 : 1;
}

} // namespace

int main(int argc, char **argv)
{
    uint64_t a = 0, b = 0;
    bool have_seeds = false;
    int check_truth = 0;         // --check-truth N: broad phase against brute force
    bool joint_caps_off = false; // --break campaign.joint_caps=off
    bool robot_timeout_off = false; // --break campaign.robot_timeout=off
    const bool no_oracles = std::getenv("FWCAMPAIGN_NO_ORACLES") != nullptr; // cost split (bench only)
    const bool debug_ticks = std::getenv("FWCAMPAIGN_TICKS") != nullptr; // per-tick CSV on stderr (diagnosis)
    static settings_t user, broken, firmware;
    settings_init(&user);
    settings_init(&broken);
    std::string urdf = "data/panda.urdf", cell = "data/cell.json";
    char err[SETTINGS_ERR_LEN];
    for (int i = 1; i < argc; i++) {
        const std::string o = argv[i];
        auto value = [&](const char *name) -> const char * {
            const size_t n = std::strlen(name);
            if (o.size() > n && o.compare(0, n, name) == 0 && o[n] == '=') {
                return argv[i] + n + 1;
            }
            if (o == name && i + 1 < argc) {
                return argv[++i];
            }
            return nullptr;
        };
        const char *v = nullptr;
        if (o == "--help" || o == "-h") {
            usage(stdout);
            return 0;
        } else if ((v = value("--seeds")) != nullptr) {
            if (!parse_seeds(v, &a, &b)) {
                std::fprintf(stderr, "fwcampaign: --seeds A:B with 0 <= A <= B, not \"%s\"\n", v);
                return 2;
            }
            have_seeds = true;
        } else if ((v = value("--set")) != nullptr) {
            if (settings_put_assignment(&user, v, err) != 0) {
                std::fprintf(stderr, "fwcampaign: %s\n", err);
                return 2;
            }
        } else if ((v = value("--break")) != nullptr) {
            if (std::strcmp(v, "campaign.joint_caps=off") == 0) {
                joint_caps_off = true;
            } else if (std::strcmp(v, "campaign.robot_timeout=off") == 0) {
                robot_timeout_off = true;
            } else if (settings_put_assignment(&broken, v, err) != 0) {
                std::fprintf(stderr, "fwcampaign: --break: %s\n", err);
                return 2;
            }
        } else if ((v = value("--overlay")) != nullptr) {
            std::string text;
            if (!read_file(v, &text)) {
                std::fprintf(stderr, "fwcampaign: cannot read %s\n", v);
                return 2;
            }
            if (settings_put_ini(&user, v, text.c_str(), err) != 0) {
                std::fprintf(stderr, "fwcampaign: %s\n", err);
                return 2;
            }
        } else if ((v = value("--check-truth")) != nullptr) {
            check_truth = std::atoi(v);
            if (check_truth <= 0) {
                std::fprintf(stderr, "fwcampaign: --check-truth N with N > 0\n");
                return 2;
            }
        } else if ((v = value("--urdf")) != nullptr) {
            urdf = v;
        } else if ((v = value("--cell")) != nullptr) {
            cell = v;
        } else {
            std::fprintf(stderr, "fwcampaign: unknown option or missing value \"%s\"\n", argv[i]);
            usage(stderr);
            return 2;
        }
    }
    if (check_truth > 0) {
        return check_truth_main(urdf, cell, check_truth);
    }
    if (!have_seeds) {
        std::fprintf(stderr, "fwcampaign: --seeds A:B is required\n");
        usage(stderr);
        return 2;
    }
    firmware = user;
    if (settings_merge(&firmware, &broken, err) != 0) {
        std::fprintf(stderr, "fwcampaign: %s\n", err);
        return 2;
    }
    // the settings must make a valid scenario (checked on the first episode)
    {
        episode_t ep;
        episode_generate(a, &ep);
        if (campaign_run_begin(&g_ref, &ep, &firmware, err) != 0) {
            std::fprintf(stderr, "fwcampaign: the settings make no valid scenario: %s\n", err);
            return 2;
        }
    }
    campaign::Truth truth;
    bool truth_ready = false;
    Eigen::Isometry3d T_W_B_truth = Eigen::Isometry3d::Identity();
    char settings_json[8192];
    if (settings_to_json(&user, settings_json, sizeof settings_json) != 0) {
        std::snprintf(settings_json, sizeof settings_json, "{}");
    }
    for (uint64_t seed = a; seed < b; seed++) {
        const std::clock_t c0 = std::clock();
        episode_t ep;
        episode_generate(seed, &ep);
        std::string line = "{\"seed\":" + std::to_string(seed);
        if (campaign_run_begin(&g_ref, &ep, &user, err) != 0 || campaign_run_begin(&g_run, &ep, &firmware, err) != 0) {
            line += ",\"error\":" + jstr(err) + "}";
            std::printf("%s\n", line.c_str());
            continue;
        }
        if (joint_caps_off) {
            // beyond what the scenario loader and fw_ctrl_init accept: set after init (the
            // tick reads its configuration every call). The IK's rate caps go to Franka's
            // dq_max (ik_step refuses more), the joint-acceleration guard and the stop
            // deceleration to 1000 rad/s^2 (no guard: a stop is a step to rest).
            for (unsigned i = 0; i < FW_CTRL_NJ; i++) {
                g_run.sc.ctrl.ik.dq_cap[i] = PANDA_JOINT_LIMITS[i].dq_max;
                g_run.sc.ctrl.ddq_stop[i] = FW_R(1000.0);
            }
            g_run.sc.ctrl.ik.step_max = FW_R(0.5);
        }
        if (robot_timeout_off) {
            g_run.sc.ctrl.robot_timeout_ticks = 0xFFFFFFFFu; // a lost robot stream never faults
        }
        const fw_scenario_t &ref = g_ref.sc;
        const Eigen::Isometry3d T_W_B = to_iso(ref.ctrl.T_W_B);
        if (!truth_ready || !T_W_B.isApprox(T_W_B_truth, 0.0)) {
            std::string e;
            if (!truth.init(urdf, cell, T_W_B, to_iso(ref.ctrl.kin.T_F_T), &e)) {
                std::fprintf(stderr, "fwcampaign: ground truth: %s\n", e.c_str());
                return 2;
            }
            truth_ready = true;
            T_W_B_truth = T_W_B;
        }
        const episode_t &ep_run = g_run.ep; // goal as run (pulled in if the firmware refused it)
        campaign::Oracles oracles(&truth, oracle_params(ref), ep_run);
        campaign_tick_t tk;
        bool completed = false;
        double t_complete = -1.0, t_hold = 0.0;
        uint32_t ticks = 0;
        while (campaign_run_tick(&g_run, &tk)) {
            if (!no_oracles) {
                oracles.feed(tk);
            }
            if (debug_ticks) {
                const fw_ctrl_telemetry_t &te = tk.out.tel;
                std::fprintf(stderr, "%" PRIu64 ",%u,%.4f,%s,%s,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%d,%.5f\n", seed, tk.k, tk.t,
                             safety_mode_name(static_cast<safety_mode_t>(te.mode)), safety_cause_name(static_cast<safety_cause_t>(te.cause)),
                             static_cast<double>(te.d_min), static_cast<double>(te.r_stop_eff), static_cast<double>(te.r_release_eff),
                             oracles.last_clearance(), oracles.last_tcp_speed(), static_cast<double>(te.ssm_k), tk.frame ? 1 : 0,
                             oracles.last_vr());
            }
            if (tk.out.tel.completed && !completed) {
                completed = true;
                t_complete = tk.t;
            }
            t_hold += (tk.out.tel.mode == SAFETY_MODE_HOLD) ? ep_run.period_s : 0.0;
            ticks++;
        }
        const campaign::EpisodeResult r = oracles.finish();
        const bool inside = !ep_run.fast && r.person_speed_max <= 1.6 + 1e-9;
        int n_viol = 0;
        for (int c : r.count) {
            n_viol += c;
        }
        char goal[160];
        std::snprintf(goal, sizeof goal, "[%s,%s,%s]", num(ep_run.goal_W[0]).c_str(), num(ep_run.goal_W[1]).c_str(),
                      num(ep_run.goal_W[2]).c_str());
        line += ",\"scenario\":" + std::to_string(ep_run.scenario) + ",\"period_s\":" + num(ep_run.period_s) +
                ",\"duration_s\":" + num(ep_run.duration_s) + ",\"ticks\":" + std::to_string(ticks) +
                ",\"goal_W_m\":" + (ep_run.scenario <= 4u ? std::string(goal) : std::string("null"));
        line += ",\"inside\":" + std::string(inside ? "true" : "false") + ",\"outside_reasons\":[";
        if (!inside) {
            line += ep_run.fast ? "\"speed_drawn_above_v_h\"" : "\"person_speed_above_v_h\"";
        }
        line += "],\"person_speed_max_mps\":" + num(r.person_speed_max) + ",\"approaches\":[";
        for (uint32_t i = 0; i < ep_run.n_approaches; i++) {
            line += std::string(i ? "," : "") + "{\"kind\":\"" + approach_kind_name(ep_run.ap[i].kind) +
                    "\",\"t0_s\":" + num(ep_run.ap[i].t0_s) + ",\"speed_mps\":" + num(ep_run.ap[i].speed_mps) + "}";
        }
        line += "],\"sensor\":{\"latency_s\":" + num(ep_run.latency_s) + ",\"latency_jit_s\":" + num(ep_run.latency_jit_s) +
                ",\"jitter_s\":" + num(ep_run.jitter_s) + ",\"p_drop\":" + num(ep_run.p_drop) +
                ",\"p_invalid\":" + num(ep_run.p_invalid) + ",\"p_nan\":" + num(ep_run.p_nan) + "}";
        line += ",\"fault\":\"" + std::string(fault_kind_name(ep_run.fault)) + "\",\"fault_t_s\":" +
                (ep_run.fault == FAULT_NONE ? std::string("null") : num(ep_run.fault_t_s));
        line += ",\"violations\":{";
        for (int o = 1; o <= campaign::kOracles; o++) {
            line += std::string(o > 1 ? "," : "") + "\"" + campaign::oracle_name(o) + "\":" + std::to_string(r.count[static_cast<size_t>(o - 1)]);
        }
        line += "},\"n_violations\":" + std::to_string(n_viol) + ",\"first_violations\":[";
        for (size_t i = 0; i < r.first.size(); i++) {
            line += std::string(i ? "," : "") + "{\"oracle\":\"" + campaign::oracle_name(r.first[i].oracle) +
                    "\",\"tick\":" + std::to_string(r.first[i].tick) + ",\"t_s\":" + num(r.first[i].t) +
                    ",\"reason\":" + jstr(r.first[i].reason) + "}";
        }
        line += "],\"completed\":" + std::string(completed ? "true" : "false") +
                ",\"t_complete_s\":" + (completed ? num(t_complete) : std::string("null")) +
                ",\"stops\":" + std::to_string(r.stops) + ",\"stops_sensor_fault\":" + std::to_string(r.stops_sensor_fault) +
                ",\"o4_sensor_fault\":" + std::string(r.chatter_sensor_fault ? "true" : "false") +
                ",\"stops_per_approach\":" + num(static_cast<double>(r.stops) / ep_run.n_approaches) +
                ",\"time_in_hold_s\":" + num(t_hold) + ",\"d_true_min_m\":" + num(r.d_true_min) +
                ",\"clearance_at_stop_m\":" + num_list(r.clearance_at_stop) + ",\"time_to_stop_s\":" + num_list(r.time_to_stop) +
                ",\"stop_below_sp\":" + bool_list(r.stop_below_sp) + ",\"resume_lag_s\":" + num_list(r.resume_lag) +
                ",\"fault_ticks_to_decel\":" + (r.fault_ticks_to_decel < 0 ? std::string("null") : num(r.fault_ticks_to_decel)) +
                ",\"fault_ticks_to_rest\":" + (r.fault_ticks_to_rest < 0 ? std::string("null") : num(r.fault_ticks_to_rest)) +
                ",\"tcp_drift_mm\":" + (ep_run.scenario == 5u ? num(r.drift_p_max * 1e3) : std::string("null")) +
                ",\"tcp_drift_deg\":" + (ep_run.scenario == 5u ? num(r.drift_r_max) : std::string("null")) +
                ",\"truth_exact_ticks\":" + std::to_string(r.truth_exact_ticks) +
                ",\"truth_pairs\":" + std::to_string(r.truth_pairs) + ",\"settings\":" + settings_json +
                ",\"cpu_s\":" + num(static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC) + "}";
        std::printf("%s\n", line.c_str());
        std::fflush(stdout);
    }
    return 0;
}
