/*
 * bench_passes.c - the two passes over the seeded S4 episodes (bench.h):
 *   bench_run_full    every fw_ctrl_tick timed with CLOCK_MONOTONIC around the call, on the real
 *                     HAL clock (the tick's own budget check and overrun policy stay live)
 *   bench_run_stages  the same episodes again; before each tick the stages are timed alone on
 *                     copies of the state with the inputs fw_ctrl_tick builds for them, then the
 *                     tick runs (timed again). Its HAL replays the durations of the first pass
 *                     (BENCH_CLOCK_REPLAY), so every tick takes the same overrun decision and
 *                     both passes see bit-identical inputs; the stage outputs are compared with
 *                     the tick's telemetry every tick.
 */
#define _GNU_SOURCE
#include <string.h>

#include "bench.h"
#include "ctrl_internal.h" /* ctrl_ssm_*, ctrl_task_reference/shape: stages 3-6, timed alone */
#include "fw_fault.h"

const char *const BENCH_STAGE_NAME[ST_N] = {"stage.kin", "stage.safety", "stage.task", "stage.ik", "stage.sum"};
/* The state copies the stages run on (static: fw_ctrl_t is large). */
static fw_ctrl_t g_snap, g_scratch;
static safety_t g_safety_scratch;
static ik_t g_ik_scratch;

/* What the replayed stages produced, to compare with the tick's telemetry. */
typedef struct {
    fw_real xdot[6];
    uint8_t mode;
    fw_real d_min, lambda, kappa, gamma, leak_post;
} stage_result_t;

static bool same_as_tick(const stage_result_t *r, const fw_ctrl_telemetry_t *tel)
{
    return memcmp(r->xdot, tel->xdot, sizeof r->xdot) == 0 && r->mode == tel->mode && r->d_min == tel->d_raw &&
           r->lambda == tel->lambda && r->kappa == tel->kappa && r->gamma == tel->gamma &&
           r->leak_post == tel->leak_post;
}

/* Times the four stages of the next tick of ep on copies of its state (ep itself is not
 * touched), with the inputs fw_ctrl_tick builds for them; t[ST_*] in ns. */
static void time_stages(const bench_ep_t *ep, uint32_t t[ST_N], stage_result_t *res)
{
    const fw_ctrl_cfg_t *cfg = &ep->cfg;
    const fw_ctrl_in_t *in = &ep->in;
    g_snap = ep->ctrl;

    /* stage 2: FK and Jacobian on the reference configuration */
    kin_frames_t f;
    fw_mat_t J;
    uint64_t t0 = bench_now_ns();
    (void)kin_fk(&cfg->kin, g_snap.q_ref, &f);
    (void)kin_jacobian(&f, KIN_FRAME_BASE, &J);
    uint64_t t1 = bench_now_ns();
    t[ST_KIN] = (uint32_t)(t1 - t0);

    /* stages 3-4: proximity and the supervisor gate (safety_step) */
    safety_in_t sin;
    safety_out_t so;
    memset(&sin, 0, sizeof sin);
    sin.frame = in->human;
    sin.now_us = in->now_us;
    for (uint32_t i = 0; i < FW_CTRL_NJ; i++) {
        sin.q[i] = in->q[i];
        sin.dq[i] = in->dq[i];
    }
    sin.target_valid = true;
    sin.ik_ok = g_snap.ik_ok_prev;
    sin.overrun = g_snap.overrun_pending;
    sin.ack = false;
    sin.internal_fault = (fw_fault_get().count != 0u);
    g_scratch = g_snap;
    ctrl_ssm_prepare(&g_scratch, cfg, &f, sin.r_caution_vol); /* as stage 3-4: CAUTION where k < 1 */
    g_safety_scratch = g_snap.safety;
    t0 = bench_now_ns();
    (void)safety_step(&g_safety_scratch, &cfg->safety, &sin, &so);
    t1 = bench_now_ns();
    t[ST_SAFETY] = (uint32_t)(t1 - t0);

    /* stages 5-6: SSM speed bound, reference sample (LSPB phase), task twist (caps, rate
     * limiter): as fw_ctrl_tick calls them (ctrl_tick.c; keep in step with it: the replay
     * check below reports any difference) */
    fw_ctrl_telemetry_t tel;
    memset(&tel, 0, sizeof tel);
    memset(res->xdot, 0, sizeof res->xdot);
    const fw_real eta = g_snap.overrun_pending ? cfg->overrun_gain : FW_R(1.0);
    t0 = bench_now_ns();
    const ctrl_ssm_out_t ssm = ctrl_ssm_bound(&g_scratch, cfg, &so, &tel); /* SSM speed bound, k */
    fw_real raw[6];
    (void)ctrl_task_reference(&g_scratch, cfg, &f.T_B_T, &so.sup, &ssm, raw, &tel);
    (void)ctrl_task_shape(&g_scratch, cfg, raw, eta, res->xdot, &tel);
    t1 = bench_now_ns();
    t[ST_TASK] = (uint32_t)(t1 - t0);

    /* stages 7-10: bias, null-space projection, leak guard, saturation, integration (ik_step) */
    ik_in_t iin;
    ik_out_t iout;
    for (uint32_t i = 0; i < FW_CTRL_NJ; i++) {
        iin.q[i] = g_snap.q_ref[i];
        iin.qdot_rep[i] = cfg->repulsion_enabled ? so.rep.dq_bias[i] : FW_R(0.0);
    }
    iin.J = J;
    for (int i = 0; i < 6; i++) {
        iin.xdot[i] = res->xdot[i];
    }
    iin.posture_gain = so.sup.posture_gain;
    iin.leak_frac_active = (so.sup.mode == SAFETY_MODE_RECOVERY);
    g_ik_scratch = g_snap.ik;
    t0 = bench_now_ns();
    (void)ik_step(&g_ik_scratch, &cfg->ik, &iin, &iout);
    t1 = bench_now_ns();
    t[ST_IK] = (uint32_t)(t1 - t0);
    t[ST_SUM] = t[ST_KIN] + t[ST_SAFETY] + t[ST_TASK] + t[ST_IK];

    res->mode = (uint8_t)so.sup.mode;
    res->d_min = so.dist.min.d;
    res->lambda = iout.lambda;
    res->kappa = iout.kappa;
    res->gamma = iout.gamma;
    res->leak_post = iout.leak_post;
}



static bool run_episode_untimed(bench_ep_t *ep, uint64_t seed, uint32_t e)
{
    if (!bench_ep_init(ep, seed, e)) {
        return false;
    }
    for (uint32_t k = 0; k < BENCH_EPISODE_TICKS; k++) {
        bench_ep_input(ep);
        (void)bench_ep_tick(ep);
        bench_ep_plant(ep);
    }
    return true;
}

bool bench_run_full(bench_run_t *R, uint64_t seed, uint32_t warm_episodes)
{
    static bench_ep_t ep;
    bench_hal_set(BENCH_CLOCK_REAL);
    /* warm-up (other seeds): caches, branch predictors, page faults, CPU frequency */
    for (uint32_t e = 0; e < warm_episodes; e++) {
        if (!run_episode_untimed(&ep, seed + 7919u, e)) {
            return false;
        }
    }
    uint64_t i = 0;
    R->hash_full = BENCH_FNV_INIT;
    for (uint32_t e = 0; e < R->episodes; e++) {
        if (!bench_ep_init(&ep, seed, e)) {
            return false;
        }
        for (uint32_t k = 0; k < BENCH_EPISODE_TICKS; k++, i++) {
            bench_ep_input(&ep);
            const uint64_t t0 = bench_now_ns();
            const fw_status_t st = bench_ep_tick(&ep);
            const uint64_t t1 = bench_now_ns();
            R->full[i] = (uint32_t)(t1 - t0);
            R->self[i] = ep.out.tel.compute_cycles;
            R->bad_status += (st != FW_OK);
            R->overruns += (ep.out.tel.monitors & FW_CTRL_MON_TICK) != 0u;
            R->mode_hist[ep.out.tel.mode % SAFETY_MODE_COUNT]++;
            R->phase_hist[ep.out.tel.traj_phase & 7u]++;
            R->sweep_hist[(ep.ctrl.ik.svd.sweeps <= IK_SVD_MAX_SWEEPS) ? ep.ctrl.ik.svd.sweeps : 0]++;
            R->hash_full = bench_fnv(R->hash_full, ep.out.q_cmd, sizeof ep.out.q_cmd);
            bench_ep_plant(&ep);
        }
    }
    return true;
}

bool bench_run_stages(bench_run_t *R, uint64_t seed, uint32_t warm_episodes)
{
    static bench_ep_t ep;
    bench_hal_set(BENCH_CLOCK_STOPPED);
    for (uint32_t e = 0; e < warm_episodes; e++) {
        if (!run_episode_untimed(&ep, seed + 7919u, e)) {
            return false;
        }
    }
    /* the replay clock: every tick measures what it measured in the full pass */
    bench_hal_set(BENCH_CLOCK_REPLAY);
    uint64_t i = 0;
    R->hash_stage = BENCH_FNV_INIT;
    for (uint32_t e = 0; e < R->episodes; e++) {
        if (!bench_ep_init(&ep, seed, e)) {
            return false;
        }
        for (uint32_t k = 0; k < BENCH_EPISODE_TICKS; k++, i++) {
            bench_ep_input(&ep);
            uint32_t t[ST_N];
            stage_result_t res;
            const bool timed = (k > 0); /* tick 0 latches q_ref: its stages have no inputs yet */
            if (timed) {
                time_stages(&ep, t, &res);
            }
            bench_hal_replay_next(R->self[i]);
            const uint64_t t0 = bench_now_ns();
            (void)bench_ep_tick(&ep);
            R->replay[i] = (uint32_t)(bench_now_ns() - t0);
            for (int s = 0; s < ST_N; s++) {
                R->stage[s][i] = timed ? t[s] : UINT32_MAX;
            }
            if (timed) {
                R->check_ticks++;
                R->check_mismatch += !same_as_tick(&res, &ep.out.tel);
            }
            R->hash_stage = bench_fnv(R->hash_stage, ep.out.q_cmd, sizeof ep.out.q_cmd);
            bench_ep_plant(&ep);
        }
    }
    return true;
}
