/*
 * ik_step.c - one IK tick: task-priority composition (§3.3.3 - §3.3.6; docs/DESIGN.md §6)
 *
 *     J_t  = S J                          task rows (full / translation / orientation-only §3.3.6)
 *     J~   = W_t^1/2 J_t W_q^-1/2         task metric (§3.3.4), joint weights (§4.5.2)
 *     J~   = U S V^T                      ik_svd; rank r, kappa, w, m_u on J~ (§3.3.4)
 *     qdot_task = W_q^-1/2 J~#_lambda W_t^1/2 xdot_t          = W^-1 J^T (J W^-1 J^T + l^2 I)^-1
 *     N    = W_q^-1/2 (I - V_r V_r^T) W_q^1/2                  J_t N = 0, N^2 = N
 *     bias = posture + joint-limit barrier + repulsion        (§3.3.5)
 *     qdot_sec = beta N bias,  ||J_t qdot_sec|| <= LEAK_THR  (§3.3.5, §4.5.4, §4.4.7)
 *     qdot = qdot_task + qdot_sec -> ik_saturate               (§3.3.3)
 */
#include <stddef.h>

#include "ik.h"
#include "ik_internal.h"
#include "kin.h"

#define NJ PANDA_NUM_JOINTS

static void out_clear(ik_out_t *out, const ik_in_t *in)
{
    for (uint32_t i = 0u; i < NJ; i++) {
        const fw_real qi = (in != NULL) ? in->q[i] : FW_R(0.0);
        out->q_cmd[i] = fw_isfinite(qi) ? qi : FW_R(0.0);
        out->qdot_cmd[i] = FW_R(0.0);
        out->qdot_raw[i] = FW_R(0.0);
        out->qdot_task[i] = FW_R(0.0);
        out->qdot_bias[i] = FW_R(0.0);
        out->qdot_sec[i] = FW_R(0.0);
    }
    for (uint32_t i = 0u; i < 6u; i++) {
        out->sigma[i] = FW_R(0.0);
    }
    out->n_sigma = 0u;
    out->rank = 0u;
    out->svd_sweeps = 0u;
    out->kappa = FW_R(0.0);
    out->w = FW_R(0.0);
    out->m_u = FW_R(0.0);
    out->rho = FW_R(0.0);
    out->lambda = FW_R(0.0);
    out->rank_tol = FW_R(0.0);
    out->gamma = FW_R(0.0);
    out->beta = FW_R(0.0);
    out->leak_pre = FW_R(0.0);
    out->leak_post = FW_R(0.0);
    out->leak_thr = FW_R(0.0);
    out->flags = 0u;
}

static fw_status_t check_inputs(const ik_in_t *in)
{
    if ((in->J.rows != 6u) || (in->J.cols != NJ)) {
        return FW_ERR_SIZE;
    }
    if (!fw_all_finite(in->q, NJ) || !fw_mat_isfinite(&in->J) || !fw_all_finite(in->xdot, 6u) ||
        !fw_all_finite(in->qdot_rep, NJ) || !fw_isfinite(in->posture_gain)) {
        return FW_ERR_NANINF;
    }
    return (in->posture_gain >= FW_R(0.0)) ? FW_OK : FW_ERR_ARG;
}

/* Task rows: J_t (unweighted), J~ (weighted) into ik->Jt, x~ (weighted); ||xdot_t|| unweighted. */
static void build_task(const ik_cfg_t *cfg, const ik_in_t *in, const fw_real sq_w[NJ],
                       fw_mat_t *J_task, ik_t *ik, fw_vec_t *x_w, fw_real *x_norm)
{
    const uint32_t first = (cfg->task == IK_TASK_ORIENTATION) ? 3u : 0u;
    const uint32_t m = (cfg->task == IK_TASK_FULL) ? 6u : 3u;
    const fw_real sp = fw_sqrt(cfg->task_w_p);
    const fw_real sw = fw_sqrt(cfg->task_w_w);
    (void)fw_mat_zero(J_task, m, NJ);
    (void)fw_mat_zero(&ik->Jt, m, NJ);
    (void)fw_vec_zero(x_w, m);
    fw_real x_raw[6] = {FW_R(0.0)};
    for (uint32_t r = 0u; r < m; r++) {
        const uint32_t src = first + r;
        const fw_real rw = (src < 3u) ? sp : sw; /* W_t^1/2 = diag(sqrt(s_p) I3, sqrt(s_w) I3) */
        for (uint32_t c = 0u; c < NJ; c++) {
            J_task->a[r][c] = in->J.a[src][c];
            ik->Jt.a[r][c] = (rw * in->J.a[src][c]) / sq_w[c];
        }
        x_raw[r] = in->xdot[src];
        x_w->v[r] = rw * in->xdot[src];
    }
    *x_norm = ik_norm(x_raw, m);
}

/* qdot_bias = posture + barrier + repulsion [rad/s]. */
static fw_status_t build_bias(const ik_cfg_t *cfg, const ik_in_t *in, ik_out_t *out)
{
    fw_real post[NJ];
    fw_real jl[NJ];
    bool capped = false;
    fw_status_t st = ik_posture(cfg, in->q, in->posture_gain, post, &capped);
    if (st == FW_OK) {
        st = ik_joint_limit_barrier(cfg, in->q, jl);
    }
    if (st != FW_OK) {
        return st;
    }
    if (capped) {
        out->flags |= IK_SAT_POSTURE;
    }
    for (uint32_t i = 0u; i < NJ; i++) {
        out->qdot_bias[i] = (post[i] + jl[i]) + in->qdot_rep[i];
    }
    return FW_OK;
}

/* Singular values, rank, kappa, w, lambda (§3.3.3, §3.3.4). */
static fw_status_t health(const ik_cfg_t *cfg, const ik_t *ik, ik_out_t *out)
{
    const ik_svd_t *svd = &ik->svd;
    out->n_sigma = svd->k;
    out->svd_sweeps = svd->sweeps;
    out->rank_tol = ik_svd_rank_tol(svd, cfg->sigma_rank);
    out->rank = (uint8_t)ik_svd_rank(svd, cfg->sigma_rank);
    fw_real w = FW_R(1.0);
    for (uint32_t i = 0u; (i < svd->k) && (i < 6u); i++) {
        out->sigma[i] = svd->s[i];
        w *= svd->s[i]; /* Yoshikawa w = sqrt(det(J J^T)) = prod sigma_i */
        if ((i < out->rank) && (svd->s[i] < cfg->sigma_floor)) {
            out->flags |= IK_FLAG_FLOOR;
        }
    }
    out->w = w;
    out->kappa = ik_svd_kappa(svd);
    if (out->rank < svd->k) {
        out->flags |= IK_FLAG_RANK;
    }
    const fw_status_t st = ik_damping(&cfg->damp, out->kappa, svd->s[svd->k - 1u], &out->lambda);
    const bool at_max = (cfg->damp.mode == IK_DAMP_S2)
                            ? (out->kappa >= IK_S2_KAPPA_CAP)
                            : ((cfg->damp.mode != IK_DAMP_CONST) &&
                               (out->lambda >= cfg->damp.lambda_max));
    if (at_max) {
        out->flags |= IK_FLAG_DAMP_MAX;
    }
    return st;
}

/* N = W_q^-1/2 N~ W_q^1/2 and the leak-clamped secondary. */
static fw_status_t secondary(const ik_cfg_t *cfg, const ik_in_t *in, const fw_mat_t *J_task,
                             fw_real x_norm, const fw_real sq_w[NJ], ik_t *ik, ik_out_t *out)
{
    fw_status_t st = ik_nullspace_projector(&ik->svd, out->rank, &ik->N);
    if (st != FW_OK) {
        return st;
    }
    for (uint32_t a = 0u; a < NJ; a++) {
        for (uint32_t b = 0u; b < NJ; b++) {
            ik->N.a[a][b] = (ik->N.a[a][b] * sq_w[b]) / sq_w[a];
        }
    }
    fw_vec_t bias;
    fw_vec_t sec;
    fw_real nb[NJ];
    (void)fw_vec_from_array(&bias, NJ, out->qdot_bias);
    ik_mat_vec(&ik->N, NJ, NJ, bias.v, nb);
    /* rounding level of J_t N bias (see ik_leak_threshold). N = I - V_r V_r^T (issue 15) has
     * entry errors of a few eps independent of how much of the bias it removes, so the level
     * scales with ||bias||, not ||N bias||: measured max ||J N b|| / (eps ||J||_F ||b||) = 2.3
     * over 2 x 10^5 Panda Jacobians (3x7 and 6x7, double and float), against the 8 n = 56 here
     * (with ||N b|| the previous sum-form projector exceeded 56 on 0.06 % of them). */
    const fw_real roundoff = ((FW_R(8.0) * (fw_real)NJ) * FW_EPS) * fw_mat_norm_fro(J_task) *
                             ik_norm(bias.v, NJ);
    const fw_real thr = ik_leak_threshold(cfg->leak_thr, cfg->leak_frac, in->leak_frac_active,
                                          x_norm, roundoff);
    ik_leak_t leak;
    st = ik_leak_clamp(J_task, &ik->N, &bias, thr, &sec, &leak);
    if (st != FW_OK) {
        return st;
    }
    for (uint32_t i = 0u; i < NJ; i++) {
        out->qdot_sec[i] = sec.v[i];
    }
    out->leak_pre = leak.leak_pre;
    out->leak_post = leak.leak_post;
    out->leak_thr = leak.thr;
    out->beta = leak.beta;
    if (leak.beta < FW_R(1.0)) {
        out->flags |= IK_SAT_LEAK;
    }
    return FW_OK;
}

fw_status_t ik_init(ik_t *ik, const ik_cfg_t *cfg)
{
    if (ik == NULL) {
        return FW_ERR_ARG;
    }
    ik->initialised = false;
    ik->ticks = 0u;
    ik->last = FW_ERR_STATE;
    (void)fw_mat_zero(&ik->Jt, 6u, NJ);
    (void)fw_mat_identity(&ik->N, NJ);
    const fw_mat_t zero = ik->Jt;
    (void)ik_svd(&zero, &ik->svd);
    const fw_status_t st = ik_cfg_check(cfg, NULL);
    ik->initialised = (st == FW_OK);
    return st;
}

static fw_status_t step_checked(ik_t *ik, const ik_cfg_t *cfg, const ik_in_t *in, ik_out_t *out)
{
    fw_real sq_w[NJ];
    for (uint32_t i = 0u; i < NJ; i++) {
        sq_w[i] = fw_sqrt(cfg->joint_w[i]); /* W_q^1/2 */
    }
    fw_mat_t J_task;
    fw_vec_t x_w;
    fw_real x_norm = FW_R(0.0);
    build_task(cfg, in, sq_w, &J_task, ik, &x_w, &x_norm);
    const fw_status_t svd_st = ik_svd_thin(&ik->Jt, &ik->svd); /* V_r is all N needs */
    if (svd_st == FW_ERR_NOCONV) {
        out->flags |= IK_FLAG_NOCONV; /* reported; the factorization is still orthonormal */
    } else if (svd_st != FW_OK) {
        return svd_st;
    }
    fw_status_t st = health(cfg, ik, out);
    fw_vec_t qt;
    if (st == FW_OK) {
        st = ik_dls_apply(&ik->svd, out->rank, out->lambda, cfg->sigma_floor, &x_w, &qt);
    }
    if (st == FW_OK) {
        st = ik_manip_dir(&ik->svd, out->rank_tol, &x_w, &out->m_u);
    }
    if (st == FW_OK) {
        st = kin_joint_margin(in->q, &out->rho);
    }
    if (st == FW_OK) {
        st = build_bias(cfg, in, out);
    }
    if (st == FW_OK) {
        st = secondary(cfg, in, &J_task, x_norm, sq_w, ik, out);
    }
    if (st != FW_OK) {
        return st;
    }
    for (uint32_t i = 0u; i < NJ; i++) {
        out->qdot_task[i] = qt.v[i] / sq_w[i]; /* W_q^-1/2 J~# x~ */
        out->qdot_raw[i] = out->qdot_task[i] + out->qdot_sec[i];
    }
    return ik_saturate(cfg, in->q, out->qdot_raw, out->qdot_cmd, out->q_cmd, &out->gamma,
                       &out->flags);
}

fw_status_t ik_step(ik_t *ik, const ik_cfg_t *cfg, const ik_in_t *in, ik_out_t *out)
{
    if (out == NULL) {
        return FW_ERR_ARG;
    }
    out_clear(out, in);
    fw_status_t st = FW_OK;
    if ((ik == NULL) || (cfg == NULL) || (in == NULL)) {
        st = FW_ERR_ARG;
    } else if (!ik->initialised) {
        st = FW_ERR_STATE;
    } else {
        st = ik_cfg_check(cfg, NULL);
        if (st == FW_OK) {
            st = check_inputs(in);
        }
        if (st == FW_OK) {
            st = step_checked(ik, cfg, in, out);
        }
        /* last line of defence: never a non-finite command */
        if ((st == FW_OK) && (!fw_all_finite(out->qdot_cmd, NJ) ||
                              !fw_all_finite(out->q_cmd, NJ))) {
            st = FW_ERR_NANINF;
        }
        ik->ticks++;
        ik->last = st;
    }
    if (st != FW_OK) {
        out_clear(out, in);
    }
    return st;
}
