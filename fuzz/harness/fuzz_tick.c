/*
 * fuzz_tick.c - structure-aware harness of the control tick (fw_ctrl_tick, firmware/ctrl): the
 * input is a configuration choice (scenario S1-S5, period, FAULT release dwell, ack required)
 * and a script of at most MAX_TICKS ticks, each with the robot state (fresh or missing, q near
 * the command or anywhere, NaN/Inf), a skeleton frame or none (positions near or far, NaN/Inf,
 * stamps around the clock), the task stream (alive, new goals, STOP), the operator ack, the
 * controller clock step (regular, repeated, backwards, a jump) and the HAL cycle counter (value
 * and step: overruns and wrap-around). A script starts from rest, or (S1 and S3) from a snapshot
 * of the controller tracking at speed after a clean warm-up (WARM_TICKS ticks of the robot
 * following its command with the person far away, computed once per configuration and copied):
 * the short script then acts on a robot that moves (stops, faults, overruns at speed).
 *
 * Invariants after every tick (docs/DESIGN.md §3 and §8.8, ctrl.h; the Panda limits of panda_model.h):
 *   I1 the command is finite (q_cmd, dq_cmd);
 *   I2 every joint rate |dq_cmd_i| <= dq_max_i;
 *   I3 every joint acceleration |dq_cmd_i - dq_prev_i| / dt <= ddq_max_i;
 *   I4 the mode is a legal safety_mode_t and mode_prev is the previous tick's mode;
 *   I5 FAULT is sticky: it is left only to HOLD, only after an ack rising edge during the FAULT
 *      when the configuration asks for one, and only when the robot input of the last ticks
 *      was finite (its cause gone);
 *   I6 motion only in operating modes: motion_allowed only in TRACK, CAUTION, RECOVERY; in a
 *      mode that does not move (INIT, FAULT) the command only decelerates (|dq_cmd_i| <=
 *      |dq_prev_i|, no reversal).
 */
#include <math.h>
#include <string.h>

#include "ctrl.h"
#include "fw_fault.h"
#include "fuzz_bytes.h"
#include "fuzz_check.h"
#include "fuzz_hal.h"
#include "panda_model.h"

#define MAX_TICKS 40u
#define WARM_S 1.0 /* warm-up [s]: S1/S3 track at about 0.8 rad/s by then */
#define N_CLEAR 8u  /* FAULT release dwells the input chooses from [ticks] */

/* A controller state the scripts start from, with the harness's view of it. */
typedef struct {
    int ready;              /* 1: computed, -1: this configuration has no warm state */
    fw_ctrl_t c;
    fw_real q_cmd[FW_CTRL_NJ];
    fw_real dq_cmd[FW_CTRL_NJ];
    int64_t now_us;
    uint8_t mode;
} warm_t;

/* The warm-up: the robot follows its command exactly, a valid skeleton 2.5 m away at 30 Hz. */
static void warm_up(warm_t *w, const fw_ctrl_cfg_t *cfg)
{
    static fw_ctrl_out_t out;
    static safety_skeleton_t f;
    const char *why = NULL;
    fuzz_hal_set(0u, 1000u);
    fw_fault_clear();
    w->ready = -1;
    if (fw_ctrl_init(&w->c, cfg, &why) != FW_OK) {
        return;
    }
    fw_real q[FW_CTRL_NJ], dq[FW_CTRL_NJ];
    for (unsigned i = 0; i < FW_CTRL_NJ; i++) {
        q[i] = PANDA_Q_READY[i];
        dq[i] = FW_R(0.0);
    }
    int64_t now = 1000000;
    const unsigned n_ticks = (unsigned)(WARM_S / (double)cfg->dt + 0.5);
    const unsigned frame_every = (unsigned)(0.033 / (double)cfg->dt + 0.5);
    for (unsigned n = 0; n < n_ticks; n++) {
        fw_ctrl_in_t in;
        memset(&in, 0, sizeof in);
        in.now_us = now;
        in.robot_fresh = true;
        memcpy(in.q, q, sizeof q);
        memcpy(in.dq, dq, sizeof dq);
        in.target_valid = true;
        if (n % frame_every == 0u) {
            memset(&f, 0, sizeof f);
            f.t_us = now;
            f.seq = n + 1u;
            f.valid = true;
            f.joint_mask = 0x7ffu;
            for (unsigned j = 0; j < SAFETY_NUM_SKEL_JOINTS; j++) {
                f.p_S[j] = fw_v3(FW_R(0.3), FW_R(-2.5), (fw_real)(1.0 + 0.05 * j));
            }
            in.human = &f;
        }
        (void)fw_ctrl_tick(&w->c, cfg, &in, &out);
        memcpy(q, out.q_cmd, sizeof q);
        memcpy(dq, out.dq_cmd, sizeof dq);
        now += (int64_t)((double)cfg->dt * 1e6 + 0.5);
    }
    if (out.tel.mode == SAFETY_MODE_FAULT || fw_fault_get().count > 0u) {
        return; /* no clean warm state here */
    }
    memcpy(w->q_cmd, q, sizeof q);
    memcpy(w->dq_cmd, dq, sizeof dq);
    w->now_us = now;
    w->mode = out.tel.mode;
    w->ready = 1;
}
#define TOL_REL 1e-6 /* relative tolerance of the rate and acceleration bounds [-] */
#define TOL_ABS 1e-9 /* absolute [rad/s] */

static fw_real pick_real(fuzz_bytes_t *b, double nominal, double spread)
{
    return (fw_real)fb_real(b, nominal, spread);
}

static bool moves(uint8_t mode) { return mode != SAFETY_MODE_INIT && mode != SAFETY_MODE_FAULT; }
static bool task_mode(uint8_t mode)
{
    return mode == SAFETY_MODE_TRACK || mode == SAFETY_MODE_CAUTION || mode == SAFETY_MODE_RECOVERY;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static fw_ctrl_t c;
    static fw_ctrl_cfg_t cfg;
    static fw_ctrl_out_t out;
    fuzz_bytes_t b = {data, size};
    const uint8_t setup = fb_u8(&b);
    const uint32_t scenario = 1u + (setup % 5u);
    const fw_real dt = (setup & 0x08u) ? FW_R(0.005) : FW_R(0.001);
    if (fw_ctrl_cfg_default(&cfg, scenario, dt) != FW_OK) {
        return 0;
    }
    const uint32_t clear_ticks = 1u + (fb_u8(&b) % N_CLEAR);
    cfg.safety.sup.t_fault_clear = (fw_real)clear_ticks * dt;
    cfg.safety.sup.t_release = FW_R(2.0) * dt;
    cfg.safety.sup.fault_ack_required = (setup & 0x10u) != 0u;
    const char *why = NULL;
    fw_real q_cmd_prev[FW_CTRL_NJ], dq_prev[FW_CTRL_NJ];
    int64_t now_us = 1000000;
    uint8_t mode_prev = SAFETY_MODE_INIT;
    /* warm start (S1, S3): [scenario][dt][ack][clear] */
    static warm_t warm[5][2][2][N_CLEAR];
    warm_t *w = &warm[scenario - 1u][(setup & 0x08u) ? 1 : 0][(setup & 0x10u) ? 1 : 0][clear_ticks - 1u];
    const bool warm_start = ((setup & 0x20u) != 0u) && (scenario == 1u || scenario == 3u);
    if (warm_start && w->ready == 0) {
        warm_up(w, &cfg);
    }
    fw_fault_clear(); /* the fault log is global: each input starts with an empty one */
    fuzz_hal_set(0u, 1000u);
    if (warm_start && w->ready == 1) {
        memcpy(&c, &w->c, sizeof c);
        memcpy(q_cmd_prev, w->q_cmd, sizeof q_cmd_prev);
        memcpy(dq_prev, w->dq_cmd, sizeof dq_prev);
        now_us = w->now_us;
        mode_prev = w->mode;
    } else {
        if (fw_ctrl_init(&c, &cfg, &why) != FW_OK) {
            return 0; /* the harness's own configuration choice was refused: nothing to check */
        }
        for (unsigned i = 0; i < FW_CTRL_NJ; i++) {
            q_cmd_prev[i] = PANDA_Q_READY[i];
            dq_prev[i] = FW_R(0.0);
        }
    }
    bool ack_prev = false, ack_edge_in_fault = false;
    uint32_t robot_clean_run = 0u; /* consecutive ticks whose robot input was not bad data */
    safety_skeleton_t frame;
    for (unsigned n = 0; n < MAX_TICKS && b.n > 0u; n++) {
        const uint8_t flags = fb_u8(&b);
        fw_ctrl_in_t in;
        memset(&in, 0, sizeof in);
        /* the controller clock: a period, or the same stamp, backwards, a jump */
        const uint8_t clk = fb_u8(&b);
        now_us += (clk % 16u == 0u) ? 0 : (clk % 16u == 1u) ? -(int64_t)fb_u16(&b)
                : (clk % 16u == 2u) ? (int64_t)fb_u32(&b) : (int64_t)(dt * FW_R(1e6));
        in.now_us = now_us;
        in.robot_fresh = (flags & 0x01u) == 0u;
        const bool near = (flags & 0x02u) == 0u;
        for (unsigned i = 0; i < FW_CTRL_NJ; i++) {
            in.q[i] = near ? pick_real(&b, (double)q_cmd_prev[i], 1e-3) : pick_real(&b, 0.0, 3.0);
            in.dq[i] = near ? pick_real(&b, (double)dq_prev[i], 1e-2) : pick_real(&b, 0.0, 3.0);
        }
        const bool robot_bad = in.robot_fresh && !(fw_all_finite(in.q, FW_CTRL_NJ) && fw_all_finite(in.dq, FW_CTRL_NJ));
        robot_clean_run = robot_bad ? 0u : robot_clean_run + 1u;
        if (flags & 0x04u) { /* a skeleton frame this tick */
            memset(&frame, 0, sizeof frame);
            const uint8_t st = fb_u8(&b);
            frame.t_us = (st % 8u == 0u) ? fb_i64(&b) : now_us - (int64_t)(st % 64u) * 1000;
            frame.seq = (uint32_t)n + 1u + ((st & 0x80u) ? fb_u32(&b) : 0u);
            frame.valid = (st & 0x40u) == 0u;
            frame.joint_mask = (st & 0x20u) ? fb_u32(&b) : 0x7ffu;
            const double dist = (fb_u8(&b) % 4u == 0u) ? 0.3 : 1.5;
            for (unsigned j = 0; j < SAFETY_NUM_SKEL_JOINTS; j++) {
                frame.p_S[j] = fw_v3(pick_real(&b, 0.3, 0.3), pick_real(&b, -dist, 0.2), pick_real(&b, 1.2, 0.4));
            }
            in.human = &frame;
        }
        in.target_valid = (flags & 0x08u) == 0u;
        in.ack = (flags & 0x10u) != 0u;
        if (flags & 0x20u) {
            in.new_goal = true;
            in.new_goal_p_W = fw_v3(pick_real(&b, 0.45, 0.2), pick_real(&b, -0.3, 0.2), pick_real(&b, 1.2, 0.2));
        }
        in.drop_stale = (flags & 0x40u) != 0u;
        in.stop_task = (clk & 0x80u) != 0u; /* a task STOP from the task stream */
        if (flags & 0x80u) { /* the HAL counter: anywhere, any step (overruns, wrap) */
            fuzz_hal_set(fb_u32(&b), fb_u32(&b));
        } else {
            fuzz_hal_set((uint32_t)n * 1000000u, 1000u);
        }
        (void)fw_ctrl_tick(&c, &cfg, &in, &out);
        const fw_ctrl_telemetry_t *t = &out.tel;
        /* I4 */
        FUZZ_REQUIRE(t->mode < SAFETY_MODE_COUNT, "tick %u: mode %u", n, (unsigned)t->mode);
        FUZZ_REQUIRE(t->mode_prev == mode_prev, "tick %u: mode_prev %u, was %u", n, (unsigned)t->mode_prev,
                     (unsigned)mode_prev);
        for (unsigned i = 0; i < FW_CTRL_NJ; i++) {
            const double dq = (double)out.dq_cmd[i], dqp = (double)dq_prev[i];
            const double vmax = (double)PANDA_JOINT_LIMITS[i].dq_max, amax = (double)PANDA_JOINT_LIMITS[i].ddq_max;
            /* I1 */
            FUZZ_REQUIRE(isfinite((double)out.q_cmd[i]) && isfinite(dq), "tick %u joint %u: command %g %g", n, i,
                         (double)out.q_cmd[i], dq);
            /* I2 */
            FUZZ_REQUIRE(fabs(dq) <= vmax * (1.0 + TOL_REL) + TOL_ABS, "tick %u joint %u: rate %g > %g", n, i, dq, vmax);
            /* I3 (FUZZ_SKIP_I3: only for fuzz/check_breaks.sh, which shows that I2 fails on its own:
             * from rest, a rate above dq_max within MAX_TICKS needs an acceleration I3 refuses) */
#ifndef FUZZ_SKIP_I3
            FUZZ_REQUIRE(fabs(dq - dqp) <= amax * (double)dt * (1.0 + TOL_REL) + TOL_ABS,
                         "tick %u joint %u: acceleration %g > %g (rate %g after %g, mode %u)", n, i,
                         fabs(dq - dqp) / (double)dt, amax, dq, dqp, (unsigned)t->mode);
#else
            (void)amax;
#endif
            /* I6: a mode that does not move only decelerates */
            FUZZ_REQUIRE(moves(t->mode) || (fabs(dq) <= fabs(dqp) + TOL_ABS && dq * dqp >= 0.0),
                         "tick %u joint %u: rate %g after %g in mode %u", n, i, dq, dqp, (unsigned)t->mode);
        }
        /* I6 */
        FUZZ_REQUIRE(!out.motion_allowed || task_mode(t->mode), "tick %u: motion allowed in mode %u", n,
                     (unsigned)t->mode);
        /* I5 */
        if (mode_prev == SAFETY_MODE_FAULT) {
            ack_edge_in_fault = ack_edge_in_fault || (in.ack && !ack_prev);
            if (t->mode != SAFETY_MODE_FAULT) {
                FUZZ_REQUIRE(t->mode == SAFETY_MODE_HOLD, "tick %u: FAULT left to mode %u", n, (unsigned)t->mode);
                FUZZ_REQUIRE(!cfg.safety.sup.fault_ack_required || ack_edge_in_fault, "tick %u: FAULT left without ack",
                             n);
                FUZZ_REQUIRE(robot_clean_run >= clear_ticks, "tick %u: FAULT left %u ticks after bad robot data", n,
                             (unsigned)robot_clean_run);
            }
        }
        if (t->mode != SAFETY_MODE_FAULT) {
            ack_edge_in_fault = false;
        }
        ack_prev = in.ack;
        mode_prev = t->mode;
        for (unsigned i = 0; i < FW_CTRL_NJ; i++) {
            q_cmd_prev[i] = out.q_cmd[i];
            dq_prev[i] = out.dq_cmd[i];
        }
    }
    return 0;
}
