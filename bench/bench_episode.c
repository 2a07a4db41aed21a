/* bench_episode.c - the seeded S4 episodes the bench drivers run (see bench.h). */
#define _GNU_SOURCE
#include <math.h>
#include <string.h>

#include "bench.h"
#include "bench_adv.h"
#include "kin.h"

bool bench_adversarial = false;

/* Adversarial episodes: the start posture is drawn until the person wrapped around it
 * (bench_adv.h) is a frame the safety chain accepts with every proxy within 5 cm. */
static bool adversarial_ok(const fw_ctrl_cfg_t *cfg, const fw_real q[PANDA_NUM_JOINTS])
{
    fw_vec3_t p[SAFETY_NUM_SKEL_JOINTS];
    if (bench_adv_joints(cfg, q, (fw_real)BENCH_ADV_GAP, p) != FW_OK) {
        return false;
    }
    static safety_human_t h;
    safety_skeleton_t fr;
    memset(&fr, 0, sizeof fr);
    fr.t_us = 1000;
    fr.seq = 1u;
    bench_adv_frame(cfg, p, &fr);
    if (safety_human_init(&h, &cfg->safety.human) != FW_OK ||
        safety_human_update(&h, &cfg->safety.human, &fr, 1000) != FW_OK) {
        return false;
    }
    kin_frames_t f;
    safety_robot_caps_t caps;
    return kin_fk(&cfg->kin, q, &f) == FW_OK &&
           safety_proxies_pose(&cfg->safety.proxies, &cfg->safety.T_W_B, &f, &caps) == FW_OK &&
           bench_adv_coverage(&caps, h.cap) <= 0.05;
}

/* A start posture: uniform inside the limits less 10 % of each range; every link origin at
 * least 5 cm above the tabletop (the base plane) and the TCP at least 10 cm above it, so the
 * posture is one the cell allows. */
static void random_posture(bench_rng_t *r, const kin_cfg_t *kcfg, fw_real q[PANDA_NUM_JOINTS])
{
    for (int attempt = 0; attempt < 10000; attempt++) {
        for (uint32_t i = 0; i < PANDA_NUM_JOINTS; i++) {
            const double lo = PANDA_JOINT_LIMITS[i].q_min, hi = PANDA_JOINT_LIMITS[i].q_max;
            const double m = 0.10 * (hi - lo);
            q[i] = (fw_real)bench_rng_uniform(r, lo + m, hi - m);
        }
        kin_frames_t f;
        if (kin_fk(kcfg, q, &f) != FW_OK) {
            continue;
        }
        bool ok = f.T_B_T.p.v[2] >= 0.10 && f.T_B_F.p.v[2] >= 0.05;
        for (uint32_t i = 1; i < PANDA_NUM_JOINTS && ok; i++) {
            ok = f.T_B_L[i].p.v[2] >= 0.05;
        }
        if (ok) {
            return;
        }
    }
}

bool bench_ep_init(bench_ep_t *ep, uint64_t seed, uint32_t index)
{
    bench_rng_t r;
    bench_rng_seed(&r, seed * UINT64_C(1000003) + index);
    memset(ep, 0, sizeof *ep);
    ep->index = index;
    if (fw_ctrl_cfg_default(&ep->cfg, BENCH_SCENARIO, (fw_real)BENCH_DT) != FW_OK) {
        return false;
    }
    random_posture(&r, &ep->cfg.kin, ep->q0);
    for (int attempt = 0; bench_adversarial && attempt < 1000 && !adversarial_ok(&ep->cfg, ep->q0); attempt++) {
        random_posture(&r, &ep->cfg.kin, ep->q0);
    }
    ep->plant_cfg.dt = ep->cfg.dt;
    ep->plant_cfg.tau = 0.0;
    sim_plant_init(&ep->plant, ep->q0);
    /* the person: stands on the -y side, reaches with the right hand to a random point of the
     * robot's side of the table at a random time of the episode, holds, withdraws */
    sim_human_cfg_default(&ep->human_cfg);
    ep->human_cfg.stand_W = fw_v3(bench_rng_uniform(&r, 0.0, 0.7), bench_rng_uniform(&r, -1.40, -0.85), 0.0);
    ep->human_cfg.reach_W = fw_v3(bench_rng_uniform(&r, 0.1, 0.7), bench_rng_uniform(&r, -0.60, -0.15),
                                  bench_rng_uniform(&r, 0.90, 1.45));
    ep->human_cfg.t_reach = bench_rng_uniform(&r, 0.7, 1.4);
    ep->human_cfg.d_reach = bench_rng_uniform(&r, 0.2, 0.4);
    ep->human_cfg.d_hold = bench_rng_uniform(&r, 0.05, 0.3);
    ep->human_cfg.d_withdraw = bench_rng_uniform(&r, 0.2, 0.4);
    ep->human_cfg.rate_hz = 1.0 / BENCH_DT; /* a frame every tick */
    ep->cfg.safety.human.T_W_S = ep->human_cfg.T_W_S;
    ep->human_seq = UINT32_MAX;
    const char *why = NULL;
    return fw_ctrl_init(&ep->ctrl, &ep->cfg, &why) == FW_OK;
}

void bench_ep_input(bench_ep_t *ep)
{
    sim_loop_input(&ep->plant, &ep->human_cfg, &ep->human_seq, ep->ctrl.tick, ep->cfg.dt, &ep->frame, &ep->in);
    if (bench_adversarial && ep->in.human != NULL) {
        /* the same stamp and sequence number, the joints wrapped around the measured posture */
        fw_vec3_t p[SAFETY_NUM_SKEL_JOINTS];
        if (bench_adv_joints(&ep->cfg, ep->plant.q, (fw_real)BENCH_ADV_GAP, p) == FW_OK) {
            bench_adv_frame(&ep->cfg, p, &ep->frame);
        }
    }
}

fw_status_t bench_ep_tick(bench_ep_t *ep)
{
    ep->last_status = fw_ctrl_tick(&ep->ctrl, &ep->cfg, &ep->in, &ep->out);
    return ep->last_status;
}

void bench_ep_plant(bench_ep_t *ep) { (void)sim_plant_step(&ep->plant, &ep->plant_cfg, ep->out.q_cmd, ep->out.dq_cmd); }
