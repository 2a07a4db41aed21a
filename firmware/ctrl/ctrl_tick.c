/* ctrl_tick.c - fw_ctrl_init and the tick pipeline of DESIGN section 3 (§2.6.3, §5.2). */
#include <string.h>

#include "ctrl_hal.h"
#include "ctrl_internal.h"
#include "fw_fault.h"
#include "fw_so3.h"

fw_status_t fw_ctrl_init(fw_ctrl_t *c, const fw_ctrl_cfg_t *cfg, const char **why)
{
    memset(c, 0, sizeof *c);
    fw_status_t st = fw_ctrl_cfg_check(cfg, why);
    if ((st == FW_OK) && (ctrl_goal_check(cfg, cfg->goal_p_W) != FW_OK) &&
        (cfg->task != FW_CTRL_TASK_FIXED_TCP)) {
        st = FW_ERR_RANGE;
        if (why != NULL) {
            *why = "target outside the workspace (reach from the shoulder or below the table margin)";
        }
    }
    if (st == FW_OK) {
        st = ik_init(&c->ik, &cfg->ik);
    }
    if (st == FW_OK) {
        st = traj_vfield_init(&c->vfield, &cfg->vfield);
    }
    if (st == FW_OK) {
        st = traj_rate_init(&c->rate, &cfg->rate, NULL);
    }
    if (st == FW_OK) {
        st = safety_init(&c->safety, &cfg->safety);
    }
    if ((st != FW_OK) && (why != NULL) && (*why == NULL)) {
        *why = "module configuration refused (ik, vector field, rate limiter or safety)";
    }
    /* budget = beta T_c in HAL cycles (DESIGN section 3) */
    const fw_real budget = cfg->budget_frac * cfg->dt * (fw_real)fw_hal_cycles_per_second();
    c->budget_cycles = (budget >= FW_R(4294967295.0)) ? UINT32_MAX : (uint32_t)budget;
    c->ik_ok_prev = true;
    c->ready = (st == FW_OK);
    return st;
}

/* Stage 1: the measured robot state. A missing sample (robot_fresh false) reuses the last one
 * for up to robot_timeout_ticks; a sample that arrives non-finite is invalid at once (it is
 * not missing: something upstream is broken), and so is the state after the timeout. */
static bool read_robot(fw_ctrl_t *c, const fw_ctrl_cfg_t *cfg, const fw_ctrl_in_t *in,
                       fw_real q[FW_CTRL_NJ], fw_real dq[FW_CTRL_NJ])
{
    const bool finite = fw_all_finite(in->q, FW_CTRL_NJ) && fw_all_finite(in->dq, FW_CTRL_NJ);
    const bool good = in->robot_fresh && finite;
    if (good) {
        c->robot_missing = 0u;
        for (uint32_t i = 0u; i < FW_CTRL_NJ; i++) {
            c->q_meas_last[i] = in->q[i];
        }
    } else if (c->robot_missing < UINT32_MAX) {
        c->robot_missing++;
    }
    for (uint32_t i = 0u; i < FW_CTRL_NJ; i++) {
        q[i] = good ? in->q[i] : c->q_meas_last[i];
        dq[i] = good ? in->dq[i] : FW_R(0.0);
    }
    if (in->robot_fresh && !finite) {
        return false;
    }
    return c->started ? (c->robot_missing < cfg->robot_timeout_ticks) : good;
}

/* First tick: latch the reference configuration and the goal from the measured robot. */
static fw_status_t start(fw_ctrl_t *c, const fw_ctrl_cfg_t *cfg, const fw_real q[FW_CTRL_NJ])
{
    kin_frames_t f;
    for (uint32_t i = 0u; i < FW_CTRL_NJ; i++) {
        c->q_ref[i] = q[i];
        c->dq_prev[i] = FW_R(0.0);
    }
    fw_status_t st = kin_fk(&cfg->kin, c->q_ref, &f);
    if (st == FW_OK) {
        c->T_B_goal = ctrl_goal_pose_B(cfg, cfg->goal_p_W, &f.T_B_T.R);
        st = ctrl_task_start(c, cfg, &f.T_B_T);
    }
    c->started = (st == FW_OK);
    return st;
}

/* A new goal from the task stream: refused (target invalid) outside the workspace. */
static bool take_new_goal(fw_ctrl_t *c, const fw_ctrl_cfg_t *cfg, const fw_ctrl_in_t *in, const fw_tf_t *T)
{
    if (!in->new_goal) {
        return true;
    }
    if (ctrl_goal_check(cfg, in->new_goal_p_W) != FW_OK) {
        return false;
    }
    c->T_B_goal = ctrl_goal_pose_B(cfg, in->new_goal_p_W, &T->R);
    if (cfg->task == FW_CTRL_TASK_LSPB) {
        /* §3.4.2: a new goal while held restarts from the current reference pose; while
         * moving it is refused by traj (pause first), and the old move goes on. */
        return traj_lspb_set_goal(&c->lspb, &c->T_B_goal) == FW_OK;
    }
    return ctrl_task_start(c, cfg, T) == FW_OK;
}

static void fill_ik_telemetry(const ik_out_t *io, fw_ctrl_telemetry_t *tel)
{
    for (uint32_t i = 0u; i < 6u; i++) {
        tel->sigma[i] = io->sigma[i];
    }
    tel->n_sigma = io->n_sigma;
    tel->kappa = io->kappa;
    tel->w = io->w;
    tel->m_u = io->m_u;
    tel->rho = io->rho;
    tel->lambda = io->lambda;
    tel->gamma = io->gamma;
    tel->beta = io->beta;
    tel->leak_pre = io->leak_pre;
    tel->leak_post = io->leak_post;
    tel->ik_flags = io->flags;
}

static void fill_safety_telemetry(const safety_out_t *so, fw_ctrl_telemetry_t *tel)
{
    tel->mode = (uint8_t)so->sup.mode;
    tel->mode_from = (uint8_t)so->sup.from;
    tel->cause = (uint8_t)so->sup.cause;
    tel->task_enabled = so->sup.task_enabled;
    tel->speed_scale = so->sup.speed_scale;
    tel->posture_gain = so->sup.posture_gain;
    tel->sup_flags = so->sup.flags;
    tel->d_min_raw = so->dist.min.d;
    tel->d_cond = so->d_cond;
    tel->r_stop_eff = FW_R(1e-6) * (fw_real)so->sup.r_stop_eff_um;
    tel->r_release_eff = FW_R(1e-6) * (fw_real)so->sup.r_release_eff_um;
    tel->S_p = so->sp.S_p;
    tel->v_r = so->sp.v_r;
    tel->w_rob_W = so->dist.min.w_rob_W;
    tel->w_hum_W = so->dist.min.w_hum_W;
    tel->w_link = so->dist.min.link;
    tel->w_capsule = so->dist.min.capsule;
}

fw_status_t fw_ctrl_tick(fw_ctrl_t *c, const fw_ctrl_cfg_t *cfg, const fw_ctrl_in_t *in, fw_ctrl_out_t *out)
{
    const uint32_t cycles_start = fw_hal_cycles();
    fw_ctrl_telemetry_t *tel = &out->tel;
    memset(out, 0, sizeof *out);
    tel->tick = c->tick;
    tel->t = (fw_real)c->tick * cfg->dt;
    const bool overrun_prev = c->overrun_pending;
    uint32_t mon = overrun_prev ? FW_CTRL_MON_OVERRUN : 0u;
    fw_status_t st = c->ready ? FW_OK : FW_ERR_STATE;

    /* 1. read inputs */
    fw_real q_meas[FW_CTRL_NJ];
    fw_real dq_meas[FW_CTRL_NJ];
    const bool robot_ok = read_robot(c, cfg, in, q_meas, dq_meas) && (st == FW_OK);
    if (robot_ok && !c->started && (st == FW_OK)) {
        st = start(c, cfg, q_meas);
    }
    if (!c->started && (st == FW_OK)) {
        st = FW_ERR_STATE; /* no robot state yet: nothing to control, the output holds */
    }
    mon |= robot_ok ? 0u : FW_CTRL_MON_ROBOT;

    /* 2. FK and Jacobian on the reference configuration */
    kin_frames_t f;
    fw_mat_t J;
    if (st == FW_OK) {
        st = kin_fk(&cfg->kin, c->q_ref, &f);
    }
    if (st == FW_OK) {
        st = kin_jacobian(&f, KIN_FRAME_BASE, &J);
    }
    const bool target_ok = in->target_valid && (st == FW_OK) && take_new_goal(c, cfg, in, &f.T_B_T);
    mon |= target_ok ? 0u : FW_CTRL_MON_TARGET;

    /* 3-4. proximity (capsules, distances, conditioning, S_p) and the supervisor gate */
    safety_in_t sin;
    safety_out_t so;
    memset(&sin, 0, sizeof sin);
    sin.frame = in->human;
    sin.now_us = in->now_us;
    for (uint32_t i = 0u; i < FW_CTRL_NJ; i++) {
        /* an invalid robot state reaches the supervisor as a non-finite one: FAULT ROBOT_STATE */
        sin.q[i] = robot_ok ? q_meas[i] : (fw_real)NAN;
        sin.dq[i] = robot_ok ? dq_meas[i] : (fw_real)NAN;
    }
    sin.target_valid = target_ok;
    sin.ik_ok = c->ik_ok_prev;
    sin.overrun = overrun_prev;
    sin.ack = in->ack;
    /* a broken invariant anywhere (FW_CHECK) is a fault until an operator acknowledges it */
    if (in->ack && (c->safety.sup.mode == SAFETY_MODE_FAULT)) {
        fw_fault_clear();
    }
    sin.internal_fault = (fw_fault_get().count != 0u);
    ctrl_ssm_prepare(c, cfg, (st == FW_OK) ? &f : NULL, sin.r_caution_vol); /* SSM: CAUTION where k < 1 */
    (void)safety_step(&c->safety, &cfg->safety, &sin, &so); /* any failure ends in FAULT inside */
    fill_safety_telemetry(&so, tel);
    mon |= (so.data_cause != SAFETY_CAUSE_NONE) ? FW_CTRL_MON_STREAM : 0u;

    /* 5-6. reference sample (time law) and task twist: caps, rate limit, overrun gain eta */
    fw_real xdot[6] = {FW_R(0.0), FW_R(0.0), FW_R(0.0), FW_R(0.0), FW_R(0.0), FW_R(0.0)};
    if (st == FW_OK) {
        const fw_real eta = overrun_prev ? cfg->overrun_gain : FW_R(1.0);
        const ctrl_ssm_out_t ssm = ctrl_ssm_bound(c, cfg, &so, tel); /* v_allow, k (ctrl_ssm.c) */
        (void)ctrl_task_twist_ssm(c, cfg, &f.T_B_T, &so.sup, &ssm, eta, xdot, tel);
    }

    /* 7-10. secondary bias (posture, joint limits, repulsion), null-space projection with the
     * leak guard, saturation and integration: one ik_step */
    ik_in_t iin;
    ik_out_t iout;
    memset(&iout, 0, sizeof iout); /* read below only when motion_ok, i.e. after a clean ik_step */
    fw_status_t st_ik = FW_ERR_STATE;
    if (st == FW_OK) {
        for (uint32_t i = 0u; i < FW_CTRL_NJ; i++) {
            iin.q[i] = c->q_ref[i];
            iin.qdot_rep[i] = cfg->repulsion_enabled ? so.rep.dq_bias[i] : FW_R(0.0);
        }
        iin.J = J;
        for (uint32_t i = 0u; i < 6u; i++) {
            iin.xdot[i] = xdot[i];
        }
        iin.posture_gain = so.sup.posture_gain;
        iin.leak_frac_active = (so.sup.mode == SAFETY_MODE_RECOVERY);
        st_ik = ik_step(&c->ik, &cfg->ik, &iin, &iout);
        fill_ik_telemetry(&iout, tel);
    }
    c->ik_ok_prev = (st_ik == FW_OK) || !c->started;
    mon |= ((st_ik != FW_OK) && c->started) ? FW_CTRL_MON_IK_FAIL : 0u;

    /* Final gate (the "is motion allowed?" check before the output): anything but a clean
     * IK result in an operating mode, and every tick after an overrun, commands the last safe
     * command decelerated to rest within the joint acceleration limits (hold-last-safe). */
    const bool operating = (so.sup.mode == SAFETY_MODE_TRACK) || (so.sup.mode == SAFETY_MODE_CAUTION) ||
                           (so.sup.mode == SAFETY_MODE_HOLD) || (so.sup.mode == SAFETY_MODE_RECOVERY);
    const bool motion_ok = operating && (st_ik == FW_OK) && !overrun_prev && c->started;
    fw_real dq_cmd[FW_CTRL_NJ];
    if (motion_ok) {
        mon |= ctrl_accel_guard(cfg, c->dq_prev, iout.qdot_cmd, dq_cmd) ? FW_CTRL_MON_QDDOT : 0u;
    } else {
        ctrl_decelerate(cfg, c->dq_prev, dq_cmd);
    }
    fw_real q_cmd[FW_CTRL_NJ];
    ctrl_integrate(cfg, c->q_ref, dq_cmd, q_cmd);

    /* monitors (§3.4.3, §3.5.5) */
    const uint32_t sat_bits = IK_SAT_GAMMA | IK_SAT_CLIP | IK_SAT_STEP | IK_SAT_POS;
    const bool saturated = motion_ok && (((iout.flags & sat_bits) != 0u) || ((mon & FW_CTRL_MON_QDDOT) != 0u));
    c->sat_run = saturated ? ((c->sat_run < UINT32_MAX) ? c->sat_run + 1u : c->sat_run) : 0u;
    mon |= (c->sat_run >= cfg->n_sat_persist) ? FW_CTRL_MON_SAT_PERSIST : 0u;
    mon |= (motion_ok && (iout.leak_post > cfg->ik.leak_thr)) ? FW_CTRL_MON_LEAK_EVT : 0u;
    fw_real track_err = FW_R(0.0);
    for (uint32_t i = 0u; i < FW_CTRL_NJ; i++) {
        track_err = fw_max(track_err, fw_fabs(c->q_ref[i] - q_meas[i]));
    }
    mon |= (robot_ok && c->started && (track_err > cfg->track_err_max)) ? FW_CTRL_MON_TRACK_ERR : 0u;
    if (so.sup.mode == SAFETY_MODE_HOLD) {
        c->in_resume_cycle = true;
    }
    if (c->in_resume_cycle && (so.sup.from == SAFETY_MODE_RECOVERY) && (so.sup.mode == SAFETY_MODE_TRACK)) {
        mon |= FW_CTRL_MON_RESUME_OK;
        c->in_resume_cycle = false;
    }

    /* outputs and telemetry */
    for (uint32_t i = 0u; i < FW_CTRL_NJ; i++) {
        tel->q_ref[i] = c->q_ref[i];
        out->q_cmd[i] = q_cmd[i];
        out->dq_cmd[i] = dq_cmd[i];
        tel->q_cmd[i] = q_cmd[i];
        tel->dq_cmd[i] = dq_cmd[i];
        c->q_ref[i] = q_cmd[i];
        c->dq_prev[i] = dq_cmd[i];
        tel->rep_norm += fw_sq(so.rep.dq_bias[i]);
    }
    tel->rep_norm = fw_sqrt(tel->rep_norm);
    out->motion_allowed = motion_ok && so.sup.task_enabled;
    tel->fault_cause = (uint8_t)c->safety.sup.fault_cause;
    tel->completed = c->completed;
    if (st == FW_OK) {
        tel->p_W_tcp = fw_tf_apply(&cfg->T_W_B, f.T_B_T.p);
        const fw_mat3_t R_W_T = fw_m3_mul(&cfg->T_W_B.R, &f.T_B_T.R);
        tel->r_W_tcp = fw_so3_log(&R_W_T);
    }
    c->tick = (c->tick < UINT32_MAX) ? c->tick + 1u : c->tick;

    /* the static budget: compute time of this tick against beta T_c (DESIGN section 3) */
    const uint32_t cycles = fw_hal_cycles() - cycles_start; /* modular: wrap-safe */
    c->overrun_pending = cycles > c->budget_cycles;
    tel->compute_cycles = cycles;
    tel->budget_cycles = c->budget_cycles;
    tel->monitors = mon | (c->overrun_pending ? FW_CTRL_MON_TICK : 0u);
    return (st != FW_OK) ? st : ((st_ik != FW_OK) ? st_ik : FW_OK);
}
