/* sim_human.c - a synthetic person reaching into the cell and withdrawing (see sim.h). */
#include "sim.h"

/* Anthropometry of the synthetic person [m] (adult, roughly 50th percentile). */
#define HIP_HEIGHT FW_R(0.95)
#define ABD_HEIGHT FW_R(1.10)
#define SPINE_HEIGHT FW_R(1.35)
#define SHOULDER_HEIGHT FW_R(1.42)
#define HEAD_HEIGHT FW_R(1.62)
#define HALF_SHOULDER FW_R(0.20)
#define UPPER_ARM FW_R(0.30)
#define FOREARM FW_R(0.27)

void sim_human_cfg_default(sim_human_cfg_t *cfg)
{
    cfg->stand_W = fw_v3(FW_R(0.45), FW_R(-1.00), FW_R(0.0));
    cfg->reach_W = fw_v3(FW_R(0.42), FW_R(-0.45), FW_R(1.20));
    cfg->t_reach = FW_R(2.0);
    cfg->d_reach = FW_R(1.0);
    cfg->d_hold = FW_R(1.0);
    cfg->d_withdraw = FW_R(1.0);
    cfg->phase = FW_R(0.0);
    cfg->rate_hz = FW_R(30.0);
    cfg->T_W_S.R = fw_m3_rot_z(FW_R(-135.0) * FW_PI / FW_R(180.0)); /* §5.1.1 */
    cfg->T_W_S.p = fw_v3(FW_R(-0.20), FW_R(-0.40), FW_R(0.705));
    cfg->dropout_every = 0u;
}

/* Reach fraction r(t) in [0, 1]: 0 at rest, 1 at the reach point. */
static fw_real reach_fraction(const sim_human_cfg_t *cfg, fw_real t)
{
    const fw_real tl = t - cfg->phase - cfg->t_reach;
    if (tl <= FW_R(0.0)) {
        return FW_R(0.0);
    }
    if (tl < cfg->d_reach) {
        return fw_smoothstep(tl / cfg->d_reach);
    }
    const fw_real tw = tl - cfg->d_reach - cfg->d_hold;
    if (tw <= FW_R(0.0)) {
        return FW_R(1.0);
    }
    return (tw < cfg->d_withdraw) ? FW_R(1.0) - fw_smoothstep(tw / cfg->d_withdraw) : FW_R(0.0);
}

/* Two-link arm: elbow for shoulder S and wrist W (|W - S| clamped to the arm's reach), in the
 * plane spanned by S->W and the downward vertical, below the line. */
static void arm(fw_vec3_t S, fw_vec3_t W_goal, fw_vec3_t *E, fw_vec3_t *W)
{
    fw_vec3_t d = fw_v3_sub(W_goal, S);
    fw_real L = fw_v3_norm(d);
    const fw_real L_max = UPPER_ARM + FOREARM - FW_R(1e-3);
    const fw_real L_min = FW_R(0.10);
    const fw_vec3_t u = fw_v3_normalize(d, FW_R(1e-9));
    L = fw_clamp(L, L_min, L_max);
    *W = fw_v3_axpy(S, L, u);
    /* distance along u to the elbow's foot point and the elbow's offset from the line */
    const fw_real a = (UPPER_ARM * UPPER_ARM - FOREARM * FOREARM + L * L) / (FW_R(2.0) * L);
    const fw_real h = fw_sqrt(fw_max(UPPER_ARM * UPPER_ARM - a * a, FW_R(0.0)));
    /* bend direction: the part of "down" orthogonal to u (fallback: +x when u is vertical) */
    const fw_vec3_t down = fw_v3(FW_R(0.0), FW_R(0.0), FW_R(-1.0));
    fw_vec3_t n = fw_v3_sub(down, fw_v3_scale(u, fw_v3_dot(down, u)));
    n = fw_v3_normalize(n, FW_R(1e-6));
    if (fw_v3_norm(n) == FW_R(0.0)) {
        n = fw_v3(FW_R(1.0), FW_R(0.0), FW_R(0.0));
    }
    *E = fw_v3_axpy(fw_v3_axpy(S, a, u), h, n);
}

void sim_human_pose_W(const sim_human_cfg_t *cfg, fw_real t, fw_vec3_t p_W[SAFETY_NUM_SKEL_JOINTS])
{
    const fw_real x = cfg->stand_W.v[0];
    const fw_real y = cfg->stand_W.v[1];
    const fw_real z0 = cfg->stand_W.v[2];
    /* facing +y: the person's right is +x */
    p_W[SAFETY_J_HC] = fw_v3(x, y, z0 + HIP_HEIGHT);
    p_W[SAFETY_J_ABD] = fw_v3(x, y, z0 + ABD_HEIGHT);
    p_W[SAFETY_J_SPINE] = fw_v3(x, y, z0 + SPINE_HEIGHT);
    p_W[SAFETY_J_SC] = fw_v3(x, y, z0 + SHOULDER_HEIGHT);
    p_W[SAFETY_J_HEAD] = fw_v3(x, y, z0 + HEAD_HEIGHT);
    p_W[SAFETY_J_RS] = fw_v3(x + HALF_SHOULDER, y, z0 + SHOULDER_HEIGHT);
    p_W[SAFETY_J_LS] = fw_v3(x - HALF_SHOULDER, y, z0 + SHOULDER_HEIGHT);
    /* the left arm hangs, slightly forward */
    const fw_vec3_t l_goal = fw_v3_add(p_W[SAFETY_J_LS], fw_v3(FW_R(0.0), FW_R(0.10), FW_R(-0.55)));
    arm(p_W[SAFETY_J_LS], l_goal, &p_W[SAFETY_J_LE], &p_W[SAFETY_J_LW]);
    /* the right wrist moves between its rest point and the reach point */
    const fw_vec3_t r_rest = fw_v3_add(p_W[SAFETY_J_RS], fw_v3(FW_R(0.0), FW_R(0.10), FW_R(-0.55)));
    const fw_real r = reach_fraction(cfg, t);
    const fw_vec3_t r_goal = fw_v3_axpy(r_rest, r, fw_v3_sub(cfg->reach_W, r_rest));
    arm(p_W[SAFETY_J_RS], r_goal, &p_W[SAFETY_J_RE], &p_W[SAFETY_J_RW]);
}

bool sim_human_frame(const sim_human_cfg_t *cfg, fw_real t, fw_real dt, uint32_t *last_seq,
                     safety_skeleton_t *frame)
{
    /* frame k is due at t_k = k / rate; it is delivered on the first tick with t >= t_k */
    const fw_real k_due = fw_floor(t * cfg->rate_hz + FW_R(1e-6));
    if (!(k_due >= FW_R(0.0)) || (k_due > FW_R(4.0e9))) {
        return false;
    }
    const uint32_t k = (uint32_t)k_due;
    if ((*last_seq != UINT32_MAX) && (k <= *last_seq)) {
        return false;
    }
    (void)dt;
    *last_seq = k;
    const fw_real t_k = (fw_real)k / cfg->rate_hz;
    fw_vec3_t p_W[SAFETY_NUM_SKEL_JOINTS];
    sim_human_pose_W(cfg, t_k, p_W);
    const fw_tf_t T_S_W = fw_tf_inverse(&cfg->T_W_S);
    for (uint32_t j = 0u; j < SAFETY_NUM_SKEL_JOINTS; j++) {
        frame->p_S[j] = fw_tf_apply(&T_S_W, p_W[j]);
    }
    const fw_real t_us = t_k * FW_R(1e6) + FW_R(0.5);
    frame->t_us = (int64_t)t_us;
    frame->seq = k;
    frame->joint_mask = ((uint32_t)1u << SAFETY_NUM_SKEL_JOINTS) - 1u;
    frame->valid = !((cfg->dropout_every != 0u) && ((k % cfg->dropout_every) == (cfg->dropout_every - 1u)));
    return true;
}
