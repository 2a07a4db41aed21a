/* ctrl_ssm.c - the speed side of speed-and-separation monitoring (ISO/TS 15066 clause 5.5.4,
 * docs/DESIGN.md §8 and §13): one speed-bound function for the LSPB and the vector field.
 *
 * The bound. The supervisor stops at d <= max(r_stop, S_p(v_r)), S_p evaluated at the robot's
 * speed toward the person. The task speed is therefore bounded, every tick, by the largest
 * speed toward the person whose stop radius still fits the conditioned separation d with the
 * release margin m = r_release - r_stop kept (the scenario's C, Z_d, Z_r are inside S_p):
 *   S_p(v) = v_h (T_r + T_s0 + v / a) + v T_r + v^2 / (2 a) + C + Z_d + Z_r <= d - m      (1)
 *   r_stop + v T_r + v^2 / (2 a)                                          <= d - m      (2)
 * (1) <=> v^2 / (2 a) + (v_h / a + T_r) v + (v_h (T_r + T_s0) + C + Z_d + Z_r - d + m) <= 0,
 * (2) <=> v^2 / (2 a) + T_r v - (d - m - r_stop) <= 0; v_allow is the smaller positive root.
 * (2) is the r_stop side of max(r_stop, S_p): a robot that obeys it comes to rest outside
 * r_stop + m by itself, so HOLD is left for a person who moves into the stop band (and for
 * faults), and the speed goes to 0 continuously as d falls to max(r_stop, S_p(0)) + m.
 *
 * The mapping to k (CONTINUOUS). The task's path at k = 1 moves every point of the robot; the
 * speed that S_p sees is the speed toward the person (its v_r). For the TCP and for both end
 * points of every proxy the velocity per unit task rate is J_point dq/dx, dq/dx the IK's own
 * DLS mapping of the path direction (the previous tick's factorization,
 * W_q^-1/2 J~#_lambda W_t^1/2), projected on the direction from each of the person's volumes
 * (the capsules of the last good frame) to the point. A proxy's closest point to a volume lies
 * on its core segment, offset by its radius along that direction, so the link's rotation moves
 * it across the direction, not along it. v_vol = the task's rate at k = 1 x the largest of
 * these toward volume v, and
 *     k = min(1, min_v v_allow(d_v) / v_vol),   d_v = d_cond + (d_volume - d_min):
 * every body part has its own bound at its own separation (conditioned as the closest one), so
 * a switch of the closest body part cannot raise v_r past the bound. The LSPB's rate at k = 1
 * is its planned peak rate (traj_lspb_rate_ref, the rate k scales); the vector field's the upper bound min(twist cap, max(floor,
 * min(k_vf d, v_cap(d)))) of its commanded speed. The telemetry's v_allow is (1)-(2) at d_cond.
 *
 * Agreement with the supervisor. Before the safety step each volume gets its caution radius,
 * the d_v at which v_allow(d_v) = v_vol: m + max(S_p(v_vol), r_stop + v_vol T_r + v_vol^2/(2 a))
 * plus a 1 um rounding guard; the safety step hands the supervisor max_v (r_v - (d_volume -
 * d_min)), the d_cond below which some volume is inside its radius (safety_tick.c). So
 * CAUTION is entered exactly where k < 1, on the same tick, and TRACK always has k = 1. */
#include "ctrl_internal.h"

#define SSM_CAUTION_GUARD_M FW_R(1e-6) /* rounding guard of the caution radius [m] */


fw_real ctrl_ssm_speed_limit(const fw_ctrl_cfg_t *cfg, fw_real d, fw_real margin)
{
    const safety_sp_cfg_t *sp = &cfg->safety.sp;
    if (d != d) { /* NaN */
        return FW_R(0.0); /* an unknown separation allows no motion */
    }
    if (!cfg->safety.sp_enabled || !(d < SAFETY_D_FAR)) {
        return FW_REAL_MAX; /* no S_p, or nobody in the cell */
    }
    const fw_real A = FW_R(1.0) / (FW_R(2.0) * sp->a_stop);
    const fw_real B = sp->v_h / sp->a_stop + sp->T_r;
    const fw_real C = sp->v_h * (sp->T_r + sp->T_s0) + sp->C + sp->Z_d + sp->Z_r - (d - margin);
    if (C >= FW_R(0.0)) {
        return FW_R(0.0); /* even at rest the separation does not allow motion */
    }
    /* positive root of A v^2 + B v + C = 0, in the cancellation-free form 2C / (-B - sqrt(.)) */
    return (FW_R(-2.0) * C) / (B + fw_sqrt(B * B - FW_R(4.0) * A * C));
}

static fw_real ssm_margin(const fw_ctrl_cfg_t *cfg)
{
    return cfg->safety.sup.r_release - cfg->safety.sup.r_stop;
}

/* (2): r_stop + v T_r + v^2 / (2 a) <= d - margin, positive root 2 x / (T_r + sqrt(T_r^2 + 2 x / a)). */
static fw_real stop_radius_speed(const fw_ctrl_cfg_t *cfg, fw_real d, fw_real margin)
{
    const safety_sp_cfg_t *sp = &cfg->safety.sp;
    const fw_real room = d - margin - cfg->safety.sup.r_stop;
    if (!(room > FW_R(0.0))) {
        return FW_R(0.0);
    }
    return (FW_R(2.0) * room) / (sp->T_r + fw_sqrt(sp->T_r * sp->T_r + FW_R(2.0) * room / sp->a_stop));
}

/* The largest term of S_p(v). */
static uint8_t sp_term(const safety_sp_cfg_t *sp, fw_real v)
{
    const fw_real terms[4] = {sp->v_h * (sp->T_r + sp->T_s0 + v / sp->a_stop), v * sp->T_r,
                              (v * v) / (FW_R(2.0) * sp->a_stop), sp->C + sp->Z_d + sp->Z_r};
    uint32_t best = 0u;
    for (uint32_t i = 1u; i < 4u; i++) {
        best = (terms[i] > terms[best]) ? i : best;
    }
    return (uint8_t)(FW_CTRL_SSM_BIND_HUMAN + best);
}

/* v_allow of (1) and (2) at separation d, and the bound that binds. */
fw_real ctrl_ssm_speed_bound(const fw_ctrl_cfg_t *cfg, fw_real d, uint8_t *bind)
{
    *bind = FW_CTRL_SSM_BIND_NONE;
    if (d != d) { /* NaN */
        *bind = FW_CTRL_SSM_BIND_NO_MOTION;
        return FW_R(0.0); /* an unknown separation allows no motion */
    }
    if (!(d < SAFETY_D_FAR)) {
        return FW_REAL_MAX; /* nobody in the cell */
    }
    const fw_real m = ssm_margin(cfg);
    const fw_real v_sp = ctrl_ssm_speed_limit(cfg, d, m);
    const fw_real v_rs = stop_radius_speed(cfg, d, m);
    const fw_real v = fw_min(v_sp, v_rs);
    if (!(v > FW_R(0.0))) {
        *bind = FW_CTRL_SSM_BIND_NO_MOTION;
    } else {
        *bind = (v_rs < v_sp) ? (uint8_t)FW_CTRL_SSM_BIND_R_STOP : sp_term(&cfg->safety.sp, v);
    }
    return v;
}

/* The separation at which v_allow reaches v (the inverse of continuous_bound), plus the guard. */
fw_real ctrl_ssm_caution_radius(const fw_ctrl_cfg_t *cfg, fw_real v)
{
    if (!(v > FW_R(0.0))) {
        return FW_R(0.0); /* nothing moves toward the person: never limited, no caution band */
    }
    const safety_sp_cfg_t *sp = &cfg->safety.sp;
    const fw_real own = cfg->safety.sup.r_stop + v * sp->T_r + (v * v) / (FW_R(2.0) * sp->a_stop);
    fw_real need = own;
    if (cfg->safety.sp_enabled) {
        safety_sp_out_t o;
        const fw_status_t st = safety_sp_eval(sp, v, &o); /* on error S_p = SAFETY_D_FAR */
        need = (st == FW_OK) ? fw_max(own, o.S_p) : SAFETY_D_FAR;
    }
    return ssm_margin(cfg) + need + SSM_CAUTION_GUARD_M;
}

/* The task's path direction per unit rate (B: dir[0..2] [m], dir[3..5] [rad]) and its rate at
 * k = 1 ([1/s] for the LSPB, [m/s] for the vector field's unit direction); rate 0: no motion. */
static fw_real task_direction(const fw_ctrl_t *c, const fw_ctrl_cfg_t *cfg, const kin_frames_t *f,
                              fw_real dir[6])
{
    for (uint32_t i = 0u; i < 6u; i++) {
        dir[i] = FW_R(0.0);
    }
    if (cfg->task == FW_CTRL_TASK_LSPB) {
        for (uint32_t i = 0u; i < 3u; i++) {
            dir[i] = c->lspb.path.dp_B.v[i];
            dir[i + 3u] = c->lspb.path.w_B.v[i];
        }
        return traj_lspb_rate_ref(&c->lspb); /* the planned rate k scales; 0 when done */
    }
    if ((cfg->task != FW_CTRL_TASK_VFIELD) || (c->vfield.phase != TRAJ_VF_APPROACH)) {
        return FW_R(0.0);
    }
    const fw_vec3_t e = fw_v3_sub(c->T_B_goal.p, f->T_B_T.p);
    const fw_real d = fw_v3_norm(e);
    if (!(d > FW_R(1e-9))) {
        return FW_R(0.0);
    }
    for (uint32_t i = 0u; i < 3u; i++) {
        dir[i] = e.v[i] / d;
    }
    /* upper bound of the field's commanded speed (§6.1.1; traj_vfield.c) and the twist cap */
    const traj_vfield_cfg_t *vf = &cfg->vfield;
    const fw_real v_cap = fw_min(vf->v_max * fw_min(FW_R(1.0), d / vf->d_lin), fw_sqrt(FW_R(2.0) * vf->a_max * d));
    const fw_real v_des = fw_max(vf->v_floor, fw_min(vf->k * d, v_cap));
    return fw_min(cfg->caps.v_max, v_des);
}

/* dq per unit task rate: the IK's mapping of the last factorization (ik_step.c). */
static void joint_rate(const fw_ctrl_t *c, const fw_ctrl_cfg_t *cfg, const fw_real dir[6],
                       fw_real dq[FW_CTRL_NJ])
{
    for (uint32_t i = 0u; i < FW_CTRL_NJ; i++) {
        dq[i] = FW_R(0.0);
    }
    const ik_cfg_t *ik = &cfg->ik;
    const ik_svd_t *svd = &c->ik.svd;
    const uint32_t first = (ik->task == IK_TASK_ORIENTATION) ? 3u : 0u;
    const uint32_t m = (ik->task == IK_TASK_FULL) ? 6u : 3u;
    if (!c->ik.initialised || (c->ik.ticks == 0u) || (svd->m != m) || (svd->k == 0u)) {
        return; /* no factorization yet: only the TCP's own motion counts */
    }
    fw_vec_t x;
    fw_vec_t qt;
    (void)fw_vec_zero(&x, m);
    for (uint32_t r = 0u; r < m; r++) {
        const uint32_t src = first + r;
        x.v[r] = fw_sqrt((src < 3u) ? ik->task_w_p : ik->task_w_w) * dir[src];
    }
    fw_real lambda = FW_R(0.0);
    const uint32_t rank = ik_svd_rank(svd, ik->sigma_rank);
    fw_status_t st = ik_damping(&ik->damp, ik_svd_kappa(svd), svd->s[svd->k - 1u], &lambda);
    if (st == FW_OK) {
        st = ik_dls_apply(svd, rank, lambda, ik->sigma_floor, &x, &qt);
    }
    for (uint32_t i = 0u; (i < FW_CTRL_NJ) && (st == FW_OK); i++) {
        dq[i] = qt.v[i] / fw_sqrt(ik->joint_w[i]);
    }
}

/* Speed toward each of the person's volumes (the capsules of the last good frame) of a robot
 * point p_B moving at v_B, along the direction from the volume's core segment to the point
 * (for the closest pair that is the separation direction S_p uses); per[v] keeps the largest. */
static void toward(const fw_ctrl_t *c, const fw_ctrl_cfg_t *cfg, fw_vec3_t p_B, fw_vec3_t v_B,
                   fw_real per[SAFETY_NUM_HUMAN_CAPSULES])
{
    const fw_vec3_t p_W = fw_tf_apply(&cfg->T_W_B, p_B);
    const fw_vec3_t v_W = fw_m3_apply(&cfg->T_W_B.R, v_B);
    const safety_capsule_t *cap = c->safety.human.cap;
    for (uint32_t i = 0u; i < SAFETY_NUM_HUMAN_CAPSULES; i++) {
        if (!cap[i].active) {
            continue;
        }
        const fw_vec3_t ab = fw_v3_sub(cap[i].b, cap[i].a);
        const fw_real L2 = fw_v3_dot(ab, ab);
        const fw_real t = (L2 > FW_R(0.0)) ? fw_clamp(fw_v3_dot(fw_v3_sub(p_W, cap[i].a), ab) / L2, FW_R(0.0), FW_R(1.0))
                                           : FW_R(0.0);
        const fw_vec3_t r = fw_v3_sub(p_W, fw_v3_axpy(cap[i].a, t, ab)); /* volume -> point */
        const fw_real rn = fw_v3_norm(r);
        const fw_real sp = (rn > FW_R(1e-9)) ? (-fw_v3_dot(r, v_W) / rn) : fw_v3_norm(v_W);
        per[i] = fw_max(per[i], fw_isfinite(sp) ? sp : FW_REAL_MAX);
    }
}

/* The largest speed toward each human volume, per unit task rate, of the TCP (velocity dir)
 * and of every proxy's end points under the joint rates dq. Link L's velocity field: v(p) = w_L x p - c_L with
 * w_L = sum_{j<L} z_j dq_j and c_L = sum_{j<L} (z_j dq_j) x o_j (B). */
static void fastest_toward(const fw_ctrl_t *c, const fw_ctrl_cfg_t *cfg, const kin_frames_t *f,
                           const fw_real dir[6], const fw_real dq[FW_CTRL_NJ], fw_real per[SAFETY_NUM_HUMAN_CAPSULES])
{
    fw_vec3_t w[FW_CTRL_NJ + 1u];
    fw_vec3_t cl[FW_CTRL_NJ + 1u];
    w[0] = fw_v3_zero();
    cl[0] = fw_v3_zero();
    for (uint32_t j = 0u; j < FW_CTRL_NJ; j++) {
        const fw_mat3_t *R = &f->T_B_L[j].R;
        const fw_vec3_t zdq = fw_v3_scale(fw_v3(R->m[0][2], R->m[1][2], R->m[2][2]), dq[j]);
        w[j + 1u] = fw_v3_add(w[j], zdq);
        cl[j + 1u] = fw_v3_add(cl[j], fw_v3_cross(zdq, f->T_B_L[j].p));
    }
    for (uint32_t i = 0u; i < SAFETY_NUM_HUMAN_CAPSULES; i++) {
        per[i] = FW_R(0.0);
    }
    toward(c, cfg, f->T_B_T.p, fw_v3(dir[0], dir[1], dir[2]), per);
    const safety_proxy_cfg_t *px = &cfg->safety.proxies;
    for (uint32_t i = 0u; i < SAFETY_MAX_PROXIES; i++) {
        const uint32_t L = (i < px->n) ? (uint32_t)px->p[i].link : 0u;
        if ((L == 0u) || (L > FW_CTRL_NJ)) {
            continue; /* unused slot, or the fixed base */
        }
        const fw_tf_t *T = &f->T_B_L[L - 1u];
        const fw_vec3_t ends[2] = {fw_tf_apply(T, px->p[i].a_L), fw_tf_apply(T, px->p[i].b_L)};
        for (uint32_t e = 0u; e < 2u; e++) {
            const fw_vec3_t v = fw_v3_sub(fw_v3_cross(w[L], ends[e]), cl[L]);
            toward(c, cfg, ends[e], v, per);
        }
    }
}

void ctrl_ssm_prepare(fw_ctrl_t *c, const fw_ctrl_cfg_t *cfg, const kin_frames_t *f,
                      fw_real r_caution_vol[SAFETY_NUM_HUMAN_CAPSULES])
{
    const bool continuous = (cfg->safety.sup.ssm == SAFETY_SSM_CONTINUOUS);
    c->ssm.v_nom = FW_R(0.0);
    for (uint32_t i = 0u; i < SAFETY_NUM_HUMAN_CAPSULES; i++) {
        c->ssm.v_vol[i] = FW_R(0.0);
        /* STOP_ONLY ignores it; the fixed-TCP task (S5) has no task speed: the fixed band */
        r_caution_vol[i] = cfg->safety.sup.r_caution;
    }
    if (!continuous || (cfg->task == FW_CTRL_TASK_FIXED_TCP)) {
        return;
    }
    fw_real dir[6];
    const fw_real rate = (f != NULL) ? task_direction(c, cfg, f, dir) : FW_R(0.0);
    if (rate > FW_R(0.0)) {
        fw_real dq[FW_CTRL_NJ];
        fw_real per[SAFETY_NUM_HUMAN_CAPSULES];
        joint_rate(c, cfg, dir, dq);
        fastest_toward(c, cfg, f, dir, dq, per);
        for (uint32_t i = 0u; i < SAFETY_NUM_HUMAN_CAPSULES; i++) {
            c->ssm.v_vol[i] = rate * per[i];
            c->ssm.v_nom = fw_max(c->ssm.v_nom, c->ssm.v_vol[i]);
        }
    }
    for (uint32_t i = 0u; i < SAFETY_NUM_HUMAN_CAPSULES; i++) {
        r_caution_vol[i] = ctrl_ssm_caution_radius(cfg, c->ssm.v_vol[i]);
    }
}

/* CONTINUOUS: k = min over the person's volumes of v_allow(d_v) / v_vol, d_v the conditioned
 * separation plus the volume's gap over the closest one (d_cond + d_volume - d_min: the
 * conditioning applies to every volume alike). */
static fw_real scale_of(const fw_ctrl_t *c, const fw_ctrl_cfg_t *cfg, const safety_out_t *so, uint8_t *bind)
{
    fw_real k = FW_R(1.0);
    *bind = FW_CTRL_SSM_BIND_NONE;
    for (uint32_t i = 0u; i < SAFETY_NUM_HUMAN_CAPSULES; i++) {
        const fw_real v = c->ssm.v_vol[i];
        const fw_real gap = so->dist.d_capsule[i] - so->dist.min.d;
        if (!(v > FW_R(0.0)) || !(so->dist.d_capsule[i] < SAFETY_D_FAR)) {
            continue; /* nothing moves toward this volume, or it is not there */
        }
        uint8_t b = FW_CTRL_SSM_BIND_NONE;
        const fw_real va = ctrl_ssm_speed_bound(cfg, so->d_cond + fw_max(gap, FW_R(0.0)), &b);
        if (va < k * v) {
            k = va / v;
            *bind = b;
        }
    }
    return fw_clamp(k, FW_R(0.0), FW_R(1.0));
}

ctrl_ssm_out_t ctrl_ssm_bound(fw_ctrl_t *c, const fw_ctrl_cfg_t *cfg, const safety_out_t *so,
                              fw_ctrl_telemetry_t *tel)
{
    ctrl_ssm_out_t o;
    o.k = FW_R(1.0);
    if (cfg->safety.sup.ssm == SAFETY_SSM_CONTINUOUS) {
        uint8_t b = FW_CTRL_SSM_BIND_NONE;
        o.v_allow = ctrl_ssm_speed_bound(cfg, so->d_cond, &b); /* at the closest volume (telemetry) */
        o.k = scale_of(c, cfg, so, &o.bind);
    } else {
        /* STOP_ONLY: the bound of (1) caps the vector field's TCP speed; the LSPB picks its
         * resume speed from it (ctrl_task.c) */
        o.v_allow = ctrl_ssm_speed_limit(cfg, so->d_cond, ssm_margin(cfg));
        o.bind = !(o.v_allow < FW_REAL_MAX) ? (uint8_t)FW_CTRL_SSM_BIND_NONE
                 : ((o.v_allow > FW_R(0.0)) ? sp_term(&cfg->safety.sp, o.v_allow)
                                            : (uint8_t)FW_CTRL_SSM_BIND_NO_MOTION);
    }
    tel->v_allow = fw_min(o.v_allow, FW_R(1e3));
    tel->ssm_k = o.k;
    tel->ssm_bind = o.bind;
    tel->v_ssm_nom = c->ssm.v_nom;
    tel->r_caution_eff = FW_R(1e-6) * (fw_real)so->sup.r_caution_eff_um;
    return o;
}
