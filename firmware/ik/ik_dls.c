/*
 * ik_dls.c - damping schedules and the damped least-squares inverse from the SVD (§3.3.3,
 * §3.3.4, §6.1.1, S2), docs/DESIGN.md §6.
 *
 *     J#_lambda = V diag(f_i) U^T,   f_i = s~_i / (s~_i^2 + lambda^2),   s~_i = max(s_i, sigma_floor)
 *
 * equals J^T (J J^T + lambda^2 I)^-1 for lambda > 0 (and floor 0); every f_i <= 1 / (2 lambda),
 * so ||J#||_2 <= 1 / (2 lambda) and ||J# xdot|| <= ||xdot|| / (2 lambda) whatever the
 * configuration. f_i is evaluated as 1 / (s~ + (lambda / s~) lambda): the same value without
 * forming s~^2 or lambda^2, which could underflow.
 */
#include <stddef.h>

#include "ik.h"
#include "ik_internal.h"

fw_real ik_svd_kappa(const ik_svd_t *svd)
{
    const fw_real s_max = svd->s[0];
    const fw_real s_min = svd->s[(svd->k > 0u) ? (svd->k - 1u) : 0u];
    /* numerically singular (s_min at or below the automatic rank tolerance) or A = 0 */
    if (!(s_max > FW_R(0.0)) || !(s_min > ik_svd_rank_tol(svd, FW_R(0.0)))) {
        return IK_KAPPA_MAX;
    }
    return s_max / s_min; /* < 1 / (max(m, n) eps) < IK_KAPPA_MAX */
}

fw_status_t ik_damp_cfg_check(const ik_damp_cfg_t *cfg, const char **why)
{
    const char *reason = NULL;
    const fw_real v[6] = {cfg->lambda_min, cfg->lambda_max, cfg->kappa_ok,
                          cfg->kappa_hi,   cfg->sigma_lo,   cfg->sigma_hi};
    fw_status_t st = FW_ERR_ARG;
    if (!fw_all_finite(v, 6u)) {
        reason = "damping: lambda, kappa and sigma bounds must be finite";
        st = FW_ERR_NANINF;
    } else if ((cfg->mode != IK_DAMP_CONST) && (cfg->mode != IK_DAMP_KAPPA) &&
               (cfg->mode != IK_DAMP_SIGMA_MIN) && (cfg->mode != IK_DAMP_S2)) {
        reason = "damping: unknown mode";
    } else if (!(cfg->lambda_min >= FW_R(0.0)) || !(cfg->lambda_max >= cfg->lambda_min)) {
        reason = "damping: need 0 <= lambda_min <= lambda_max";
    } else if (!(cfg->kappa_ok >= FW_R(1.0)) || !(cfg->kappa_hi > cfg->kappa_ok)) {
        reason = "damping: need 1 <= kappa_ok < kappa_hi";
    } else if (!(cfg->sigma_lo >= FW_R(0.0)) || !(cfg->sigma_hi > cfg->sigma_lo)) {
        reason = "damping: need 0 <= sigma_lo < sigma_hi";
    } else {
        st = FW_OK;
    }
    if (why != NULL) {
        *why = reason;
    }
    return st;
}

fw_status_t ik_damping(const ik_damp_cfg_t *cfg, fw_real kappa, fw_real sigma_min,
                       fw_real *lambda)
{
    *lambda = FW_R(0.0);
    const fw_status_t st = ik_damp_cfg_check(cfg, NULL);
    if (st != FW_OK) {
        return st;
    }
    if (!fw_isfinite(kappa) || !fw_isfinite(sigma_min)) {
        return FW_ERR_NANINF;
    }
    const fw_real span = cfg->lambda_max - cfg->lambda_min;
    switch (cfg->mode) {
    case IK_DAMP_KAPPA: {
        /* §3.3.3: lambda = lambda_min + (lambda_max - lambda_min) s((kappa - k_ok)/(k_hi - k_ok)) */
        const fw_real x = (kappa - cfg->kappa_ok) / (cfg->kappa_hi - cfg->kappa_ok);
        *lambda = cfg->lambda_min + (span * fw_smoothstep(x));
        break;
    }
    case IK_DAMP_SIGMA_MIN: {
        /* §6.1.1: lambda(sigma_min) monotone decreasing in [lambda_min, lambda_max]; the same C1
         * blend: lambda_max at sigma_min <= sigma_lo, lambda_min at sigma_min >= sigma_hi. */
        const fw_real x = (cfg->sigma_hi - sigma_min) / (cfg->sigma_hi - cfg->sigma_lo);
        *lambda = cfg->lambda_min + (span * fw_smoothstep(x));
        break;
    }
    case IK_DAMP_S2:
        /* S2 (§6.1.2): lambda = 0.12 + 0.003 min(cond(J_lin), 400) */
        *lambda = IK_S2_LAMBDA0 + (IK_S2_SLOPE * fw_min(kappa, IK_S2_KAPPA_CAP));
        break;
    case IK_DAMP_CONST:
    default:
        *lambda = cfg->lambda_min;
        break;
    }
    return FW_OK;
}

fw_status_t ik_dls_factors(const ik_svd_t *svd, uint32_t rank, fw_real lambda,
                           fw_real sigma_floor, fw_real f[FW_MAT_MAX])
{
    for (uint32_t i = 0u; i < FW_MAT_MAX; i++) {
        f[i] = FW_R(0.0);
    }
    if ((rank > svd->k) || (svd->k > FW_MAT_MAX) || !fw_isfinite(lambda) ||
        !fw_isfinite(sigma_floor) || (lambda < FW_R(0.0)) || (sigma_floor < FW_R(0.0))) {
        return FW_ERR_ARG;
    }
    for (uint32_t i = 0u; i < rank; i++) {
        const fw_real st = fw_max(svd->s[i], sigma_floor); /* §3.3.3 floor */
        if (!(st > FW_R(0.0))) {
            continue; /* cannot happen for i < rank (s_i > rank tolerance >= 0) */
        }
        const fw_real fi = FW_R(1.0) / (st + ((lambda / st) * lambda));
        if (!fw_isfinite(fi)) {
            for (uint32_t j = 0u; j < FW_MAT_MAX; j++) {
                f[j] = FW_R(0.0);
            }
            return FW_ERR_RANGE;
        }
        f[i] = fi;
    }
    return FW_OK;
}

fw_status_t ik_dls_inverse(const ik_svd_t *svd, uint32_t rank, fw_real lambda,
                           fw_real sigma_floor, fw_mat_t *J_pinv)
{
    const uint32_t m = svd->m;
    const uint32_t n = svd->n;
    fw_status_t st = fw_mat_zero(J_pinv, n, m);
    fw_real f[FW_MAT_MAX];
    if (st == FW_OK) {
        st = ik_dls_factors(svd, rank, lambda, sigma_floor, f);
    }
    if (st != FW_OK) {
        return st;
    }
    /* J#[a][b] = sum_i V[a][i] f_i U[b][i] */
    for (uint32_t a = 0u; a < n; a++) {
        for (uint32_t b = 0u; b < m; b++) {
            fw_real acc = FW_R(0.0);
            for (uint32_t i = 0u; i < rank; i++) {
                acc += (svd->V.a[a][i] * f[i]) * svd->U.a[b][i];
            }
            J_pinv->a[a][b] = acc;
        }
    }
    return FW_OK;
}

fw_status_t ik_dls_apply(const ik_svd_t *svd, uint32_t rank, fw_real lambda, fw_real sigma_floor,
                         const fw_vec_t *xdot, fw_vec_t *qdot)
{
    const uint32_t m = svd->m;
    const uint32_t n = svd->n;
    fw_status_t st = fw_vec_zero(qdot, n);
    if ((st == FW_OK) && (xdot->n != m)) {
        st = FW_ERR_SIZE;
    }
    fw_real f[FW_MAT_MAX];
    if (st == FW_OK) {
        st = ik_dls_factors(svd, rank, lambda, sigma_floor, f);
    }
    if ((st == FW_OK) && !fw_vec_isfinite(xdot)) {
        st = FW_ERR_NANINF;
    }
    if (st != FW_OK) {
        return st;
    }
    fw_real c[FW_MAT_MAX] = {FW_R(0.0)};
    for (uint32_t i = 0u; i < rank; i++) {
        fw_real acc = FW_R(0.0); /* c_i = f_i u_i^T xdot */
        for (uint32_t r = 0u; r < m; r++) {
            acc += svd->U.a[r][i] * xdot->v[r];
        }
        c[i] = f[i] * acc;
    }
    ik_mat_vec(&svd->V, n, rank, c, qdot->v); /* qdot = V_r c */
    if (!fw_vec_isfinite(qdot)) {
        (void)fw_vec_zero(qdot, n);
        return FW_ERR_RANGE;
    }
    return FW_OK;
}

fw_status_t ik_manip_dir(const ik_svd_t *svd, fw_real rank_tol, const fw_vec_t *xdot,
                         fw_real *m_u)
{
    *m_u = FW_R(0.0);
    const uint32_t m = svd->m;
    if ((xdot->n != m) || (m > FW_MAT_MAX)) {
        return FW_ERR_SIZE;
    }
    if (!fw_vec_isfinite(xdot) || !fw_isfinite(rank_tol)) {
        return FW_ERR_NANINF;
    }
    const fw_real norm = ik_norm(xdot->v, m);
    const fw_real tol = fw_max(rank_tol, ik_svd_rank_tol(svd, FW_R(0.0)));
    if (!(norm > FW_R(0.0)) || !(tol > FW_R(0.0))) {
        return FW_OK; /* no direction, or A = 0: m_u = 0 */
    }
    /* m_u^-2 = sum_i (u_i . u)^2 / max(s_i, tol)^2 over all m columns of U (s_i = 0 for i >= k). */
    fw_real t[FW_MAT_MAX] = {FW_R(0.0)};
    for (uint32_t i = 0u; i < m; i++) {
        fw_real c = FW_R(0.0);
        for (uint32_t r = 0u; r < m; r++) {
            c += svd->U.a[r][i] * (xdot->v[r] / norm);
        }
        const fw_real s = (i < svd->k) ? svd->s[i] : FW_R(0.0);
        t[i] = c / fw_max(s, tol);
    }
    const fw_real inv = ik_norm(t, m); /* ||J^+ u|| with the floored singular values */
    *m_u = (inv > FW_R(0.0)) ? (FW_R(1.0) / inv) : FW_R(0.0);
    if (!fw_isfinite(*m_u)) {
        *m_u = FW_R(0.0);
    }
    return FW_OK;
}
