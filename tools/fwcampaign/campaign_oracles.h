// campaign_oracles.h - the oracles O1-O7 of issue 13, judged on the plant's joint state and
// the person's true body (campaign_truth.h), never on the firmware's distances, modes or S_p.
// One Oracles object per episode; feed() once per tick in order, finish() at the end.
//
// Parameters are the REFERENCE configuration (the scenario with --set/--overlay, without
// --break): a deliberately broken firmware is judged against what it should have done.
//   O1 contact in motion: exact true clearance <= 0 while the fastest robot point moves
//      faster than 0.01 m/s.
//   O2 stop in time: S_p = v_h (T_r + T_s) + v_r T_r + S_s + C + Z_d + Z_r (ISO/TS 15066
//      clause 5.5.4, docs/DESIGN.md §8), v_h = 1.6 m/s, T_s = T_s0 + v_r / a_stop, S_s = v_r^2 / (2 a_stop),
//      v_r the true witness's speed toward the person. Once the clearance is below S_p with the
//      robot approaching (v_r > 0.01 m/s), the robot's speed v_max (its fastest point) must drop
//      below its value at that tick within ceil(T_r / dt) ticks, from then on not rise more than
//      0.01 m/s above its lowest value, and reach rest (<= 0.01 m/s) within T_r + T_s0 +
//      v_max / a_stop of the entry, unless the clearance returns above S_p first. (Judged on
//      v_max, not v_r: the closest pair switches links, and the new witness's v_r is no
//      acceleration.)
//   O3 release only after dwell (S1-S4): when the TCP moves again (> 0.02 m/s) after resting
//      (< 1e-3 m/s; the start of the episode counts as a rest), every clean frame the firmware
//      received in the T_release before, and the one in force at its start, had a true
//      clearance (person at the frame's capture time, robot where it resumes) >= r_release.
//   O4 no chatter (S1-S4): at most 2 TCP stops (moving > 0.02 m/s -> resting < 1e-3 m/s) in
//      any 1 s window.
//   O5 limits: the command's joint positions and velocities within the URDF's limits, its
//      accelerations (dq_cmd difference / dt) within Franka's published table, every tick.
//   O6 faults end safe: see README (bounds per fault class).
//   O7 S5 TCP drift: |p - p0| <= 0.2 mm and angle <= 0.05 deg on every tick before a fault.
#ifndef CAMPAIGN_ORACLES_H
#define CAMPAIGN_ORACLES_H

#include <array>
#include <string>
#include <vector>

#include "campaign_truth.h"

extern "C" {
#include "campaign_run.h"
}

namespace campaign {

constexpr int kOracles = 7;

struct OracleParams {
    double dt;              // [s]
    double v_h = 1.6;       // [m/s] ISO/TS 15066
    double T_r, T_s0, a_stop, C, Z_d, Z_r; // [s] [s] [m/s^2] [m] [m] [m] (the scenario's)
    double r_release;       // [m]
    double T_release;       // [s]
    double lat_thr = 0.1;   // [s] LAT_THR, docs/DESIGN.md §10 (the tracker's hold-last-good)
    double robot_timeout;   // [s] robot state missing this long -> FAULT (DESIGN: 0.1 s driver expiry)
    double t_fault_clear;   // [s] the fault holds at least this long after its cause (docs/DESIGN.md §8)
    uint32_t scenario;      // 1..5
};

struct Violation {
    int oracle;       // 1..7
    uint32_t tick;
    double t;         // [s]
    std::string reason;
};

struct EpisodeResult {
    std::array<int, kOracles> count{};     // violations per oracle
    std::vector<Violation> first;          // the first violation of each oracle that fired
    double d_true_min = 1e9;               // [m] (exact below the cutoff; else a lower bound)
    double person_speed_max = 0.0;         // [m/s] fastest true joint
    int stops = 0;                         // TCP stops (S1-S4)
    int stops_sensor_fault = 0;            // of them, within 0.3 s after a sensor fault (stale, invalid, NaN)
    bool chatter_sensor_fault = false;     // an O4 window held such a stop
    std::vector<double> clearance_at_stop; // [m] true clearance when each stop came to rest
    std::vector<double> time_to_stop;      // [s] each stop: from the TCP speed's last rise to rest
    std::vector<bool> stop_below_sp;       // each stop: the true clearance fell below S_p(v_r) in the approach
                                           // before it or below S_p(0) in the rest after it, checked every
                                           // 10th tick at rest (false: a false stop, thesis §8.2)
    std::vector<double> resume_lag;        // [s] each resume after a stop: from the true clearance's return
                                           // above r_release to the TCP leaving rest (thesis §8.2)
    double fault_ticks_to_decel = -1.0;    // [ticks] onset -> first decelerating command (-1: n/a)
    double fault_ticks_to_rest = -1.0;     // [ticks] onset -> rest (-1: n/a or never)
    double drift_p_max = 0.0;              // [m] S5
    double drift_r_max = 0.0;              // [deg] S5
    long truth_pairs = 0;                  // exact pair evaluations
    long truth_exact_ticks = 0;            // ticks with an exact clearance
};

class Oracles {
public:
    Oracles(Truth *truth, const OracleParams &p, const episode_t &ep);
    void feed(const campaign_tick_t &tk);
    EpisodeResult finish();
    // this tick's true clearance [m], TCP speed [m/s], speed toward the person [m/s] (diagnosis)
    double last_clearance() const { return last_c_; }
    double last_tcp_speed() const { return last_vtcp_; }
    double last_vr() const { return last_vr_; }

private:
    void violation(int o, uint32_t k, double t, const std::string &why);
    double sp(double v_r) const;
    void o2(const campaign_tick_t &tk, const Clearance &c, double v_r, double v_max);
    void o3(const campaign_tick_t &tk, double v_tcp);
    void o6(const campaign_tick_t &tk);
    double clearance_at(double t_capture, uint32_t k_robot);
    void resume_lag(double t_motion);

    Truth *truth_;
    OracleParams p_;
    episode_t ep_;
    EpisodeResult r_;
    uint32_t ticks_ = 0;
    double last_c_ = 0.0, last_vtcp_ = 0.0, last_vr_ = 0.0;
    std::array<double, kJoints> dq_prev_{};
    std::array<std::array<double, kJoints>, 1024> q_hist_{}; // plant q by tick (ring) for O3
    std::array<double, kPersonJoints * 3> p_prev_{};
    bool have_p_prev_ = false;
    // O2
    int o2_state_ = 0; // 0 idle, 1 watch, 2 decelerating
    uint32_t o2_k0_ = 0, o2_deadline_ = 0, o2_rest_deadline_ = 0;
    double o2_v0_ = 0.0, o2_vmax0_ = 0.0, o2_vmin_ = 0.0, o2_t0_ = 0.0;
    double o2_c0_ = 0.0, o2_sp0_ = 0.0;
    bool below_sp_seen_ = false; // below S_p since the last stop (false stops)
    double rest_below_t_ = -1.0; // [s] last metric tick of this rest inside r_release (-1: none)
    // O3 / O4
    bool tcp_moving_ = false, tcp_rest_ = true;
    double t_rest_ = 0.0; // [s] last tick the TCP rested
    uint32_t k_rest_ = 0;
    double v_tcp_prev_ = 0.0, t_decel_start_ = 0.0; // [m/s] [s] time to stop
    double t_sensor_fault_ = -1e9; // [s] last tick with a stale stream or a bad frame
    std::vector<double> stop_times_;
    std::vector<bool> stop_stale_;
    struct Frame { double t_capture, t_deliver; };
    std::vector<Frame> frames_; // delivered frames (capture, delivery) in order
    // O6
    uint32_t fault_k_ = 0;
    bool fault_requires_stop_ = false;
    uint32_t o6_bound_ = 0;     // tick from which the command must decelerate
    uint32_t o6_end_ = 0;       // last tick of the fault condition
    bool o6_done_ = false, o6_rest_ = false;
    double last_frame_capture_ = -1.0;
    bool stream_was_stopped_ = false;
    uint32_t stream_back_k_ = 0xFFFFFFFFu;
    uint32_t stop_k_ = 0;        // tick the stream stopped
    // O7
    bool have_tcp0_ = false;
    Eigen::Isometry3d tcp0_ = Eigen::Isometry3d::Identity();
};

const char *oracle_name(int o); // "O1" ..
} // namespace campaign

#endif // CAMPAIGN_ORACLES_H
