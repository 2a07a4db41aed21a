/*
 * ik_svd.c - SVD of an m x n matrix (m, n <= 7) by one-sided (Hestenes) Jacobi (docs/DESIGN.md §6).
 *
 * G is A (m >= n) or A^T (m < n): p x k with p = max(m, n) rows and k = min(m, n) columns.
 * Plane rotations from the right orthogonalise the columns of G, G W = U_k S with W orthogonal,
 * so for m >= n: A = U_k S W^T (U = U_k completed, V = W) and for m < n: A^T = U_k S W^T, i.e.
 * A = W S U_k^T (U = W, V = U_k completed).
 *
 * One-sided Jacobi on the columns of G computes every singular value of G = B D (D diagonal,
 * B well conditioned) to high relative accuracy (Demmel & Veselic 1992), not only to eps s_0:
 * the rotation only ever combines two columns, the test is relative (|cos| of the pair) and the
 * singular values are the final column norms.
 *
 * Rotation (Rutishauser 1966; Demmel & Veselic 1992, Alg. 4.1): for columns g_i, g_j with
 *     alpha = ||g_i||^2, beta = ||g_j||^2, gamma = g_i . g_j,
 *     zeta = (beta - alpha) / (2 gamma),  t = sign(zeta) / (|zeta| + sqrt(1 + zeta^2)),
 *     c = 1 / sqrt(1 + t^2),  s = c t,
 *     g_i <- c g_i - s g_j,  g_j <- s g_i + c g_j,
 * which makes g_i . g_j = 0 with the smaller of the two possible angles (|theta| <= pi/4).
 * t is evaluated as sign(zeta) 2|gamma| / (|beta - alpha| + sqrt((beta - alpha)^2 + 4 gamma^2))
 * (the same quotient times |2 gamma|; no overflow in the scaled problem, see jacobi_tan).
 *
 * Scaling: A is divided by max |a_ij| first (and s multiplied back at the end), so squares of
 * column norms neither overflow nor underflow for any finite A with max |a_ij| <= FW_REAL_MAX/8.
 */
#include <stddef.h>

#include "ik.h"
#include "ik_internal.h"

/* In the scaled problem (max |g_rc| = 1, so s_0 >= 1) a column with ||g|| <= eps^2 is treated
 * as exactly zero: it is never rotated and its singular vector comes from the basis completion.
 * Its whole contribution to A is below eps^2 max|a_ij|, far under the rounding level. */
#define SVD_ZERO_COL (FW_EPS * FW_EPS)
#define SVD_ZERO_COL2 (SVD_ZERO_COL * SVD_ZERO_COL)

/* Sizes, sweeps and s = 0 (m, n out of range: 1 x 1). */
static void set_sizes(ik_svd_t *out, uint32_t m, uint32_t n)
{
    const bool ok = (m >= 1u) && (m <= FW_MAT_MAX) && (n >= 1u) && (n <= FW_MAT_MAX);
    const uint32_t mm = ok ? m : 1u;
    const uint32_t nn = ok ? n : 1u;
    out->m = (uint8_t)mm;
    out->n = (uint8_t)nn;
    out->k = (uint8_t)((mm < nn) ? mm : nn);
    out->sweeps = 0u;
    out->full = true;
    for (uint32_t i = 0u; i < FW_MAT_MAX; i++) {
        out->s[i] = FW_R(0.0);
    }
}

/* The documented output of a refused input: s = 0, U and V identities. */
static fw_status_t refuse(ik_svd_t *out, uint32_t m, uint32_t n, fw_status_t st)
{
    set_sizes(out, m, n);
    (void)fw_mat_identity(&out->U, out->m);
    (void)fw_mat_identity(&out->V, out->n);
    return st;
}

/* Rotate columns i and j of the first `rows` rows of M by (c, s): see the header comment. */
static void rotate_columns(fw_mat_t *M, uint32_t rows, uint32_t i, uint32_t j, fw_real c,
                           fw_real s)
{
    for (uint32_t r = 0u; r < rows; r++) {
        const fw_real gi = M->a[r][i];
        const fw_real gj = M->a[r][j];
        M->a[r][i] = (c * gi) - (s * gj);
        M->a[r][j] = (s * gi) + (c * gj);
    }
}

/* tan of the Jacobi angle, |t| <= 1: t = sign(zeta) / (|zeta| + sqrt(1 + zeta^2)) with
 * zeta = (beta - alpha) / (2 gamma), multiplied through by |2 gamma| (issue 15: one division
 * and one square root instead of three divisions and one; no overflow because in the scaled
 * problem alpha, beta <= p and |gamma| <= p). sign(zeta) < 0 exactly when (beta - alpha) gamma
 * < 0, and zeta = 0 gives t = +1 as before. */
static fw_real jacobi_tan(fw_real alpha, fw_real beta, fw_real gamma)
{
    const fw_real d = beta - alpha;
    const fw_real g2 = FW_R(2.0) * fw_fabs(gamma);
    const fw_real t = g2 / (fw_fabs(d) + fw_sqrt((d * d) + (g2 * g2)));
    return ((d * gamma) < FW_R(0.0)) ? -t : t;
}

/* One cyclic sweep over all pairs (i < j) in row order; returns the number of rotations. */
static uint32_t jacobi_sweep(fw_mat_t *G, fw_mat_t *W, uint32_t p, uint32_t k)
{
    uint32_t rotations = 0u;
    for (uint32_t i = 0u; (i + 1u) < k; i++) {
        for (uint32_t j = i + 1u; j < k; j++) {
            fw_real alpha = FW_R(0.0);
            fw_real beta = FW_R(0.0);
            fw_real gamma = FW_R(0.0);
            for (uint32_t r = 0u; r < p; r++) {
                alpha += G->a[r][i] * G->a[r][i];
                beta += G->a[r][j] * G->a[r][j];
                gamma += G->a[r][i] * G->a[r][j];
            }
            /* ||g|| <= SVD_ZERO_COL and |gamma| <= IK_SVD_TOL ||g_i|| ||g_j||, squared: no square
             * root per pair (issue 15). In the scaled problem alpha, beta <= p and gamma^2 <= p^2,
             * and the squared thresholds (>= 2e-63 in double, 2e-28 in float) are normal numbers. */
            if ((alpha <= SVD_ZERO_COL2) || (beta <= SVD_ZERO_COL2) ||
                ((gamma * gamma) <= ((IK_SVD_TOL * IK_SVD_TOL) * alpha) * beta)) {
                continue; /* zero column or already orthogonal to within the tolerance */
            }
            const fw_real t = jacobi_tan(alpha, beta, gamma);
            const fw_real c = FW_R(1.0) / fw_sqrt(FW_R(1.0) + (t * t));
            const fw_real s = c * t;
            rotate_columns(G, p, i, j, c, s);
            rotate_columns(W, k, i, j, c, s);
            rotations++;
        }
    }
    return rotations;
}

/* Column norms of G into s, then sort descending (selection sort, first maximum wins, so ties
 * keep their order), permuting the columns of G and W alike. */
static void norms_and_sort(fw_mat_t *G, fw_mat_t *W, uint32_t p, uint32_t k, fw_real *s)
{
    for (uint32_t c = 0u; c < k; c++) {
        fw_real acc = FW_R(0.0);
        for (uint32_t r = 0u; r < p; r++) {
            acc += G->a[r][c] * G->a[r][c];
        }
        s[c] = fw_sqrt(acc);
    }
    for (uint32_t pos = 0u; pos < k; pos++) {
        uint32_t best = pos;
        for (uint32_t c = pos + 1u; c < k; c++) {
            if (s[c] > s[best]) {
                best = c;
            }
        }
        if (best != pos) {
            const fw_real ts = s[pos];
            s[pos] = s[best];
            s[best] = ts;
            ik_swap_columns(G, p, pos, best);
            ik_swap_columns(W, k, pos, best);
        }
    }
}

static fw_status_t svd_run(const fw_mat_t *A, uint32_t max_sweeps, bool full, ik_svd_t *out)
{
    if (out == NULL) {
        return FW_ERR_ARG;
    }
    if (A == NULL) {
        return refuse(out, 1u, 1u, FW_ERR_ARG);
    }
    if ((A->rows < 1u) || (A->rows > FW_MAT_MAX) || (A->cols < 1u) || (A->cols > FW_MAT_MAX)) {
        return refuse(out, A->rows, A->cols, FW_ERR_SIZE);
    }
    if ((max_sweeps < 1u) || (max_sweeps > IK_SVD_MAX_SWEEPS)) {
        return refuse(out, A->rows, A->cols, FW_ERR_ARG);
    }
    if (!fw_mat_isfinite(A)) {
        return refuse(out, A->rows, A->cols, FW_ERR_NANINF);
    }
    const uint32_t m = A->rows;
    const uint32_t n = A->cols;
    fw_real amax = FW_R(0.0);
    for (uint32_t r = 0u; r < m; r++) {
        for (uint32_t c = 0u; c < n; c++) {
            amax = fw_max(amax, fw_fabs(A->a[r][c]));
        }
    }
    if (amax > (FW_REAL_MAX / FW_R(8.0))) {
        return refuse(out, m, n, FW_ERR_RANGE);
    }
    /* accepted: U and V are both written below (G zeroed, W the identity), not twice */
    set_sizes(out, m, n);
    const bool tall = (m >= n);
    const uint32_t p = tall ? m : n; /* rows of G */
    const uint32_t k = tall ? n : m; /* columns of G */
    fw_mat_t *G = tall ? &out->U : &out->V; /* p x p storage, G in columns 0..k-1 */
    fw_mat_t *W = tall ? &out->V : &out->U; /* k x k, starts as the identity */
    (void)fw_mat_zero(G, p, p);
    (void)fw_mat_identity(W, k);
    if (amax > FW_R(0.0)) {
        for (uint32_t r = 0u; r < m; r++) {
            for (uint32_t c = 0u; c < n; c++) {
                const fw_real g = A->a[r][c] / amax;
                if (tall) {
                    G->a[r][c] = g;
                } else {
                    G->a[c][r] = g;
                }
            }
        }
    }
    bool converged = false;
    uint32_t sweeps = 0u;
    for (uint32_t sweep = 0u; (sweep < IK_SVD_MAX_SWEEPS) && !converged; sweep++) {
        if (sweep < max_sweeps) {
            sweeps++;
            converged = (jacobi_sweep(G, W, p, k) == 0u);
        }
    }
    out->sweeps = (uint8_t)sweeps;
    norms_and_sort(G, W, p, k, out->s);
    /* Left (m >= n) or right (m < n) singular vectors: g_c / s_c, completed to a basis (or,
     * thin with m < n, only the k right singular vectors: the other columns of V stay zero). */
    const bool thin = !full && !tall; /* U (m >= n) is always completed: ik_manip_dir uses it */
    ik_complete_basis(G, p, k, thin ? k : p, out->s, SVD_ZERO_COL, converged);
    out->full = !thin;
    for (uint32_t c = 0u; c < k; c++) {
        out->s[c] *= amax;
    }
    return converged ? FW_OK : FW_ERR_NOCONV;
}

fw_status_t ik_svd_bounded(const fw_mat_t *A, uint32_t max_sweeps, ik_svd_t *out)
{
    return svd_run(A, max_sweeps, true, out);
}

fw_status_t ik_svd(const fw_mat_t *A, ik_svd_t *out)
{
    return svd_run(A, IK_SVD_MAX_SWEEPS, true, out);
}

fw_status_t ik_svd_thin(const fw_mat_t *A, ik_svd_t *out)
{
    return svd_run(A, IK_SVD_MAX_SWEEPS, false, out);
}

fw_real ik_svd_rank_tol(const ik_svd_t *svd, fw_real sigma_tol)
{
    const uint32_t mn = (svd->m > svd->n) ? svd->m : svd->n;
    const fw_real auto_tol = ((fw_real)mn * FW_EPS) * svd->s[0];
    const fw_real user_tol = (sigma_tol > FW_R(0.0)) ? sigma_tol : FW_R(0.0); /* NaN -> 0 */
    return fw_max(user_tol, auto_tol);
}

uint32_t ik_svd_rank(const ik_svd_t *svd, fw_real sigma_tol)
{
    const fw_real tol = ik_svd_rank_tol(svd, sigma_tol);
    uint32_t r = 0u;
    for (uint32_t i = 0u; (i < svd->k) && (i < FW_MAT_MAX); i++) {
        if (svd->s[i] > tol) {
            r++;
        }
    }
    return r;
}
