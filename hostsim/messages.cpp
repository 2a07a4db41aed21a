// hostsim/messages.cpp - fill LCM messages from the simulator (see messages.h).
#include "messages.h"

#include <algorithm>

namespace hostsim {

void fill_status(const Simulator &sim, drake::lcmt_panda_status *out)
{
    const size_t n = static_cast<size_t>(kNumJoints);
    const OdeWorld &w = sim.world();
    const JointServo &s = sim.servo();
    out->utime = sim.utime();
    out->num_joints = kNumJoints;
    out->joint_position.assign(w.q().begin(), w.q().end());
    out->joint_position_desired.assign(s.q_desired().begin(), s.q_desired().end());
    out->joint_velocity.assign(w.dq().begin(), w.dq().end());
    out->joint_velocity_desired.assign(s.dq_desired().begin(), s.dq_desired().end());
    out->joint_acceleration_desired.assign(n, 0.0);
    out->joint_torque.assign(w.tau().begin(), w.tau().end());
    out->joint_torque_desired.assign(n, 0.0);
    out->joint_torque_external.assign(n, 0.0);
    out->control_command_success_rate = sim.command_success_rate();
    out->robot_mode = drake::lcmt_panda_status::kMove;
    out->robot_utime = sim.utime();
    out->control_mode = static_cast<int8_t>(s.mode());
}

void fill_truth(const Simulator &sim, hrc::lcmt_sim_truth *out)
{
    const TruthResult &t = sim.truth();
    out->utime = sim.utime();
    out->step = sim.step();
    out->t = sim.t();
    out->period = sim.period();
    out->t_trace = sim.t_trace();
    out->human_present = sim.mannequin().present() ? 1 : 0;
    out->min_distance = t.min_distance;
    for (int i = 0; i < 3; i++) {
        out->p_W_robot[i] = t.p_W_robot[i];
        out->p_W_human[i] = t.p_W_human[i];
    }
    out->robot_link = t.link;
    out->robot_shape = t.shape;
    out->human_part = static_cast<int8_t>(t.part);
    for (int l = 0; l < hrc::lcmt_sim_truth::NUM_LINKS; l++) {
        out->link_min_distance[l] = (static_cast<size_t>(l) < t.link_min.size()) ? t.link_min[static_cast<size_t>(l)] : kDistNone;
    }
    for (int p = 0; p < kNumParts; p++) {
        const PartCapsule &c = sim.mannequin().parts()[static_cast<size_t>(p)];
        for (int i = 0; i < 3; i++) {
            out->part_a_W[p][i] = c.a_W[i];
            out->part_b_W[p][i] = c.b_W[i];
        }
        out->part_radius[p] = c.radius;
    }
    const std::vector<ContactReport> &cs = sim.contacts();
    const size_t nc = std::min(cs.size(), kMaxContacts);
    out->num_contacts = static_cast<int32_t>(nc);
    out->contact_p_W.assign(nc, std::vector<double>(3, 0.0));
    out->contact_normal_W.assign(nc, std::vector<double>(3, 0.0));
    out->contact_depth.assign(nc, 0.0);
    out->contact_link.assign(nc, 0);
    out->contact_part.assign(nc, 0);
    for (size_t k = 0; k < nc; k++) {
        for (int i = 0; i < 3; i++) {
            out->contact_p_W[k][static_cast<size_t>(i)] = cs[k].p_W[i];
            out->contact_normal_W[k][static_cast<size_t>(i)] = cs[k].n_W[i];
        }
        out->contact_depth[k] = cs[k].depth;
        out->contact_link[k] = cs[k].link;
        out->contact_part[k] = static_cast<int8_t>(cs[k].other);
    }
    const Eigen::Vector3d tip = sim.p_W_flange();
    for (int i = 0; i < 3; i++) {
        out->p_W_flange[i] = tip[i];
    }
    out->command_expired = sim.servo().holding() ? 1 : 0;
    out->commands_rejected = static_cast<int32_t>(sim.commands_rejected());
}

void fill_skeleton(const PlayedFrame &f, int32_t source_id, int32_t cell_id, int64_t publish_utime,
                   hrc::lcmt_human_skeleton *out)
{
    out->utime = publish_utime;
    out->seq = f.seq;
    out->source_id = source_id;
    out->cell_id = cell_id;
    out->sensor_utime = f.capture_utime;
    for (int j = 0; j < kNumSkelJoints; j++) {
        for (int i = 0; i < 3; i++) {
            out->p_W[j][i] = f.frame.p_W[static_cast<size_t>(j)][i];
        }
        out->joint_valid[j] = f.frame.joint_valid[static_cast<size_t>(j)] ? 1 : 0;
    }
    out->valid = f.frame.valid ? 1 : 0;
    for (int i = 0; i < 32; i++) {
        out->auth_tag[i] = 0; // written by LcmIo::publish_skeleton after encoding
    }
    out->crc32 = 0;
}

JointCommand command_from_lcm(const drake::lcmt_panda_command &m)
{
    JointCommand c;
    c.utime = m.utime;
    c.control_mode_expected = m.control_mode_expected;
    c.num_position = m.num_joint_position;
    c.num_velocity = m.num_joint_velocity;
    c.num_torque = m.num_joint_torque;
    for (size_t j = 0; j < static_cast<size_t>(kNumJoints); j++) {
        c.q[j] = (m.num_joint_position == kNumJoints) ? m.joint_position[j] : 0.0;
        c.dq[j] = (m.num_joint_velocity == kNumJoints) ? m.joint_velocity[j] : 0.0;
    }
    return c;
}

} // namespace hostsim
