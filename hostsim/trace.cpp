// hostsim/trace.cpp - trace sampling on the frames of the C reader (see trace.h).
#include "trace.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hostsim {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr size_t kErrLen = 512u;

} // namespace

bool Trace::take(int rc, trace_t *tr, const char *msg, std::string *err)
{
    rows_.clear();
    valid_rows_.clear();
    if (rc != 0) {
        trace_free(tr);
        *err = msg;
        return false;
    }
    rows_.reserve(tr->n);
    for (size_t k = 0; k < tr->n; k++) {
        const trace_frame_t &in = tr->frames[k];
        SkeletonFrame f;
        f.t = in.t;
        f.valid = in.valid;
        for (size_t j = 0; j < kNumSkelJoints; j++) {
            f.p_W[j] = Eigen::Vector3d(in.p_W[j][0], in.p_W[j][1], in.p_W[j][2]);
            f.joint_valid[j] = f.p_W[j].allFinite(); // the reader leaves NaN where a cell was empty
        }
        if (f.valid) {
            valid_rows_.push_back(rows_.size());
        }
        rows_.push_back(f);
    }
    trace_free(tr);
    return true;
}

bool Trace::load(const std::string &path, std::string *err)
{
    trace_t tr{0, nullptr};
    char msg[kErrLen] = "";
    const int rc = trace_load(path.c_str(), &tr, msg, sizeof msg);
    return take(rc, &tr, msg, err);
}

bool Trace::parse(const std::string &text, const std::string &name, std::string *err)
{
    trace_t tr{0, nullptr};
    char msg[kErrLen] = "";
    const int rc = trace_parse(name.c_str(), text.c_str(), &tr, msg, sizeof msg);
    return take(rc, &tr, msg, err);
}

namespace {

// Blend two frames: (1 - a) f0 + a f1; a joint (the frame) is valid if it is in both.
SkeletonFrame blend(const SkeletonFrame &f0, const SkeletonFrame &f1, double a, double t)
{
    SkeletonFrame out;
    out.t = t;
    out.valid = f0.valid && f1.valid;
    for (size_t j = 0; j < kNumSkelJoints; j++) {
        out.joint_valid[j] = f0.joint_valid[j] && f1.joint_valid[j];
        out.p_W[j] = out.joint_valid[j] ? Eigen::Vector3d((1.0 - a) * f0.p_W[j] + a * f1.p_W[j])
                                        : Eigen::Vector3d(kNaN, kNaN, kNaN);
    }
    return out;
}

// Interpolation weight below which a sample is taken as exactly on a row (a sample time
// computed in floating point lands a few ulps off a row time).
constexpr double kOnRow = 1e-9;

} // namespace

SkeletonFrame Trace::sample(double t) const
{
    // First row with row.t > t.
    const auto it = std::upper_bound(rows_.begin(), rows_.end(), t,
                                     [](double tq, const SkeletonFrame &r) { return tq < r.t; });
    if (it == rows_.begin()) {
        SkeletonFrame f = rows_.front();
        f.t = t;
        return f;
    }
    if (it == rows_.end()) {
        SkeletonFrame f = rows_.back();
        f.t = t;
        return f;
    }
    const SkeletonFrame &f1 = *it;
    const SkeletonFrame &f0 = *(it - 1);
    const double a = (t - f0.t) / (f1.t - f0.t);
    if (a < kOnRow) {
        return blend(f0, f0, 0.0, t);
    }
    if (a > 1.0 - kOnRow) {
        return blend(f1, f1, 0.0, t);
    }
    return blend(f0, f1, a, t);
}

bool Trace::sample_truth(double t, SkeletonFrame *out) const
{
    if (valid_rows_.empty()) {
        return false;
    }
    const auto it = std::upper_bound(valid_rows_.begin(), valid_rows_.end(), t,
                                     [this](double tq, size_t i) { return tq < rows_[i].t; });
    if (it == valid_rows_.begin()) {
        *out = blend(rows_[valid_rows_.front()], rows_[valid_rows_.front()], 0.0, t);
    } else if (it == valid_rows_.end()) {
        *out = blend(rows_[valid_rows_.back()], rows_[valid_rows_.back()], 0.0, t);
    } else {
        const SkeletonFrame &f0 = rows_[*(it - 1)];
        const SkeletonFrame &f1 = rows_[*it];
        *out = blend(f0, f1, (t - f0.t) / (f1.t - f0.t), t);
    }
    return true;
}

} // namespace hostsim
