/* tests/ik/test_tasks.c - the three primary tasks of ik_step: the orientation-only lock of
 * §3.3.6 (attitude held, translation free; the lock twist), the translational 3x7 task (only the
 * linear rows matter) and the indicators of docs/DESIGN.md §6 (kappa, Yoshikawa w, rho, lambda,
 * m_u, rank) at regular and singular configurations.
 *
 * Float bounds (stated): Yoshikawa w within 2e-5 relative of a long-double determinant; kappa
 * 1e-5 relative; attitude leak of the secondary 2e-6. */
#include "test_support.h"

#include "ik_test_util.h"

static void test_orientation_only_lock_holds_attitude_and_frees_translation(void **state)
{
    (void)state;
    test_rng_t rng;
    test_rng_seed(&rng, 5004u);
    for (int i = 0; i < 300; i++) {
        fw_real q[NJ];
        random_q(&rng, 5.0 * D2R, q);
        ik_cfg_t cfg = ik_cfg_default();
        cfg.task = IK_TASK_ORIENTATION;
        ik_in_t in = make_input(q);
        random_twist(&rng, 1e-3, in.xdot);
        for (uint32_t j = 0u; j < NJ; j++) {
            in.qdot_rep[j] = (fw_real)(0.05 * test_rng_normal(&rng));
        }
        ik_out_t out;
        assert_int_equal(step_once(&cfg, &in, &out), FW_OK);
        assert_int_equal(out.n_sigma, 3);
        assert_int_equal(out.rank, 3);
        const fw_mat_t Jl = mat_rows(&in.J, 0u, 3u), Jw = mat_rows(&in.J, 3u, 3u);
        /* the secondary may move the TCP position (S = diag(0 I3, I3)) but not its attitude */
        assert_le(dleak(&Jw, out.qdot_sec), TOL(1e-6, 2e-6));
        assert_true(dleak(&Jl, out.qdot_sec) > 1e-5);
        /* and the primary follows the angular rows only */
        double res = 0.0;
        for (uint32_t r = 0u; r < 3u; r++) {
            double v = 0.0;
            for (uint32_t c = 0u; c < NJ; c++) {
                v += (double)Jw.a[r][c] * (double)out.qdot_task[c];
            }
            res = fmax(res, fabs(v - (double)in.xdot[3u + r]));
        }
        assert_le(res, 1e-3 * 0.01); /* lambda^2 / s_min^2 ~ 1e-3 at lambda 0.01 */
    }
    /* ik_lock_twist: S zeroes the translational part of the lock twist */
    const ik_lock_cfg_t lk = {FW_R(1.0), FW_R(1.0), FW_R(0.01), FW_R(0.02), FW_R(0.001), FW_R(0.002)};
    const fw_real q0[NJ] = {FW_R(0.0), FW_R(-0.3), FW_R(0.0), FW_R(-2.2), FW_R(0.0), FW_R(2.0), FW_R(0.78)};
    const kin_cfg_t kc = kin_cfg_default();
    kin_frames_t f;
    assert_int_equal(kin_fk(&kc, q0, &f), FW_OK);
    fw_tf_t lock = f.T_B_T;
    lock.p.v[0] += FW_R(0.05); /* 5 cm off: beyond POS_TOL */
    fw_real x[6];
    uint32_t viol = 0u;
    assert_int_equal(ik_lock_twist(&lk, IK_TASK_ORIENTATION, &lock, &f.T_B_T, x, &viol), FW_OK);
    assert_true(x[0] == FW_R(0.0) && x[1] == FW_R(0.0) && x[2] == FW_R(0.0));
    assert_true((viol & IK_LOCK_POS_VIOLATION) != 0u && (viol & IK_LOCK_ROT_VIOLATION) == 0u);
    assert_int_equal(ik_lock_twist(&lk, IK_TASK_FULL, &lock, &f.T_B_T, x, &viol), FW_OK);
    assert_close(x[0], 0.01, TOL(1e-15, 1e-8)); /* K_p e_p = 0.05 m/s, capped at v_max 0.01 */
    assert_close(x[1], 0.0, TOL(1e-15, 1e-8));
    assert_int_equal(ik_lock_twist(&lk, IK_TASK_FULL, &f.T_B_T, &f.T_B_T, x, &viol), FW_OK);
    assert_int_equal(viol, 0);
    for (int k = 0; k < 6; k++) {
        assert_le(fabs((double)x[k]), TOL(1e-12, 1e-6));
    }
    ik_lock_cfg_t bad = lk;
    bad.pos_tol = FW_R(0.0);
    assert_int_equal(ik_lock_twist(&bad, IK_TASK_FULL, &lock, &f.T_B_T, x, &viol), FW_ERR_ARG);
}

static void test_translation_task_uses_only_the_linear_rows(void **state)
{
    (void)state;
    test_rng_t rng;
    test_rng_seed(&rng, 5005u);
    for (int i = 0; i < 200; i++) {
        fw_real q[NJ];
        random_q(&rng, 5.0 * D2R, q);
        ik_cfg_t cfg = ik_cfg_default();
        cfg.task = IK_TASK_TRANSLATION;
        ik_in_t in = make_input(q);
        random_twist(&rng, 0.1, in.xdot);
        ik_out_t a, b;
        memset(&a, 0, sizeof a);
        memset(&b, 0, sizeof b);
        assert_int_equal(step_once(&cfg, &in, &a), FW_OK);
        const fw_mat_t Jl = mat_rows(&in.J, 0u, 3u);
        ik_svd_t s;
        assert_int_equal(ik_svd(&Jl, &s), FW_OK);
        assert_int_equal(a.n_sigma, 3);
        for (uint32_t k = 0u; k < 3u; k++) {
            assert_true(a.sigma[k] == s.s[k]);
        }
        /* the angular rows of J and xdot do not matter */
        for (uint32_t r = 3u; r < 6u; r++) {
            in.xdot[r] = (fw_real)test_rng_normal(&rng);
            for (uint32_t c = 0u; c < NJ; c++) {
                in.J.a[r][c] = (fw_real)test_rng_normal(&rng);
            }
        }
        assert_int_equal(step_once(&cfg, &in, &b), FW_OK);
        assert_memory_equal(&a, &b, sizeof a);
    }
}

/* sqrt(det(J J^T)) in long double (Gaussian elimination with partial pivoting). */
static double yoshikawa_ref(const fw_mat_t *J)
{
    long double g[7][7];
    const uint32_t m = J->rows;
    for (uint32_t a = 0u; a < m; a++) {
        for (uint32_t b = 0u; b < m; b++) {
            g[a][b] = 0.0L;
            for (uint32_t c = 0u; c < J->cols; c++) {
                g[a][b] += (long double)J->a[a][c] * (long double)J->a[b][c];
            }
        }
    }
    long double det = 1.0L;
    for (uint32_t c = 0u; c < m; c++) {
        uint32_t p = c;
        for (uint32_t r = c + 1u; r < m; r++) {
            p = (fabsl(g[r][c]) > fabsl(g[p][c])) ? r : p;
        }
        for (uint32_t j = 0u; j < m; j++) {
            const long double t = g[c][j];
            g[c][j] = g[p][j];
            g[p][j] = t;
        }
        det *= (p != c) ? -g[c][c] : g[c][c];
        for (uint32_t r = c + 1u; r < m; r++) {
            const long double f = g[r][c] / g[c][c];
            for (uint32_t j = c; j < m; j++) {
                g[r][j] -= f * g[c][j];
            }
        }
    }
    return (double)sqrtl(fabsl(det));
}

static void test_indicators_report_conditioning_margin_and_damping(void **state)
{
    (void)state;
    test_rng_t rng;
    test_rng_seed(&rng, 5006u);
    for (int i = 0; i < 300; i++) {
        fw_real q[NJ];
        random_q(&rng, 5.0 * D2R, q);
        const ik_cfg_t cfg = ik_cfg_default();
        ik_in_t in = make_input(q);
        random_twist(&rng, 0.01, in.xdot);
        ik_out_t out;
        assert_int_equal(step_once(&cfg, &in, &out), FW_OK);
        fw_real rho = FW_R(0.0), lambda = FW_R(0.0);
        const double w = yoshikawa_ref(&in.J);
        assert_int_equal(kin_joint_margin(q, &rho), FW_OK);
        assert_close(out.w, w, TOL(1e-12, 2e-5) * w);
        assert_true(out.rho == rho);
        assert_close(out.kappa, (double)out.sigma[0] / (double)out.sigma[5], TOL(1e-12, 1e-5) * (double)out.kappa);
        assert_int_equal(ik_damping(&cfg.damp, out.kappa, out.sigma[5], &lambda), FW_OK);
        assert_true(out.lambda == lambda);
        assert_true(out.m_u >= out.sigma[5] * FW_R(0.999) && out.m_u <= out.sigma[0] * FW_R(1.001));
        assert_int_equal(out.rank, 6);
        assert_true(out.leak_thr == cfg.leak_thr && out.gamma == FW_R(1.0));
        assert_true(out.svd_sweeps >= 1u && out.svd_sweeps <= IK_SVD_MAX_SWEEPS);
    }
    /* at q = 0 the Jacobian is singular: kappa capped, lambda at its maximum, rank 5 */
    const fw_real q0[NJ] = {FW_R(0.0)};
    const ik_cfg_t cfg = ik_cfg_default();
    ik_in_t in = make_input(q0);
    in.xdot[0] = FW_R(0.5);
    ik_out_t out;
    assert_int_equal(step_once(&cfg, &in, &out), FW_OK);
    assert_true(out.kappa == IK_KAPPA_MAX);
    assert_close(out.lambda, (double)cfg.damp.lambda_max, TOL(1e-15, 1e-7));
    assert_true((out.flags & (IK_FLAG_RANK | IK_FLAG_DAMP_MAX)) == (IK_FLAG_RANK | IK_FLAG_DAMP_MAX));
    assert_int_equal(out.rank, 5);
    assert_le(out.w, TOL(1e-14, 1e-6));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_orientation_only_lock_holds_attitude_and_frees_translation),
        cmocka_unit_test(test_translation_task_uses_only_the_linear_rows),
        cmocka_unit_test(test_indicators_report_conditioning_margin_and_damping),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
