/* tests/ik/test_svd.c - ik_svd properties in every build (double, float, ASan): matrices with known
 * singular values, reconstruction and orthonormality for every shape, the zero matrix, scale
 * invariance, determinism, the sweep bound, rank, and refusal of bad input.
 * (The 10^4-matrix comparison with Eigen is tests/ik/test_svd_eigen.cpp, double only.)
 *
 * Float bounds (stated): singular values within 2e-6 s_0, reconstruction 5e-6 ||A||,
 * orthonormality 5e-6 (about 40 float ulps; float eps = 1.2e-7). */
#include "test_support.h"

#include "ik_test_util.h"

#define TOL_S TOL(1e-13, 2e-6)
#define TOL_REC TOL(1e-13, 5e-6)
#define TOL_ORTH TOL(1e-13, 5e-6)

/* Random orthogonal n x n in double: Gram-Schmidt (twice) of a Gaussian matrix. */
static void random_orthogonal_d(test_rng_t *rng, uint32_t n, double Q[7][7])
{
    memset(Q, 0, sizeof(double) * 49u);
    for (uint32_t c = 0u; c < n; c++) {
        double v[7];
        for (uint32_t r = 0u; r < n; r++) {
            v[r] = test_rng_normal(rng);
        }
        for (int pass = 0; pass < 2; pass++) {
            for (uint32_t l = 0u; l < c; l++) {
                double d = 0.0;
                for (uint32_t r = 0u; r < n; r++) {
                    d += Q[r][l] * v[r];
                }
                for (uint32_t r = 0u; r < n; r++) {
                    v[r] -= d * Q[r][l];
                }
            }
        }
        double len = 0.0;
        for (uint32_t r = 0u; r < n; r++) {
            len += v[r] * v[r];
        }
        len = sqrt(len);
        for (uint32_t r = 0u; r < n; r++) {
            Q[r][c] = v[r] / len;
        }
    }
}

/* ||U S V^T - A||_F / ||A||_F (or the absolute error for A = 0), evaluated on A / max|a_ij|
 * so that 1e200-scaled matrices do not overflow the reference arithmetic. */
static double recon_err(const fw_mat_t *A, const ik_svd_t *s)
{
    double u[7][7], v[7][7], vt[7][7], us[7][7], a[7][7], r[7][7];
    to_d(&s->U, u);
    to_d(&s->V, v);
    to_d(A, a);
    double amax = 0.0;
    for (uint32_t i = 0u; i < 7u; i++) {
        for (uint32_t j = 0u; j < 7u; j++) {
            amax = fmax(amax, fabs(a[i][j]));
        }
    }
    amax = (amax > 0.0) ? amax : 1.0;
    for (uint32_t i = 0u; i < 7u; i++) {
        for (uint32_t j = 0u; j < 7u; j++) {
            a[i][j] /= amax;
            us[i][j] = (j < s->k) ? u[i][j] * ((double)s->s[j] / amax) : 0.0;
        }
    }
    dtranspose(v, s->n, s->n, vt);
    dmul(us, vt, s->m, s->k, s->n, r);
    for (uint32_t i = 0u; i < s->m; i++) {
        for (uint32_t j = 0u; j < s->n; j++) {
            r[i][j] -= a[i][j];
        }
    }
    const double an = dnorm_fro(a, s->m, s->n);
    const double e = dnorm_fro(r, s->m, s->n);
    return (an > 0.0) ? e / an : e;
}

static void check_factorization(const fw_mat_t *A, const ik_svd_t *s, const char *what, int idx)
{
    const double rec = recon_err(A, s);
    const double ou = orth_err(&s->U), ov = orth_err(&s->V);
    bool sorted = true;
    for (uint32_t i = 0u; i < s->k; i++) {
        sorted = sorted && (s->s[i] >= FW_R(0.0)) && ((i == 0u) || (s->s[i] <= s->s[i - 1u]));
    }
    if (!(rec <= TOL_REC) || !(ou <= TOL_ORTH) || !(ov <= TOL_ORTH) || !sorted ||
        (s->U.rows != A->rows) || (s->V.rows != A->cols)) {
        fail_msg("%s #%d (%ux%u): reconstruction %.3g, ||U'U-I|| %.3g, ||V'V-I|| %.3g, sorted %d",
                 what, idx, A->rows, A->cols, rec, ou, ov, sorted);
    }
}

static void test_svd_recovers_known_singular_values_of_every_shape(void **state)
{
    (void)state;
    test_rng_t rng;
    test_rng_seed(&rng, 1001u);
    double worst = 0.0;
    int idx = 0;
    for (uint32_t m = 1u; m <= 7u; m++) {
        for (uint32_t n = 1u; n <= 7u; n++) {
            for (int rep = 0; rep < 30; rep++, idx++) {
                const uint32_t k = (m < n) ? m : n;
                double Q1[7][7], Q2[7][7], Q2t[7][7], S[7][7] = {{0.0}}, T[7][7], A[7][7];
                random_orthogonal_d(&rng, m, Q1);
                random_orthogonal_d(&rng, n, Q2);
                double s_true[7];
                for (uint32_t i = 0u; i < k; i++) {
                    /* descending, with occasional exact repeats and zeros */
                    const double prev = (i == 0u) ? 1.0 : s_true[i - 1u];
                    const uint32_t pick = test_rng_below(&rng, 4u);
                    s_true[i] = (pick == 0u) ? prev : ((pick == 1u) ? 0.0 : prev * test_rng_uniform(&rng, 0.05, 1.0));
                    if (i > 0u && s_true[i - 1u] == 0.0) {
                        s_true[i] = 0.0;
                    }
                    S[i][i] = s_true[i];
                }
                dmul(Q1, S, m, m, n, T);
                dtranspose(Q2, n, n, Q2t);
                dmul(T, Q2t, m, n, n, A);
                fw_mat_t a;
                (void)fw_mat_zero(&a, m, n);
                for (uint32_t i = 0u; i < m; i++) {
                    for (uint32_t j = 0u; j < n; j++) {
                        a.a[i][j] = (fw_real)A[i][j];
                    }
                }
                ik_svd_t s;
                assert_int_equal(ik_svd(&a, &s), FW_OK);
                for (uint32_t i = 0u; i < k; i++) {
                    const double e = fabs((double)s.s[i] - s_true[i]);
                    worst = fmax(worst, e);
                    if (!(e <= TOL_S * s_true[0])) {
                        fail_msg("case %d (%ux%u): s[%u] = %.17g, expected %.17g", idx, m, n, i,
                                 (double)s.s[i], s_true[i]);
                    }
                }
                check_factorization(&a, &s, "known", idx);
            }
        }
    }
    print_message("worst |s - s_true| / s_0 over %d matrices: %.3g\n", idx, worst);
}

static void test_svd_factorizes_random_and_rank_deficient_matrices(void **state)
{
    (void)state;
    test_rng_t rng;
    test_rng_seed(&rng, 1002u);
    int idx = 0;
    for (uint32_t m = 1u; m <= 7u; m++) {
        for (uint32_t n = 1u; n <= 7u; n++) {
            for (int rep = 0; rep < 30; rep++, idx++) {
                fw_mat_t A = random_mat(&rng, m, n);
                if (rep % 2 == 1) {
                    /* rank r < min(m, n): A = B C */
                    const uint32_t k = (m < n) ? m : n;
                    const uint32_t r = test_rng_below(&rng, k);
                    const fw_mat_t B = random_mat(&rng, m, (r > 0u) ? r : 1u);
                    const fw_mat_t C = random_mat(&rng, (r > 0u) ? r : 1u, n);
                    assert_int_equal(fw_mat_mul(&B, &C, &A), FW_OK);
                    if (r == 0u) {
                        (void)fw_mat_zero(&A, m, n);
                    }
                }
                const fw_real scale = (fw_real)pow(10.0, test_rng_uniform(&rng, -8.0, 3.0));
                (void)fw_mat_scale(&A, scale, &A);
                ik_svd_t s;
                assert_int_equal(ik_svd(&A, &s), FW_OK);
                check_factorization(&A, &s, (rep % 2) ? "rank-deficient" : "gaussian", idx);
            }
        }
    }
}

static void test_svd_of_the_zero_matrix_is_zero_with_identity_bases(void **state)
{
    (void)state;
    for (uint32_t m = 1u; m <= 7u; m++) {
        for (uint32_t n = 1u; n <= 7u; n++) {
            fw_mat_t A;
            ik_svd_t s;
            (void)fw_mat_zero(&A, m, n);
            assert_int_equal(ik_svd(&A, &s), FW_OK);
            for (uint32_t i = 0u; i < s.k; i++) {
                assert_true(s.s[i] == FW_R(0.0));
            }
            assert_true(orth_err(&s.U) == 0.0);
            assert_true(orth_err(&s.V) == 0.0);
            assert_int_equal(ik_svd_rank(&s, FW_R(0.0)), 0);
        }
    }
}

static void test_svd_scales_exactly_with_the_matrix(void **state)
{
    (void)state;
    test_rng_t rng;
    test_rng_seed(&rng, 1003u);
    const double scales[4] = {IS_FLOAT_BUILD ? 1e-30 : 1e-200, IS_FLOAT_BUILD ? 1e30 : 1e200,
                              1e-8, 1e3};
    for (int rep = 0; rep < 50; rep++) {
        const fw_mat_t A = random_mat(&rng, 6u, 7u);
        ik_svd_t s1, s2;
        assert_int_equal(ik_svd(&A, &s1), FW_OK);
        for (int k = 0; k < 4; k++) {
            fw_mat_t B;
            (void)fw_mat_scale(&A, (fw_real)scales[k], &B);
            assert_int_equal(ik_svd(&B, &s2), FW_OK);
            for (uint32_t i = 0u; i < 6u; i++) {
                assert_close((double)s2.s[i] / scales[k], s1.s[i], TOL(1e-13, 2e-6) * s1.s[0]);
            }
            check_factorization(&B, &s2, "scaled", rep);
        }
    }
}

static void test_svd_is_bit_identical_run_to_run(void **state)
{
    (void)state;
    test_rng_t rng;
    test_rng_seed(&rng, 1004u);
    for (int rep = 0; rep < 100; rep++) {
        const uint32_t m = 1u + test_rng_below(&rng, 7u), n = 1u + test_rng_below(&rng, 7u);
        const fw_mat_t A = random_mat(&rng, m, n);
        fw_mat_t A_copy = A;
        ik_svd_t s1, s2;
        memset(&s1, 0xA5, sizeof s1);
        memset(&s2, 0x5A, sizeof s2);
        assert_int_equal(ik_svd(&A, &s1), FW_OK);
        assert_int_equal(ik_svd(&A_copy, &s2), FW_OK);
        /* every field (struct padding is not part of the result) */
        assert_memory_equal(s1.s, s2.s, sizeof s1.s);
        assert_memory_equal(s1.U.a, s2.U.a, sizeof s1.U.a);
        assert_memory_equal(s1.V.a, s2.V.a, sizeof s1.V.a);
        assert_true(s1.U.rows == s2.U.rows && s1.U.cols == s2.U.cols && s1.V.rows == s2.V.rows &&
                    s1.V.cols == s2.V.cols && s1.m == s2.m && s1.n == s2.n && s1.k == s2.k);
        assert_int_equal(s1.sweeps, s2.sweeps);
    }
}

static void test_svd_reports_noconv_at_the_sweep_bound_with_usable_bases(void **state)
{
    (void)state;
    test_rng_t rng;
    test_rng_seed(&rng, 1005u);
    int noconv = 0;
    for (int rep = 0; rep < 50; rep++) {
        const fw_mat_t A = random_mat(&rng, 6u, 7u);
        ik_svd_t s;
        const fw_status_t st = ik_svd_bounded(&A, 1u, &s);
        assert_int_equal(s.sweeps, 1);
        /* one sweep never suffices for a random 6x7: the bound must be reported */
        assert_int_equal(st, FW_ERR_NOCONV);
        noconv++;
        /* still usable: orthonormal bases, sorted non-negative finite singular values */
        assert_le(orth_err(&s.U), TOL_ORTH);
        assert_le(orth_err(&s.V), TOL_ORTH);
        for (uint32_t i = 0u; i < 6u; i++) {
            assert_true(fw_isfinite(s.s[i]) && s.s[i] >= FW_R(0.0));
            assert_true(i == 0u || s.s[i] <= s.s[i - 1u]);
        }
        /* and the full bound converges */
        ik_svd_t full;
        assert_int_equal(ik_svd(&A, &full), FW_OK);
        assert_true(full.sweeps <= IK_SVD_MAX_SWEEPS);
    }
    assert_int_equal(noconv, 50);
    fw_mat_t A = random_mat(&rng, 3u, 3u);
    ik_svd_t s;
    assert_int_equal(ik_svd_bounded(&A, 0u, &s), FW_ERR_ARG);
    assert_int_equal(ik_svd_bounded(&A, IK_SVD_MAX_SWEEPS + 1u, &s), FW_ERR_ARG);
}

static void test_svd_refuses_nan_inf_bad_sizes_and_overflowing_input(void **state)
{
    (void)state;
    test_rng_t rng;
    test_rng_seed(&rng, 1006u);
    const fw_real bad[3] = {(fw_real)NAN, (fw_real)INFINITY, (fw_real)-INFINITY};
    for (int b = 0; b < 3; b++) {
        for (uint32_t pos = 0u; pos < 42u; pos++) {
            fw_mat_t A = random_mat(&rng, 6u, 7u);
            A.a[pos / 7u][pos % 7u] = bad[b];
            ik_svd_t s;
            assert_int_equal(ik_svd(&A, &s), FW_ERR_NANINF);
            for (uint32_t i = 0u; i < FW_MAT_MAX; i++) {
                assert_true(s.s[i] == FW_R(0.0));
            }
            assert_true(orth_err(&s.U) == 0.0 && s.U.rows == 6u);
            assert_true(orth_err(&s.V) == 0.0 && s.V.rows == 7u);
        }
    }
    fw_mat_t A = random_mat(&rng, 3u, 3u);
    ik_svd_t s;
    A.rows = 8u;
    assert_int_equal(ik_svd(&A, &s), FW_ERR_SIZE);
    A.rows = 0u;
    assert_int_equal(ik_svd(&A, &s), FW_ERR_SIZE);
    A = random_mat(&rng, 3u, 3u);
    A.a[1][1] = FW_REAL_MAX / FW_R(2.0);
    assert_int_equal(ik_svd(&A, &s), FW_ERR_RANGE);
    assert_true(s.s[0] == FW_R(0.0));
    assert_int_equal(ik_svd(NULL, &s), FW_ERR_ARG);
    assert_int_equal(ik_svd(&A, NULL), FW_ERR_ARG);
}

static void test_rank_counts_singular_values_above_the_tolerance(void **state)
{
    (void)state;
    test_rng_t rng;
    test_rng_seed(&rng, 1007u);
    for (uint32_t r = 0u; r <= 6u; r++) {
        for (int rep = 0; rep < 20; rep++) {
            fw_mat_t A;
            const fw_mat_t B = random_mat(&rng, 6u, (r > 0u) ? r : 1u);
            const fw_mat_t C = random_mat(&rng, (r > 0u) ? r : 1u, 7u);
            assert_int_equal(fw_mat_mul(&B, &C, &A), FW_OK);
            if (r == 0u) {
                (void)fw_mat_zero(&A, 6u, 7u);
            }
            ik_svd_t s;
            assert_int_equal(ik_svd(&A, &s), FW_OK);
            assert_int_equal(ik_svd_rank(&s, FW_R(0.0)), r);
            /* an explicit threshold above s_0 makes the rank 0, one at s_{r-1}/2 keeps r */
            assert_int_equal(ik_svd_rank(&s, s.s[0] * FW_R(2.0) + FW_R(1.0)), 0);
            if (r > 0u) {
                assert_int_equal(ik_svd_rank(&s, s.s[r - 1u] * FW_R(0.5)), r);
            }
        }
    }
}

/* ik_svd_thin (issue 15): s, U and the first k columns of V bit-identical to ik_svd for every
 * shape, the rest of V zero when m < n (identical to ik_svd when m >= n); and the projector
 * N = I - V_r V_r^T from the thin result equals sum_{i >= r} v_i v_i^T from the full basis
 * within 1e-14 (double) / 2e-6 (float), exactly symmetric. */
static void test_thin_svd_keeps_the_singular_vectors_bit_for_bit(void **state)
{
    (void)state;
    test_rng_t rng;
    test_rng_seed(&rng, 1515u);
    double worst_n = 0.0;
    for (int it = 0; it < 4000; it++) {
        const uint32_t m = 1u + test_rng_below(&rng, 7u);
        const uint32_t n = 1u + test_rng_below(&rng, 7u);
        fw_mat_t A = random_mat(&rng, m, n);
        if ((it % 5) == 0) { /* rank deficient: a repeated column */
            for (uint32_t r = 0u; r < m; r++) {
                A.a[r][n - 1u] = A.a[r][0];
            }
        }
        ik_svd_t f, t;
        assert_int_equal(ik_svd(&A, &f), ik_svd_thin(&A, &t));
        assert_true(f.full);
        assert_int_equal(t.full, m >= n);
        assert_int_equal(t.k, f.k);
        assert_int_equal(t.sweeps, f.sweeps);
        assert_memory_equal(t.s, f.s, sizeof f.s);
        for (uint32_t r = 0u; r < m; r++) {
            assert_memory_equal(t.U.a[r], f.U.a[r], sizeof(fw_real) * m);
        }
        for (uint32_t r = 0u; r < n; r++) {
            for (uint32_t c = 0u; c < n; c++) {
                if ((c < f.k) || (m >= n)) {
                    assert_memory_equal(&t.V.a[r][c], &f.V.a[r][c], sizeof(fw_real));
                } else {
                    assert_true(t.V.a[r][c] == FW_R(0.0));
                }
            }
        }
        const uint32_t rank = ik_svd_rank(&t, FW_R(0.0));
        fw_mat_t N;
        assert_int_equal(ik_nullspace_projector(&t, rank, &N), FW_OK);
        for (uint32_t a = 0u; a < n; a++) {
            for (uint32_t b = 0u; b < n; b++) {
                double acc = 0.0;
                for (uint32_t i = rank; i < n; i++) {
                    acc += (double)f.V.a[a][i] * (double)f.V.a[b][i];
                }
                worst_n = fmax(worst_n, fabs((double)N.a[a][b] - acc));
                assert_true(N.a[a][b] == N.a[b][a]);
            }
        }
    }
    printf("    largest |(I - V_r V_r^T) - sum_{i>=r} v_i v_i^T|: %.3g\n", worst_n);
    assert_le(worst_n, TOL(1e-14, 2e-6));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_svd_recovers_known_singular_values_of_every_shape),
        cmocka_unit_test(test_svd_factorizes_random_and_rank_deficient_matrices),
        cmocka_unit_test(test_svd_of_the_zero_matrix_is_zero_with_identity_bases),
        cmocka_unit_test(test_svd_scales_exactly_with_the_matrix),
        cmocka_unit_test(test_svd_is_bit_identical_run_to_run),
        cmocka_unit_test(test_svd_reports_noconv_at_the_sweep_bound_with_usable_bases),
        cmocka_unit_test(test_svd_refuses_nan_inf_bad_sizes_and_overflowing_input),
        cmocka_unit_test(test_rank_counts_singular_values_above_the_tolerance),
        cmocka_unit_test(test_thin_svd_keeps_the_singular_vectors_bit_for_bit),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
