/* fwh_core.c - message guard, tick and encoding of the firmware host port (see fwh_core.h). */
#include "fwh_core.h"

#include <math.h>
#include <string.h>

#include "drake_lcmt_panda_command.h"
#include "drake_lcmt_panda_status.h"
#include "hrc_counts.h"
#include "hrc_crc.h"
#include "hrc_lcmt_fw_telemetry.h"
#include "hrc_lcmt_human_skeleton.h"
#include "hrc_lcmt_task_command.h"

#include "hrc_lcmt_input_verdict.h"

/* The reason values are the wire's. */
#define FWH_REASON_WIRE_CHECK(name, value, text) \
    _Static_assert((value) == HRC_LCMT_INPUT_VERDICT_REASON_##name, "FWH_REASONS vs lcmt_input_verdict: " #name);
FWH_REASONS(FWH_REASON_WIRE_CHECK)
#undef FWH_REASON_WIRE_CHECK
_Static_assert(FWH_INPUT_STATUS == HRC_LCMT_INPUT_VERDICT_KIND_STATUS, "input kinds vs the wire");
_Static_assert(FWH_INPUT_SKELETON == HRC_LCMT_INPUT_VERDICT_KIND_SKELETON, "input kinds vs the wire");
_Static_assert(FWH_INPUT_TASK == HRC_LCMT_INPUT_VERDICT_KIND_TASK, "input kinds vs the wire");
_Static_assert(FWH_INPUT_OWN_TICK == HRC_LCMT_INPUT_VERDICT_KIND_OWN_TICK, "input kinds vs the wire");

const char *fwh_reason_name(fwh_reason_t r)
{
    switch (r) {
#define FWH_REASON_CASE(name, value, text) \
    case FWH_REASON_##name:                \
        return text;
        FWH_REASONS(FWH_REASON_CASE)
#undef FWH_REASON_CASE
    default:
        return "?";
    }
}

void fwh_cfg_default(fwh_cfg_t *cfg)
{
    memset(cfg, 0, sizeof *cfg);
    cfg->skeleton_source = 1;
    cfg->task_source = 2;
    cfg->cell_id = 1;
    cfg->auth = false;
    cfg->seq_window = FWH_SEQ_WINDOW_DEFAULT;
}

int fwh_init(fwh_t *h, const fw_scenario_t *sc, const fwh_cfg_t *cfg, const char **why)
{
    memset(h, 0, sizeof *h);
    h->sc = *sc;
    h->cfg = *cfg;
    h->skel_seq.last = -1;
    h->task_seq.last = -1;
    h->last_utime = -1;
    if (cfg->seq_window < 1u) {
        *why = "the sequence window must be at least 1 frame";
        return -1;
    }
    return (fw_ctrl_init(&h->ctrl, &h->sc.ctrl, why) == FW_OK) ? 0 : -1;
}

/* Record the verdict on the input just handled and count it. */
static fwh_reason_t judge(fwh_t *h, fwh_input_t kind, fwh_reason_t reason, int64_t input_id)
{
    h->verdict.kind = kind;
    h->verdict.reason = reason;
    h->verdict.utime = h->now_us;
    h->verdict.input_id = input_id;
    uint32_t *n = &h->counts[kind][reason];
    *n = (*n < UINT32_MAX) ? *n + 1u : *n;
    return reason;
}

/* a - b saturated to the int64 range: the guards compare differences of values an input sets
 * freely (stamps, sequence numbers), which must not overflow (found by fuzz/harness). */
static int64_t sat_sub(int64_t a, int64_t b)
{
    int64_t d;
    if (__builtin_sub_overflow(a, b, &d)) {
        return (b < 0) ? INT64_MAX : INT64_MIN;
    }
    return d;
}

uint32_t fwh_count(const fwh_t *h, fwh_input_t kind, fwh_reason_t reason)
{
    return ((unsigned)kind < FWH_INPUT_KINDS && (unsigned)reason < FWH_REASON_COUNT) ? h->counts[kind][reason] : 0u;
}

uint32_t fwh_rejected(const fwh_t *h, fwh_input_t kind)
{
    uint32_t n = 0u;
    for (unsigned r = 1u; r < FWH_REASON_COUNT; r++) {
        n += fwh_count(h, kind, (fwh_reason_t)r);
    }
    return n;
}

/* Checks 1-2 on the raw bytes: CRC (the channel), then the tag (an attacker). */
static fwh_reason_t guard_bytes(const fwh_t *h, const uint8_t *data, size_t len)
{
    if (hrc_crc_check(data, len) != HRC_CRC_OK) {
        return FWH_REASON_CRC;
    }
    if (h->cfg.auth && hrc_auth_check(data, len, h->cfg.key) != HRC_AUTH_OK) {
        return FWH_REASON_AUTH;
    }
    return FWH_REASON_ACCEPTED;
}

/* Checks 4-5: addressing and source. */
static fwh_reason_t guard_origin(int32_t cell_id, int32_t cell_expected, int32_t source, int32_t source_expected)
{
    if (cell_id != cell_expected) {
        return FWH_REASON_ADDRESS;
    }
    return (source != source_expected) ? FWH_REASON_FOREIGN : FWH_REASON_ACCEPTED;
}

/* Check 7, after 1-6 passed: the sequence against the last accepted, with the window and the
 * re-synchronisation of a source that really restarted or jumped. Updates st on acceptance. */
static fwh_reason_t guard_seq(fwh_seq_t *st, uint32_t window, int64_t seq)
{
    fwh_reason_t r = FWH_REASON_ACCEPTED;
    if (st->last >= 0) {
        if (seq == st->last) {
            r = FWH_REASON_REPEATED;
        } else if (seq < st->last) {
            r = FWH_REASON_REORDERED;
        } else if (sat_sub(seq, st->last) > (int64_t)window) {
            r = FWH_REASON_SEQ_JUMP;
        }
    }
    const bool far = (st->last >= 0) &&
                     ((sat_sub(seq, st->last) > (int64_t)window) || (sat_sub(st->last, seq) > (int64_t)window));
    if (far) {
        /* far outside the window (a restart or a jump; a recent frame played again is not):
         * never the new baseline by itself */
        st->cand_run = (st->cand_run > 0u && st->cand < INT64_MAX && seq == st->cand + 1) ? st->cand_run + 1u : 1u;
        st->cand = seq;
        if (st->cand_run >= FWH_RESYNC_FRAMES) {
            r = FWH_REASON_ACCEPTED; /* FWH_RESYNC_FRAMES consecutive frames: the source moved on */
        }
    }
    if (r == FWH_REASON_ACCEPTED) {
        st->last = seq;
        st->cand_run = 0u;
    }
    return r;
}

fwh_reason_t fwh_on_skeleton(fwh_t *h, const uint8_t *data, size_t len)
{
    fwh_reason_t r = guard_bytes(h, data, len);
    if (r != FWH_REASON_ACCEPTED) {
        return judge(h, FWH_INPUT_SKELETON, r, -1);
    }
    hrc_lcmt_human_skeleton m;
    if (hrc_lcmt_human_skeleton_decode(data, 0, (int)len, &m) < 0) {
        return judge(h, FWH_INPUT_SKELETON, FWH_REASON_MALFORMED, -1);
    }
    r = guard_origin(m.cell_id, h->cfg.cell_id, m.source_id, h->cfg.skeleton_source);
    if ((r == FWH_REASON_ACCEPTED) && (m.seq < 0)) {
        r = FWH_REASON_MALFORMED; /* a negative seq would disable the sequence check (last < 0: none yet) */
    }
    const safety_human_cfg_t *hc = &h->sc.ctrl.safety.human;
    if ((r == FWH_REASON_ACCEPTED) && (h->last_utime >= 0)) {
        if (sat_sub(h->last_utime, m.sensor_utime) > hc->lat_thr_us) {
            r = FWH_REASON_LATE; /* captured longer ago than LAT_THR: useless for the stop decision */
        } else if (sat_sub(m.sensor_utime, h->last_utime) > hc->future_tol_us) {
            r = FWH_REASON_FUTURE; /* a capture time the controller has not reached */
        }
    }
    if (r == FWH_REASON_ACCEPTED) {
        r = guard_seq(&h->skel_seq, h->cfg.seq_window, m.seq);
    }
    if (r == FWH_REASON_ACCEPTED) {
        safety_skeleton_t *f = &h->frame;
        f->t_us = m.sensor_utime;
        f->seq = (uint32_t)m.seq;
        f->valid = (m.valid != 0);
        f->joint_mask = 0u;
        for (unsigned j = 0; j < SAFETY_NUM_SKEL_JOINTS; j++) {
            f->joint_mask |= (m.joint_valid[j] != 0) ? (1u << j) : 0u;
            /* skeleton messages are in W: the scenario's sensor frame must be the identity */
            f->p_S[j] = fw_v3((fw_real)m.p_W[j][0], (fw_real)m.p_W[j][1], (fw_real)m.p_W[j][2]);
        }
        h->have_frame = true;
    }
    const int64_t id = m.seq;
    hrc_lcmt_human_skeleton_decode_cleanup(&m);
    return judge(h, FWH_INPUT_SKELETON, r, id);
}

fwh_reason_t fwh_on_task(fwh_t *h, const uint8_t *data, size_t len)
{
    fwh_reason_t r = guard_bytes(h, data, len);
    if (r != FWH_REASON_ACCEPTED) {
        return judge(h, FWH_INPUT_TASK, r, -1);
    }
    hrc_lcmt_task_command m;
    if (hrc_lcmt_task_command_decode(data, 0, (int)len, &m) < 0) {
        return judge(h, FWH_INPUT_TASK, FWH_REASON_MALFORMED, -1);
    }
    r = guard_origin(m.cell_id, h->cfg.cell_id, m.source_id, h->cfg.task_source);
    if ((r == FWH_REASON_ACCEPTED) && (m.command != HRC_LCMT_TASK_COMMAND_COMMAND_START) &&
        (m.command != HRC_LCMT_TASK_COMMAND_COMMAND_NONE) && (m.command != HRC_LCMT_TASK_COMMAND_COMMAND_STOP)) {
        r = FWH_REASON_UNSUPPORTED; /* a command value this port does not know */
    }
    if ((r == FWH_REASON_ACCEPTED) && (m.seq < 0)) {
        r = FWH_REASON_MALFORMED; /* a negative seq would disable the sequence check (last < 0: none yet) */
    }
    if (r == FWH_REASON_ACCEPTED) {
        r = guard_seq(&h->task_seq, h->cfg.seq_window, m.seq);
    }
    if ((r == FWH_REASON_ACCEPTED) && (m.command == HRC_LCMT_TASK_COMMAND_COMMAND_START)) {
        /* the goal replaces a pending STOP of the same tick: the later command wins */
        h->goal_W = fw_v3((fw_real)m.p_W_goal[0], (fw_real)m.p_W_goal[1], (fw_real)m.p_W_goal[2]);
        h->have_goal = true;
        h->have_stop = false;
    } else if ((r == FWH_REASON_ACCEPTED) && (m.command == HRC_LCMT_TASK_COMMAND_COMMAND_STOP)) {
        h->have_stop = true; /* a controlled stop: the task holds until a new START */
        h->have_goal = false;
    }
    const int64_t id = m.seq;
    hrc_lcmt_task_command_decode_cleanup(&m);
    return judge(h, FWH_INPUT_TASK, r, id);
}

int fwh_encode_verdict(const fwh_t *h, int64_t record_seq, int64_t input_seq, uint8_t *buf, int cap)
{
    hrc_lcmt_input_verdict m;
    memset(&m, 0, sizeof m);
    m.utime = h->verdict.utime;
    m.record_seq = record_seq;
    m.input_seq = input_seq;
    m.kind = (int8_t)h->verdict.kind;
    m.accepted = (h->verdict.reason == FWH_REASON_ACCEPTED) ? 1 : 0;
    m.reason = (int32_t)h->verdict.reason;
    m.input_id = h->verdict.input_id;
    return hrc_lcmt_input_verdict_encode(buf, 0, cap, &m);
}

static int32_t sat_flags(uint32_t ik)
{
    int32_t f = 0;
    f |= (ik & IK_SAT_GAMMA) ? HRC_LCMT_FW_TELEMETRY_SAT_UNIFORM : 0;
    f |= (ik & IK_SAT_CLIP) ? HRC_LCMT_FW_TELEMETRY_SAT_CLIP : 0;
    f |= (ik & IK_SAT_STEP) ? HRC_LCMT_FW_TELEMETRY_SAT_STEP : 0;
    f |= (ik & IK_SAT_POS) ? HRC_LCMT_FW_TELEMETRY_SAT_POSITION : 0;
    f |= (ik & IK_SAT_LEAK) ? HRC_LCMT_FW_TELEMETRY_SAT_LEAK : 0;
    return f;
}

/* Monitor bits of the wire type: FW_CTRL_MON_<name> -> MON_<name>, for every row of
 * FW_CTRL_MON_LIST (a firmware monitor without its wire constant does not compile). */
#define WIRE_MON_(name, bit, what) f |= ((m & FW_CTRL_MON_##name) != 0u) ? HRC_LCMT_FW_TELEMETRY_MON_##name : 0;
static int32_t mon_flags(uint32_t m)
{
    int32_t f = 0;
    FW_CTRL_MON_LIST(WIRE_MON_)
    return f;
}
#undef WIRE_MON_

static void encode(fwh_t *h, int64_t utime, const fw_real q_meas[7], const fw_real dq_meas[7], fw_status_t st,
                   fwh_out_t *o)
{
    const fw_ctrl_telemetry_t *t = &o->out.tel;
    double q_cmd[7], dq_cmd[7];
    for (int i = 0; i < 7; i++) {
        q_cmd[i] = (double)o->out.q_cmd[i];
        dq_cmd[i] = (double)o->out.dq_cmd[i];
    }
    drake_lcmt_panda_command cmd;
    memset(&cmd, 0, sizeof cmd);
    cmd.utime = utime; /* lockstep: the command answers the status of the same utime */
    cmd.num_joint_position = 7;
    cmd.joint_position = q_cmd;
    cmd.num_joint_velocity = 7;
    cmd.joint_velocity = dq_cmd;
    cmd.num_joint_torque = 0;
    cmd.joint_torque = NULL;
    cmd.control_mode_expected = 1; /* CONTROL_MODE_POSITION */
    o->command_len = drake_lcmt_panda_command_encode(o->command, 0, (int)FWH_MAX_MSG, &cmd);

    hrc_lcmt_fw_telemetry m;
    memset(&m, 0, sizeof m);
    m.utime = utime;
    m.tick = t->tick;
    m.t = (double)t->t;
    m.period = (double)h->sc.ctrl.dt;
    m.scenario = (int8_t)h->sc.ctrl.scenario;
    m.mode = (int8_t)t->mode;
    m.mode_prev = (int8_t)t->mode_prev;
    m.cause = t->cause;
    m.task_enabled = t->task_enabled ? 1 : 0;
    m.completed = t->completed ? 1 : 0;
    m.speed_scale = (double)t->speed_scale;
    m.posture_gain = (double)t->posture_gain;
    m.human_ok = ((t->monitors & FW_CTRL_MON_STREAM) == 0u) ? 1 : 0;
    m.skeleton_seq = h->skel_seq.last;
    m.skeleton_age = (h->skel_seq.last >= 0) ? 1e-6 * ((double)utime - (double)h->frame.t_us) : NAN;
    const bool person = t->d_raw < SAFETY_D_FAR;
    m.d_raw = person ? (double)t->d_raw : NAN;
    m.d_min = person ? (double)t->d_min : NAN;
    m.d_min_um = person ? (int32_t)lround(1e6 * (double)t->d_min) : INT32_MAX;
    m.s_p = (double)t->S_p;
    m.r_stop_eff = (double)t->r_stop_eff;
    for (int i = 0; i < 3; i++) {
        m.p_W_witness_robot[i] = person ? (double)t->w_rob_W.v[i] : NAN;
        m.p_W_witness_human[i] = person ? (double)t->w_hum_W.v[i] : NAN;
        m.p_W_tcp[i] = (double)t->p_W_tcp.v[i];
        m.p_W_ref[i] = (double)t->p_W_des.v[i];
    }
    m.witness_robot_link = person ? (int8_t)t->w_link : -1;
    m.witness_human_capsule = person ? (int8_t)t->w_capsule : -1;
    m.v_r = (double)t->v_r;
    m.ssm_k = (double)t->ssm_k;
    m.v_allow = (double)t->v_allow;
    m.v_ssm_nom = (double)t->v_ssm_nom;
    m.r_caution_eff = (double)t->r_caution_eff;
    m.ssm_bind = (int8_t)t->ssm_bind;
    _Static_assert((HRC_LCMT_FW_TELEMETRY_SSM_BIND_NONE == FW_CTRL_SSM_BIND_NONE) &&
                       (HRC_LCMT_FW_TELEMETRY_SSM_BIND_NO_MOTION == FW_CTRL_SSM_BIND_NO_MOTION),
                   "wire SSM_BIND_* = fw_ctrl_ssm_bind_t");
    const bool lspb = (h->sc.ctrl.task == FW_CTRL_TASK_LSPB);
    m.s = lspb ? (double)t->s : NAN;
    m.sdot = lspb ? (double)t->sdot : NAN;
    const double ang = sqrt((double)fw_v3_dot(t->r_W_tcp, t->r_W_tcp));
    const double k = (ang > 1e-12) ? sin(0.5 * ang) / ang : 0.5;
    m.quat_W_tcp[0] = cos(0.5 * ang);
    for (int i = 0; i < 3; i++) {
        m.quat_W_tcp[i + 1] = k * (double)t->r_W_tcp.v[i];
    }
    m.e_pos = (double)fw_v3_norm(fw_v3_sub(t->p_W_des, t->p_W_tcp));
    m.e_rot = NAN;
    for (int i = 0; i < 6; i++) {
        m.twist_B_cmd[i] = (double)t->xdot[i];
        m.sigma[i] = (i < t->n_sigma) ? (double)t->sigma[i] : NAN;
    }
    for (int i = 0; i < 7; i++) {
        m.q[i] = (double)q_meas[i];
        m.dq[i] = (double)dq_meas[i];
        m.dq_cmd[i] = dq_cmd[i];
        m.q_cmd[i] = q_cmd[i];
    }
    m.sigma_min = (t->n_sigma > 0) ? (double)t->sigma[t->n_sigma - 1] : NAN;
    m.kappa = (double)t->kappa;
    m.manipulability = (double)t->w;
    m.joint_margin = (double)t->rho;
    m.damping_lambda = (double)t->lambda;
    m.gamma = (double)t->gamma;
    m.leak_pre = (double)t->leak_pre;
    m.leak_post = (double)t->leak_post;
    m.rank = (int8_t)t->n_sigma;
    m.saturation_flags = sat_flags(t->ik_flags);
    m.monitor_flags = mon_flags(t->monitors);
    m.compute_cycles = t->compute_cycles;
    m.budget_cycles = t->budget_cycles;
    if (t->monitors & FW_CTRL_MON_TICK) {
        h->overrun_count++;
        h->overrun_consecutive = (h->overrun_consecutive < 127u) ? (uint8_t)(h->overrun_consecutive + 1u) : 127u;
    } else {
        h->overrun_consecutive = 0;
    }
    m.overrun_count = (int32_t)h->overrun_count;
    m.overrun_consecutive = (int8_t)h->overrun_consecutive;
    m.status = (int32_t)st;
    o->telemetry_len = hrc_lcmt_fw_telemetry_encode(o->telemetry, 0, (int)FWH_MAX_MSG, &m);
}

static void tick(fwh_t *h, int64_t now_us, bool fresh, const fw_real q[7], const fw_real dq[7], fwh_out_t *o)
{
    fw_ctrl_in_t in;
    memset(&in, 0, sizeof in);
    in.now_us = now_us;
    in.robot_fresh = fresh;
    memcpy(in.q, q, sizeof in.q);
    memcpy(in.dq, dq, sizeof in.dq);
    in.human = h->have_frame ? &h->frame : NULL;
    in.target_valid = true;
    in.stop_task = h->have_stop;
    in.new_goal = h->have_goal;
    in.new_goal_p_W = h->goal_W;
    const fw_status_t st = fw_ctrl_tick(&h->ctrl, &h->sc.ctrl, &in, &o->out);
    h->have_frame = false;
    h->have_goal = false;
    h->have_stop = false;
    h->now_us = now_us;
    encode(h, now_us, q, dq, st, o);
}

fwh_reason_t fwh_on_status(fwh_t *h, const uint8_t *data, size_t len, fwh_out_t *out)
{
    drake_lcmt_panda_status s;
    /* the counts first: the generated decoder allocates from them (hrc_counts.h) */
    if ((len > (size_t)INT32_MAX) || !hrc_counts_fit_panda_status(data, len) ||
        (drake_lcmt_panda_status_decode(data, 0, (int)len, &s) < 0)) {
        return judge(h, FWH_INPUT_STATUS, FWH_REASON_MALFORMED, -1);
    }
    /* the sender's robot clock against its utime (saturated: a clock that far off is another
     * source anyway) */
    const int64_t offset = sat_sub(s.robot_utime, s.utime);
    fwh_reason_t r = (s.num_joints != 7)          ? FWH_REASON_JOINT_COUNT
                     : (s.utime <= h->last_utime) ? FWH_REASON_UTIME /* monotonicity guard */
                                                  : FWH_REASON_ACCEPTED;
    if ((r == FWH_REASON_ACCEPTED) && h->status_latched &&
        ((s.control_mode != h->status_control_mode) ||
         (sat_sub(offset, h->status_clock_offset) > FWH_STATUS_CLOCK_TOL_US) ||
         (sat_sub(h->status_clock_offset, offset) > FWH_STATUS_CLOCK_TOL_US))) {
        r = FWH_REASON_SOURCE_CHANGE; /* another robot (or a sender playing one) */
    }
    fw_real q[7], dq[7];
    for (int i = 0; (r == FWH_REASON_ACCEPTED) && i < 7; i++) {
        q[i] = (fw_real)s.joint_position[i];
        dq[i] = (fw_real)s.joint_velocity[i];
    }
    const int64_t utime = s.utime;
    const int8_t mode = s.control_mode;
    drake_lcmt_panda_status_decode_cleanup(&s);
    if (r != FWH_REASON_ACCEPTED) {
        return judge(h, FWH_INPUT_STATUS, r, utime);
    }
    if (!h->status_latched) {
        h->status_latched = true;
        h->status_clock_offset = offset;
        h->status_control_mode = mode;
    }
    h->last_utime = utime;
    tick(h, utime, true, q, dq, out);
    return judge(h, FWH_INPUT_STATUS, FWH_REASON_ACCEPTED, utime);
}

void fwh_tick_without_status(fwh_t *h, int64_t now_us, fwh_out_t *out)
{
    const fw_real *q = h->ctrl.q_meas_last;
    const fw_real zero[7] = {0};
    tick(h, now_us, false, q, zero, out);
    (void)judge(h, FWH_INPUT_OWN_TICK, FWH_REASON_ACCEPTED, now_us);
}
