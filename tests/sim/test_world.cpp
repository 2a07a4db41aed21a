// tests/sim/test_world.cpp - the ODE world and the simulator core, in process (no LCM):
// bodies at the URDF pose of q0 on the cell's base pose, the position servo tracking a
// moving command (deadbeat, within the velocity limit, inside the position limits) with the
// ODE link poses matching the firmware's kin_fk at the measured q, gravity held, command
// expiry after 0.1 s, rejected commands, and the ground truth / ODE contacts against a
// mannequin placed by hand.
#include <chrono>
#include <cstdlib>
#include <string>

#include "kin.h"
#include "hostsim/sim.h"
#include "sim_test_util.h"

#include "test_support.h" // last: cmocka's macros clash with <ios>

using namespace hostsim;
using Eigen::Vector3d;

namespace {

const JointArray kQ0{0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.78539816339744831};

std::string data_path(const char *name)
{
    const char *dir = std::getenv("FW_DATA_DIR");
    return std::string(dir != nullptr ? dir : "data") + "/" + name;
}

RobotModel panda()
{
    RobotModel m;
    std::string err;
    if (!load_robot_urdf(data_path("panda.urdf"), &m, &err)) {
        fail_msg("%s", err.c_str());
    }
    return m;
}

void init_sim(Simulator *sim, const Trace *trace, ControlMode mode = ControlMode::kPosition)
{
    SimConfig cfg;
    cfg.q0 = kQ0;
    cfg.mode = mode;
    std::string err;
    if (!sim->init(panda(), default_cell(), trace, cfg, &err)) {
        fail_msg("%s", err.c_str());
    }
}

JointCommand position_command(int64_t utime, const JointArray &q)
{
    JointCommand c;
    c.utime = utime;
    c.control_mode_expected = 1;
    c.num_position = kNumJoints;
    c.q = q;
    return c;
}

// kin_fk (firmware, base frame) of q, in the world: T_W_B * T_B_F.
Vector3d firmware_flange_W(const JointArray &q)
{
    fw_real qq[PANDA_NUM_JOINTS];
    for (int i = 0; i < 7; i++) {
        qq[i] = q[static_cast<size_t>(i)];
    }
    kin_frames_t f;
    const kin_cfg_t cfg = kin_cfg_default();
    assert_int_equal(kin_fk(&cfg, qq, &f), FW_OK);
    return default_cell().T_W_B * Vector3d(f.T_B_F.p.v[0], f.T_B_F.p.v[1], f.T_B_F.p.v[2]);
}

void test_bodies_start_at_the_urdf_pose_of_q0_on_the_base(void **)
{
    Simulator sim;
    init_sim(&sim, nullptr);
    const RobotModel m = panda();
    const std::vector<Eigen::Isometry3d> T = m.fk(kQ0);
    for (int i = 0; i < 8; i++) {
        const Eigen::Isometry3d expect = default_cell().T_W_B * T[static_cast<size_t>(i)];
        assert_true(sim.world().T_W_link(i).isApprox(expect, 1e-12));
    }
    // docs/DESIGN.md §5: at this q the flange is at (0.473724, 0, 0.515513) in B.
    const Vector3d tip = sim.p_W_flange();
    assert_close(tip.x(), 0.473724, 1e-6);
    assert_close(tip.y(), 0.0, 1e-9);
    assert_close(tip.z(), 0.515513 + 0.75, 1e-6);
}

void test_the_servo_tracks_a_moving_command_and_ode_matches_the_firmware_fk(void **)
{
    Simulator sim;
    init_sim(&sim, nullptr);
    double worst_track = 0.0, worst_fk = 0.0;
    for (int k = 0; k < 1500; k++) {
        JointArray q = kQ0;
        const double s = 0.5 * (1.0 - std::cos(M_PI * k / 1500.0)); // smooth 0 -> 1 over 1.5 s
        for (size_t j = 0; j < 7; j++) {
            q[j] += 0.6 * s * ((j % 2) ? -1.0 : 1.0);
        }
        std::string why;
        assert_true(sim.apply_command(position_command(sim.utime(), q), &why));
        sim.advance();
        for (size_t j = 0; j < 7; j++) {
            worst_track = std::max(worst_track, std::fabs(sim.world().q()[j] - q[j]));
        }
        if (k % 50 == 0) {
            worst_fk = std::max(worst_fk, (sim.p_W_flange() - firmware_flange_W(sim.world().q())).norm());
        }
    }
    print_message("servo tracking error %.3g rad, ODE flange vs kin_fk(q) %.3g m\n", worst_track, worst_fk);
    assert_le(worst_track, 1e-4); // deadbeat servo: q_{k+1} = command_k up to ODE's joint error
    assert_le(worst_fk, 1e-5);
    assert_close(sim.servo().q_desired()[0], kQ0[0] + 0.6, 1e-6);
}

void test_gravity_is_held_and_loads_the_shoulder_not_the_vertical_axis(void **)
{
    Simulator sim;
    init_sim(&sim, nullptr);
    for (int k = 0; k < 1000; k++) {
        std::string why;
        sim.apply_command(position_command(sim.utime(), kQ0), &why);
        sim.advance();
    }
    for (size_t j = 0; j < 7; j++) {
        assert_close(sim.world().q()[j], kQ0[j], 1e-5);
        assert_close(sim.world().dq()[j], 0.0, 1e-3);
    }
    print_message("holding torques at q0: %.3f %.3f %.3f %.3f %.3f %.3f %.3f N m\n", sim.world().tau()[0],
                  sim.world().tau()[1], sim.world().tau()[2], sim.world().tau()[3], sim.world().tau()[4],
                  sim.world().tau()[5], sim.world().tau()[6]);
    assert_le(std::fabs(sim.world().tau()[0]), 0.05); // joint 1 axis is vertical
    assert_true(std::fabs(sim.world().tau()[1]) > 1.0 && std::fabs(sim.world().tau()[3]) > 1.0);
}

void test_a_far_target_is_approached_at_the_velocity_limit_and_clamped_to_the_joint_limit(void **)
{
    Simulator sim;
    init_sim(&sim, nullptr);
    JointArray far = kQ0;
    far[0] = 10.0; // beyond q_max = 2.8973
    double max_rate = 0.0;
    for (int k = 0; k < 2000; k++) {
        const double before = sim.world().q()[0];
        std::string why;
        sim.apply_command(position_command(sim.utime(), far), &why);
        sim.advance();
        max_rate = std::max(max_rate, (sim.world().q()[0] - before) / sim.period());
        assert_le(sim.world().q()[0], 2.8973 + 1e-5); // braking: no overshoot of the limit
    }
    assert_close(max_rate, 2.175, 1e-3);
    assert_close(sim.world().q()[0], 2.8973, 1e-5);
    assert_close(sim.servo().q_desired()[0], 2.8973, 0.0);
}

void test_a_command_expires_after_a_tenth_of_a_second_and_the_robot_holds(void **)
{
    Simulator sim;
    init_sim(&sim, nullptr);
    JointArray target = kQ0;
    target[0] += 1.0;
    std::string why;
    assert_true(sim.apply_command(position_command(0, target), &why)); // once, at utime 0
    double dq_before = 0.0, q_hold = NAN;
    for (int k = 0; k < 400; k++) {
        sim.advance();
        // The step from state k uses the command while utime_k - 0 <= 100000 us: k <= 100.
        if (sim.step() == 101) {
            assert_false(sim.servo().holding());
            dq_before = sim.world().dq()[0];
        }
        if (sim.step() == 102) {
            assert_true(sim.servo().holding());
            q_hold = sim.servo().q_desired()[0]; // latched where holding began
        }
    }
    assert_close(dq_before, 2.175, 1e-6); // it was moving at the velocity limit
    assert_true(q_hold > kQ0[0] + 0.2 && q_hold < kQ0[0] + 0.23); // ~0.1 s at 2.175 rad/s
    assert_close(sim.world().q()[0], q_hold, 1e-6);              // and holds there
    assert_close(sim.world().dq()[0], 0.0, 1e-6);
    // A fresh command resumes.
    assert_true(sim.apply_command(position_command(sim.utime(), target), &why));
    sim.advance();
    assert_false(sim.servo().holding());
    assert_true(sim.world().dq()[0] > 0.1);
}

void test_malformed_commands_are_rejected_and_the_last_good_one_stays(void **)
{
    Simulator sim;
    init_sim(&sim, nullptr);
    std::string why;
    JointCommand good = position_command(0, kQ0);
    good.q[1] = -0.2;
    assert_true(sim.apply_command(good, &why));
    JointCommand c = good;
    c.q[3] = NAN;
    assert_false(sim.apply_command(c, &why));
    assert_true(why.find("non-finite") != std::string::npos);
    c = good;
    c.control_mode_expected = 2;
    assert_false(sim.apply_command(c, &why));
    c = good;
    c.num_position = 6;
    assert_false(sim.apply_command(c, &why));
    c = good;
    c.num_torque = 7;
    assert_false(sim.apply_command(c, &why));
    assert_int_equal(sim.commands_rejected(), 4);
    assert_int_equal(sim.commands_accepted(), 1);
    sim.advance();
    assert_close(sim.servo().q_desired()[1], -0.2, 0.0); // the good one is in effect
    for (int k = 0; k < 400; k++) { // 0.1 rad under the braking bound: ~0.2 s
        good.utime = sim.utime();
        assert_true(sim.apply_command(good, &why));
        sim.advance();
    }
    assert_close(sim.world().q()[1], -0.2, 1e-6);
}

void test_velocity_mode_integrates_the_commanded_rate(void **)
{
    Simulator sim;
    init_sim(&sim, nullptr, ControlMode::kVelocity);
    JointCommand c;
    c.control_mode_expected = 2;
    c.num_velocity = kNumJoints;
    c.dq[6] = 0.5;
    std::string why;
    for (int k = 0; k < 200; k++) {
        c.utime = sim.utime();
        assert_true(sim.apply_command(c, &why));
        sim.advance();
    }
    assert_close(sim.world().q()[6], kQ0[6] + 0.5 * 0.2, 1e-4);
    assert_close(sim.world().dq()[6], 0.5, 1e-4);
}

// A person whose every joint sits at `far` except HEAD at `head`.
Trace person_with_head_at(const Vector3d &head, const Vector3d &far)
{
    const auto f = [&](int j, int a) { return (j == kHEAD) ? head[a] : far[a]; };
    Trace tr;
    std::string err;
    if (!tr.parse(simtest::trace_header() + simtest::trace_row(0.0, f) + simtest::trace_row(10.0, f), "mem", &err)) {
        fail_msg("%s", err.c_str());
    }
    return tr;
}

void test_truth_distance_to_the_base_matches_a_hand_computed_value(void **)
{
    // Head sphere (r 0.10) 0.5 m in front of the base axis at the height of link 0's
    // cylinder centre (z_B = 0.11, r 0.09): link 0's distance = 0.5 - 0.09 - 0.10.
    const Trace tr = person_with_head_at(Vector3d(0.0, -0.5, 0.75 + 0.11), Vector3d(0.0, -3.0, 1.0));
    Simulator sim;
    init_sim(&sim, &tr);
    assert_true(sim.mannequin().present());
    assert_close(sim.truth().link_min[0], 0.31, 1e-9);
    assert_true(sim.truth().min_distance <= 0.31 + 1e-12);
    assert_true(sim.contacts().empty());
}

void test_a_person_inside_the_robot_gives_a_negative_truth_and_ode_contacts(void **)
{
    Simulator sim;
    init_sim(&sim, nullptr);
    // Head sphere centred on the flange: deep inside link 7's geometry.
    const Trace tr = person_with_head_at(sim.p_W_flange(), Vector3d(0.0, -3.0, 1.0));
    Simulator s2;
    init_sim(&s2, &tr);
    assert_true(s2.truth().min_distance < -0.05);
    assert_true(s2.truth().link >= 5);
    assert_int_equal(s2.truth().part, kPartHead);
    assert_false(s2.contacts().empty());
    for (const ContactReport &c : s2.contacts()) {
        assert_true(c.link >= 5 && c.other == kPartHead && c.depth > 0.0);
        assert_close(c.n_W.norm(), 1.0, 1e-9);
    }
    print_message("head on the flange: truth %.4f m, %zu ODE contacts, deepest %.4f m\n", s2.truth().min_distance,
                  s2.contacts().size(), s2.contacts()[0].depth);
    // A shallow contact from the -y side: ODE agrees with the truth on the depth, and the
    // normal (robot first) points from the person into the robot: +y.
    const Vector3d head = sim.p_W_flange() - Vector3d(0.0, 0.14, 0.0);
    const Trace tr3 = person_with_head_at(head, Vector3d(0.0, -3.0, 1.0));
    Simulator s3;
    init_sim(&s3, &tr3);
    const double d = s3.truth().min_distance;
    assert_true(d < 0.0 && d > -0.03);
    assert_false(s3.contacts().empty());
    double deepest = 0.0;
    for (const ContactReport &c : s3.contacts()) {
        assert_true(c.n_W.y() > 0.9);
        deepest = std::max(deepest, c.depth);
    }
    assert_close(deepest, -d, 2e-3); // ODE's sphere-cylinder/sphere colliders vs the exact truth
    print_message("shallow contact: truth %.5f m, ODE deepest %.5f m\n", d, deepest);
}

void test_physics_step_cost_with_the_mannequin(void **)
{
    Trace tr;
    std::string err;
    assert_true(tr.load(data_path("traces/sim/reach_right_arm.csv"), &err));
    Simulator sim;
    init_sim(&sim, &tr);
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<PlayedFrame> frames;
    for (int k = 0; k < 2000; k++) {
        std::string why;
        sim.apply_command(position_command(sim.utime(), kQ0), &why);
        sim.due_frames(&frames);
        sim.advance();
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    print_message("2000 steps with the mannequin (no LCM): %.3f s wall, %.1f us/step, real-time factor %.1f at 1 kHz\n",
                  wall, wall / 2000 * 1e6, 2.0 / wall);
    assert_true(sim.truth().min_distance > 0.0 && sim.truth().min_distance < 1.0);
}

} // namespace

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bodies_start_at_the_urdf_pose_of_q0_on_the_base),
        cmocka_unit_test(test_the_servo_tracks_a_moving_command_and_ode_matches_the_firmware_fk),
        cmocka_unit_test(test_gravity_is_held_and_loads_the_shoulder_not_the_vertical_axis),
        cmocka_unit_test(test_a_far_target_is_approached_at_the_velocity_limit_and_clamped_to_the_joint_limit),
        cmocka_unit_test(test_a_command_expires_after_a_tenth_of_a_second_and_the_robot_holds),
        cmocka_unit_test(test_malformed_commands_are_rejected_and_the_last_good_one_stays),
        cmocka_unit_test(test_velocity_mode_integrates_the_commanded_rate),
        cmocka_unit_test(test_truth_distance_to_the_base_matches_a_hand_computed_value),
        cmocka_unit_test(test_a_person_inside_the_robot_gives_a_negative_truth_and_ode_contacts),
        cmocka_unit_test(test_physics_step_cost_with_the_mannequin),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
