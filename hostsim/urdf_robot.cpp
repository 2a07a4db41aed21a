// hostsim/urdf_robot.cpp - URDF (urdfdom) to RobotModel (see urdf_robot.h).
#include "urdf_robot.h"

#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <fstream>

namespace hostsim {

namespace {

Eigen::Isometry3d to_iso(const urdf::Pose &p)
{
    double x, y, z, w;
    p.rotation.getQuaternion(x, y, z, w);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
    T.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
    return T;
}

bool is_movable(const urdf::Joint &j) { return j.type == urdf::Joint::REVOLUTE || j.type == urdf::Joint::CONTINUOUS; }

// Mass properties accumulated over a rigid group, in the group frame L.
struct MassSum {
    double m = 0.0;
    Eigen::Vector3d mc = Eigen::Vector3d::Zero();                  // sum m_i c_i
    std::vector<double> ms;
    std::vector<Eigen::Vector3d> cs;
    std::vector<Eigen::Matrix3d> Is;
};

// Add link `l` (posed at T_L_X in the group frame) to the group.
bool add_link(const urdf::Link &l, const Eigen::Isometry3d &T_L_X, LinkModel *g, MassSum *ms, std::string *err)
{
    if (l.inertial) {
        const urdf::Inertial &in = *l.inertial;
        if (!(in.mass >= 0.0) || !std::isfinite(in.mass)) {
            *err = "link " + l.name + ": mass must be finite and >= 0";
            return false;
        }
        const Eigen::Isometry3d T_L_I = T_L_X * to_iso(in.origin);
        Eigen::Matrix3d I_I;
        I_I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
        ms->m += in.mass;
        ms->mc += in.mass * T_L_I.translation();
        ms->ms.push_back(in.mass);
        ms->cs.push_back(T_L_I.translation());
        ms->Is.push_back(T_L_I.linear() * I_I * T_L_I.linear().transpose());
    }
    for (const urdf::CollisionSharedPtr &c : l.collision_array) {
        if (!c || !c->geometry) {
            continue;
        }
        CollisionShape s;
        s.T_L_S = T_L_X * to_iso(c->origin);
        switch (c->geometry->type) {
        case urdf::Geometry::SPHERE:
            s.kind = CollisionShape::kSphere;
            s.radius = static_cast<const urdf::Sphere &>(*c->geometry).radius;
            break;
        case urdf::Geometry::CYLINDER: {
            const auto &cy = static_cast<const urdf::Cylinder &>(*c->geometry);
            s.kind = CollisionShape::kCylinder;
            s.radius = cy.radius;
            s.length = cy.length;
            break;
        }
        default:
            // Boxes too: FCL 0.7's signed distance does not terminate when a sphere or segment
            // end lies on a box corner (hostsim/truth_distance.h).
            *err = "link " + l.name + ": only sphere and cylinder collision geometry is supported (the ground truth)";
            return false;
        }
        if (!(s.radius > 0.0) || !(s.length >= 0.0)) {
            *err = "link " + l.name + ": collision geometry with a non-positive size";
            return false;
        }
        g->shapes.push_back(s);
    }
    return true;
}

void finish_mass(const MassSum &ms, LinkModel *g)
{
    g->mass = ms.m;
    g->p_L_com = (ms.m > 0.0) ? Eigen::Vector3d(ms.mc / ms.m) : Eigen::Vector3d::Zero();
    g->I_L_com.setZero();
    for (size_t i = 0; i < ms.ms.size(); i++) {
        // Parallel axis: I_c = I_i + m_i (|d|^2 E - d d^T), d = c_i - c.
        const Eigen::Vector3d d = ms.cs[i] - g->p_L_com;
        g->I_L_com += ms.Is[i] + ms.ms[i] * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
    }
}

// Build the rigid group rooted at `root`: merge fixed descendants; return its movable
// child joint (nullptr if none) or fail on a branch / unsupported joint.
bool build_group(const urdf::LinkConstSharedPtr &root, LinkModel *g, urdf::JointConstSharedPtr *next,
                 Eigen::Isometry3d *T_L_next_parent, std::string *err)
{
    g->name = root->name;
    MassSum ms;
    *next = nullptr;
    std::vector<std::pair<urdf::LinkConstSharedPtr, Eigen::Isometry3d>> todo{{root, Eigen::Isometry3d::Identity()}};
    while (!todo.empty()) {
        const auto [l, T_L_X] = todo.back();
        todo.pop_back();
        if (!add_link(*l, T_L_X, g, &ms, err)) {
            return false;
        }
        for (size_t c = 0; c < l->child_joints.size(); c++) {
            const urdf::JointConstSharedPtr j = l->child_joints[c];
            if (j->type == urdf::Joint::FIXED) {
                const Eigen::Isometry3d T_L_C = T_L_X * to_iso(j->parent_to_joint_origin_transform);
                todo.push_back({l->child_links[c], T_L_C});
                g->merged_names.push_back(l->child_links[c]->name);
                g->T_L_merged.push_back(T_L_C);
            } else if (is_movable(*j)) {
                if (*next) {
                    *err = "joint " + j->name + ": only a serial chain of revolute joints is supported";
                    return false;
                }
                *next = j;
                *T_L_next_parent = T_L_X; // the joint's parent link, posed in the group frame
            } else {
                *err = "joint " + j->name + ": only revolute, continuous and fixed joints are supported";
                return false;
            }
        }
    }
    finish_mass(ms, g);
    return true;
}

bool read_joint(const urdf::Joint &j, JointModel *out, std::string *err)
{
    out->name = j.name;
    out->T_P_J = to_iso(j.parent_to_joint_origin_transform);
    const Eigen::Vector3d axis(j.axis.x, j.axis.y, j.axis.z);
    if (!(axis.norm() > 1e-9)) {
        *err = "joint " + j.name + ": zero axis";
        return false;
    }
    out->axis_J = axis.normalized();
    if (!j.limits) {
        *err = "joint " + j.name + ": no <limit> (velocity and effort limits are needed by the servo)";
        return false;
    }
    out->dq_max = j.limits->velocity;
    out->effort = j.limits->effort;
    if (j.type == urdf::Joint::CONTINUOUS) {
        out->q_min = -1e9;
        out->q_max = 1e9;
    } else {
        out->q_min = j.limits->lower;
        out->q_max = j.limits->upper;
    }
    if (!(out->q_min < out->q_max) || !(out->dq_max > 0.0) || !(out->effort > 0.0) ||
        !std::isfinite(out->dq_max) || !std::isfinite(out->effort)) {
        *err = "joint " + j.name + ": needs lower < upper and positive, finite velocity and effort limits";
        return false;
    }
    return true;
}

} // namespace

bool load_robot_urdf(const std::string &path, RobotModel *out, std::string *err)
{
    *out = RobotModel();
    if (!std::ifstream(path).good()) {
        *err = path + ": cannot open URDF file";
        return false;
    }
    const urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(path);
    if (!model || !model->getRoot()) {
        *err = path + ": not a valid URDF (urdfdom could not parse it)";
        return false;
    }
    urdf::LinkConstSharedPtr link = model->getRoot();
    int movable_total = 0;
    for (const auto &kv : model->joints_) {
        movable_total += is_movable(*kv.second) ? 1 : 0;
    }
    while (link) {
        LinkModel g;
        urdf::JointConstSharedPtr next;
        Eigen::Isometry3d T_L_parent = Eigen::Isometry3d::Identity();
        if (!build_group(link, &g, &next, &T_L_parent, err)) {
            *err = path + ": " + *err;
            return false;
        }
        if (!out->links.empty()) {
            const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(g.I_L_com);
            if (!(g.mass > 0.0) || !(es.eigenvalues().minCoeff() > 0.0)) {
                *err = path + ": link " + g.name + ": a moving link needs mass > 0 and a positive-definite inertia";
                return false;
            }
        }
        out->links.push_back(g);
        if (!next) {
            break;
        }
        JointModel jm;
        if (!read_joint(*next, &jm, err)) {
            *err = path + ": " + *err;
            return false;
        }
        jm.T_P_J = T_L_parent * jm.T_P_J;
        out->joints.push_back(jm);
        link = model->getLink(next->child_link_name);
    }
    if (static_cast<int>(out->joints.size()) != kNumJoints || movable_total != kNumJoints) {
        *err = path + ": expected a serial chain of " + std::to_string(kNumJoints) + " revolute joints, found " +
               std::to_string(out->joints.size()) + " in the chain (" + std::to_string(movable_total) + " in the file)";
        return false;
    }
    return true;
}

std::vector<Eigen::Isometry3d> RobotModel::fk(const std::array<double, kNumJoints> &q) const
{
    std::vector<Eigen::Isometry3d> T(links.size(), Eigen::Isometry3d::Identity());
    for (size_t i = 1; i < links.size(); i++) {
        const JointModel &j = joints[i - 1];
        T[i] = T[i - 1] * j.T_P_J * Eigen::AngleAxisd(q[i - 1], j.axis_J);
    }
    return T;
}

bool RobotModel::find_merged(const std::string &name, int *link, Eigen::Isometry3d *T_L_X) const
{
    for (size_t i = 0; i < links.size(); i++) {
        for (size_t k = 0; k < links[i].merged_names.size(); k++) {
            if (links[i].merged_names[k] == name) {
                *link = static_cast<int>(i);
                *T_L_X = links[i].T_L_merged[k];
                return true;
            }
        }
    }
    return false;
}

} // namespace hostsim
