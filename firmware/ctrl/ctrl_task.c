/* ctrl_task.c - the reference sample of each primary task (stage 5 of the tick): vector field
 * (§6.1.1), LSPB with its position loop (§3.4.2, Table 6.6), pose lock (§3.3.6); and the task
 * twist (stage 6): the overrun gain, the norm caps and the rate limiter (§3.4.3). */
#include "ctrl_internal.h"
#include "fw_so3.h"

fw_tf_t ctrl_goal_pose_B(const fw_ctrl_cfg_t *cfg, fw_vec3_t goal_p_W, const fw_mat3_t *R_B_keep)
{
    const fw_tf_t T_B_W = fw_tf_inverse(&cfg->T_W_B);
    fw_tf_t T;
    T.p = fw_tf_apply(&T_B_W, goal_p_W);
    T.R = cfg->goal_keep_orientation ? *R_B_keep : fw_m3_mul(&T_B_W.R, &cfg->goal_R_W);
    return T;
}

fw_status_t ctrl_goal_check(const fw_ctrl_cfg_t *cfg, fw_vec3_t goal_p_W)
{
    if (!fw_v3_isfinite(goal_p_W)) {
        return FW_ERR_NANINF;
    }
    const fw_tf_t T_B_W = fw_tf_inverse(&cfg->T_W_B);
    const fw_vec3_t p_B = fw_tf_apply(&T_B_W, goal_p_W);
    const fw_vec3_t shoulder_B = fw_v3(FW_R(0.0), FW_R(0.0), PANDA_MDH[0].d);
    const bool reachable = fw_v3_norm(fw_v3_sub(p_B, shoulder_B)) <= cfg->reach_max;
    return (reachable && (goal_p_W.v[2] >= cfg->z_min_W)) ? FW_OK : FW_ERR_RANGE;
}

fw_status_t ctrl_task_start(fw_ctrl_t *c, const fw_ctrl_cfg_t *cfg, const fw_tf_t *T_B_tcp)
{
    c->done_count = 0u;
    c->completed = false;
    switch (cfg->task) {
    case FW_CTRL_TASK_VFIELD:
        traj_vfield_reset(&c->vfield);
        return FW_OK;
    case FW_CTRL_TASK_LSPB: {
        traj_goal_t goal;
        goal.T_B_start = *T_B_tcp;
        goal.T_B_goal = c->T_B_goal;
        return traj_lspb_init(&c->lspb, &cfg->lspb, &goal);
    }
    case FW_CTRL_TASK_FIXED_TCP:
        c->T_B_lock = *T_B_tcp; /* S5: hold the TCP where it is */
        return FW_OK;
    default:
        return FW_ERR_ARG;
    }
}

static fw_status_t vfield_twist(fw_ctrl_t *c, const fw_ctrl_cfg_t *cfg, const fw_tf_t *T,
                                const safety_sup_out_t *gate, const ctrl_ssm_out_t *ssm, fw_real raw[6],
                                fw_ctrl_telemetry_t *tel)
{
    traj_vfield_in_t in;
    traj_vfield_out_t out;
    in.p_B = T->p;
    in.R_B = T->R;
    in.p_tgt_B = c->T_B_goal.p;
    in.R_tgt_B = c->T_B_goal.R;
    in.hold = !gate->task_enabled; /* the supervisor gate: zero twist, timers frozen */
    const fw_status_t st = traj_vfield_step(&c->vfield, &in, &out);
    /* the field's speed, scaled by the supervisor and by the SSM bound (direction kept):
     * CONTINUOUS the time scale k of the fastest point toward the person (ctrl_ssm.c),
     * STOP_ONLY a cap of the TCP speed at v_allow */
    const fw_real v = gate->speed_scale * fw_v3_norm(out.v_B);
    const bool continuous = (cfg->safety.sup.ssm == SAFETY_SSM_CONTINUOUS);
    fw_real k = (v > ssm->v_allow) ? ssm->v_allow / v : FW_R(1.0);
    if (continuous) {
        /* k scales the speed the field commands after the twist cap (the speed k was computed
         * for, ctrl_ssm.c): k min(1, cap / v); k = 1 leaves the field as it is */
        k = (ssm->k < FW_R(1.0)) ? ssm->k * ((v > cfg->caps.v_max) ? cfg->caps.v_max / v : FW_R(1.0))
                                 : FW_R(1.0);
    }
    for (uint32_t i = 0u; i < 3u; i++) {
        raw[i] = k * gate->speed_scale * out.v_B.v[i];
        raw[i + 3u] = gate->speed_scale * out.w_B.v[i];
    }
    tel->traj_phase = (uint8_t)out.phase;
    tel->d_goal = out.d;
    tel->p_W_des = fw_tf_apply(&cfg->T_W_B, c->T_B_goal.p);
    c->completed = c->completed || out.complete;
    return st;
}

static fw_status_t lspb_twist(fw_ctrl_t *c, const fw_ctrl_cfg_t *cfg, const fw_tf_t *T,
                              const safety_sup_out_t *gate, const ctrl_ssm_out_t *ssm, fw_real raw[6],
                              fw_ctrl_telemetry_t *tel)
{
    traj_lspb_out_t out;
    const bool continuous = (cfg->safety.sup.ssm == SAFETY_SSM_CONTINUOUS);
    fw_status_t st_lim = FW_OK; /* a refused speed bound on resume is reported (MON_TASK_ERR) */
    if (!continuous && (gate->from == SAFETY_MODE_HOLD) && (gate->mode == SAFETY_MODE_RECOVERY)) {
        /* STOP_ONLY resume (§3.4.2): the rest of the move is re-planned from (s, 0) on this
         * tick, with its speed bounded by what the separation allows (ctrl_ssm.c), so the
         * resumed motion does not raise S_p above the distance and stop again. */
        traj_lspb_cfg_t lim = cfg->lspb;
        lim.v_max = fw_clamp(ssm->v_allow, FW_R(0.01), cfg->lspb.v_max);
        st_lim = traj_lspb_set_limits(&c->lspb, &lim);
    }
    /* Pause semantics (§3.4.2, §4.4.6): the phase s decelerates and then holds while the gate
     * is closed; the LSPB's own jerk-limited re-plan is the resume, so speed_scale is not
     * applied on top of it (that would break the s <-> time relation). CONTINUOUS: the phase
     * runs on the time-scaled clock k of the SSM bound (traj_scale.c); the path is the same. */
    fw_status_t st = continuous ? traj_lspb_step_scaled(&c->lspb, !gate->task_enabled, ssm->k, &out)
                                : traj_lspb_step(&c->lspb, !gate->task_enabled, &out);
    fw_real e[6];
    if (st == FW_OK) {
        st = kin_pose_error(&out.T_B_des, T, FW_PI, e);
    }
    if (st != FW_OK) {
        for (uint32_t i = 0u; i < 6u; i++) {
            raw[i] = FW_R(0.0);
        }
        return st;
    }
    /* v = v_ff + K_p (p(s) - p), w = w_ff + K_w log(R(s) R^T)   (Table 6.6 position loop).
     * The loop closes only while the gate is open: with the gate closed (HOLD, FAULT) the
     * twist is the pause's own feed-forward alone, so a pose error left by a joint-space stop
     * (hold-last-safe in FAULT) is not pulled back while the robot must hold (issue 13
     * campaign, seed 136: 0.03 m/s of TCP motion in HOLD toward the old path point with the
     * person 0.15 m away); it is corrected once the task runs again. */
    const fw_real k_p = gate->task_enabled ? cfg->k_pos : FW_R(0.0);
    const fw_real k_w = gate->task_enabled ? cfg->k_rot : FW_R(0.0);
    for (uint32_t i = 0u; i < 3u; i++) {
        raw[i] = out.v_B.v[i] + k_p * e[i];
        raw[i + 3u] = out.w_B.v[i] + k_w * e[i + 3u];
    }
    const fw_real d_goal = fw_v3_norm(fw_v3_sub(c->T_B_goal.p, T->p));
    /* Completion (Table 6.6): at s = 1, inside the acceptance sphere for dwell + final hold. */
    const uint32_t n_done = (uint32_t)fw_ceil((cfg->t_dwell + cfg->t_hold) / cfg->dt - FW_R(1e-6));
    if ((out.phase == TRAJ_LSPB_DONE) && (d_goal <= cfg->accept_radius)) {
        c->done_count = (c->done_count < n_done) ? (c->done_count + 1u) : c->done_count;
    } else {
        c->done_count = 0u;
    }
    c->completed = c->completed || (c->done_count >= n_done);
    tel->s = out.s;
    tel->sdot = out.sdot;
    tel->traj_phase = (uint8_t)out.phase;
    tel->d_goal = d_goal;
    tel->p_W_des = fw_tf_apply(&cfg->T_W_B, out.T_B_des.p);
    return st_lim;
}

static fw_status_t lock_twist(fw_ctrl_t *c, const fw_ctrl_cfg_t *cfg, const fw_tf_t *T, fw_real raw[6],
                              fw_ctrl_telemetry_t *tel)
{
    uint32_t violation = 0u;
    const fw_status_t st = ik_lock_twist(&cfg->lock, IK_TASK_FULL, &c->T_B_lock, T, raw, &violation);
    tel->d_goal = fw_v3_norm(fw_v3_sub(c->T_B_lock.p, T->p));
    tel->p_W_des = fw_tf_apply(&cfg->T_W_B, c->T_B_lock.p);
    return st;
}

fw_status_t ctrl_task_reference(fw_ctrl_t *c, const fw_ctrl_cfg_t *cfg, const fw_tf_t *T_B_tcp,
                                const safety_sup_out_t *gate, const ctrl_ssm_out_t *ssm, fw_real raw[6],
                                fw_ctrl_telemetry_t *tel)
{
    for (uint32_t i = 0u; i < 6u; i++) {
        raw[i] = FW_R(0.0);
    }
    fw_status_t st;
    switch (cfg->task) {
    case FW_CTRL_TASK_VFIELD: st = vfield_twist(c, cfg, T_B_tcp, gate, ssm, raw, tel); break;
    case FW_CTRL_TASK_LSPB: st = lspb_twist(c, cfg, T_B_tcp, gate, ssm, raw, tel); break;
    case FW_CTRL_TASK_FIXED_TCP: st = lock_twist(c, cfg, T_B_tcp, raw, tel); break;
    default: st = FW_ERR_ARG; break;
    }
    if (st != FW_OK) {
        for (uint32_t i = 0u; i < 6u; i++) {
            raw[i] = FW_R(0.0); /* a failed time law asks for no motion */
        }
    }
    return st;
}

fw_status_t ctrl_task_shape(fw_ctrl_t *c, const fw_ctrl_cfg_t *cfg, const fw_real raw[6], fw_real eta,
                            fw_real xdot[6], fw_ctrl_telemetry_t *tel)
{
    fw_real scaled[6];
    for (uint32_t i = 0u; i < 6u; i++) {
        scaled[i] = eta * raw[i];
    }
    fw_real capped[6];
    const fw_status_t st_cap = traj_twist_caps(&cfg->caps, scaled, capped, NULL);
    bool limited = false;
    const fw_status_t st_rate = traj_rate_step(&c->rate, capped, xdot, &limited);
    for (uint32_t i = 0u; i < 6u; i++) {
        tel->xdot[i] = xdot[i];
    }
    return (st_cap != FW_OK) ? st_cap : st_rate;
}
