// hostsim/cell.h - the work cell (docs/DESIGN.md §9): world frame W on the floor under the
// robot base, z up; the robot base B on the tabletop, T_W_B = translation (0, 0, 0.75) m;
// the person on the -y side of the table. data/cell.json holds the same numbers as
// default_cell() (tests/sim checks that); --cell FILE replaces them.
#ifndef HOSTSIM_CELL_H
#define HOSTSIM_CELL_H

#include <Eigen/Geometry>
#include <string>

namespace hostsim {

// Physical radii of the mannequin's parts [m]. Anthropometric basis (adult, 50th-95th
// percentile circumferences C, r = C / 2 pi): upper arm C ~ 0.31 m -> 0.05; forearm
// C ~ 0.26 m -> 0.04; torso: a capsule of radius 0.15 covers a chest depth ~0.24 m and
// most of a shoulder-to-shoulder half width; head breadth ~0.155 m, length ~0.195 m -> 0.10.
// Each must not exceed the firmware's conservative radius (below) so the firmware's
// distance is never larger than the true one.
struct MannequinRadii {
    double upper_arm = 0.05; // [m] shoulder-elbow capsules
    double forearm = 0.04;   // [m] elbow-wrist capsules
    double torso = 0.15;     // [m] ABD-SPINE capsule
    double head = 0.10;      // [m] HEAD sphere
};

// The firmware's conservative capsule radii (docs/DESIGN.md §8): upper arm, forearm,
// torso, head [m].
constexpr double kFirmwareRadiusUpperArm = 0.06;
constexpr double kFirmwareRadiusForearm = 0.05;
constexpr double kFirmwareRadiusTorso = 0.17;
constexpr double kFirmwareRadiusHead = 0.12;

struct CellConfig {
    Eigen::Isometry3d T_W_B = Eigen::Isometry3d::Identity();      // robot base pose in W
    Eigen::Vector3d table_center_W = Eigen::Vector3d::Zero();    // [m] table box centre in W
    Eigen::Vector3d table_size = Eigen::Vector3d::Zero();        // [m] table box extents (x, y, z)
    Eigen::Vector3d gravity_W = Eigen::Vector3d(0.0, 0.0, -9.81); // [m/s^2] in W
    MannequinRadii radii;
};

// The built-in cell (equal to data/cell.json).
CellConfig default_cell();

// Read a cell file (JSON, keys as in data/cell.json; unknown keys refused); false with
// "path[:line]: reason" in *err.
bool load_cell_json(const std::string &path, CellConfig *out, std::string *err);

// Check radii against the firmware's conservative ones; false with a reason.
bool check_radii(const MannequinRadii &r, std::string *err);

} // namespace hostsim

#endif // HOSTSIM_CELL_H
