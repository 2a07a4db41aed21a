// hostsim/ode_world.cpp - ODE bodies, hinges, motors, table and contacts (see ode_world.h).
#include "ode_world.h"

#include <cmath>
#include <cstdint>

namespace hostsim {

using Eigen::Isometry3d;
using Eigen::Vector3d;

void *geom_tag(GeomOwner owner, int index, int sub)
{
    const intptr_t v = static_cast<intptr_t>(owner) * 1000000 + index * 1000 + sub + 1;
    return reinterpret_cast<void *>(v);
}

bool geom_untag(dGeomID g, GeomOwner *owner, int *index, int *sub)
{
    const intptr_t v = reinterpret_cast<intptr_t>(dGeomGetData(g)) - 1;
    if (v < 0) {
        return false;
    }
    *owner = static_cast<GeomOwner>(v / 1000000);
    *index = static_cast<int>((v / 1000) % 1000);
    *sub = static_cast<int>(v % 1000);
    return true;
}

namespace {

void to_ode(const Eigen::Matrix3d &R, dMatrix3 out)
{
    // dMatrix3 is 3x4 row-major (the 4th column is padding).
    for (int r = 0; r < 3; r++) {
        for (int c = 0; c < 3; c++) {
            out[r * 4 + c] = R(r, c);
        }
        out[r * 4 + 3] = 0.0;
    }
}

Isometry3d from_ode(const dReal *p, const dReal *R)
{
    Isometry3d T = Isometry3d::Identity();
    for (int r = 0; r < 3; r++) {
        for (int c = 0; c < 3; c++) {
            T.linear()(r, c) = R[r * 4 + c];
        }
        T.translation()[r] = p[r];
    }
    return T;
}

void set_pose(dGeomID g, const Isometry3d &T)
{
    dMatrix3 R;
    to_ode(T.linear(), R);
    dGeomSetPosition(g, T.translation().x(), T.translation().y(), T.translation().z());
    dGeomSetRotation(g, R);
}

dGeomID make_geom(dSpaceID space, const CollisionShape &s)
{
    switch (s.kind) {
    case CollisionShape::kSphere:
        return dCreateSphere(space, s.radius);
    case CollisionShape::kCylinder:
        return dCreateCylinder(space, s.radius, s.length);
    }
    return nullptr;
}

constexpr double kStopMargin = 0.01; // [rad] ODE stops beyond the URDF joint limits

double wrap_pi(double a)
{
    // Into (-pi, pi]: the difference of two hinge readings.
    while (a > M_PI) {
        a -= 2.0 * M_PI;
    }
    while (a <= -M_PI) {
        a += 2.0 * M_PI;
    }
    return a;
}

} // namespace

OdeWorld::OdeWorld() { dInitODE2(0); }

OdeWorld::~OdeWorld()
{
    if (world_ != nullptr) {
        dSpaceDestroy(robot_space_);
        dSpaceDestroy(human_space_);
        dSpaceDestroy(env_space_);
        dWorldDestroy(world_);
    }
    dCloseODE();
}

bool OdeWorld::build(const RobotModel &model, const CellConfig &cell, const JointArray &q0, std::string *err)
{
    if (world_ != nullptr) {
        *err = "ODE world already built";
        return false;
    }
    model_ = model;
    cell_ = cell;
    q0_ = q0;
    world_ = dWorldCreate();
    dWorldSetGravity(world_, cell.gravity_W.x(), cell.gravity_W.y(), cell.gravity_W.z());
    dWorldSetERP(world_, 0.2);   // ODE default: joint error reduction per step
    dWorldSetCFM(world_, 1e-10); // ODE double default: near-rigid constraints
    robot_space_ = dSimpleSpaceCreate(nullptr);
    human_space_ = dSimpleSpaceCreate(nullptr);
    env_space_ = dSimpleSpaceCreate(nullptr);

    // Table.
    const dGeomID table = dCreateBox(env_space_, cell.table_size.x(), cell.table_size.y(), cell.table_size.z());
    Isometry3d T_table = Isometry3d::Identity();
    T_table.translation() = cell.table_center_W;
    set_pose(table, T_table);
    dGeomSetData(table, geom_tag(GeomOwner::kTable, 0, 0));

    const std::vector<Isometry3d> T_B_L = model.fk(q0);
    const size_t nl = model.links.size();
    bodies_.assign(nl, nullptr);
    for (size_t i = 0; i < nl; i++) {
        const LinkModel &lm = model.links[i];
        const Isometry3d T_W_L = cell.T_W_B * T_B_L[i];
        Isometry3d T_L_body = Isometry3d::Identity();
        if (i > 0) {
            // Body at the COM, axes of the link frame.
            T_L_body.translation() = lm.p_L_com;
            const dBodyID b = dBodyCreate(world_);
            const Isometry3d T_W_body = T_W_L * T_L_body;
            dMatrix3 R;
            to_ode(T_W_body.linear(), R);
            dBodySetPosition(b, T_W_body.translation().x(), T_W_body.translation().y(), T_W_body.translation().z());
            dBodySetRotation(b, R);
            dMass m;
            dMassSetParameters(&m, lm.mass, 0.0, 0.0, 0.0, lm.I_L_com(0, 0), lm.I_L_com(1, 1), lm.I_L_com(2, 2),
                               lm.I_L_com(0, 1), lm.I_L_com(0, 2), lm.I_L_com(1, 2));
            if (dMassCheck(&m) == 0) {
                *err = "link " + lm.name + ": ODE refuses its mass/inertia";
                return false;
            }
            dBodySetMass(b, &m);
            dBodySetAutoDisableFlag(b, 0);
            bodies_[i] = b;
        }
        for (size_t s = 0; s < lm.shapes.size(); s++) {
            const dGeomID g = make_geom(robot_space_, lm.shapes[s]);
            dGeomSetData(g, geom_tag(GeomOwner::kRobot, static_cast<int>(i), static_cast<int>(s)));
            if (i == 0) {
                set_pose(g, T_W_L * lm.shapes[s].T_L_S);
            } else {
                dGeomSetBody(g, bodies_[i]);
                const Isometry3d T_body_S = T_L_body.inverse() * lm.shapes[s].T_L_S;
                dMatrix3 R;
                to_ode(T_body_S.linear(), R);
                dGeomSetOffsetPosition(g, T_body_S.translation().x(), T_body_S.translation().y(),
                                       T_body_S.translation().z());
                dGeomSetOffsetRotation(g, R);
            }
        }
    }
    hinges_.assign(static_cast<size_t>(kNumJoints), nullptr);
    feedback_.assign(static_cast<size_t>(kNumJoints), dJointFeedback());
    for (int j = 0; j < kNumJoints; j++) {
        const JointModel &jm = model.joints[static_cast<size_t>(j)];
        const Isometry3d T_W_child = cell.T_W_B * T_B_L[static_cast<size_t>(j) + 1u];
        const Vector3d anchor = T_W_child.translation();
        const Vector3d axis = T_W_child.linear() * jm.axis_J;
        const dJointID h = dJointCreateHinge(world_, nullptr);
        // body1 = child, body2 = parent (0 = the static cell for joint 1): a positive
        // hinge angle turns the child positively about the axis, as q does.
        dJointAttach(h, bodies_[static_cast<size_t>(j) + 1u], bodies_[static_cast<size_t>(j)]);
        dJointSetHingeAnchor(h, anchor.x(), anchor.y(), anchor.z());
        dJointSetHingeAxis(h, axis.x(), axis.y(), axis.z());
        // Backstops kStopMargin outside the URDF limits: the servo keeps q inside them (it
        // clamps its target); the stops only catch a joint the motor cannot hold. (Stops at
        // the limits themselves fight the deadbeat motor and overshoot by ~1e-3 rad.)
        const double lo = jm.q_min - kStopMargin - q0[static_cast<size_t>(j)];
        const double hi = jm.q_max + kStopMargin - q0[static_cast<size_t>(j)];
        if (lo > -M_PI + 1e-3 && hi < M_PI - 1e-3) {
            dJointSetHingeParam(h, dParamLoStop, lo);
            dJointSetHingeParam(h, dParamHiStop, hi);
        }
        dJointSetHingeParam(h, dParamVel, 0.0);
        dJointSetHingeParam(h, dParamFMax, jm.effort);
        dJointSetFeedback(h, &feedback_[static_cast<size_t>(j)]);
        hinges_[static_cast<size_t>(j)] = h;
    }
    for (int j = 0; j < kNumJoints; j++) {
        angle_prev_[static_cast<size_t>(j)] = 0.0;
        q_[static_cast<size_t>(j)] = q0[static_cast<size_t>(j)];
        dq_[static_cast<size_t>(j)] = 0.0;
        tau_[static_cast<size_t>(j)] = 0.0;
    }
    return true;
}

void OdeWorld::set_motor_velocities(const JointArray &v)
{
    for (int j = 0; j < kNumJoints; j++) {
        dJointSetHingeParam(hinges_[static_cast<size_t>(j)], dParamVel, v[static_cast<size_t>(j)]);
    }
}

void OdeWorld::step(double dt)
{
    dWorldStep(world_, dt);
    read_joints();
}

void OdeWorld::read_joints()
{
    for (size_t j = 0; j < static_cast<size_t>(kNumJoints); j++) {
        const dJointID h = hinges_[j];
        const double a = dJointGetHingeAngle(h);
        q_[j] += wrap_pi(a - angle_prev_[j]);
        angle_prev_[j] = a;
        dq_[j] = dJointGetHingeAngleRate(h);
        // Torque on the child about the joint axis: t1 is about the child's COM, so move it
        // to the anchor: T = t1 + (c1 - anchor) x f1, tau = T . axis.
        dVector3 anchor, axis;
        dJointGetHingeAnchor(h, anchor);
        dJointGetHingeAxis(h, axis);
        const dReal *c1 = dBodyGetPosition(bodies_[j + 1u]);
        const dJointFeedback &fb = feedback_[j];
        const Vector3d f1(fb.f1[0], fb.f1[1], fb.f1[2]), t1(fb.t1[0], fb.t1[1], fb.t1[2]);
        const Vector3d r(c1[0] - anchor[0], c1[1] - anchor[1], c1[2] - anchor[2]);
        tau_[j] = (t1 + r.cross(f1)).dot(Vector3d(axis[0], axis[1], axis[2]));
    }
}

Isometry3d OdeWorld::T_W_link(int i) const
{
    if (i == 0) {
        return cell_.T_W_B;
    }
    const dBodyID b = bodies_[static_cast<size_t>(i)];
    Isometry3d T_L_body = Isometry3d::Identity();
    T_L_body.translation() = model_.links[static_cast<size_t>(i)].p_L_com;
    return from_ode(dBodyGetPosition(b), dBodyGetRotation(b)) * T_L_body.inverse();
}

void OdeWorld::robot_shapes_W(std::vector<std::vector<Convex>> *out) const
{
    out->resize(model_.links.size());
    for (size_t i = 0; i < model_.links.size(); i++) {
        const Isometry3d T_W_L = T_W_link(static_cast<int>(i));
        std::vector<Convex> &v = (*out)[i];
        v.clear();
        for (const CollisionShape &s : model_.links[i].shapes) {
            const Isometry3d T = T_W_L * s.T_L_S;
            switch (s.kind) {
            case CollisionShape::kSphere:
                v.push_back(Convex::sphere(T.translation(), s.radius));
                break;
            case CollisionShape::kCylinder:
                v.push_back(Convex::cylinder(T, s.radius, s.length));
                break;
            }
        }
    }
}

namespace {

struct CollideContext {
    std::vector<ContactReport> *out;
    size_t max;
};

void near_callback(void *data, dGeomID o1, dGeomID o2)
{
    CollideContext &ctx = *static_cast<CollideContext *>(data);
    GeomOwner w1, w2;
    int i1, i2, s1, s2;
    if (!geom_untag(o1, &w1, &i1, &s1) || !geom_untag(o2, &w2, &i2, &s2)) {
        return;
    }
    if (w2 == GeomOwner::kRobot) { // robot first, so the normal is the robot's way out
        std::swap(o1, o2);
        std::swap(w1, w2);
        std::swap(i1, i2);
    }
    if (w1 != GeomOwner::kRobot || w2 == GeomOwner::kRobot || (w2 == GeomOwner::kTable && i1 == 0)) {
        return;
    }
    dContactGeom cg[4];
    const int n = dCollide(o1, o2, 4, cg, sizeof(dContactGeom));
    for (int k = 0; k < n && ctx.out->size() < ctx.max; k++) {
        ContactReport c;
        c.p_W = Vector3d(cg[k].pos[0], cg[k].pos[1], cg[k].pos[2]);
        c.n_W = Vector3d(cg[k].normal[0], cg[k].normal[1], cg[k].normal[2]);
        c.depth = cg[k].depth;
        c.link = i1;
        c.other = (w2 == GeomOwner::kTable) ? kContactTable : i2;
        ctx.out->push_back(c);
    }
}

} // namespace

void OdeWorld::contacts(std::vector<ContactReport> *out, size_t max_contacts)
{
    out->clear();
    CollideContext ctx{out, max_contacts};
    dSpaceCollide2(reinterpret_cast<dGeomID>(robot_space_), reinterpret_cast<dGeomID>(human_space_), &ctx,
                   near_callback);
    dSpaceCollide2(reinterpret_cast<dGeomID>(robot_space_), reinterpret_cast<dGeomID>(env_space_), &ctx,
                   near_callback);
}

} // namespace hostsim
