// campaign_truth.h - the campaign's ground truth, independent of firmware/kin and
// firmware/safety: the robot's collision geometry from data/panda.urdf posed by hostsim's
// URDF chain (urdfdom, hostsim/urdf_robot.cpp), the person's physical body (hostsim's
// mannequin parts and data/cell.json radii), distances by hostsim's FCL truth
// (hostsim/truth_distance.cpp, shape_distance).
//
// Broad phase (exact, conservative): each robot shape and body part has a bounding sphere,
// lower(pair) = |c1 - c2| - R1 - R2 <= the pair's true distance; a pair that passes gets the
// tighter bound of the shape's axis segment (a point for a sphere: exact) against the part's
// core segment, minus both radii (a cylinder lies inside the capsule of its axis and radius). clearance(cutoff) returns
// the global minimum exactly when any pair's lower bound is below `cutoff` (pairs evaluated in
// increasing lower bound until the bound reaches the best so far: the brute-force minimum,
// tested), else the smallest lower bound with exact = false (then the true clearance is at
// least that, and above the cutoff).
#ifndef CAMPAIGN_TRUTH_H
#define CAMPAIGN_TRUTH_H

#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

#include "hostsim/cell.h"
#include "hostsim/mannequin.h"
#include "hostsim/truth_distance.h"
#include "hostsim/urdf_robot.h"

namespace campaign {

constexpr int kJoints = hostsim::kNumJoints;
constexpr int kPersonJoints = 11;

struct Clearance {
    double d = 0.0;                               // [m] signed (exact) or a lower bound
    bool exact = false;                           // d is the true minimum
    Eigen::Vector3d w_robot = Eigen::Vector3d::Zero(); // [m, W] witness on the robot (exact)
    Eigen::Vector3d w_human = Eigen::Vector3d::Zero(); // [m, W] witness on the person (exact)
    int link = -1;                                // robot link of the witness (exact)
    int pairs = 0;                                // exact pair evaluations
};

class Truth {
public:
    // Load the URDF and the cell; false with a reason.
    bool init(const std::string &urdf_path, const std::string &cell_path, const Eigen::Isometry3d &T_W_B,
              const Eigen::Isometry3d &T_F_T, std::string *err);

    // Forget the previous pose (a new episode: the first pose has no speed).
    void begin_episode() { T_W_L_.clear(); have_prev_ = false; }
    // Pose the robot at q [rad]; the previous pose is kept for the speeds.
    void pose_robot(const std::array<double, kJoints> &q);
    // Pose the person from true joints [m, W] (safety_joint_t order).
    void pose_person(const double p_W[kPersonJoints][3]);

    Clearance clearance(double cutoff) const;
    Clearance brute_force() const; // every pair, exact (tests)

    // [m/s] the fastest robot point between the previous pose and this one over dt: per
    // shape |delta centre| / dt + |omega| R (an upper bound of the shape's point speeds).
    double robot_speed_max(double dt) const;
    // [m/s] speed of the robot witness toward the person: max(0, v . n), v the velocity of the
    // witness point (fixed in its link) between the poses, n from it toward w_human.
    double speed_toward(const Clearance &c, double dt) const;
    // TCP of this pose [W].
    Eigen::Isometry3d tcp_W() const;
    // [m/s] TCP speed between the previous pose and this one.
    double tcp_speed(double dt) const;

    const hostsim::RobotModel &model() const { return model_; }
    const hostsim::MannequinRadii &radii() const { return cell_.radii; }

private:
    struct Shape {
        int link;
        hostsim::Convex convex;              // posed in W
        Eigen::Isometry3d T_L_S;             // shape frame in its link
        Eigen::Vector3d c_prev = Eigen::Vector3d::Zero();
        double radius = 0.0;                 // [m] sphere / cylinder radius
        double half_length = 0.0;            // [m] cylinder half length (sphere: 0)
        Eigen::Vector3d axis_a_W = Eigen::Vector3d::Zero(), axis_b_W = Eigen::Vector3d::Zero(); // [m, W]
    };
    hostsim::RobotModel model_;
    hostsim::CellConfig cell_;
    Eigen::Isometry3d T_W_B_ = Eigen::Isometry3d::Identity();
    Eigen::Isometry3d T_F_T_ = Eigen::Isometry3d::Identity();
    int flange_link_ = -1;
    Eigen::Isometry3d T_L_F_ = Eigen::Isometry3d::Identity();
    std::vector<Shape> shapes_;
    std::vector<Eigen::Isometry3d> T_W_L_, T_W_L_prev_;
    bool have_prev_ = false;
    // the person: bounding spheres always, FCL shapes built when a pair needs them
    std::array<hostsim::PartCapsule, hostsim::kNumParts> part_caps_{};
    std::array<Eigen::Vector3d, hostsim::kNumParts> part_centre_{};
    std::array<double, hostsim::kNumParts> part_bound_{};
    mutable std::vector<hostsim::Convex> parts_;
    mutable bool parts_built_ = false;
    void build_parts() const;
};

} // namespace campaign

#endif // CAMPAIGN_TRUTH_H
