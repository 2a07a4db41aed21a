// hostsim/mannequin.h - the person as kinematic ODE capsules, moved from the trace.
//
// Parts (docs/DESIGN.md §8, thesis §4.1.3): right/left upper arm RS-RE / LS-LE, right/left forearm
// RE-RW / LE-LW, torso ABD-SPINE (capsules), head: a sphere at HEAD; radii from the cell
// (MannequinRadii, the person's physical size). The bodies are ODE kinematic bodies: they
// are posed every physics step from the trace (Trace::sample_truth) and never simulated;
// their geoms live in the world's human space for contact reports.
#ifndef HOSTSIM_MANNEQUIN_H
#define HOSTSIM_MANNEQUIN_H

#include <ode/ode.h>

#include <array>
#include <vector>

#include "cell.h"
#include "truth_distance.h"
#include "trace.h"

namespace hostsim {

// Part indices (hrc.lcmt_sim_truth PART_*).
enum MannequinPart : int {
    kPartRUpperArm = 0, kPartRForearm, kPartLUpperArm, kPartLForearm, kPartTorso, kPartHead, kNumParts
};

struct PartCapsule {
    Eigen::Vector3d a_W = Eigen::Vector3d::Zero(); // [m] segment start in W
    Eigen::Vector3d b_W = Eigen::Vector3d::Zero(); // [m] segment end in W (head: = a)
    double radius = 0.0;                           // [m]
};

// The parts for a (valid) skeleton frame.
std::array<PartCapsule, kNumParts> mannequin_parts(const SkeletonFrame &f, const MannequinRadii &r);

class Mannequin {
public:
    // Create the kinematic bodies and geoms (owned by `world` / `space`).
    void init(dWorldID world, dSpaceID space, const MannequinRadii &radii);
    // Pose every part from a truth frame; `present` = false hides the person (geoms
    // disabled, no parts for the distance).
    void update(const SkeletonFrame &truth, bool present);

    bool present() const { return present_; }
    const std::array<PartCapsule, kNumParts> &parts() const { return parts_; }
    // The parts as convex shapes for the distance (empty when absent).
    std::vector<Convex> convex() const;

private:
    MannequinRadii radii_;
    std::array<dBodyID, kNumParts> bodies_{};
    std::array<dGeomID, kNumParts> geoms_{};
    std::array<PartCapsule, kNumParts> parts_{};
    bool present_ = false;
};

} // namespace hostsim

#endif // HOSTSIM_MANNEQUIN_H
