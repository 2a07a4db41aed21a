/*
 * ik_svd_basis.c - orthonormal bases from the Jacobi columns: normalisation and deterministic
 * completion (ik_svd.c).
 *
 * Column c of the result is, in order c = 0, 1, ..., p-1:
 *   - the normalised Jacobi column g_c / ||g_c|| when c < k and ||g_c|| is above the zero-column
 *     threshold, or otherwise
 *   - the canonical vector e_j whose component orthogonal to columns 0..c-1 is largest (first j
 *     on ties). Since sum_j ||(I - Q_c Q_c^T) e_j||^2 = p - c >= 1, that component has norm at
 *     least 1/sqrt(p) >= 0.37, so the completion is always well conditioned;
 * then orthogonalised against columns 0..c-1 twice (modified Gram-Schmidt with one
 * reorthogonalisation pass: "twice is enough", Parlett 1980 / Giraud et al. 2005) and normalised;
 * a singular vector of a converged Jacobi result once (issue 15: it is orthogonal to
 * |cos| <= IK_SVD_TOL = 8 eps before, so one pass leaves rounding-level components only).
 * For a converged Jacobi result the first pass removes only rounding-level components (the
 * columns are orthogonal to IK_SVD_TOL already); a candidate that loses more than half its norm
 * (only possible after FW_ERR_NOCONV) is replaced by a canonical vector, so Q is orthonormal in
 * every case.
 * The thin SVD (ik_svd_thin) stops after column k - 1: the completion columns k..p-1, 61 % of
 * the 3x7 SVD's instructions, are not needed by N = I - V_r V_r^T (ik_nullspace.c) or the DLS.
 */
#include "ik_internal.h"

/* v <- v - sum_{l < c} (q_l . v) q_l, `passes` times (2: MGS2). Returns ||v|| afterwards. */
static fw_real orthogonalise(const fw_mat_t *Q, uint32_t p, uint32_t c, fw_real v[FW_MAT_MAX], uint32_t passes)
{
    for (uint32_t pass = 0u; (pass < passes) && (pass < 2u); pass++) {
        for (uint32_t l = 0u; l < c; l++) {
            fw_real d = FW_R(0.0);
            for (uint32_t r = 0u; r < p; r++) {
                d += Q->a[r][l] * v[r];
            }
            for (uint32_t r = 0u; r < p; r++) {
                v[r] -= d * Q->a[r][l];
            }
        }
    }
    return ik_norm(v, p);
}

/* The canonical vector with the largest component orthogonal to columns 0..c-1 of Q. */
static uint32_t best_canonical(const fw_mat_t *Q, uint32_t p, uint32_t c)
{
    uint32_t best = 0u;
    fw_real best_res = FW_R(-1.0);
    for (uint32_t j = 0u; j < p; j++) {
        fw_real proj = FW_R(0.0); /* ||Q_c^T e_j||^2 = sum_l Q[j][l]^2 */
        for (uint32_t l = 0u; l < c; l++) {
            proj += Q->a[j][l] * Q->a[j][l];
        }
        const fw_real res = FW_R(1.0) - proj;
        if (res > best_res) {
            best_res = res;
            best = j;
        }
    }
    return best;
}

void ik_complete_basis(fw_mat_t *Q, uint32_t p, uint32_t k, uint32_t cols, const fw_real *norm,
                       fw_real zero_norm, bool converged)
{
    /* a converged Jacobi column is orthogonal to the others to |cos| <= IK_SVD_TOL already: one
     * pass brings it to the rounding level; after FW_ERR_NOCONV, and for completion vectors, two */
    uint32_t passes_sv = 2u;
    if (converged) {
        passes_sv = 1u;
    }
    const uint32_t last = (cols < p) ? cols : p;
    for (uint32_t c = 0u; c < last; c++) {
        fw_real v[FW_MAT_MAX] = {FW_R(0.0)};
        fw_real len = FW_R(0.0);
        if ((c < k) && (norm[c] > zero_norm)) {
            for (uint32_t r = 0u; r < p; r++) {
                v[r] = Q->a[r][c] / norm[c];
            }
            len = orthogonalise(Q, p, c, v, passes_sv);
        }
        if (!(len >= FW_R(0.5))) {
            for (uint32_t r = 0u; r < p; r++) {
                v[r] = FW_R(0.0);
            }
            v[best_canonical(Q, p, c)] = FW_R(1.0);
            len = orthogonalise(Q, p, c, v, 2u);
        }
        for (uint32_t r = 0u; r < p; r++) {
            Q->a[r][c] = v[r] / len;
        }
    }
    Q->rows = (uint8_t)p;
    Q->cols = (uint8_t)p;
}
