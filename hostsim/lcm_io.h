// hostsim/lcm_io.h - hostsim's LCM transport: publishes PANDA_STATUS, HUMAN_SKELETON
// (signed with the cell key and crc32 stamped on the encoded bytes, lcmtypes/hrc_auth.h and
// hrc_crc.h) and SIM_TRUTH, and queues the
// PANDA_COMMAND messages it receives (decoded here; undecodable ones are counted). Uses
// LCM's C API (the C++ wrapper's member-function subscription misbehaves under UBSan with
// this LCM 1.3 build); the messages are the generated C++ types.
#ifndef HOSTSIM_LCM_IO_H
#define HOSTSIM_LCM_IO_H

#include <lcm/lcm.h>

#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "drake/lcmt_panda_command.hpp"
#include "drake/lcmt_panda_status.hpp"
#include "hrc/lcmt_human_skeleton.hpp"
#include "hrc/lcmt_sim_truth.hpp"

namespace hostsim {

// Channel names (docs/DESIGN.md §10).
// The channel names of lcmtypes/hrc_channels.h (the one place they are written).
extern const char *const kChannelStatus;   // HRC_CHANNEL_PANDA_STATUS
extern const char *const kChannelCommand;  // HRC_CHANNEL_PANDA_COMMAND
extern const char *const kChannelSkeleton; // HRC_CHANNEL_HUMAN_SKELETON
extern const char *const kChannelTruth;    // HRC_CHANNEL_SIM_TRUTH

class LcmIo {
public:
    LcmIo() = default;
    ~LcmIo();
    LcmIo(const LcmIo &) = delete;
    LcmIo &operator=(const LcmIo &) = delete;

    // url "" = LCM's default (LCM_DEFAULT_URL or udpm://239.255.76.67:7667).
    bool open(const std::string &url, std::string *err);

    bool publish_status(const drake::lcmt_panda_status &m);
    bool publish_truth(const hrc::lcmt_sim_truth &m);
    // Encodes, signs (HMAC-SHA256 tag with the key, if one is set) and stamps crc32 over the
    // encoded bytes (lcmtypes/hrc_auth.h), publishes.
    bool publish_skeleton(const hrc::lcmt_human_skeleton &m);
    // The cell's key for publish_skeleton (32 bytes); without one the tag stays zero.
    void set_key(const uint8_t key[32]);

    // Wait up to timeout_us [us] for traffic and dispatch what arrived: > 0 handled,
    // 0 timeout (or interrupted by a signal), < 0 LCM error.
    int handle(int64_t timeout_us);
    // Oldest received command; false if none.
    bool pop_command(drake::lcmt_panda_command *out);
    int64_t decode_errors() const { return decode_errors_; }

private:
    static void on_command(const lcm_recv_buf_t *rbuf, const char *channel, void *self);
    bool publish(const char *channel, const std::vector<uint8_t> &bytes);

    lcm_t *lcm_ = nullptr;
    std::deque<drake::lcmt_panda_command> commands_;
    bool have_key_ = false;
    uint8_t key_[32] = {};
    int64_t decode_errors_ = 0;
};

} // namespace hostsim

#endif // HOSTSIM_LCM_IO_H
