/*
 * ik_nullspace.c - exact null-space projector from the SVD and the leak guard (§3.3.5, §4.4.7,
 * §4.5.4; docs/DESIGN.md §6 and §12.2).
 *
 * The thesis' N = I - J#_lambda J is not a projector when lambda > 0:
 * J N = U diag(s lambda^2 / (s^2 + lambda^2)) V^T (docs/DESIGN.md §12.2). We use the projector onto the
 * numerical null space of the SVD instead:
 *     N = I - V_r V_r^T = sum_{i >= r} v_i v_i^T,   r = numerical rank (ik_svd_rank),
 * formed as I - V_r V_r^T from the r singular vectors (a thin SVD suffices),
 * so J N = sum_{i >= r} s_i u_i v_i^T with every s_i (i >= r) below the rank tolerance
 * max(sigma_tol, max(m, n) eps s_0): ||J N|| is at the rounding level, N = N^T = N^2.
 *
 * Leak guard (§3.3.5, §4.5.4): l = ||J N qdot_bias||; if l > thr the secondary is scaled by
 *     beta = min(1, thr / (l + delta))
 * and the leak re-measured on the scaled vector, so the bound holds for the numbers actually
 * commanded, not only in exact arithmetic.
 */
#include <stddef.h>

#include "ik.h"
#include "ik_internal.h"

/* delta of §4.5.4 relative to the threshold: the scaled leak is thr l / (l + delta) < thr, a
 * margin of delta / (l + delta) that covers the rounding of the re-measurement. */
#define LEAK_DELTA_REL FW_R(1e-3)
/* Further halvings when rounding still leaves the re-measured leak above thr (then zero). */
#define LEAK_RETRIES 3u

fw_status_t ik_nullspace_projector(const ik_svd_t *svd, uint32_t rank, fw_mat_t *N)
{
    const uint32_t n = svd->n;
    if ((n < 1u) || (n > FW_MAT_MAX) || (rank > svd->k)) {
        const fw_status_t st = fw_mat_zero(N, n, n);
        return (st != FW_OK) ? st : FW_ERR_ARG;
    }
    N->rows = (uint8_t)n;
    N->cols = (uint8_t)n;
    for (uint32_t a = n; a < FW_MAT_MAX; a++) { /* the padding stays zero (fw_mat_t) */
        for (uint32_t b = 0u; b < FW_MAT_MAX; b++) {
            N->a[a][b] = FW_R(0.0);
            N->a[b][a] = FW_R(0.0);
        }
    }
    /* N[a][b] = delta_ab - sum_{i < rank} V[a][i] V[b][i] (issue 15: from V_r, r <= 6 columns,
     * instead of the n - r completion columns): the products commute and are summed in the same
     * order for (a, b) and (b, a), so N is symmetric bit for bit; computed for a <= b and
     * mirrored. Equal to sum_{i >= r} v_i v_i^T up to rounding (V orthonormal). */
    for (uint32_t a = 0u; a < n; a++) {
        for (uint32_t b = a; b < n; b++) {
            fw_real acc = FW_R(0.0);
            for (uint32_t i = 0u; i < rank; i++) {
                acc += svd->V.a[a][i] * svd->V.a[b][i];
            }
            const fw_real v = ((a == b) ? FW_R(1.0) : FW_R(0.0)) - acc;
            N->a[a][b] = v;
            N->a[b][a] = v;
        }
    }
    return FW_OK;
}

fw_status_t ik_leak(const fw_mat_t *J, const fw_vec_t *v, fw_real *leak)
{
    *leak = FW_R(0.0);
    if ((J->rows < 1u) || (J->rows > FW_MAT_MAX) || (J->cols > FW_MAT_MAX) || (v->n != J->cols)) {
        return FW_ERR_SIZE;
    }
    if (!fw_mat_isfinite(J) || !fw_vec_isfinite(v)) {
        return FW_ERR_NANINF;
    }
    fw_real r[FW_MAT_MAX] = {FW_R(0.0)};
    ik_mat_vec(J, J->rows, J->cols, v->v, r);
    *leak = ik_norm(r, J->rows);
    return fw_isfinite(*leak) ? FW_OK : FW_ERR_RANGE;
}

fw_real ik_leak_threshold(fw_real leak_thr, fw_real leak_frac, bool frac_active,
                          fw_real xdot_norm, fw_real roundoff)
{
    if (!frac_active) {
        return leak_thr;
    }
    /* §4.4.7: ||J N qdot_rep|| <= lambda_leak ||xdot_task||, never above LEAK_THR, never below
     * the rounding level of an exact projection, and always > 0 (with a zero task twist and a
     * zero bias both of those are 0, and the clamp needs a positive threshold). */
    return fw_min(leak_thr, fw_max(fw_max(leak_frac * xdot_norm, roundoff), FW_R(1e-30)));
}

static void clear_leak(fw_vec_t *qdot_sec, uint32_t n, ik_leak_t *info)
{
    (void)fw_vec_zero(qdot_sec, (n >= 1u) ? n : 1u);
    info->leak_pre = FW_R(0.0);
    info->leak_proj = FW_R(0.0);
    info->leak_post = FW_R(0.0);
    info->thr = FW_R(0.0);
    info->beta = FW_R(0.0);
}

fw_status_t ik_leak_clamp(const fw_mat_t *J, const fw_mat_t *N, const fw_vec_t *qdot_bias,
                          fw_real thr, fw_vec_t *qdot_sec, ik_leak_t *info)
{
    const uint32_t n = J->cols;
    clear_leak(qdot_sec, (n <= FW_MAT_MAX) ? n : 1u, info);
    if ((n < 1u) || (n > FW_MAT_MAX) || (N->rows != n) || (N->cols != n) || (qdot_bias->n != n)) {
        return FW_ERR_SIZE;
    }
    if (!fw_isfinite(thr) || !fw_mat_isfinite(N) || !fw_vec_isfinite(qdot_bias)) {
        return FW_ERR_NANINF;
    }
    if (!(thr > FW_R(0.0))) {
        return FW_ERR_ARG;
    }
    fw_status_t st = ik_leak(J, qdot_bias, &info->leak_pre);
    fw_vec_t proj;
    (void)fw_vec_zero(&proj, n);
    ik_mat_vec(N, n, n, qdot_bias->v, proj.v); /* N qdot_bias */
    if (st == FW_OK) {
        st = ik_leak(J, &proj, &info->leak_proj);
    }
    if (st != FW_OK) {
        clear_leak(qdot_sec, n, info);
        return st;
    }
    fw_real beta = FW_R(1.0);
    if (info->leak_proj > thr) {
        beta = thr / (info->leak_proj + (LEAK_DELTA_REL * thr)); /* §4.5.4 */
    }
    fw_real leak_post = FW_R(0.0);
    bool ok = false;
    for (uint32_t attempt = 0u; (attempt <= LEAK_RETRIES) && !ok; attempt++) {
        for (uint32_t i = 0u; i < n; i++) {
            qdot_sec->v[i] = beta * proj.v[i];
        }
        if (beta == FW_R(1.0)) {
            leak_post = info->leak_proj; /* 1 x proj is proj bit for bit: the same leak, not remeasured */
            st = FW_OK;
        } else {
            st = ik_leak(J, qdot_sec, &leak_post);
        }
        ok = (st == FW_OK) && (leak_post <= thr);
        if (!ok) {
            beta *= FW_R(0.5); /* rounding left it above thr: halve and re-measure */
        }
    }
    if (!ok) {
        beta = FW_R(0.0); /* safe: no secondary at all */
        leak_post = FW_R(0.0);
        (void)fw_vec_zero(qdot_sec, n);
    }
    info->leak_post = leak_post;
    info->thr = thr;
    info->beta = beta;
    return FW_OK;
}
