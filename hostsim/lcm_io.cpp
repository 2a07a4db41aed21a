// hostsim/lcm_io.cpp - LCM publish / receive (see lcm_io.h).
#include "lcm_io.h"

#include <sys/select.h>

#include <cerrno>
#include <vector>

#include "hrc_auth.h"
#include "hrc_channels.h"
#include "hrc_counts.h"
#include "hrc_crc.h"

namespace hostsim {

const char *const kChannelStatus = HRC_CHANNEL_PANDA_STATUS;
const char *const kChannelCommand = HRC_CHANNEL_PANDA_COMMAND;
const char *const kChannelSkeleton = HRC_CHANNEL_HUMAN_SKELETON;
const char *const kChannelTruth = HRC_CHANNEL_SIM_TRUTH;

namespace {

template <class M> std::vector<uint8_t> encode(const M &m)
{
    const int n = m.getEncodedSize();
    std::vector<uint8_t> buf(static_cast<size_t>(n > 0 ? n : 0));
    if (n <= 0 || m.encode(buf.data(), 0, n) != n) {
        buf.clear();
    }
    return buf;
}

} // namespace

LcmIo::~LcmIo()
{
    if (lcm_ != nullptr) {
        lcm_destroy(lcm_);
    }
}

bool LcmIo::open(const std::string &url, std::string *err)
{
    lcm_ = lcm_create(url.empty() ? nullptr : url.c_str());
    if (lcm_ == nullptr) {
        *err = "cannot open LCM at \"" + url + "\"";
        return false;
    }
    lcm_subscribe(lcm_, kChannelCommand, &LcmIo::on_command, this);
    return true;
}

bool LcmIo::publish(const char *channel, const std::vector<uint8_t> &b)
{
    return !b.empty() && lcm_publish(lcm_, channel, b.data(), static_cast<unsigned>(b.size())) == 0;
}

bool LcmIo::publish_status(const drake::lcmt_panda_status &m) { return publish(kChannelStatus, encode(m)); }

bool LcmIo::publish_truth(const hrc::lcmt_sim_truth &m) { return publish(kChannelTruth, encode(m)); }

void LcmIo::set_key(const uint8_t key[32])
{
    for (int i = 0; i < 32; i++) {
        key_[i] = key[i];
    }
    have_key_ = true;
}

bool LcmIo::publish_skeleton(const hrc::lcmt_human_skeleton &m)
{
    std::vector<uint8_t> b = encode(m);
    if (b.empty()) {
        return false;
    }
    if (have_key_ ? (hrc_auth_sign(b.data(), b.size(), key_) != HRC_AUTH_OK)
                  : (hrc_crc_stamp(b.data(), b.size()) != HRC_CRC_OK)) {
        return false;
    }
    return publish(kChannelSkeleton, b);
}

int LcmIo::handle(int64_t timeout_us)
{
    const int fd = lcm_get_fileno(lcm_);
    fd_set fds;
    FD_ZERO(&fds);
    FD_SET(fd, &fds);
    timeval tv;
    tv.tv_sec = static_cast<time_t>(timeout_us / 1000000);
    tv.tv_usec = static_cast<suseconds_t>(timeout_us % 1000000);
    const int r = select(fd + 1, &fds, nullptr, nullptr, &tv);
    if (r < 0) {
        return (errno == EINTR) ? 0 : -1;
    }
    if (r == 0) {
        return 0;
    }
    return (lcm_handle(lcm_) == 0) ? 1 : -1;
}

bool LcmIo::pop_command(drake::lcmt_panda_command *out)
{
    if (commands_.empty()) {
        return false;
    }
    *out = commands_.front();
    commands_.pop_front();
    return true;
}

void LcmIo::on_command(const lcm_recv_buf_t *rbuf, const char * /*channel*/, void *self)
{
    LcmIo &io = *static_cast<LcmIo *>(self);
    drake::lcmt_panda_command m;
    // the array counts first: the generated decoder sizes its vectors from them (hrc_counts.h)
    if (!hrc_counts_fit_panda_command(static_cast<const uint8_t *>(rbuf->data), rbuf->data_size) ||
        m.decode(rbuf->data, 0, static_cast<int>(rbuf->data_size)) != static_cast<int>(rbuf->data_size)) {
        io.decode_errors_++;
        return;
    }
    io.commands_.push_back(m);
}

} // namespace hostsim
