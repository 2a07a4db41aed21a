// hostsim/ode_world.h - the ODE world: the Panda from the URDF model, the table, gravity.
//
// Bodies: one per moving link group, placed at the URDF pose for q0, with the URDF mass
// and inertia (ODE wants the body origin at the centre of mass, so body frame = link frame
// shifted to the COM). The root link is fixed to the cell at T_W_B: it has no body (its
// geoms are static) and joint 1 attaches link 1 to the static environment. Joints: ODE
// hinges at the URDF joint origins and axes, with backstops 0.01 rad outside the URDF
// limits (when that range seen from q0 fits ODE's (-pi, pi) angle; the servo's clamp keeps
// the joint inside the limits themselves) and a velocity motor (dParamVel / dParamFMax, FMax = the URDF
// effort) that the servo drives. Angles are unwrapped, so q = q0 + accumulated hinge angle.
// Stepping: dWorldStep (exact LCP, deterministic). No contact joints are created: robot
// contacts with the person and the table are detected and reported, not resolved.
#ifndef HOSTSIM_ODE_WORLD_H
#define HOSTSIM_ODE_WORLD_H

#include <ode/ode.h>

#include <array>
#include <string>
#include <vector>

#include "cell.h"
#include "truth_distance.h"
#include "urdf_robot.h"

namespace hostsim {

using JointArray = std::array<double, kNumJoints>;

// A contact reported by ODE collision detection (robot geometry first).
struct ContactReport {
    Eigen::Vector3d p_W = Eigen::Vector3d::Zero(); // [m] contact position in W
    Eigen::Vector3d n_W = Eigen::Vector3d::Zero(); // [-] unit normal: moving the robot by depth along it separates
    double depth = 0.0;                            // [m] penetration depth >= 0
    int link = -1;                                 // robot link index
    int other = -1;                                // human part index, or kContactTable
};
constexpr int kContactTable = 6; // hrc.lcmt_sim_truth PART_TABLE

// Geom data tags (dGeomSetData): which object a geom belongs to.
enum class GeomOwner { kRobot = 1, kHuman = 2, kTable = 3 };
void *geom_tag(GeomOwner owner, int index, int sub);
bool geom_untag(dGeomID g, GeomOwner *owner, int *index, int *sub);

class OdeWorld {
public:
    OdeWorld();
    ~OdeWorld();
    OdeWorld(const OdeWorld &) = delete;
    OdeWorld &operator=(const OdeWorld &) = delete;

    bool build(const RobotModel &model, const CellConfig &cell, const JointArray &q0, std::string *err);

    // Motor target velocities [rad/s] for the next step (FMax stays the URDF effort).
    void set_motor_velocities(const JointArray &v);
    // Advance by dt [s].
    void step(double dt);

    const JointArray &q() const { return q_; }     // [rad] measured joint positions
    const JointArray &dq() const { return dq_; }   // [rad/s] measured joint velocities
    const JointArray &tau() const { return tau_; } // [N m] joint torques of the last step (motor + stops)
    // Link frame of group i in W, from the ODE body pose (root: T_W_B).
    Eigen::Isometry3d T_W_link(int i) const;
    // Every collision shape of every link in W (index [link][shape], URDF order).
    void robot_shapes_W(std::vector<std::vector<Convex>> *out) const;
    // Contacts robot <-> person (geoms in human_space()) and robot <-> table (link 0
    // excluded: it stands on the table), at most max_contacts.
    void contacts(std::vector<ContactReport> *out, size_t max_contacts);

    dWorldID world() const { return world_; }
    dSpaceID human_space() const { return human_space_; }
    const RobotModel &model() const { return model_; }

private:
    void read_joints();

    RobotModel model_;
    CellConfig cell_;
    dWorldID world_ = nullptr;
    dSpaceID robot_space_ = nullptr, human_space_ = nullptr, env_space_ = nullptr;
    std::vector<dBodyID> bodies_;  // [link], nullptr for the root
    std::vector<dJointID> hinges_; // [joint]
    std::vector<dJointFeedback> feedback_;
    JointArray q0_{}, q_{}, dq_{}, tau_{}, angle_prev_{};
};

} // namespace hostsim

#endif // HOSTSIM_ODE_WORLD_H
