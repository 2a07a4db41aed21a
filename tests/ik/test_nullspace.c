/* tests/ik/test_nullspace.c - the exact null-space projector N = I - V_r V_r^T at random and
 * singular Panda configurations (||J N||_F, symmetry, idempotence, dimension), the leak clamp
 * (post-projection leak <= LEAK_THR = 1e-6 for biases up to 1e3 rad/s, with exact and inexact
 * projectors) and the fractional cap of §4.4.7.
 *
 * Float bounds (stated): ||J N||_F <= 5e-6, ||N^2 - N||_F <= 5e-6 (~40 float ulps of a unit
 * matrix; measured 1.6e-6 and 3.7e-7). The leak bound holds exactly in the firmware's own arithmetic (leak_post <= thr);
 * re-measured in double it holds up to the rounding of the float product,
 * thr + 8 n eps_f ||J||_F ||qdot_sec||. */
#include "test_support.h"

#include "ik_test_util.h"

#define TOL_JN TOL(1e-12, 5e-6)
#define TOL_IDEM TOL(1e-12, 5e-6)

typedef struct {
    double jn, idem;
} proj_stats_t;

/* N for J (m x 7) with rank tolerance sigma_rank; checks ||J N||, N = N^T, N^2 = N, tr N. */
static void check_projector(const fw_mat_t *J, fw_real sigma_rank, const char *what, int idx,
                            uint32_t expect_rank, proj_stats_t *st)
{
    ik_svd_t s;
    fw_mat_t N;
    assert_int_equal(ik_svd(J, &s), FW_OK);
    const uint32_t r = ik_svd_rank(&s, sigma_rank);
    assert_int_equal(ik_nullspace_projector(&s, r, &N), FW_OK);
    double j[7][7], n[7][7], jn[7][7], nn[7][7];
    to_d(J, j);
    to_d(&N, n);
    dmul(j, n, J->rows, 7u, 7u, jn);
    dmul(n, n, 7u, 7u, 7u, nn);
    double tr = 0.0;
    bool sym = true;
    for (uint32_t a = 0u; a < 7u; a++) {
        tr += n[a][a];
        for (uint32_t b = 0u; b < 7u; b++) {
            nn[a][b] -= n[a][b];
            sym = sym && (N.a[a][b] == N.a[b][a]);
        }
    }
    const double e_jn = dnorm_fro(jn, J->rows, 7u), e_idem = dnorm_fro(nn, 7u, 7u);
    if (!(e_jn <= TOL_JN) || !(e_idem <= TOL_IDEM) || !sym || !(fabs(tr - (7.0 - r)) <= 1e-5) ||
        ((expect_rank > 0u) && (r != expect_rank))) {
        fail_msg("%s #%d (%ux7): rank %u (expected %u), ||J N||_F = %.3g, ||N^2 - N||_F = %.3g, "
                 "symmetric %d, trace %.17g",
                 what, idx, J->rows, r, expect_rank, e_jn, e_idem, sym, tr);
    }
    st->jn = fmax(st->jn, e_jn);
    st->idem = fmax(st->idem, e_idem);
}

static void test_projector_annihilates_the_task_at_random_configurations(void **state)
{
    (void)state;
    test_rng_t rng;
    test_rng_seed(&rng, 3001u);
    proj_stats_t st = {0.0, 0.0};
    for (int i = 0; i < 600; i++) {
        fw_real q[NJ];
        fw_mat_t J;
        random_q(&rng, 5.0 * D2R, q);
        panda_jacobian(q, (i % 2) ? KIN_FRAME_TOOL : KIN_FRAME_BASE, &J);
        check_projector(&J, FW_R(0.0), "full", i, 6u, &st);
        const fw_mat_t Jl = mat_rows(&J, 0u, 3u);
        check_projector(&Jl, FW_R(0.0), "translation", i, 3u, &st);
        const fw_mat_t Jw = mat_rows(&J, 3u, 3u);
        check_projector(&Jw, FW_R(0.0), "orientation", i, 3u, &st);
    }
    print_message("random q: worst ||J N||_F %.3g, ||N^2 - N||_F %.3g\n", st.jn, st.idem);
}

static void test_projector_annihilates_the_task_at_singular_configurations(void **state)
{
    (void)state;
    test_rng_t rng;
    test_rng_seed(&rng, 3002u);
    proj_stats_t st = {0.0, 0.0};
    /* q = 0 is singular (sigma_6 = 0): rank 5, a 2-dimensional null space */
    fw_real q0[NJ] = {FW_R(0.0)};
    fw_mat_t J;
    panda_jacobian(q0, KIN_FRAME_BASE, &J);
    ik_svd_t s;
    assert_int_equal(ik_svd(&J, &s), FW_OK);
    assert_le(s.s[5], TOL(1e-12, 1e-6));
    check_projector(&J, FW_R(0.0), "q=0", 0, 5u, &st);
    /* joints at their limits, and q = 0 perturbed by 1e-9 .. 1e-3 (near-singular) */
    for (int i = 0; i < 400; i++) {
        fw_real q[NJ];
        random_q(&rng, 0.0, q);
        if (i < 200) {
            const uint32_t j = test_rng_below(&rng, NJ);
            const panda_joint_limit_t *L = &PANDA_JOINT_LIMITS[j];
            q[j] = (test_rng_below(&rng, 2u) == 0u) ? L->q_min : L->q_max;
            q[3] = (i % 3 == 0) ? PANDA_JOINT_LIMITS[3].q_max : q[3]; /* q4 at its upper limit */
        } else {
            for (uint32_t j = 0u; j < NJ; j++) {
                q[j] = (fw_real)(test_rng_normal(&rng) * pow(10.0, test_rng_uniform(&rng, -9.0, -3.0)));
            }
        }
        panda_jacobian(q, KIN_FRAME_BASE, &J);
        check_projector(&J, FW_R(0.0), "limits/near-singular", i, 0u, &st);
        const fw_mat_t Jl = mat_rows(&J, 0u, 3u);
        check_projector(&Jl, FW_R(0.0), "limits/near-singular translation", i, 0u, &st);
    }
    /* structurally singular Jacobians: a repeated row, locked joints (zero columns) */
    for (int i = 0; i < 200; i++) {
        fw_real q[NJ];
        random_q(&rng, 5.0 * D2R, q);
        panda_jacobian(q, KIN_FRAME_BASE, &J);
        const uint32_t r = test_rng_below(&rng, 6u);
        for (uint32_t c = 0u; c < NJ; c++) {
            J.a[(r + 1u) % 6u][c] = J.a[r][c]; /* rank 5 */
        }
        check_projector(&J, FW_R(0.0), "repeated row", i, 5u, &st);
        for (uint32_t c = 4u; c < NJ; c++) {
            for (uint32_t k = 0u; k < 6u; k++) {
                J.a[k][c] = FW_R(0.0); /* joints 5..7 locked: rank <= 4 */
            }
        }
        check_projector(&J, FW_R(0.0), "locked joints", i, 0u, &st);
    }
    print_message("singular q: worst ||J N||_F %.3g, ||N^2 - N||_F %.3g\n", st.jn, st.idem);
}

/* N = I - J#_lambda J: the thesis' projector, not exact when lambda > 0 (docs/DESIGN.md §12.2). */
static void thesis_projector(const ik_svd_t *s, const fw_mat_t *J, fw_real lambda, fw_mat_t *N)
{
    fw_mat_t Jp, P;
    assert_int_equal(ik_dls_inverse(s, ik_svd_rank(s, FW_R(0.0)), lambda, FW_R(0.0), &Jp), FW_OK);
    assert_int_equal(fw_mat_mul(&Jp, J, &P), FW_OK);
    assert_int_equal(fw_mat_identity(N, 7u), FW_OK);
    assert_int_equal(fw_mat_sub(N, &P, N), FW_OK);
}

static void test_leak_clamp_holds_the_leak_at_or_below_1e6_for_biases_up_to_1e3(void **state)
{
    (void)state;
    test_rng_t rng;
    test_rng_seed(&rng, 3003u);
    int engaged = 0, cases = 0;
    double worst_post = 0.0;
    for (int i = 0; i < 600; i++) {
        fw_real q[NJ];
        fw_mat_t J, N;
        if (i % 4 == 3) {
            for (uint32_t j = 0u; j < NJ; j++) {
                q[j] = (fw_real)(1e-4 * test_rng_normal(&rng)); /* near q = 0 */
            }
        } else {
            random_q(&rng, 5.0 * D2R, q);
        }
        panda_jacobian(q, KIN_FRAME_BASE, &J);
        if (i % 2 == 1) {
            J = mat_rows(&J, 0u, 3u);
        }
        ik_svd_t s;
        assert_int_equal(ik_svd(&J, &s), FW_OK);
        for (int kind = 0; kind < 3; kind++) {
            switch (kind) {
            case 0: /* exact projector */
                assert_int_equal(ik_nullspace_projector(&s, ik_svd_rank(&s, FW_R(0.0)), &N), FW_OK);
                break;
            case 1: /* rank tolerance 0.05: weak task directions are treated as null */
                assert_int_equal(ik_nullspace_projector(&s, ik_svd_rank(&s, FW_R(0.05)), &N), FW_OK);
                break;
            default: /* the thesis' damped N = I - J#J */
                thesis_projector(&s, &J, FW_R(0.1), &N);
                break;
            }
            fw_vec_t bias, sec;
            (void)fw_vec_zero(&bias, 7u);
            const double mag = pow(10.0, test_rng_uniform(&rng, -3.0, 3.0));
            for (uint32_t k = 0u; k < 7u; k++) {
                bias.v[k] = (fw_real)(mag * test_rng_normal(&rng) / sqrt(7.0));
            }
            ik_leak_t info;
            assert_int_equal(ik_leak_clamp(&J, &N, &bias, IK_LEAK_THR, &sec, &info), FW_OK);
            const double post = dleak(&J, sec.v);
            const double slack = IS_FLOAT_BUILD ? 8.0 * 7.0 * 1.1920929e-07 *
                                                      (double)fw_mat_norm_fro(&J) * dnorm_vec(sec.v, 7u)
                                                : 0.0;
            if (!(info.leak_post <= IK_LEAK_THR) || !(post <= 1e-6 + slack) ||
                !(info.beta >= FW_R(0.0) && info.beta <= FW_R(1.0))) {
                fail_msg("case %d kind %d |bias| %.3g: leak reported %.3g, re-measured %.3g "
                         "(slack %.3g), beta %.3g, leak before clamp %.3g",
                         i, kind, mag, (double)info.leak_post, post, slack, (double)info.beta,
                         (double)info.leak_proj);
            }
            /* qdot_sec = beta N bias: the clamp scales, it does not turn the secondary */
            fw_vec_t nb;
            assert_int_equal(fw_mat_apply(&N, &bias, &nb), FW_OK);
            for (uint32_t k = 0u; k < 7u; k++) {
                assert_close(sec.v[k], (double)info.beta * (double)nb.v[k],
                             TOL(1e-12, 1e-5) * (1e-9 + fabs((double)info.beta * (double)nb.v[k])));
            }
            if (info.beta < FW_R(1.0)) {
                engaged++;
                /* least reduction: the clamped leak sits just under the threshold */
                if (!IS_FLOAT_BUILD) {
                    assert_true(info.leak_post >= FW_R(0.99) * IK_LEAK_THR);
                }
            }
            worst_post = fmax(worst_post, post);
            cases++;
        }
    }
    print_message("%d cases, clamp engaged in %d, worst re-measured post leak %.3g\n", cases,
                  engaged, worst_post);
    assert_true(engaged > 300); /* the inexact projectors do leak: the clamp was exercised */
}

static void test_fractional_cap_limits_the_leak_to_a_fraction_of_the_task_twist(void **state)
{
    (void)state;
    /* threshold rule of §4.4.7 */
    assert_true(ik_leak_threshold(FW_R(1e-6), FW_R(0.05), false, FW_R(1e-9), FW_R(0.0)) == FW_R(1e-6));
    assert_true(ik_leak_threshold(FW_R(1e-6), FW_R(0.05), true, FW_R(1.0), FW_R(0.0)) == FW_R(1e-6));
    assert_close(ik_leak_threshold(FW_R(1e-6), FW_R(0.05), true, FW_R(1e-6), FW_R(0.0)), 5e-8,
                 TOL(1e-22, 1e-14));
    assert_close(ik_leak_threshold(FW_R(1e-6), FW_R(0.05), true, FW_R(0.0), FW_R(3e-9)), 3e-9,
                 TOL(1e-22, 1e-15));
    test_rng_t rng;
    test_rng_seed(&rng, 3004u);
    for (int i = 0; i < 200; i++) {
        fw_real q[NJ];
        fw_mat_t J, N;
        random_q(&rng, 5.0 * D2R, q);
        panda_jacobian(q, KIN_FRAME_BASE, &J);
        ik_svd_t s;
        assert_int_equal(ik_svd(&J, &s), FW_OK);
        fw_vec_t bias, sec;
        (void)fw_vec_zero(&bias, 7u);
        for (uint32_t k = 0u; k < 7u; k++) {
            bias.v[k] = (fw_real)test_rng_normal(&rng);
        }
        ik_leak_t info;
        /* inexact projector, task twist 1e-6: the leak is held to 0.05 * 1e-6 */
        thesis_projector(&s, &J, FW_R(0.1), &N);
        const fw_real thr = ik_leak_threshold(IK_LEAK_THR, FW_R(0.05), true, FW_R(1e-6), FW_R(0.0));
        assert_int_equal(ik_leak_clamp(&J, &N, &bias, thr, &sec, &info), FW_OK);
        assert_true(info.leak_post <= thr);
        assert_true(info.beta < FW_R(1.0));
        /* exact projector and a zero task twist: the rounding floor keeps the secondary whole */
        assert_int_equal(ik_nullspace_projector(&s, ik_svd_rank(&s, FW_R(0.0)), &N), FW_OK);
        fw_vec_t nb;
        assert_int_equal(fw_mat_apply(&N, &bias, &nb), FW_OK);
        /* the rounding level of I - V_r V_r^T applied to b scales with ||b|| (ik_step.c) */
        const fw_real roundoff = FW_R(8.0) * FW_R(7.0) * FW_EPS * fw_mat_norm_fro(&J) * fw_vec_norm(&bias);
        const fw_real thr0 = ik_leak_threshold(IK_LEAK_THR, FW_R(0.05), true, FW_R(0.0), roundoff);
        assert_int_equal(ik_leak_clamp(&J, &N, &bias, thr0, &sec, &info), FW_OK);
        if (!(info.beta == FW_R(1.0))) {
            fail_msg("case %d: exact projection clamped by the fractional cap at xdot = 0: leak %.3g,"
                     " floor %.3g", i, (double)info.leak_proj, (double)roundoff);
        }
    }
}

static void test_leak_clamp_refuses_bad_input_with_a_zero_secondary(void **state)
{
    (void)state;
    test_rng_t rng;
    test_rng_seed(&rng, 3005u);
    const fw_mat_t J = random_mat(&rng, 6u, 7u);
    fw_mat_t N;
    ik_svd_t s;
    assert_int_equal(ik_svd(&J, &s), FW_OK);
    assert_int_equal(ik_nullspace_projector(&s, 6u, &N), FW_OK);
    fw_vec_t bias, sec;
    ik_leak_t info;
    const fw_real bad[3] = {(fw_real)NAN, (fw_real)INFINITY, (fw_real)-INFINITY};
    for (int b = 0; b < 3; b++) {
        for (uint32_t k = 0u; k < 7u; k++) {
            (void)fw_vec_zero(&bias, 7u);
            bias.v[(k + 1u) % 7u] = FW_R(1.0);
            bias.v[k] = bad[b];
            assert_int_equal(ik_leak_clamp(&J, &N, &bias, IK_LEAK_THR, &sec, &info), FW_ERR_NANINF);
            for (uint32_t i = 0u; i < 7u; i++) {
                assert_true(sec.v[i] == FW_R(0.0));
            }
            assert_true(info.beta == FW_R(0.0));
        }
    }
    (void)fw_vec_zero(&bias, 6u);
    assert_int_equal(ik_leak_clamp(&J, &N, &bias, IK_LEAK_THR, &sec, &info), FW_ERR_SIZE);
    (void)fw_vec_zero(&bias, 7u);
    assert_int_equal(ik_leak_clamp(&J, &N, &bias, FW_R(0.0), &sec, &info), FW_ERR_ARG);
    assert_int_equal(ik_leak_clamp(&J, &N, &bias, (fw_real)NAN, &sec, &info), FW_ERR_NANINF);
    assert_int_equal(ik_nullspace_projector(&s, 7u, &N), FW_ERR_ARG); /* rank > min(m, n) */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_projector_annihilates_the_task_at_random_configurations),
        cmocka_unit_test(test_projector_annihilates_the_task_at_singular_configurations),
        cmocka_unit_test(test_leak_clamp_holds_the_leak_at_or_below_1e6_for_biases_up_to_1e3),
        cmocka_unit_test(test_fractional_cap_limits_the_leak_to_a_fraction_of_the_task_twist),
        cmocka_unit_test(test_leak_clamp_refuses_bad_input_with_a_zero_secondary),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
