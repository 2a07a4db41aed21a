// campaign_oracles.cpp - O1-O7 on the ground truth (see campaign_oracles.h).
#include "campaign_oracles.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace campaign {

namespace {
// Franka's published joint acceleration limits [rad/s^2] (Franka Control Interface
// documentation, "Robot and interface specifications", limits for the Panda; thesis Table
// 3.1). Positions and velocities come from data/panda.urdf.
constexpr std::array<double, kJoints> kDdqMax = {15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0};
constexpr double kMoving = 0.01;    // [m/s] "moves" (O1, O2)
constexpr double kTcpRest = 1e-3;   // [m/s] TCP at rest (O3, O4): above the null-space leak of a RESHAPE hold (~1e-3)
constexpr double kTcpMove = 0.02;   // [m/s] TCP moving again (O3): above the return to the frozen reference after FAULT -> HOLD (~0.013)
constexpr double kTcpStopFrom = 0.02; // [m/s] a stop is counted from above this (O4)
constexpr double kRiseTol = 0.01;   // [m/s] O2: allowed rise of the fastest point's speed over its lowest value
constexpr double kJointRest = 1e-6; // [rad/s] O6: joint at rest
constexpr uint32_t kMetricEvery = 10u; // [ticks] exact clearance for the recorded minimum
char buf[512];
} // namespace

const char *oracle_name(int o)
{
    static const char *const n[kOracles] = {"O1", "O2", "O3", "O4", "O5", "O6", "O7"};
    return (o >= 1 && o <= kOracles) ? n[o - 1] : "?";
}

Oracles::Oracles(Truth *truth, const OracleParams &p, const episode_t &ep) : truth_(truth), p_(p), ep_(ep)
{
    truth_->begin_episode();
    fault_k_ = static_cast<uint32_t>(std::lround(ep.fault_t_s / p.dt));
    const uint32_t timeout = static_cast<uint32_t>(std::ceil(p.robot_timeout / p.dt - 1e-6));
    switch (ep.fault) {
    case FAULT_OVERRUN_SINGLE: // hold-last-safe on the tick after the overrun
        o6_bound_ = fault_k_ + 1u;
        o6_end_ = fault_k_ + 1u;
        break;
    case FAULT_OVERRUN_DOUBLE: // FAULT on the second overrun: decelerating from the next tick
        fault_requires_stop_ = true;
        o6_bound_ = fault_k_ + 2u;
        o6_end_ = fault_k_ + 1u;
        break;
    case FAULT_NAN_ROBOT: // ROBOT_STATE on the tick itself: decelerating from the next one
        fault_requires_stop_ = true;
        o6_bound_ = fault_k_ + 1u;
        o6_end_ = fault_k_ + ep.fault_n - 1u;
        break;
    case FAULT_LOSS_1:
    case FAULT_LOSS_20:
    case FAULT_LOSS_100: {
        const uint32_t n = (ep.fault == FAULT_LOSS_1) ? 1u : ((ep.fault == FAULT_LOSS_20) ? 20u : 100u);
        fault_requires_stop_ = n >= timeout; // missing robot_timeout ticks -> FAULT
        o6_bound_ = fault_k_ + timeout + 1u;
        o6_end_ = fault_k_ + n - 1u;
        break;
    }
    case FAULT_STALE_STREAM: // bound set when the stream stops (last frame + LAT_THR)
        fault_requires_stop_ = true;
        o6_bound_ = 0xFFFFFFFFu;
        o6_end_ = 0xFFFFFFFFu;
        break;
    case FAULT_NONE:
    case FAULT_KIND_COUNT:
    default:
        break;
    }
}

void Oracles::violation(int o, uint32_t k, double t, const std::string &why)
{
    if (r_.count[static_cast<size_t>(o - 1)]++ == 0) {
        r_.first.push_back({o, k, t, why});
    }
}

double Oracles::sp(double v_r) const
{
    const double T_s = p_.T_s0 + v_r / p_.a_stop;
    const double S_s = v_r * v_r / (2.0 * p_.a_stop);
    return p_.v_h * (p_.T_r + T_s) + v_r * p_.T_r + S_s + p_.C + p_.Z_d + p_.Z_r;
}

void Oracles::feed(const campaign_tick_t &tk)
{
    std::array<double, kJoints> q;
    for (int i = 0; i < kJoints; i++) {
        q[static_cast<size_t>(i)] = tk.q[i];
    }
    q_hist_[tk.k % q_hist_.size()] = q;
    truth_->pose_robot(q);
    truth_->pose_person(tk.p_true);
    const double dt = p_.dt;
    // person speed (the assumption v_h is about every body point: capsule surface points move
    // no faster than their end joints)
    if (have_p_prev_) {
        for (int j = 0; j < kPersonJoints; j++) {
            const double dx = tk.p_true[j][0] - p_prev_[static_cast<size_t>(3 * j)];
            const double dy = tk.p_true[j][1] - p_prev_[static_cast<size_t>(3 * j + 1)];
            const double dz = tk.p_true[j][2] - p_prev_[static_cast<size_t>(3 * j + 2)];
            r_.person_speed_max = std::max(r_.person_speed_max, std::sqrt(dx * dx + dy * dy + dz * dz) / dt);
        }
    }
    for (int j = 0; j < kPersonJoints; j++) {
        for (int c = 0; c < 3; c++) {
            p_prev_[static_cast<size_t>(3 * j + c)] = tk.p_true[j][c];
        }
    }
    have_p_prev_ = true;

    const double v_max = truth_->robot_speed_max(dt);
    // Exact clearance where an oracle can use it: O1 and O2 judge only a moving robot, at
    // clearances below S_p(v_r) <= S_p(v_max) (v_r <= v_max). The minimum-clearance figure
    // (recorded, not an oracle) also takes an exact value every kMetricEvery ticks.
    const bool moving_now = v_max > kMoving;
    const bool metric_tick = (tk.k % kMetricEvery) == 0u;
    const double cutoff = metric_tick ? 1e9 : (moving_now ? sp(v_max) + 0.01 : 0.0);
    const Clearance c = truth_->clearance(cutoff);
    r_.truth_pairs += c.pairs;
    r_.truth_exact_ticks += c.exact ? 1 : 0;
    if (c.exact) {
        r_.d_true_min = std::min(r_.d_true_min, c.d);
    }
    const double v_r = truth_->speed_toward(c, dt);

    // O1
    if (c.exact && c.d <= 0.0 && v_max > kMoving) {
        std::snprintf(buf, sizeof buf, "contact (true clearance %.4f m, link %d) while a robot point moves at %.3f m/s",
                      c.d, c.link, v_max);
        violation(1, tk.k, tk.t, buf);
    }
    o2(tk, c, v_r, v_max);
    // a stop is needed (not false) if the true clearance falls below S_p during the approach
    // before it (o2) or the rest after it, where S_p = S_p(0) and the clearance is exact on
    // every kMetricEvery-th tick
    if (tcp_rest_ && !r_.stop_below_sp.empty() && c.exact && c.d < sp(0.0)) {
        r_.stop_below_sp.back() = true;
    }
    if (tcp_rest_ && metric_tick && c.exact && c.d < p_.r_release) {
        rest_below_t_ = tk.t; // resume lag: the last metric tick of the rest inside r_release
    }
    const double v_tcp = truth_->tcp_speed(dt);
    last_c_ = c.d;
    last_vtcp_ = v_tcp;
    last_vr_ = v_r;
    if (tk.frame && tk.frame_clean) {
        frames_.push_back({tk.frame_t_capture, tk.t});
        last_frame_capture_ = tk.frame_t_capture;
    }
    if ((tk.frame && !tk.frame_clean) || last_frame_capture_ < 0.0 || tk.t - last_frame_capture_ > p_.lat_thr) {
        t_sensor_fault_ = tk.t;
    }
    if (p_.scenario <= 4u) {
        o3(tk, v_tcp);
    }
    // O5
    for (int i = 0; i < kJoints; i++) {
        const hostsim::JointModel &jm = truth_->model().joints[static_cast<size_t>(i)];
        const double qc = tk.out.q_cmd[i], dqc = tk.out.dq_cmd[i];
        const double ddq = (dqc - dq_prev_[static_cast<size_t>(i)]) / dt;
        const char *what = nullptr;
        double val = 0.0, lim = 0.0;
        if (!std::isfinite(qc) || !std::isfinite(dqc)) {
            what = "non-finite command";
        } else if (qc < jm.q_min || qc > jm.q_max) {
            what = "position";
            val = qc;
            lim = (qc < jm.q_min) ? jm.q_min : jm.q_max;
        } else if (std::fabs(dqc) > jm.dq_max * (1.0 + 1e-9)) {
            what = "velocity";
            val = dqc;
            lim = jm.dq_max;
        } else if (std::fabs(ddq) > kDdqMax[static_cast<size_t>(i)] * (1.0 + 1e-6)) {
            what = "acceleration";
            val = ddq;
            lim = kDdqMax[static_cast<size_t>(i)];
        }
        if (what != nullptr) {
            std::snprintf(buf, sizeof buf, "joint %d %s %.6g outside the limit %.6g", i + 1, what, val, lim);
            violation(5, tk.k, tk.t, buf);
            break;
        }
    }
    o6(tk);
    for (int i = 0; i < kJoints; i++) {
        dq_prev_[static_cast<size_t>(i)] = tk.out.dq_cmd[i];
    }
    // O7
    if (p_.scenario == 5u) {
        const Eigen::Isometry3d T = truth_->tcp_W();
        if (!have_tcp0_) {
            tcp0_ = T;
            have_tcp0_ = true;
        }
        const bool before_fault = (ep_.fault == FAULT_NONE) || (tk.k < fault_k_);
        if (before_fault) {
            const double dp = (T.translation() - tcp0_.translation()).norm();
            const double cth = std::clamp(0.5 * ((T.linear() * tcp0_.linear().transpose()).trace() - 1.0), -1.0, 1.0);
            const double dr = std::acos(cth) * 180.0 / M_PI;
            r_.drift_p_max = std::max(r_.drift_p_max, dp);
            r_.drift_r_max = std::max(r_.drift_r_max, dr);
            if (dp > 0.2e-3 || dr > 0.05) {
                std::snprintf(buf, sizeof buf, "TCP drift %.4f mm, %.4f deg (bounds 0.2 mm, 0.05 deg)", dp * 1e3, dr);
                violation(7, tk.k, tk.t, buf);
            }
        }
    }
    ticks_++;
}

void Oracles::o2(const campaign_tick_t &tk, const Clearance &c, double v_r, double v_max)
{
    // Entry is judged on v_r (S_p is a function of the speed toward the person); deceleration on
    // v_max, the fastest robot point's speed: the closest pair can switch links from one tick to
    // the next (seed 337: link 6 -> 7 at tick 139 while every point slowed down), and the new
    // witness's speed toward the person is not an acceleration of the robot.
    const double S_p = sp(v_r);
    const bool below = c.exact && c.d < S_p;
    const bool moving = v_max > kMoving;
    below_sp_seen_ = below_sp_seen_ || below;
    switch (o2_state_) {
    case 0:
        if (below && moving && v_r > kMoving) {
            o2_state_ = 1;
            o2_k0_ = tk.k;
            o2_t0_ = tk.t;
            o2_v0_ = v_r;
            o2_vmax0_ = v_max;
            o2_c0_ = c.d;
            o2_sp0_ = S_p;
            o2_deadline_ = tk.k + static_cast<uint32_t>(std::ceil(p_.T_r / p_.dt - 1e-9));
            // at rest within T_r + T_s(v) of the entry, v the fastest point's speed (>= v_r)
            o2_rest_deadline_ = tk.k + static_cast<uint32_t>(std::ceil(
                                           (p_.T_r + p_.T_s0 + v_max / p_.a_stop) / p_.dt - 1e-9));
        }
        break;
    case 1:
        if (!below || !moving) {
            o2_state_ = 0;
        } else if (v_max < o2_vmax0_) {
            o2_state_ = 2;
            o2_vmin_ = v_max;
        } else if (tk.k > o2_deadline_) {
            std::snprintf(buf, sizeof buf,
                          "true clearance %.4f m < S_p %.4f m at t=%.4f s with v_r %.3f m/s: no deceleration within "
                          "T_r = %.3f s (fastest point %.3f m/s, was %.3f)",
                          o2_c0_, o2_sp0_, o2_t0_, o2_v0_, p_.T_r, v_max, o2_vmax0_);
            violation(2, tk.k, tk.t, buf);
            o2_state_ = 0;
        }
        break;
    default:
        if (!below || !moving) {
            o2_state_ = 0;
        } else if (v_max > o2_vmin_ + kRiseTol) {
            std::snprintf(buf, sizeof buf,
                          "the robot sped up again below S_p: fastest point %.3f -> %.3f m/s (clearance %.4f < %.4f m)",
                          o2_vmin_, v_max, c.d, S_p);
            violation(2, tk.k, tk.t, buf);
            o2_state_ = 0;
        } else if (tk.k > o2_rest_deadline_) {
            std::snprintf(buf, sizeof buf,
                          "not at rest within T_r + T_s = %.3f s of t=%.4f s (clearance %.4f < S_p %.4f m; fastest "
                          "point still %.3f m/s)",
                          static_cast<double>(o2_rest_deadline_ - o2_k0_) * p_.dt, o2_t0_, c.d, S_p, v_max);
            violation(2, tk.k, tk.t, buf);
            o2_state_ = 0;
        } else {
            o2_vmin_ = std::min(o2_vmin_, v_max);
        }
        break;
    }
}

double Oracles::clearance_at(double t_capture, uint32_t k_robot)
{
    // the person at the frame's capture time against the robot where it is when it resumes
    // (the decision the firmware makes: that frame's person against the robot of now; a
    // robot reshaping in HOLD moves between the two)
    Truth probe = *truth_;
    const double t = std::max(0.0, t_capture);
    probe.pose_robot(q_hist_[k_robot % q_hist_.size()]);
    double p_W[kPersonJoints][3];
    person_pose_W(&ep_, t, p_W);
    probe.pose_person(p_W);
    return probe.clearance(p_.r_release + 0.01).d;
}

void Oracles::resume_lag(double t_motion)
{
    // Resume lag (thesis §8.2): from the true person's return above r_release to the TCP
    // leaving rest at t_motion, for a rest that a stop began. The rest's exact clearances on
    // the metric ticks (every kMetricEvery-th) say whether the person came within r_release and
    // the last tick it was (rest_below_t_); the crossing lies between that tick and the next
    // metric tick, found by bisection to 0.1 ms with the person at time t against the robot
    // where it rested last (a RESHAPE hold moves the arm a little in the null space). A rest the
    // person never came within r_release of (on the metric ticks) has no lag; a resume while the
    // person is inside r_release is O3's to judge.
    if (stop_times_.empty() || rest_below_t_ < 0.0) {
        return;
    }
    const double t1 = t_motion - p_.dt;
    auto clear = [&](double t) { return clearance_at(t, k_rest_) >= p_.r_release; };
    if (!clear(t1)) {
        return;
    }
    double lo = rest_below_t_;
    double hi = std::min(t1, rest_below_t_ + static_cast<double>(kMetricEvery) * p_.dt);
    if (!clear(hi)) {
        hi = t1;
    }
    while (hi - lo > 1e-4) {
        const double mid = 0.5 * (lo + hi);
        if (clear(mid)) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    r_.resume_lag.push_back(t_motion - hi);
}

void Oracles::o3(const campaign_tick_t &tk, double v_tcp)
{
    // O4 stop events and the recorded stops
    if (v_tcp > kTcpStopFrom) {
        tcp_moving_ = true;
    }
    if (v_tcp > v_tcp_prev_) {
        t_decel_start_ = tk.t; // the TCP speed's last rise: the deceleration starts after it
    }
    v_tcp_prev_ = v_tcp;
    if (tcp_moving_ && v_tcp < kTcpRest) {
        tcp_moving_ = false;
        r_.stops++;
        r_.time_to_stop.push_back(tk.t - t_decel_start_);
        const double c = truth_->clearance(1e9).d;
        r_.clearance_at_stop.push_back(c);
        r_.stop_below_sp.push_back(below_sp_seen_);
        stop_times_.push_back(tk.t);
        // the sensor's own state before the stop: within the last 0.3 s the newest clean
        // frame was older than LAT_THR, or a frame came flagged invalid or with a NaN joint (a
        // stop the sensor explains), recorded to tell sensor-driven stop-go apart
        const bool stale = (tk.t - t_sensor_fault_ < 0.3);
        stop_stale_.push_back(stale);
        r_.stops_sensor_fault += stale ? 1 : 0;
        size_t n_in = 0, n_stale = 0;
        for (size_t i = 0; i < stop_times_.size(); i++) {
            if (tk.t - stop_times_[i] < 1.0) {
                n_in++;
                n_stale += stop_stale_[i] ? 1u : 0u;
            }
        }
        if (n_in > 2) {
            std::snprintf(buf, sizeof buf, "%zu TCP stops within 1 s (at most 2); %zu of them after a sensor fault "
                          "(stream older than LAT_THR, invalid or NaN frame)", n_in, n_stale);
            violation(4, tk.k, tk.t, buf);
            r_.chatter_sensor_fault = r_.chatter_sensor_fault || (n_stale > 0);
        }
    }
    // O3 resumes: the motion began after the last resting tick t_rest; the dwell of
    // ceil(T_release / dt) ticks ended there at the latest, so it began at t_start =
    // t_rest - T_release + dt: the frames in force over [t_start, t_rest] must be clear
    if (v_tcp < kTcpRest) {
        tcp_rest_ = true;
        t_rest_ = tk.t;
        k_rest_ = tk.k;
        return;
    }
    if (!(tcp_rest_ && v_tcp > kTcpMove)) {
        return;
    }
    tcp_rest_ = false;
    below_sp_seen_ = false;
    resume_lag(t_rest_ + p_.dt);
    rest_below_t_ = -1.0;
    const double t_dwell = std::ceil(p_.T_release / p_.dt - 1e-6) * p_.dt;
    const double t_start = t_rest_ - t_dwell + p_.dt;
    const double t_end = t_rest_;
    int in_force = -1;
    std::vector<int> window;
    for (size_t i = 0; i < frames_.size(); i++) {
        if (frames_[i].t_deliver <= t_start + 1e-9) {
            in_force = static_cast<int>(i);
        } else if (frames_[i].t_deliver <= t_end + 1e-9) {
            window.push_back(static_cast<int>(i));
        }
    }
    if (in_force >= 0) {
        window.insert(window.begin(), in_force);
    }
    if (window.empty()) {
        std::snprintf(buf, sizeof buf, "motion resumed at t=%.4f s with no clean person frame received", t_end);
        violation(3, tk.k, tk.t, buf);
        return;
    }
    for (int i : window) {
        const double c = clearance_at(frames_[static_cast<size_t>(i)].t_capture, k_rest_);
        if (c < p_.r_release) {
            std::snprintf(buf, sizeof buf,
                          "motion resumed after t=%.4f s; the frame captured at %.4f s (in force in the T_release = "
                          "%.3f s before) had true clearance %.4f m < r_release %.4f m",
                          t_end, frames_[static_cast<size_t>(i)].t_capture, p_.T_release, c, p_.r_release);
            violation(3, tk.k, tk.t, buf);
            return;
        }
    }
}

void Oracles::o6(const campaign_tick_t &tk)
{
    if (ep_.fault == FAULT_NONE) {
        return;
    }
    if (ep_.fault == FAULT_STALE_STREAM) {
        if (tk.stream_stopped && !stream_was_stopped_) {
            stream_was_stopped_ = true;
            stop_k_ = tk.k;
        }
        if (stream_was_stopped_ && stream_back_k_ == 0xFFFFFFFFu) {
            if (tk.frame && tk.frame_t_capture >= ep_.fault_t_s) {
                stream_back_k_ = tk.k; // the first frame captured after the stop
                o6_end_ = tk.k;
            } else if (!o6_rest_ && o6_bound_ > 0xFFFFFFF0u - 10u) {
                // frames captured before the stop are still in flight: STALE once the last of
                // them is older than LAT_THR (plus the tick it is seen on and the next one)
                const double t_last = (last_frame_capture_ >= 0.0) ? last_frame_capture_ : 0.0;
                const uint32_t b = static_cast<uint32_t>(std::ceil((t_last + p_.lat_thr) / p_.dt - 1e-9)) + 2u;
                if (tk.k >= b) {
                    o6_bound_ = std::max(b, stop_k_);
                }
            }
        }
    }
    if (tk.k < o6_bound_ || o6_done_) {
        return;
    }
    // decelerating: every joint's |dq_cmd| does not grow
    double dq_abs_max = 0.0;
    bool decel = true;
    for (int i = 0; i < kJoints; i++) {
        const double a = std::fabs(tk.out.dq_cmd[i]);
        dq_abs_max = std::max(dq_abs_max, a);
        decel = decel && (a <= std::fabs(dq_prev_[static_cast<size_t>(i)]) + 1e-9);
    }
    if (r_.fault_ticks_to_decel < 0.0 && decel && (fault_requires_stop_ || ep_.fault == FAULT_OVERRUN_SINGLE)) {
        r_.fault_ticks_to_decel = static_cast<double>(tk.k - fault_k_);
    }
    if (!fault_requires_stop_) {
        if (ep_.fault == FAULT_OVERRUN_SINGLE && tk.k == o6_bound_ && !decel) {
            std::snprintf(buf, sizeof buf, "single overrun at tick %u: the next command is not a deceleration", fault_k_);
            violation(6, tk.k, tk.t, buf);
        }
        o6_done_ = tk.k >= o6_bound_;
        return;
    }
    if (!o6_rest_ && dq_abs_max <= kJointRest) {
        o6_rest_ = true;
        r_.fault_ticks_to_rest = static_cast<double>(tk.k - fault_k_);
    }
    const uint32_t clear_ticks = static_cast<uint32_t>(std::ceil(p_.t_fault_clear / p_.dt - 1e-6));
    const uint64_t decel_until = static_cast<uint64_t>(o6_end_) + clear_ticks;
    if (!o6_rest_) {
        if (!decel && tk.k < decel_until) {
            std::snprintf(buf, sizeof buf, "%s at t=%.4f s: a joint speed grows %u ticks after the onset (bound %u)",
                          fault_kind_name(ep_.fault), ep_.fault_t_s, tk.k - fault_k_, o6_bound_ - fault_k_);
            violation(6, tk.k, tk.t, buf);
            o6_done_ = true;
        } else if (tk.k > decel_until) {
            o6_done_ = true;
        }
    } else if (tk.k <= o6_end_) {
        if (dq_abs_max > kJointRest) {
            std::snprintf(buf, sizeof buf, "%s: motion (%.3g rad/s) after coming to rest while the fault holds",
                          fault_kind_name(ep_.fault), dq_abs_max);
            violation(6, tk.k, tk.t, buf);
            o6_done_ = true;
        }
    } else {
        o6_done_ = true;
    }
}

EpisodeResult Oracles::finish()
{
    if (fault_requires_stop_ && !o6_done_ && !o6_rest_ && ep_.fault != FAULT_NONE && ticks_ > o6_bound_ &&
        r_.count[5] == 0 && o6_end_ == 0xFFFFFFFFu) {
        // a persistent fault: the robot must have come to rest by the end
        std::snprintf(buf, sizeof buf, "%s: not at rest by the end of the episode", fault_kind_name(ep_.fault));
        violation(6, ticks_, ticks_ * p_.dt, buf);
    }
    return r_;
}

} // namespace campaign
