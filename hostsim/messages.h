// hostsim/messages.h - simulator state <-> LCM messages (generated C++ types in
// $(BUILD)/lcmtypes/cpp). Field meanings and units: lcmtypes/*.lcm.
#ifndef HOSTSIM_MESSAGES_H
#define HOSTSIM_MESSAGES_H

#include "drake/lcmt_panda_command.hpp"
#include "drake/lcmt_panda_status.hpp"
#include "hrc/lcmt_human_skeleton.hpp"
#include "hrc/lcmt_sim_truth.hpp"
#include "sim.h"

namespace hostsim {

// PANDA_STATUS of the current state (utime = simulation time, robot_mode kMove).
void fill_status(const Simulator &sim, drake::lcmt_panda_status *out);

// SIM_TRUTH of the current state.
void fill_truth(const Simulator &sim, hrc::lcmt_sim_truth *out);

// HUMAN_SKELETON for a played frame, published at publish_utime [us]; crc32 = 0 (the
// sender stamps the encoded bytes, lcm_io.cpp).
void fill_skeleton(const PlayedFrame &f, int32_t source_id, int32_t cell_id, int64_t publish_utime,
                   hrc::lcmt_human_skeleton *out);

// PANDA_COMMAND to a servo command (array sizes kept as sent, so the servo can refuse).
JointCommand command_from_lcm(const drake::lcmt_panda_command &m);

} // namespace hostsim

#endif // HOSTSIM_MESSAGES_H
