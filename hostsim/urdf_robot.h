// hostsim/urdf_robot.h - the robot as hostsim simulates it, read from a URDF with urdfdom.
//
// Accepted URDFs: a serial chain of revolute (or continuous) joints from the root link,
// with exactly kNumJoints of them; fixed joints are allowed anywhere and merge their child
// link (mass, inertia and collision geometry) into the parent, so "links" below are rigid
// groups named after their first link. Collision geometry: sphere and cylinder (mesh and box
// are refused: the ground truth, truth_distance.h, handles these robustly). Every moving group needs a
// positive mass and a positive-definite inertia; every joint positive velocity and effort
// limits and q_min < q_max.
#ifndef HOSTSIM_URDF_ROBOT_H
#define HOSTSIM_URDF_ROBOT_H

#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

namespace hostsim {

constexpr int kNumJoints = 7; // the Panda; PANDA_STATUS num_joints

struct CollisionShape {
    enum Kind { kSphere, kCylinder };
    Kind kind = kSphere;
    double radius = 0.0;                      // [m] sphere / cylinder radius
    double length = 0.0;                      // [m] cylinder length along the shape's z axis
    Eigen::Isometry3d T_L_S = Eigen::Isometry3d::Identity(); // shape pose in its link frame L
};

struct LinkModel {
    std::string name;                                   // URDF name of the group's first link
    double mass = 0.0;                                  // [kg] (merged fixed children included)
    Eigen::Vector3d p_L_com = Eigen::Vector3d::Zero();  // [m] centre of mass in L
    Eigen::Matrix3d I_L_com = Eigen::Matrix3d::Zero();  // [kg m^2] about the COM, L axes
    std::vector<CollisionShape> shapes;                 // URDF order, merged children after
    std::vector<std::string> merged_names;              // fixed-joint children merged in
    std::vector<Eigen::Isometry3d> T_L_merged;          // their frames in L
};

struct JointModel {
    std::string name;
    Eigen::Isometry3d T_P_J = Eigen::Isometry3d::Identity(); // joint origin in the parent frame
    Eigen::Vector3d axis_J = Eigen::Vector3d::UnitZ();       // unit axis in the joint (child) frame
    double q_min = 0.0;  // [rad]
    double q_max = 0.0;  // [rad]
    double dq_max = 0.0; // [rad/s] URDF velocity limit
    double effort = 0.0; // [N m] URDF effort limit
};

struct RobotModel {
    std::vector<LinkModel> links;   // links[0] = root group (fixed to the cell), links[i] moved by joints[i-1]
    std::vector<JointModel> joints; // kNumJoints, chain order from the root

    // Link frames in the base frame B (= the root link frame): T_B_L[i], i = 0..links-1.
    std::vector<Eigen::Isometry3d> fk(const std::array<double, kNumJoints> &q) const;
    // Frame of a merged link (e.g. "panda_flange") relative to its group; false if none.
    bool find_merged(const std::string &name, int *link, Eigen::Isometry3d *T_L_X) const;
};

// Load and validate; false with a one-line reason in *err.
bool load_robot_urdf(const std::string &path, RobotModel *out, std::string *err);

} // namespace hostsim

#endif // HOSTSIM_URDF_ROBOT_H
