// tests/sim/test_urdf_cell.cpp - hostsim's URDF loader and cell file: data/panda.urdf
// loads as 8 rigid links (the flange merged into link 7) and 7 hinges with the Panda's
// limits (docs/DESIGN.md §5), masses and inertias are physical, bad URDFs are refused with
// a reason, and data/cell.json equals the built-in cell; bad cells are refused.
#include <cstdlib>
#include <string>

#include "hostsim/cell.h"
#include "panda_model.h"
#include "sim_test_util.h"
#include "hostsim/urdf_robot.h"

#include "test_support.h" // last: cmocka's macros clash with <ios>

using namespace hostsim;

namespace {

std::string data_path(const char *name)
{
    const char *dir = std::getenv("FW_DATA_DIR");
    return std::string(dir != nullptr ? dir : "data") + "/" + name;
}

void test_the_panda_urdf_loads_as_a_seven_joint_chain_with_the_design_limits(void **)
{
    RobotModel m;
    std::string err;
    if (!load_robot_urdf(data_path("panda.urdf"), &m, &err)) {
        fail_msg("%s", err.c_str());
    }
    assert_int_equal(m.links.size(), 8);
    assert_int_equal(m.joints.size(), 7);
    assert_string_equal(m.links[0].name.c_str(), "panda_link0");
    assert_string_equal(m.links[7].name.c_str(), "panda_link7");
    int link = -1;
    Eigen::Isometry3d T;
    assert_true(m.find_merged("panda_flange", &link, &T));
    assert_int_equal(link, 7);
    assert_close(T.translation().z(), 0.107, 1e-12);
    double mass = 0.0;
    for (size_t i = 0; i < 7; i++) {
        const JointModel &j = m.joints[i];
        assert_close(j.q_min, PANDA_JOINT_LIMITS[i].q_min, 1e-12);
        assert_close(j.q_max, PANDA_JOINT_LIMITS[i].q_max, 1e-12);
        assert_close(j.dq_max, PANDA_JOINT_LIMITS[i].dq_max, 1e-12);
        assert_close(j.effort, i < 4 ? 87.0 : 12.0, 1e-12);
        assert_false(m.links[i + 1].shapes.empty());
        mass += m.links[i + 1].mass;
    }
    // Gaz et al.: about 17 kg of moving links.
    assert_true(mass > 12.0 && mass < 20.0);
}

void expect_refused(const std::string &urdf_text, const char *what)
{
    const std::string path = simtest::write_temp(urdf_text, ".urdf");
    RobotModel m;
    std::string err;
    const bool ok = load_robot_urdf(path, &m, &err);
    std::remove(path.c_str());
    if (ok || err.find(what) == std::string::npos) {
        fail_msg("expected refusal with \"%s\", got %s \"%s\"", what, ok ? "success" : "error", err.c_str());
    }
}

std::string link_xml(const std::string &name, const std::string &geometry = "<sphere radius=\"0.05\"/>")
{
    return "<link name=\"" + name +
           "\"><inertial><mass value=\"1\"/><inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" "
           "izz=\"0.01\"/></inertial><collision><geometry>" +
           geometry + "</geometry></collision></link>";
}

std::string joint_xml(int i, const std::string &type = "revolute")
{
    return "<joint name=\"j" + std::to_string(i) + "\" type=\"" + type + "\"><parent link=\"l" + std::to_string(i - 1) +
           "\"/><child link=\"l" + std::to_string(i) +
           "\"/><origin xyz=\"0 0 0.1\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" velocity=\"2\" "
           "effort=\"10\"/></joint>";
}

std::string chain(int n, int special = -1, const std::string &type = "revolute", const std::string &geometry = "")
{
    std::string s = "<robot name=\"r\">" + link_xml("l0");
    for (int i = 1; i <= n; i++) {
        s += link_xml("l" + std::to_string(i), (i == special && !geometry.empty()) ? geometry : "<sphere radius=\"0.05\"/>");
        s += joint_xml(i, i == special ? type : "revolute");
    }
    return s + "</robot>";
}

void test_bad_urdfs_are_refused_with_a_reason(void **)
{
    RobotModel m;
    std::string err;
    assert_false(load_robot_urdf("/nonexistent/panda.urdf", &m, &err));
    assert_true(err.find("cannot open URDF file") != std::string::npos);
    expect_refused("<robot name=\"r\"><link name=\"a\"></robot", "not a valid URDF");
    expect_refused(chain(6), "expected a serial chain of 7 revolute joints");
    expect_refused(chain(7, 3, "prismatic"), "only revolute, continuous and fixed joints");
    expect_refused(chain(7, 4, "revolute", "<mesh filename=\"x.stl\"/>"), "link l4: only sphere and cylinder collision");
    expect_refused(chain(7, 2, "revolute", "<box size=\"0.1 0.1 0.1\"/>"), "link l2: only sphere and cylinder collision");
    // urdfdom itself refuses a revolute joint without <limit>; a continuous one passes it,
    // but the servo needs its velocity and effort limits.
    std::string no_limit = chain(7, 1, "continuous");
    no_limit.replace(no_limit.find("<limit"), no_limit.find("/></joint>") - no_limit.find("<limit") + 2, "");
    expect_refused(no_limit, "no <limit>");
    std::string massless = chain(7);
    massless.replace(massless.find("<mass value=\"1\"/>", massless.find("\"l2\"")), 17, "<mass value=\"0\"/>");
    expect_refused(massless, "needs mass > 0");
    // A valid 7-joint chain loads.
    const std::string ok = simtest::write_temp(chain(7), ".urdf");
    assert_true(load_robot_urdf(ok, &m, &err));
    std::remove(ok.c_str());
}

void test_the_cell_file_equals_the_built_in_cell(void **)
{
    CellConfig c;
    std::string err;
    if (!load_cell_json(data_path("cell.json"), &c, &err)) {
        fail_msg("%s", err.c_str());
    }
    const CellConfig d = default_cell();
    assert_true(c.T_W_B.isApprox(d.T_W_B, 1e-15));
    assert_close(c.T_W_B.translation().z(), 0.75, 0.0); // docs/DESIGN.md §9
    assert_true(c.table_center_W == d.table_center_W && c.table_size == d.table_size);
    assert_close(c.table_center_W.z() + 0.5 * c.table_size.z(), 0.75, 1e-15); // the base sits on the top
    assert_true(c.gravity_W == d.gravity_W);
    assert_close(c.radii.upper_arm, d.radii.upper_arm, 0.0);
    assert_close(c.radii.forearm, d.radii.forearm, 0.0);
    assert_close(c.radii.torso, d.radii.torso, 0.0);
    assert_close(c.radii.head, d.radii.head, 0.0);
}

void expect_cell_refused(const std::string &text, const char *what)
{
    const std::string path = simtest::write_temp(text, ".json");
    CellConfig c;
    std::string err;
    const bool ok = load_cell_json(path, &c, &err);
    std::remove(path.c_str());
    if (ok || err.find(what) == std::string::npos) {
        fail_msg("expected refusal with \"%s\", got %s \"%s\"", what, ok ? "success" : "error", err.c_str());
    }
}

const char *kGoodCell = R"({"T_W_B": {"p": [0, 0, 0.75], "rpy": [0, 0, 0]},
 "table": {"center": [0.2, 0, 0.375], "size": [1.2, 0.8, 0.75]}, "gravity": [0, 0, -9.81],
 "mannequin_radii": {"upper_arm": 0.05, "forearm": 0.04, "torso": 0.15, "head": 0.10}, "person_side": "-y"})";

void test_bad_cells_and_radii_above_the_firmwares_are_refused(void **)
{
    const std::string good = kGoodCell;
    const auto with = [&good](const std::string &from, const std::string &to) {
        std::string s = good;
        s.replace(s.find(from), from.size(), to);
        return s;
    };
    {
        const std::string path = simtest::write_temp(good, ".json");
        CellConfig c;
        std::string err;
        assert_true(load_cell_json(path, &c, &err));
        std::remove(path.c_str());
    }
    expect_cell_refused(with("\"head\": 0.10", "\"head\": 0.13"), "must be in (0, 0.12]");
    expect_cell_refused(with("\"torso\": 0.15", "\"torso\": 0.18"), "conservative");
    expect_cell_refused(with("\"gravity\"", "\"gravty\""), "unknown key \"gravty\"");
    expect_cell_refused(with("[1.2, 0.8, 0.75]", "[1.2, 0.8]"), "array of 3 numbers");
    expect_cell_refused(with("\"-y\"", "\"+y\""), "person_side");
    expect_cell_refused(with(", \"gravity\": [0, 0, -9.81]", ""), "missing key \"gravity\"");
    expect_cell_refused("{\n\"T_W_B\": {\n  \"p\": [0, 0,, 0.75]}}", ":3: not valid JSON");
}

} // namespace

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_the_panda_urdf_loads_as_a_seven_joint_chain_with_the_design_limits),
        cmocka_unit_test(test_bad_urdfs_are_refused_with_a_reason),
        cmocka_unit_test(test_the_cell_file_equals_the_built_in_cell),
        cmocka_unit_test(test_bad_cells_and_radii_above_the_firmwares_are_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
