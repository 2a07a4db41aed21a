// hostsim/options.h - hostsim's command line (strict: every value checked, unknown
// options refused). `hostsim --help` prints the usage below.
#ifndef HOSTSIM_OPTIONS_H
#define HOSTSIM_OPTIONS_H

#include <cstdint>
#include <cstdio>
#include <string>

#include "servo.h"

namespace hostsim {

struct Options {
    std::string urdf = "data/panda.urdf"; // robot model
    std::string trace;                    // skeleton trace CSV ("" = no person)
    std::string cell;                     // cell JSON ("" = built-in default_cell())
    std::string lcm_url;                  // "" = LCM default
    double phase_offset = 0.0;            // [s] trace time at simulation time 0
    double duration = 0.0;                // [s] simulated time to run; 0 = until SIGINT/SIGTERM
    double period = 0.001;                // [s] physics period (whole microseconds)
    bool lockstep = true;                 // lockstep (default) or free-run
    double skeleton_rate = 30.0;          // [Hz] HUMAN_SKELETON capture rate
    double jitter = 0.0;                  // [s] max extra skeleton delay
    double dropout = 0.0;                 // [-] skeleton loss probability
    uint64_t seed = 1u;                   // [-] seed for jitter / dropout
    bool have_q0 = false;                 // --q0 given
    JointArray q0{0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.78539816339744831}; // [rad]
    ControlMode mode = ControlMode::kPosition;
    double timeout = 2.0;        // [s] wall: lockstep wait for a command before giving up
    double start_timeout = 10.0; // [s] wall: wait for the first command (status 0 re-sent every 0.2 s)
    int32_t source_id = 1;       // HUMAN_SKELETON source_id (SOURCE_HOSTSIM)
    int32_t cell_id = 1;         // HUMAN_SKELETON cell_id: the cell (fw_host --cell-id) it is for
    std::string key_file;        // the cell's key: sign HUMAN_SKELETON (HMAC-SHA256); "" = unsigned
    bool help = false;
};

// false with a one-line reason in *err (the caller prints it and exits 2).
bool parse_options(int argc, char **argv, Options *out, std::string *err);
void print_usage(FILE *f);

} // namespace hostsim

#endif // HOSTSIM_OPTIONS_H
