/* tests/sim/test_lcm_fingerprints.c - the generated LCM types are wire-compatible with
 * Drake's: the fingerprint that opens every encoded message equals Drake's for
 * lcmt_panda_status (0x19571cdf4d82fae6) and lcmt_panda_command (0xe68df777004d59d0), both
 * as the generated hash and as the first 8 bytes on the wire; and the field layout
 * round-trips (encode -> decode gives the same values, sizes as the .lcm declares). */
#include "test_support.h"

#include <stdlib.h>
#include <string.h>

#include "drake_lcmt_panda_command.h"
#include "drake_lcmt_panda_status.h"
#include "hrc_lcmt_human_skeleton.h"

#define STATUS_FINGERPRINT 0x19571cdf4d82fae6ull
#define COMMAND_FINGERPRINT 0xe68df777004d59d0ull

static uint64_t wire_fingerprint(const uint8_t *buf)
{
    uint64_t f = 0u;
    for (int i = 0; i < 8; i++) {
        f = (f << 8) | buf[i];
    }
    return f;
}

static void test_status_hash_is_drakes(void **state)
{
    (void)state;
    assert_int_equal((uint64_t)__drake_lcmt_panda_status_get_hash(), STATUS_FINGERPRINT);
}

static void test_command_hash_is_drakes(void **state)
{
    (void)state;
    assert_int_equal((uint64_t)__drake_lcmt_panda_command_get_hash(), COMMAND_FINGERPRINT);
}

static void test_encoded_status_starts_with_drakes_fingerprint_and_round_trips(void **state)
{
    (void)state;
    double v[8][7];
    for (int a = 0; a < 8; a++) {
        for (int j = 0; j < 7; j++) {
            v[a][j] = 0.1 * a + 0.01 * j - 0.5;
        }
    }
    drake_lcmt_panda_status m = {0};
    m.utime = 123456789;
    m.num_joints = 7;
    m.joint_position = v[0];
    m.joint_position_desired = v[1];
    m.joint_velocity = v[2];
    m.joint_velocity_desired = v[3];
    m.joint_acceleration_desired = v[4];
    m.joint_torque = v[5];
    m.joint_torque_desired = v[6];
    m.joint_torque_external = v[7];
    m.control_command_success_rate = 0.75;
    m.robot_mode = DRAKE_LCMT_PANDA_STATUS_kMove;
    m.robot_utime = 987654321;
    m.control_mode = DRAKE_LCMT_PANDA_STATUS_CONTROL_MODE_POSITION;
    const int n = drake_lcmt_panda_status_encoded_size(&m);
    /* 8 fingerprint + 8 utime + 4 num + 8 arrays of 7 doubles + 8 rate + 1 + 8 + 1. */
    assert_int_equal(n, 8 + 8 + 4 + 8 * 7 * 8 + 8 + 1 + 8 + 1);
    uint8_t *buf = malloc((size_t)n);
    assert_int_equal(drake_lcmt_panda_status_encode(buf, 0, n, &m), n);
    assert_int_equal(wire_fingerprint(buf), STATUS_FINGERPRINT);
    drake_lcmt_panda_status d;
    assert_int_equal(drake_lcmt_panda_status_decode(buf, 0, n, &d), n);
    assert_int_equal(d.utime, m.utime);
    assert_int_equal(d.num_joints, 7);
    assert_memory_equal(d.joint_torque_external, v[7], sizeof v[7]);
    assert_true(d.control_command_success_rate == 0.75);
    assert_int_equal(d.robot_mode, 2);
    assert_int_equal(d.robot_utime, m.robot_utime);
    assert_int_equal(d.control_mode, 1);
    drake_lcmt_panda_status_decode_cleanup(&d);
    free(buf);
}

static void test_encoded_command_starts_with_drakes_fingerprint_and_round_trips(void **state)
{
    (void)state;
    double q[7] = {0.1, -0.2, 0.3, -2.0, 0.5, 1.9, 0.7};
    drake_lcmt_panda_command m = {0};
    m.utime = 42000;
    m.num_joint_position = 7;
    m.joint_position = q;
    m.num_joint_velocity = 0;
    m.num_joint_torque = 0;
    m.control_mode_expected = DRAKE_LCMT_PANDA_STATUS_CONTROL_MODE_POSITION;
    const int n = drake_lcmt_panda_command_encoded_size(&m);
    assert_int_equal(n, 8 + 8 + 4 + 7 * 8 + 4 + 4 + 1);
    uint8_t buf[256];
    assert_int_equal(drake_lcmt_panda_command_encode(buf, 0, (int)sizeof buf, &m), n);
    assert_int_equal(wire_fingerprint(buf), COMMAND_FINGERPRINT);
    drake_lcmt_panda_command d;
    assert_int_equal(drake_lcmt_panda_command_decode(buf, 0, n, &d), n);
    assert_int_equal(d.num_joint_position, 7);
    assert_memory_equal(d.joint_position, q, sizeof q);
    assert_int_equal(d.control_mode_expected, 1);
    drake_lcmt_panda_command_decode_cleanup(&d);
}

static void test_a_message_with_another_fingerprint_is_not_decoded_as_a_status(void **state)
{
    (void)state;
    double q[7] = {0};
    drake_lcmt_panda_command c = {0};
    c.num_joint_position = 7;
    c.joint_position = q;
    uint8_t buf[256];
    const int n = drake_lcmt_panda_command_encode(buf, 0, (int)sizeof buf, &c);
    assert_true(n > 0);
    drake_lcmt_panda_status d;
    assert_true(drake_lcmt_panda_status_decode(buf, 0, n, &d) < 0);
}

static void test_skeleton_type_has_the_eleven_joints_and_ends_with_its_tag_and_crc32(void **state)
{
    (void)state;
    assert_int_equal(HRC_LCMT_HUMAN_SKELETON_NUM_JOINTS, 11);
    assert_int_equal(HRC_LCMT_HUMAN_SKELETON_JOINT_HC, 0);
    assert_int_equal(HRC_LCMT_HUMAN_SKELETON_JOINT_SPINE, 10);
    hrc_lcmt_human_skeleton m;
    memset(&m, 0, sizeof m);
    m.crc32 = (int32_t)0x11223344;
    uint8_t buf[512];
    const int n = hrc_lcmt_human_skeleton_encode(buf, 0, (int)sizeof buf, &m);
    /* fingerprint, utime, seq, source_id, cell_id, sensor_utime, p_W, joint_valid, valid, auth_tag, crc32 */
    assert_int_equal(n, 8 + 8 + 8 + 4 + 4 + 8 + 11 * 3 * 8 + 11 + 1 + 32 + 4);
    assert_int_equal(buf[n - 4], 0x11);
    assert_int_equal(buf[n - 1], 0x44);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_status_hash_is_drakes),
        cmocka_unit_test(test_command_hash_is_drakes),
        cmocka_unit_test(test_encoded_status_starts_with_drakes_fingerprint_and_round_trips),
        cmocka_unit_test(test_encoded_command_starts_with_drakes_fingerprint_and_round_trips),
        cmocka_unit_test(test_a_message_with_another_fingerprint_is_not_decoded_as_a_status),
        cmocka_unit_test(test_skeleton_type_has_the_eleven_joints_and_ends_with_its_tag_and_crc32),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
