// hostsim/trace.h - human skeleton traces (docs/DESIGN.md §8, "Trace format"), read by the
// project's one C reader (firmware/port/host/trace_csv.c, also fwsim's) and sampled here.
//
// The reader's grammar: the header `t,HC_x,HC_y,HC_z,...,SPINE_z,valid` on line 1, one row per
// frame, t [s] strictly increasing, positions [m] in the WORLD frame W, valid 1/0. A row with
// valid = 0 or an empty / NaN coordinate cell is an INVALID FRAME: kept and replayed as
// invalid, not an error. A malformed file (bad header, wrong column count, junk or an
// infinite value in a cell, t not increasing, an empty line inside, no frame) is refused with
// "file:line: reason".
#ifndef HOSTSIM_TRACE_H
#define HOSTSIM_TRACE_H

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "trace_csv.h"

namespace hostsim {

// Skeleton joints, in the order of the trace columns and of hrc.lcmt_human_skeleton.p_W.
enum SkelJoint : int {
    kHC = 0, kSC, kHEAD, kLS, kLE, kLW, kRS, kRE, kRW, kABD, kSPINE, kNumSkelJoints
};
static_assert(kNumSkelJoints == SAFETY_NUM_SKEL_JOINTS, "the trace columns are the firmware's skeleton joints");
// Their names in the trace header (the C reader's table).
inline const char *skel_joint_name(int j) { return trace_joint_names[j]; }

struct SkeletonFrame {
    double t = 0.0;                                    // [s] trace time
    std::array<Eigen::Vector3d, kNumSkelJoints> p_W{}; // [m] world frame; NaN if not seen
    std::array<bool, kNumSkelJoints> joint_valid{};    // [-] joint measured in this frame
    bool valid = false;                                // [-] frame usable as a whole
};

class Trace {
public:
    // Read a trace file; false with err = "path:line: reason" on a malformed file.
    bool load(const std::string &path, std::string *err);
    // Read CSV text; `name` stands for the file name in error messages.
    bool parse(const std::string &text, const std::string &name, std::string *err);

    size_t size() const { return rows_.size(); }
    const SkeletonFrame &row(size_t i) const { return rows_[i]; }
    double t_first() const { return rows_.front().t; } // [s]
    double t_last() const { return rows_.back().t; }   // [s]
    bool has_valid_row() const { return !valid_rows_.empty(); }

    // What a sensor reports at trace time t [s]: linear interpolation between the rows
    // bracketing t; invalid if a row used is invalid (a joint: if it is missing in a row
    // used). Before the first row: the first row; after the last: the last row.
    SkeletonFrame sample(double t) const;

    // Where the person really is at trace time t [s] (for the mannequin): interpolation
    // between the nearest VALID rows before and after t (holding the first/last valid
    // row outside them). False if the trace has no valid row.
    bool sample_truth(double t, SkeletonFrame *out) const;

private:
    bool take(int rc, trace_t *tr, const char *msg, std::string *err); // keep the reader's frames
    std::vector<SkeletonFrame> rows_;
    std::vector<size_t> valid_rows_; // indices of the valid rows, increasing
};

} // namespace hostsim

#endif // HOSTSIM_TRACE_H
