/* ctrl_tick.c - fw_ctrl_init and the tick: fw_ctrl_tick calls the stages of ctrl.h in order,
 * one static function each (docs/DESIGN.md §3; §2.6.3, §5.2). */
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
    /* budget = beta T_c in HAL cycles (docs/DESIGN.md §3) */
    const fw_real budget = cfg->budget_frac * cfg->dt * (fw_real)fw_hal_cycles_per_second();
    c->budget_cycles = (budget >= FW_R(4294967295.0)) ? UINT32_MAX : (uint32_t)budget;
    c->ik_ok_prev = true;
    c->ready = (st == FW_OK);
    return st;
}

/* What one tick carries from stage to stage (on the caller's stack; nothing persists). */
typedef struct {
    fw_status_t st;               /* first error of the pipeline (FW_OK: every stage can run) */
    fw_status_t st_ik;            /* ik_step's status (FW_ERR_STATE: not run) */
    uint32_t mon;                 /* FW_CTRL_MON_* raised so far */
    bool overrun_prev;            /* the previous tick overran: this one holds last safe */
    bool robot_ok;                /* the measured robot state is usable */
    bool target_ok;               /* the task stream is alive and a new goal was accepted */
    bool motion_ok;               /* the final gate: the IK command is sent */
    fw_real q_meas[FW_CTRL_NJ];   /* measured joint positions (the last good ones if missing) [rad] */
    fw_real dq_meas[FW_CTRL_NJ];  /* measured joint velocities (0 if missing) [rad/s] */
    kin_frames_t f;               /* FK of the reference configuration q_ref [B] */
    fw_mat_t J;                   /* its TCP Jacobian [B] */
    safety_out_t so;              /* proximity, S_p, supervisor, repulsion */
    fw_real raw[6];               /* reference twist of the time law [m/s, rad/s, B] */
    fw_real xdot[6];              /* task twist after eta, caps, rate limit [m/s, rad/s, B] */
    ik_out_t iout;                /* IK result (zero unless ik_step ran) */
    fw_real dq_cmd[FW_CTRL_NJ];   /* joint-rate command [rad/s] */
    fw_real q_cmd[FW_CTRL_NJ];    /* joint-position command [rad] */
} tick_t;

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

/* The LSPB takes a new goal only at rest (§3.4.2: the new move starts from the current
 * reference pose); a goal that arrives while it moves waits, and the move pauses for it. */
static bool lspb_at_rest(const fw_ctrl_t *c)
{
    return (c->lspb.mode == TRAJ_MODE_HOLD) || (c->lspb.mode == TRAJ_MODE_DONE);
}

/* A new goal from the task stream, or the one waiting for the LSPB to come to rest: refused
 * (target invalid) outside the workspace. An accepted goal ends an operator STOP. */
static bool take_new_goal(fw_ctrl_t *c, const fw_ctrl_cfg_t *cfg, const fw_ctrl_in_t *in, const fw_tf_t *T)
{
    if (in->new_goal) {
        if (ctrl_goal_check(cfg, in->new_goal_p_W) != FW_OK) {
            return false;
        }
        c->T_B_goal = ctrl_goal_pose_B(cfg, in->new_goal_p_W, &T->R);
        c->goal_pending = true;
    }
    if (!c->goal_pending) {
        return true;
    }
    bool ok = true;
    if (cfg->task == FW_CTRL_TASK_LSPB) {
        if (!lspb_at_rest(c)) {
            return true; /* the move pauses (stage 5) and the goal waits for its rest */
        }
        ok = traj_lspb_set_goal(&c->lspb, &c->T_B_goal) == FW_OK;
    } else {
        ok = ctrl_task_start(c, cfg, T) == FW_OK;
    }
    c->goal_pending = false;
    if (ok) {
        c->task_stopped = false;
        c->completed = false;
    }
    return ok;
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
    tel->mode_prev = (uint8_t)so->sup.from;
    tel->cause = (uint8_t)so->sup.cause;
    tel->task_enabled = so->sup.task_enabled;
    tel->speed_scale = so->sup.speed_scale;
    tel->posture_gain = so->sup.posture_gain;
    tel->sup_flags = so->sup.flags;
    tel->d_raw = so->dist.min.d;
    tel->d_min = so->d_cond;
    tel->r_stop_eff = FW_R(1e-6) * (fw_real)so->sup.r_stop_eff_um;
    tel->r_release_eff = FW_R(1e-6) * (fw_real)so->sup.r_release_eff_um;
    tel->S_p = so->sp.S_p;
    tel->v_r = so->sp.v_r;
    tel->w_rob_W = so->dist.min.w_rob_W;
    tel->w_hum_W = so->dist.min.w_hum_W;
    tel->w_link = so->dist.min.link;
    tel->w_capsule = so->dist.min.capsule;
}

/* Stage 1: read inputs (robot state; the first usable one starts the controller). */
static void stage_read_inputs(fw_ctrl_t *c, const fw_ctrl_cfg_t *cfg, const fw_ctrl_in_t *in, tick_t *k)
{
    k->robot_ok = read_robot(c, cfg, in, k->q_meas, k->dq_meas) && (k->st == FW_OK);
    if (k->robot_ok && !c->started && (k->st == FW_OK)) {
        k->st = start(c, cfg, k->q_meas);
    }
    if (!c->started && (k->st == FW_OK)) {
        k->st = FW_ERR_STATE; /* no robot state yet: nothing to control, the output holds */
    }
    k->mon |= k->robot_ok ? 0u : FW_CTRL_MON_ROBOT;
}

/* Stage 2: FK and Jacobian on the reference configuration; a new goal from the task stream. */
static void stage_kinematics(fw_ctrl_t *c, const fw_ctrl_cfg_t *cfg, const fw_ctrl_in_t *in, tick_t *k)
{
    if (k->st == FW_OK) {
        k->st = kin_fk(&cfg->kin, c->q_ref, &k->f);
    }
    if (k->st == FW_OK) {
        k->st = kin_jacobian(&k->f, KIN_FRAME_BASE, &k->J);
    }
    if (in->stop_task) {
        c->task_stopped = true; /* operator STOP: latched until a new goal is accepted */
    }
    k->target_ok = in->target_valid && (k->st == FW_OK) && take_new_goal(c, cfg, in, &k->f.T_B_T);
    k->mon |= k->target_ok ? 0u : FW_CTRL_MON_TARGET;
}

/* Stages 3-4: proximity (capsules, distances, conditioning, S_p) and the supervisor gate, on
 * the measured state. safety_step ends in FAULT on any failure; a refusal to run at all (no
 * usable safety state) is MON_SAFETY_ERR. */
static void stage_safety(fw_ctrl_t *c, const fw_ctrl_cfg_t *cfg, const fw_ctrl_in_t *in, tick_t *k,
                         fw_ctrl_telemetry_t *tel)
{
    safety_in_t sin;
    memset(&sin, 0, sizeof sin);
    sin.frame = in->human;
    sin.now_us = in->now_us;
    for (uint32_t i = 0u; i < FW_CTRL_NJ; i++) {
        /* an invalid robot state reaches the supervisor as a non-finite one: FAULT ROBOT_STATE */
        sin.q[i] = k->robot_ok ? k->q_meas[i] : (fw_real)NAN;
        sin.dq[i] = k->robot_ok ? k->dq_meas[i] : (fw_real)NAN;
    }
    sin.target_valid = k->target_ok;
    sin.ik_ok = c->ik_ok_prev;
    sin.overrun = k->overrun_prev;
    sin.ack = in->ack;
    /* a broken invariant anywhere (FW_CHECK) is a fault until an operator acknowledges it */
    if (in->ack && (c->safety.sup.mode == SAFETY_MODE_FAULT)) {
        fw_fault_clear();
    }
    sin.internal_fault = (fw_fault_get().count != 0u);
    ctrl_ssm_prepare(c, cfg, (k->st == FW_OK) ? &k->f : NULL, sin.r_caution_vol); /* SSM: CAUTION where k < 1 */
    const fw_status_t st = safety_step(&c->safety, &cfg->safety, &sin, &k->so);
    fill_safety_telemetry(&k->so, tel);
    k->mon |= (st != FW_OK) ? FW_CTRL_MON_SAFETY_ERR : 0u;
    k->mon |= (k->so.data_cause != SAFETY_CAUSE_NONE) ? FW_CTRL_MON_STREAM : 0u;
}

/* Stage 5: reference sample (vector field / LSPB phase / pose lock) under the supervisor's
 * gate, at most the SSM speed the separation allows (ctrl_ssm.c: v_allow, the time scale k). */
static void stage_reference(fw_ctrl_t *c, const fw_ctrl_cfg_t *cfg, tick_t *k, fw_ctrl_telemetry_t *tel)
{
    if (k->st == FW_OK) {
        const ctrl_ssm_out_t ssm = ctrl_ssm_bound(c, cfg, &k->so, tel);
        /* an operator STOP gates the task like a hold: the time law pauses along its path; so
         * does a new goal that waits for the LSPB's rest */
        safety_sup_out_t gate = k->so.sup;
        gate.task_enabled = gate.task_enabled && !c->task_stopped && !c->goal_pending;
        const fw_status_t st = ctrl_task_reference(c, cfg, &k->f.T_B_T, &gate, &ssm, k->raw, tel);
        k->mon |= (st != FW_OK) ? FW_CTRL_MON_TASK_ERR : 0u;
    }
}

/* Stage 6: task twist: overrun gain eta, norm caps, rate limiter. */
static void stage_task_twist(fw_ctrl_t *c, const fw_ctrl_cfg_t *cfg, tick_t *k, fw_ctrl_telemetry_t *tel)
{
    for (uint32_t i = 0u; i < 6u; i++) {
        k->xdot[i] = FW_R(0.0);
    }
    if (k->st == FW_OK) {
        const fw_real eta = k->overrun_prev ? cfg->overrun_gain : FW_R(1.0);
        const fw_status_t st = ctrl_task_shape(c, cfg, k->raw, eta, k->xdot, tel);
        k->mon |= (st != FW_OK) ? FW_CTRL_MON_TASK_ERR : 0u;
    }
}

/* Stages 7-10: secondary bias (posture, joint limits, repulsion), null-space projection with
 * the leak guard, saturation and integration: one ik_step on q_ref. */
static void stage_ik(fw_ctrl_t *c, const fw_ctrl_cfg_t *cfg, tick_t *k, fw_ctrl_telemetry_t *tel)
{
    memset(&k->iout, 0, sizeof k->iout); /* read only when motion_ok, i.e. after a clean ik_step */
    k->st_ik = FW_ERR_STATE;
    if (k->st == FW_OK) {
        ik_in_t iin;
        for (uint32_t i = 0u; i < FW_CTRL_NJ; i++) {
            iin.q[i] = c->q_ref[i];
            /* a STOP is a standstill: no null-space motion either */
            iin.qdot_rep[i] = (cfg->repulsion_enabled && !c->task_stopped) ? k->so.rep.dq_bias[i] : FW_R(0.0);
        }
        iin.J = k->J;
        for (uint32_t i = 0u; i < 6u; i++) {
            iin.xdot[i] = k->xdot[i];
        }
        iin.posture_gain = c->task_stopped ? FW_R(0.0) : k->so.sup.posture_gain;
        iin.leak_frac_active = (k->so.sup.mode == SAFETY_MODE_RECOVERY);
        k->st_ik = ik_step(&c->ik, &cfg->ik, &iin, &k->iout);
        fill_ik_telemetry(&k->iout, tel);
    }
    c->ik_ok_prev = (k->st_ik == FW_OK) || !c->started;
    k->mon |= ((k->st_ik != FW_OK) && c->started) ? FW_CTRL_MON_IK_FAIL : 0u;
}

/* Stage 11, safety-critical: the final gate, the "is motion allowed?" check right before the
 * output. Only a clean IK result in a mode that moves (SAFETY_MODE_LIST), once started and
 * never on the tick after an overrun, is commanded (through the joint-acceleration guard);
 * anything else commands the last safe command decelerated to rest within the joint
 * acceleration limits (hold-last-safe). */
static void stage_final_gate(fw_ctrl_t *c, const fw_ctrl_cfg_t *cfg, tick_t *k)
{
    k->motion_ok = safety_mode_moves(k->so.sup.mode) && (k->st_ik == FW_OK) && !k->overrun_prev &&
                   c->started;
    if (k->motion_ok) {
        k->mon |= ctrl_accel_guard(cfg, c->dq_prev, k->iout.qdot_cmd, k->dq_cmd) ? FW_CTRL_MON_QDDOT : 0u;
    } else {
        ctrl_decelerate(cfg, c->dq_prev, k->dq_cmd);
        /* Once hold-last-safe has brought the command to rest, the task twist's rate limiter
         * starts again from rest too: it ramps down more slowly than the joint-space stop, and
         * its leftover twist would otherwise move the TCP when the gate opens into HOLD (issue
         * 13 campaign, seed 1166: 0.02 m/s of TCP motion in HOLD after FAULT, person 0.17 m). */
        bool at_rest = true;
        for (uint32_t i = 0u; i < FW_CTRL_NJ; i++) {
            at_rest = at_rest && (k->dq_cmd[i] == FW_R(0.0));
        }
        if (at_rest) {
            (void)traj_rate_init(&c->rate, &cfg->rate, NULL);
        }
    }
    ctrl_integrate(cfg, c->q_ref, k->dq_cmd, k->q_cmd);
}

/* Stage 12: runtime monitors (§3.4.3, §3.5.5). */
static void stage_monitors(fw_ctrl_t *c, const fw_ctrl_cfg_t *cfg, tick_t *k)
{
    const uint32_t sat_bits = IK_SAT_GAMMA | IK_SAT_CLIP | IK_SAT_STEP | IK_SAT_POS;
    const bool saturated = k->motion_ok && (((k->iout.flags & sat_bits) != 0u) ||
                                            ((k->mon & FW_CTRL_MON_QDDOT) != 0u));
    c->sat_run = saturated ? ((c->sat_run < UINT32_MAX) ? c->sat_run + 1u : c->sat_run) : 0u;
    k->mon |= (c->sat_run >= cfg->n_sat_persist) ? FW_CTRL_MON_SAT_PERSIST : 0u;
    k->mon |= (k->motion_ok && (k->iout.leak_post > cfg->ik.leak_thr)) ? FW_CTRL_MON_LEAK_EVT : 0u;
    k->mon |= c->task_stopped ? FW_CTRL_MON_TASK_STOPPED : 0u;
    fw_real track_err = FW_R(0.0);
    for (uint32_t i = 0u; i < FW_CTRL_NJ; i++) {
        track_err = fw_max(track_err, fw_fabs(c->q_ref[i] - k->q_meas[i]));
    }
    k->mon |= (k->robot_ok && c->started && (track_err > cfg->track_err_max)) ? FW_CTRL_MON_TRACK_ERR : 0u;
    const safety_sup_out_t *sup = &k->so.sup;
    if (sup->mode == SAFETY_MODE_HOLD) {
        c->in_resume_cycle = true;
    }
    if (c->in_resume_cycle && (sup->from == SAFETY_MODE_RECOVERY) && (sup->mode == SAFETY_MODE_TRACK)) {
        k->mon |= FW_CTRL_MON_RESUME_OK;
        c->in_resume_cycle = false;
    }
}

/* Stage 13: outputs and telemetry; the command becomes the next reference configuration. */
static void stage_outputs(fw_ctrl_t *c, const fw_ctrl_cfg_t *cfg, const tick_t *k, fw_ctrl_out_t *out)
{
    fw_ctrl_telemetry_t *tel = &out->tel;
    for (uint32_t i = 0u; i < FW_CTRL_NJ; i++) {
        tel->q_ref[i] = c->q_ref[i];
        out->q_cmd[i] = k->q_cmd[i];
        out->dq_cmd[i] = k->dq_cmd[i];
        tel->q_cmd[i] = k->q_cmd[i];
        tel->dq_cmd[i] = k->dq_cmd[i];
        c->q_ref[i] = k->q_cmd[i];
        c->dq_prev[i] = k->dq_cmd[i];
        tel->rep_norm += fw_sq(k->so.rep.dq_bias[i]);
    }
    tel->rep_norm = fw_sqrt(tel->rep_norm);
    out->motion_allowed = k->motion_ok && k->so.sup.task_enabled;
    tel->fault_cause = (uint8_t)c->safety.sup.fault_cause;
    tel->completed = c->completed;
    if (k->st == FW_OK) {
        tel->p_W_tcp = fw_tf_apply(&cfg->T_W_B, k->f.T_B_T.p);
        const fw_mat3_t R_W_T = fw_m3_mul(&cfg->T_W_B.R, &k->f.T_B_T.R);
        tel->r_W_tcp = fw_so3_log(&R_W_T);
    }
    c->tick = (c->tick < UINT32_MAX) ? c->tick + 1u : c->tick;
}

fw_status_t fw_ctrl_tick(fw_ctrl_t *c, const fw_ctrl_cfg_t *cfg, const fw_ctrl_in_t *in, fw_ctrl_out_t *out)
{
    const uint32_t cycles_start = fw_hal_cycles();
    fw_ctrl_telemetry_t *tel = &out->tel;
    memset(out, 0, sizeof *out);
    tel->tick = c->tick;
    tel->t = (fw_real)c->tick * cfg->dt;
    tick_t k;
    k.st = c->ready ? FW_OK : FW_ERR_STATE;
    k.overrun_prev = c->overrun_pending;
    k.mon = k.overrun_prev ? FW_CTRL_MON_OVERRUN : 0u;

    stage_read_inputs(c, cfg, in, &k);      /* 1     robot state, start */
    stage_kinematics(c, cfg, in, &k);       /* 2     FK, J on q_ref; new goal */
    stage_safety(c, cfg, in, &k, tel);      /* 3-4   proximity and supervisor gate */
    stage_reference(c, cfg, &k, tel);       /* 5     reference sample */
    stage_task_twist(c, cfg, &k, tel);      /* 6     task twist */
    stage_ik(c, cfg, &k, tel);              /* 7-10  secondary, projection, saturation, integration */
    stage_final_gate(c, cfg, &k);           /* 11    safety: is motion allowed? */
    stage_monitors(c, cfg, &k);             /* 12    runtime monitors */
    stage_outputs(c, cfg, &k, out);         /* 13    outputs and telemetry */

    /* the static budget: compute time of this tick against beta T_c (docs/DESIGN.md §3) */
    const uint32_t cycles = fw_hal_cycles() - cycles_start; /* modular: wrap-safe */
    c->overrun_pending = cycles > c->budget_cycles;
    tel->compute_cycles = cycles;
    tel->budget_cycles = c->budget_cycles;
    tel->monitors = k.mon | (c->overrun_pending ? FW_CTRL_MON_TICK : 0u);
    return (k.st != FW_OK) ? k.st : ((k.st_ik != FW_OK) ? k.st_ik : FW_OK);
}
