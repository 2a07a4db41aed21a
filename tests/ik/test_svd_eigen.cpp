/* tests/ik/test_svd_eigen.cpp - ik_svd against Eigen's JacobiSVD on 10,045 seeded matrices of
 * every shape m, n in 1..7: Gaussian, rank-deficient, repeated singular values, wide dynamic
 * range, column/row-graded and zero matrices, overall scales 1e-8 .. 1e3 (double build only).
 *
 * Acceptance (docs/DESIGN.md §6, issue 3):
 *   |s_i - s_i_ref| <= 1e-12 max(s_0, tiny)     ||U S V^T - A||_F <= 1e-12 ||A||_F
 *   ||U^T U - I||_F <= 1e-12, ||V^T V - I||_F <= 1e-12, s sorted descending, no FW_ERR_NOCONV.
 * Graded matrices G = B D (kappa(B) < 30, D spanning 10 decades) are also checked for high
 * relative accuracy, |s_i - s_i_ref| <= 1e-12 s_i_ref against Eigen's JacobiSVD in long double
 * (whose own error on them is ~2e-14): a bound that a merely normwise-accurate SVD (error
 * ~ eps s_0) can miss by 1e4, and that Eigen's double JacobiSVD misses (errors up to 4e-11 on
 * such matrices), while one-sided Jacobi keeps ~1e-13. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

/* GCC's -Wmaybe-uninitialized fires inside Eigen's triangular products (a known false
 * positive); silence it for Eigen's headers only. */
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <Eigen/Dense>
#pragma GCC diagnostic pop
#include <algorithm>

/* cmocka.h has no extern "C" of its own; the C headers above are already included, so only the
 * declarations end up inside this block. */
extern "C" {
#include "test_support.h"
}
#include "ik.h"

using MatD = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic>;
using MatL = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;

static const double TOL_REL = 1e-12;
static const double TINY = 1e-300;

enum Kind { GAUSS = 0, RANK_DEF, REPEATED, WIDE_RANGE, GRADED, ZERO, NUM_KINDS };
static const char *const KIND_NAME[NUM_KINDS] = {"gaussian", "rank-deficient", "repeated",
                                                 "wide-range", "graded", "zero"};
/* matrices per shape and kind: 49 shapes x 205 = 10,045 */
static const int PER_KIND[NUM_KINDS] = {60, 45, 40, 30, 29, 1};

typedef struct {
    double worst_s, worst_rec, worst_orth, worst_graded_rel;
    unsigned max_sweeps;
    int count;
} stats_t;

static MatD gaussian(test_rng_t *rng, int r, int c)
{
    MatD M(r, c);
    for (int i = 0; i < r; i++) {
        for (int j = 0; j < c; j++) {
            M(i, j) = test_rng_normal(rng);
        }
    }
    return M;
}

static MatD random_orthogonal(test_rng_t *rng, int n)
{
    Eigen::HouseholderQR<MatD> qr(gaussian(rng, n, n));
    return qr.householderQ() * MatD::Identity(n, n);
}

/* A random matrix of the given kind, before the overall scale. */
static MatD make_matrix(test_rng_t *rng, Kind kind, int m, int n)
{
    const int k = std::min(m, n);
    switch (kind) {
    case RANK_DEF: {
        const int r = (int)test_rng_below(rng, (uint32_t)k); /* 0 .. k-1 */
        if (r == 0) {
            return MatD::Zero(m, n);
        }
        return gaussian(rng, m, r) * gaussian(rng, r, n);
    }
    case REPEATED: {
        /* clusters of equal singular values: {1, 1, 0.5, 0.5, 0.5, 1e-3, 0} style */
        MatD S = MatD::Zero(m, n);
        const double levels[4] = {1.0, 0.5, 1e-3, 0.0};
        int lvl = 0;
        for (int i = 0; i < k; i++) {
            if ((i > 0) && (test_rng_below(rng, 3u) == 0u) && (lvl < 3)) {
                lvl++;
            }
            S(i, i) = levels[lvl];
        }
        return random_orthogonal(rng, m) * S * random_orthogonal(rng, n).transpose();
    }
    case WIDE_RANGE: {
        MatD M = gaussian(rng, m, n);
        for (int i = 0; i < m; i++) {
            for (int j = 0; j < n; j++) {
                M(i, j) *= pow(10.0, test_rng_uniform(rng, -6.0, 0.0));
            }
        }
        return M;
    }
    case GRADED: {
        /* G = B D along the short dimension: columns of A (m >= n) or rows of A (m < n) */
        MatD B;
        do {
            B = gaussian(rng, std::max(m, n), k);
            Eigen::JacobiSVD<MatD> sv(B);
            const double kb = sv.singularValues()(0) / sv.singularValues()(k - 1);
            if (kb < 30.0) {
                break;
            }
        } while (true);
        MatD D = MatD::Zero(k, k);
        for (int i = 0; i < k; i++) {
            D(i, i) = pow(10.0, -10.0 * (double)i / (double)std::max(k - 1, 1));
        }
        const MatD G = B * D;
        return (m >= n) ? G : MatD(G.transpose());
    }
    case ZERO:
        return MatD::Zero(m, n);
    case GAUSS:
    default:
        return gaussian(rng, m, n);
    }
}

static fw_mat_t to_fw(const MatD &A)
{
    fw_mat_t a;
    (void)fw_mat_zero(&a, (uint32_t)A.rows(), (uint32_t)A.cols());
    for (int i = 0; i < A.rows(); i++) {
        for (int j = 0; j < A.cols(); j++) {
            a.a[i][j] = A(i, j);
        }
    }
    return a;
}

static MatD from_fw(const fw_mat_t &a)
{
    MatD M(a.rows, a.cols);
    for (int i = 0; i < a.rows; i++) {
        for (int j = 0; j < a.cols; j++) {
            M(i, j) = a.a[i][j];
        }
    }
    return M;
}

static void print_matrix(const MatD &A)
{
    for (int i = 0; i < A.rows(); i++) {
        fprintf(stderr, "  [");
        for (int j = 0; j < A.cols(); j++) {
            fprintf(stderr, " %.17g", A(i, j));
        }
        fprintf(stderr, " ]\n");
    }
}

static void check_one(const MatD &A, Kind kind, int m, int n, int idx, stats_t *st)
{
    const int k = std::min(m, n);
    const fw_mat_t a = to_fw(A);
    ik_svd_t svd;
    const fw_status_t status = ik_svd(&a, &svd);
    const MatD U = from_fw(svd.U);
    const MatD V = from_fw(svd.V);
    Eigen::JacobiSVD<MatD> ref(A);
    const Eigen::VectorXd s_ref = ref.singularValues();
    const double s0 = std::max(s_ref(0), TINY);
    double err_s = 0.0;
    bool sorted = true;
    for (int i = 0; i < k; i++) {
        err_s = std::max(err_s, fabs(svd.s[i] - s_ref(i)) / s0);
        sorted = sorted && (svd.s[i] >= 0.0) && ((i == 0) || (svd.s[i] <= svd.s[i - 1]));
    }
    MatD S = MatD::Zero(m, n);
    for (int i = 0; i < k; i++) {
        S(i, i) = svd.s[i];
    }
    const double a_norm = A.norm();
    const double rec = (U * S * V.transpose() - A).norm();
    const double err_rec = (a_norm > 0.0) ? rec / a_norm : rec;
    const double orth = std::max((U.transpose() * U - MatD::Identity(m, m)).norm(),
                                 (V.transpose() * V - MatD::Identity(n, n)).norm());
    double graded_rel = 0.0;
    if (kind == GRADED) {
        Eigen::JacobiSVD<MatL> ref_l(A.cast<long double>());
        for (int i = 0; i < k; i++) {
            const double sl = (double)ref_l.singularValues()(i);
            graded_rel = std::max(graded_rel, fabs(svd.s[i] - sl) / sl);
        }
    }
    const bool ok = (status == FW_OK) && (U.rows() == m) && (U.cols() == m) && (V.rows() == n) &&
                    (V.cols() == n) && (svd.k == k) && sorted && (err_s <= TOL_REL) &&
                    (err_rec <= TOL_REL) && (orth <= TOL_REL) && (graded_rel <= TOL_REL);
    if (!ok) {
        fprintf(stderr, "failing %s matrix #%d (%dx%d):\n", KIND_NAME[kind], idx, m, n);
        print_matrix(A);
        fail_msg("%s #%d %dx%d: status %s, sweeps %u, sorted %d, |s - s_ref|/s0 = %.3g, "
                 "rec = %.3g, orth = %.3g, graded rel = %.3g (tol %.0e)",
                 KIND_NAME[kind], idx, m, n, fw_status_name(status), svd.sweeps, sorted, err_s,
                 err_rec, orth, graded_rel, TOL_REL);
    }
    st->worst_s = std::max(st->worst_s, err_s);
    st->worst_rec = std::max(st->worst_rec, err_rec);
    st->worst_orth = std::max(st->worst_orth, orth);
    st->worst_graded_rel = std::max(st->worst_graded_rel, graded_rel);
    st->max_sweeps = std::max(st->max_sweeps, (unsigned)svd.sweeps);
    st->count++;
}

static void test_svd_matches_eigen_on_10045_matrices_of_every_shape(void **state)
{
    (void)state;
    test_rng_t rng;
    test_rng_seed(&rng, 0x5eed5fdULL);
    stats_t st = {0.0, 0.0, 0.0, 0.0, 0u, 0};
    int idx = 0;
    for (int m = 1; m <= 7; m++) {
        for (int n = 1; n <= 7; n++) {
            for (int kind = 0; kind < NUM_KINDS; kind++) {
                for (int rep = 0; rep < PER_KIND[kind]; rep++) {
                    const double scale = pow(10.0, test_rng_uniform(&rng, -8.0, 3.0));
                    const MatD A = make_matrix(&rng, (Kind)kind, m, n) * scale;
                    check_one(A, (Kind)kind, m, n, idx, &st);
                    idx++;
                }
            }
        }
    }
    assert_true(st.count >= 10000);
    print_message("%d matrices: worst |s - s_ref|/s0 %.3g, reconstruction %.3g, orthonormality "
                  "%.3g, graded relative %.3g, max sweeps %u (bound %u)\n",
                  st.count, st.worst_s, st.worst_rec, st.worst_orth, st.worst_graded_rel,
                  st.max_sweeps, IK_SVD_MAX_SWEEPS);
}

/* Panda-like 6x7 and 3x7 Jacobian shapes with one column scaled toward zero (a wrist
 * singularity being approached): sigma_min must track the reference down to 1e-12 s_0. */
static void test_svd_tracks_a_vanishing_singular_value_to_1e12(void **state)
{
    (void)state;
    test_rng_t rng;
    test_rng_seed(&rng, 42u);
    stats_t st = {0.0, 0.0, 0.0, 0.0, 0u, 0};
    for (int rep = 0; rep < 200; rep++) {
        const int m = (rep % 2 == 0) ? 6 : 3;
        MatD A = gaussian(&rng, m, 7);
        /* make row m-1 a combination of the others plus a vanishing perturbation */
        const double eps_dir = pow(10.0, test_rng_uniform(&rng, -14.0, -1.0));
        const MatD row = A.topRows(m - 1).transpose() * gaussian(&rng, m - 1, 1) +
                         eps_dir * gaussian(&rng, 7, 1);
        A.row(m - 1) = row.transpose();
        check_one(A, GAUSS, m, 7, rep, &st);
    }
    print_message("near-singular 6x7/3x7: worst |s - s_ref|/s0 %.3g, max sweeps %u\n", st.worst_s,
                  st.max_sweeps);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_svd_matches_eigen_on_10045_matrices_of_every_shape),
        cmocka_unit_test(test_svd_tracks_a_vanishing_singular_value_to_1e12),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
