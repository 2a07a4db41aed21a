/* tests/kin/test_fk.c - forward kinematics: the reference poses of docs/DESIGN.md §5, the
 * modified-DH chain against an independent composition, the tool transform, bad input. */
#include "kin_test_util.h"

/* Float build: FK is a chain of 8 float transforms; 5e-6 m / 5e-6 is the stated bound. */
#define TOL_POS TOL(1e-12, 5e-6)
#define TOL_ROT TOL(1e-12, 5e-6)

static void assert_pose(const fw_tf_t *T, const double p[3], const double R[3][3])
{
    for (int i = 0; i < 3; i++) {
        assert_close(T->p.v[i], p[i], TOL_POS);
        for (int j = 0; j < 3; j++) {
            assert_close(T->R.m[i][j], R[i][j], TOL_ROT);
        }
    }
}

static void test_zero_configuration_puts_the_flange_at_the_reference_pose(void **state)
{
    (void)state;
    const fw_real q[7] = {0};
    const kin_cfg_t cfg = kin_cfg_default();
    kin_frames_t f;
    assert_int_equal(kin_fk(&cfg, q, &f), FW_OK);
    const double p[3] = {0.088, 0.0, 0.926};
    const double R[3][3] = {{1, 0, 0}, {0, -1, 0}, {0, 0, -1}};
    assert_pose(&f.T_B_F, p, R);
    assert_pose(&f.T_B_T, p, R); /* identity tool */
}

static void test_design_reference_configuration_gives_the_published_position(void **state)
{
    (void)state;
    const fw_real q[7] = {FW_R(0.0), FW_R(-0.3), FW_R(0.0), FW_R(-2.2), FW_R(0.0), FW_R(2.0),
                          FW_PI / FW_R(4.0)};
    const kin_cfg_t cfg = kin_cfg_default();
    kin_frames_t f;
    assert_int_equal(kin_fk(&cfg, q, &f), FW_OK);
    /* docs/DESIGN.md §5 gives 6 decimals. */
    assert_close(f.T_B_F.p.v[0], 0.473724, 5e-7);
    assert_close(f.T_B_F.p.v[1], 0.0, TOL(1e-12, 1e-6));
    assert_close(f.T_B_F.p.v[2], 0.515513, 5e-7);
}

/* Independent reference: build each A_i as the literal product of elementary 4x4 matrices
 * Rx(alpha) Tx(a) Rz(q) Tz(d) in double, and compare every link frame. */
static void mat4_mul(const double a[4][4], const double b[4][4], double c[4][4])
{
    double r[4][4];
    for (int i = 0; i < 4; i++) {
        for (int j = 0; j < 4; j++) {
            r[i][j] = 0.0;
            for (int k = 0; k < 4; k++) {
                r[i][j] += a[i][k] * b[k][j];
            }
        }
    }
    for (int i = 0; i < 4; i++) {
        for (int j = 0; j < 4; j++) {
            c[i][j] = r[i][j];
        }
    }
}

static void elementary(char axis, int is_rot, double v, double out[4][4])
{
    for (int i = 0; i < 4; i++) {
        for (int j = 0; j < 4; j++) {
            out[i][j] = (i == j) ? 1.0 : 0.0;
        }
    }
    if (!is_rot) {
        out[axis == 'x' ? 0 : 2][3] = v;
    } else if (axis == 'x') {
        out[1][1] = cos(v); out[1][2] = -sin(v); out[2][1] = sin(v); out[2][2] = cos(v);
    } else {
        out[0][0] = cos(v); out[0][1] = -sin(v); out[1][0] = sin(v); out[1][1] = cos(v);
    }
}

static void test_every_link_frame_matches_the_elementary_product(void **state)
{
    (void)state;
    test_rng_t rng;
    test_rng_seed(&rng, 42u);
    const kin_cfg_t cfg = kin_cfg_default();
    for (int n = 0; n < 500; n++) {
        fw_real q[7];
        random_q(&rng, 0.0, q);
        kin_frames_t f;
        assert_int_equal(kin_fk(&cfg, q, &f), FW_OK);
        double T[4][4], E[4][4];
        elementary('x', 0, 0.0, T); /* identity */
        for (uint32_t i = 0; i < 7; i++) {
            const panda_mdh_t *dh = &PANDA_MDH[i];
            elementary('x', 1, (double)dh->alpha_prev, E); mat4_mul(T, E, T);
            elementary('x', 0, (double)dh->a_prev, E);     mat4_mul(T, E, T);
            elementary('z', 1, (double)q[i], E);           mat4_mul(T, E, T);
            elementary('z', 0, (double)dh->d, E);          mat4_mul(T, E, T);
            for (int r = 0; r < 3; r++) {
                if (fabs((double)f.T_B_L[i].p.v[r] - T[r][3]) > TOL(1e-12, 5e-6)) {
                    fail_msg("case %d link %u: p[%d] = %.17g, reference %.17g", n, i + 1u, r,
                             (double)f.T_B_L[i].p.v[r], T[r][3]);
                }
                for (int c = 0; c < 3; c++) {
                    assert_close(f.T_B_L[i].R.m[r][c], T[r][c], TOL(1e-12, 5e-6));
                }
            }
        }
        elementary('z', 0, (double)PANDA_D_FLANGE, E);
        mat4_mul(T, E, T);
        for (int r = 0; r < 3; r++) {
            assert_close(f.T_B_F.p.v[r], T[r][3], TOL(1e-12, 5e-6));
        }
    }
}

static void test_tool_transform_is_applied_after_the_flange(void **state)
{
    (void)state;
    const fw_real q[7] = {FW_R(0.3), FW_R(-0.5), FW_R(0.2), FW_R(-2.0), FW_R(0.1), FW_R(1.7),
                          FW_R(0.4)};
    kin_cfg_t cfg = kin_cfg_default();
    cfg.T_F_T = kin_tool_franka_hand();
    kin_frames_t f;
    assert_int_equal(kin_fk(&cfg, q, &f), FW_OK);
    /* p_T = p_F + 0.1034 z_F, and R_T = R_F Rz(-pi/4) */
    for (int r = 0; r < 3; r++) {
        assert_close(f.T_B_T.p.v[r], (double)f.T_B_F.p.v[r] + 0.1034 * (double)f.T_B_F.R.m[r][2],
                     TOL(1e-12, 2e-6));
        const double c = cos(-TEST_PI / 4), s = sin(-TEST_PI / 4);
        assert_close(f.T_B_T.R.m[r][0], c * (double)f.T_B_F.R.m[r][0] + s * (double)f.T_B_F.R.m[r][1],
                     TOL(1e-12, 2e-6));
        assert_close(f.T_B_T.R.m[r][2], f.T_B_F.R.m[r][2], TOL(1e-15, 1e-7));
    }
}

static void test_non_finite_joint_angles_are_refused_with_identity_frames(void **state)
{
    (void)state;
    const kin_cfg_t cfg = kin_cfg_default();
    kin_frames_t f;
    const fw_real bad[3] = {(fw_real)NAN, (fw_real)INFINITY, (fw_real)-INFINITY};
    for (int b = 0; b < 3; b++) {
        for (int j = 0; j < 7; j++) {
            fw_real q[7] = {0};
            q[j] = bad[b];
            assert_int_equal(kin_fk(&cfg, q, &f), FW_ERR_NANINF);
            assert_true(fw_v3_isfinite(f.T_B_T.p));
            assert_true(f.T_B_T.p.v[0] == FW_R(0.0) && f.T_B_L[6].R.m[0][0] == FW_R(1.0));
        }
    }
    kin_cfg_t bad_tool = kin_cfg_default();
    bad_tool.T_F_T.p.v[1] = (fw_real)NAN;
    const fw_real q0[7] = {0};
    assert_int_equal(kin_fk(&bad_tool, q0, &f), FW_ERR_NANINF);
}

static void test_joint_limit_check_names_range_and_nan(void **state)
{
    (void)state;
    fw_real q[7] = {FW_R(0.0), FW_R(0.0), FW_R(0.0), FW_R(-1.0), FW_R(0.0), FW_R(1.0), FW_R(0.0)};
    assert_int_equal(panda_check_joint_limits(q, FW_R(0.0)), FW_OK);
    q[3] = FW_R(0.0); /* joint 4's upper limit is -0.0698 */
    assert_int_equal(panda_check_joint_limits(q, FW_R(0.0)), FW_ERR_RANGE);
    assert_int_equal(panda_check_joint_limits(q, FW_R(0.07)), FW_OK);
    q[3] = (fw_real)NAN;
    assert_int_equal(panda_check_joint_limits(q, FW_R(0.0)), FW_ERR_NANINF);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_zero_configuration_puts_the_flange_at_the_reference_pose),
        cmocka_unit_test(test_design_reference_configuration_gives_the_published_position),
        cmocka_unit_test(test_every_link_frame_matches_the_elementary_product),
        cmocka_unit_test(test_tool_transform_is_applied_after_the_flange),
        cmocka_unit_test(test_non_finite_joint_angles_are_refused_with_identity_frames),
        cmocka_unit_test(test_joint_limit_check_names_range_and_nan),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
