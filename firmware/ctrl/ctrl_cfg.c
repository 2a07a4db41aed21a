/* ctrl_cfg.c - controller defaults per scenario (docs/DESIGN.md §8, Tables 4.1, 6.2, 6.6) and
 * the configuration check. Where the thesis leaves a value blank or gives one tuned for its
 * 90 ms CoppeliaSim tick, the choice and its reason are stated next to it (docs/DESIGN.md §12.7). */
#include "ctrl.h"

/* Thesis targets (world frame, docs/DESIGN.md §9). */
static const fw_real GOAL_S1_W[3] = {FW_R(0.650), FW_R(-0.300), FW_R(0.900)};
static const fw_real GOAL_S3_W[3] = {FW_R(0.468), FW_R(-0.360), FW_R(1.300)};

static void ik_defaults(fw_ctrl_cfg_t *cfg, fw_real dt)
{
    cfg->ik = ik_cfg_default();
    cfg->ik.dt = dt;
    /* S1-S4: translational primary J_lin (Table 6.1); S5: the full 6x7 lock (§4.5). */
    cfg->ik.task = (cfg->task == FW_CTRL_TASK_FIXED_TCP) ? IK_TASK_FULL : IK_TASK_TRANSLATION;
    /* Posture reference: ik_cfg_default's q_rest, Franka's ready pose PANDA_Q_READY. The thesis'
     * Q_REST = [NaN, 0.10, -0.60, 0.20, NaN, 0, 0] is in CoppeliaSim's joint offsets (its q4 =
     * 0.20 is outside the Panda's q4 range); we keep its NaN pattern: joints 1 and 5 are not
     * pulled. */
    for (uint32_t i = 0u; i < FW_CTRL_NJ; i++) {
        /* Table 6.2 posture K = 0.08 1/s, cap 0.10 rad/s; joints 1 and 5 free (NaN in Q_REST). */
        cfg->ik.k_post[i] = ((i == 0u) || (i == 4u)) ? FW_R(0.0) : FW_R(0.08);
        cfg->ik.dq_cap[i] = FW_R(1.0);              /* Table 6.2: 1.0 rad/s */
    }
    cfg->ik.post_cap = FW_R(0.10);
    cfg->ik.step_max = FW_R(6.0) * FW_PI / FW_R(180.0); /* Table 6.2: 6 deg per tick */
    if (cfg->scenario == 2u) {
        cfg->ik.damp.mode = IK_DAMP_S2; /* §6.1.2: lambda = 0.12 + 0.003 min(cond, 400) */
    }
}

static void task_defaults(fw_ctrl_cfg_t *cfg, fw_real dt)
{
    const fw_real *goal = (cfg->task == FW_CTRL_TASK_LSPB) ? GOAL_S3_W : GOAL_S1_W;
    cfg->goal_p_W = fw_v3(goal[0], goal[1], goal[2]);
    cfg->goal_keep_orientation = true;
    cfg->goal_R_W = fw_m3_identity();
    cfg->reach_max = FW_R(0.80);  /* Panda reach from the shoulder is 0.855 m: keep 5.5 cm */
    cfg->z_min_W = FW_R(0.80);    /* tabletop (0.75 m) + 5 cm */
    cfg->vfield = traj_vfield_cfg_default(dt);
    /* Table 6.6: V_MAX_FF 0.35 m/s, A_MAX_FF 1.2 m/s^2. Jerk and rotation bounds are not given:
     * 12 m/s^3 makes each blend ramp 0.1 s; rotation bounds chosen on the same scale. */
    cfg->lspb.dt = dt;
    cfg->lspb.v_max = FW_R(0.35);
    cfg->lspb.a_max = FW_R(1.2);
    cfg->lspb.j_max = FW_R(12.0);
    cfg->lspb.w_max = FW_R(0.5);
    cfg->lspb.alpha_max = FW_R(2.5);
    cfg->lspb.jw_max = FW_R(25.0);
    /* Table 6.6 uses K_POS_P = 0.6 1/s at a 90 ms tick. At 1-5 ms the loop can be stiffer:
     * the Euler step q += dt qdot leaves a second-order path error of about |d2x/dq2| |dq|^2
     * per tick (6 um at 5 ms and 0.35 m/s), which the loop removes with time constant 1/k;
     * k = 10 1/s keeps the cross-track error near 0.1 mm at 5 ms (k dt = 0.05: far from the
     * discrete stability limit k dt = 2). */
    cfg->k_pos = FW_R(10.0);
    cfg->k_rot = FW_R(10.0);
    cfg->accept_radius = FW_R(0.05); /* Table 6.6: 5 cm sphere, 0.25 s dwell, 2.0 s hold */
    cfg->t_dwell = FW_R(0.25);
    cfg->t_hold = FW_R(2.0);
    /* S5 lock (§3.3.6): gains and caps small against the 0.2 mm / 0.01 deg targets. */
    cfg->lock.k_p = FW_R(5.0);
    cfg->lock.k_w = FW_R(5.0);
    cfg->lock.v_max = FW_R(0.05);
    cfg->lock.w_max = FW_R(0.1);
    cfg->lock.pos_tol = FW_R(2e-4);
    cfg->lock.rot_tol = FW_R(1.75e-4);
    /* Task-space norm caps (§3.4.3). The vector field asks for up to v_max = 1.2 m/s far from
     * the target; with the 1.0 rad/s joint caps of Table 6.2 and sigma_min(J_lin) ~ 0.3 the
     * arm can follow about 0.3 m/s in every direction (joint 2 binds first on the way down to the
     * S1 target at 0.4 m/s), so the twist is capped at 0.3 m/s and
     * the joint caps stay a guard (Table 6.3: no speed-cap hits). */
    cfg->caps.v_max = (cfg->task == FW_CTRL_TASK_VFIELD) ? FW_R(0.3) : FW_R(1.0);
    cfg->caps.w_max = FW_R(1.0);
    cfg->caps.use_axis = false;
    for (uint32_t i = 0u; i < 3u; i++) {
        cfg->caps.v_axis[i] = FW_R(1.0);
        cfg->caps.w_axis[i] = FW_R(1.0);
    }
    /* Task-twist limiter: the vector field's output jumps when it starts, so it is smoothed
     * with a_max 1.2 m/s^2 (§6.1.1) and 12 m/s^3; the LSPB and the lock are already smooth, so
     * their limiter sits at Franka's Cartesian limits as a guard only. */
    cfg->rate.n = 6u;
    cfg->rate.dt = dt;
    cfg->rate.use_jerk = true;
    if (cfg->task == FW_CTRL_TASK_VFIELD) {
        cfg->rate.a_max[0] = FW_R(1.2);
        cfg->rate.a_max[1] = FW_R(2.5);
        cfg->rate.j_max[0] = FW_R(12.0);
        cfg->rate.j_max[1] = FW_R(25.0);
    } else {
        cfg->rate.a_max[0] = PANDA_CARTESIAN_LIMITS.a_max;
        cfg->rate.a_max[1] = PANDA_CARTESIAN_LIMITS.alpha_max;
        cfg->rate.j_max[0] = PANDA_CARTESIAN_LIMITS.j_max;
        cfg->rate.j_max[1] = PANDA_CARTESIAN_LIMITS.jw_max;
    }
}

fw_status_t fw_ctrl_cfg_default(fw_ctrl_cfg_t *cfg, uint32_t scenario, fw_real dt)
{
    if ((scenario < 1u) || (scenario > 5u) || !fw_isfinite(dt) || (dt <= FW_R(0.0))) {
        return FW_ERR_ARG;
    }
    cfg->scenario = scenario;
    cfg->task = (scenario <= 2u) ? FW_CTRL_TASK_VFIELD
                                 : ((scenario <= 4u) ? FW_CTRL_TASK_LSPB : FW_CTRL_TASK_FIXED_TCP);
    cfg->dt = dt;
    cfg->budget_frac = FW_R(0.6); /* §3.6.2 beta */
    cfg->overrun_gain = FW_R(0.7); /* docs/DESIGN.md §3 eta */
    cfg->T_W_B = fw_tf_identity();
    cfg->T_W_B.p = fw_v3(FW_R(0.0), FW_R(0.0), FW_R(0.75)); /* base on the tabletop */
    cfg->kin = kin_cfg_default();
    task_defaults(cfg, dt);
    ik_defaults(cfg, dt);
    for (uint32_t i = 0u; i < FW_CTRL_NJ; i++) {
        /* half of Franka's joint acceleration limit: the stop stays well inside it */
        cfg->ddq_stop[i] = FW_R(0.5) * PANDA_JOINT_LIMITS[i].ddq_max;
    }
    cfg->track_err_max = FW_R(0.05);
    cfg->n_sat_persist = 50u;
    /* 0.1 s, drake-franka-driver's command expiry, in whole ticks (at least 1) */
    const fw_real n = fw_ceil(FW_R(0.1) / dt - FW_R(1e-6));
    cfg->robot_timeout_ticks = (n < FW_R(1.0)) ? 1u : (uint32_t)n;
    const bool human = (scenario == 2u) || (scenario == 4u) || (scenario == 5u);
    cfg->repulsion_enabled = human;
    safety_cfg_default(&cfg->safety, dt);
    cfg->safety.T_W_B = cfg->T_W_B;
    cfg->safety.human.tracking_enabled = human;
    /* S4 freezes the LSPB phase (STOP/RELEASE); S2 and S5 keep reshaping in the null space. */
    cfg->safety.sup.hold_policy = (scenario == 4u) ? SAFETY_HOLD_FREEZE : SAFETY_HOLD_RESHAPE;
    /* docs/DESIGN.md §13: continuous SSM (the speed follows the separation, HOLD is the protective stop);
     * scenario key safety.ssm = stop_only restores the stop-and-go of before */
    cfg->safety.sup.ssm = SAFETY_SSM_CONTINUOUS;
    return FW_OK;
}

static fw_status_t why(const char **out, const char *msg, fw_status_t st)
{
    if (out != NULL) {
        *out = msg;
    }
    return st;
}

fw_status_t fw_ctrl_cfg_check(const fw_ctrl_cfg_t *cfg, const char **out_why)
{
    const char *sub = NULL;
    if (!fw_isfinite(cfg->dt) || (cfg->dt < FW_R(1e-4)) || (cfg->dt > FW_R(0.1))) {
        return why(out_why, "dt must be in [1e-4, 0.1] s", FW_ERR_ARG);
    }
    if (!(cfg->budget_frac > FW_R(0.0)) || (cfg->budget_frac > FW_R(1.0))) {
        return why(out_why, "budget_frac must be in (0, 1]", FW_ERR_ARG);
    }
    if (!(cfg->overrun_gain > FW_R(0.0)) || (cfg->overrun_gain > FW_R(1.0))) {
        return why(out_why, "overrun_gain must be in (0, 1]", FW_ERR_ARG);
    }
    if ((cfg->task != FW_CTRL_TASK_VFIELD) && (cfg->task != FW_CTRL_TASK_LSPB) &&
        (cfg->task != FW_CTRL_TASK_FIXED_TCP)) {
        return why(out_why, "unknown task", FW_ERR_ARG);
    }
    if (!fw_v3_isfinite(cfg->goal_p_W) || !fw_m3_isfinite(&cfg->goal_R_W) ||
        !fw_m3_isfinite(&cfg->T_W_B.R) || !fw_v3_isfinite(cfg->T_W_B.p)) {
        return why(out_why, "goal or base pose is not finite", FW_ERR_NANINF);
    }
    const fw_real scalars[] = {cfg->k_pos, cfg->k_rot, cfg->accept_radius, cfg->t_dwell, cfg->t_hold,
                               cfg->track_err_max, cfg->reach_max};
    for (uint32_t i = 0u; i < (uint32_t)(sizeof scalars / sizeof scalars[0]); i++) {
        if (!fw_isfinite(scalars[i]) || (scalars[i] < FW_R(0.0))) {
            return why(out_why, "gains, radii and times must be finite and >= 0", FW_ERR_ARG);
        }
    }
    for (uint32_t i = 0u; i < FW_CTRL_NJ; i++) {
        if (!fw_isfinite(cfg->ddq_stop[i]) || (cfg->ddq_stop[i] <= FW_R(0.0)) ||
            (cfg->ddq_stop[i] > PANDA_JOINT_LIMITS[i].ddq_max)) {
            return why(out_why, "ddq_stop must be in (0, Franka ddq_max]", FW_ERR_ARG);
        }
    }
    if ((cfg->n_sat_persist == 0u) || (cfg->robot_timeout_ticks == 0u)) {
        return why(out_why, "n_sat_persist and robot_timeout_ticks must be >= 1", FW_ERR_ARG);
    }
    if ((cfg->ik.dt != cfg->dt) || (cfg->lspb.dt != cfg->dt) || (cfg->vfield.dt != cfg->dt) ||
        (cfg->rate.dt != cfg->dt) || (cfg->safety.dt != cfg->dt)) {
        return why(out_why, "every module must run at the controller's dt", FW_ERR_ARG);
    }
    if ((cfg->task == FW_CTRL_TASK_FIXED_TCP) != (cfg->ik.task == IK_TASK_FULL)) {
        return why(out_why, "the fixed-TCP task needs the full 6x7 IK task (and only it)", FW_ERR_ARG);
    }
    if (cfg->rate.n != 6u) {
        return why(out_why, "the task-twist limiter has 6 components", FW_ERR_ARG);
    }
    if (ik_cfg_check(&cfg->ik, &sub) != FW_OK) {
        return why(out_why, (sub != NULL) ? sub : "ik configuration", FW_ERR_ARG);
    }
    if (traj_lspb_cfg_check(&cfg->lspb) != FW_OK) {
        return why(out_why, "lspb configuration", FW_ERR_ARG);
    }
    return FW_OK;
}
