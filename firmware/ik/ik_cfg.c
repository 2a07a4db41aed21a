/*
 * ik_cfg.c - default IK configuration and its validation (refuse bad values with a reason).
 *
 * Defaults and where they come from (thesis Table 4.1 leaves damping and weights blank, docs/DESIGN.md
 * §12.7: chosen here, documented, tested):
 *   task            full 6x7 pose task, unit task metric and joint weights (§3.3.4, §4.5.2)
 *   damping         kappa schedule (§3.3.3): lambda 0.01 -> 0.15 as kappa 25 -> 250. The Panda's
 *                   6x7 TCP Jacobian has kappa ~ 3..20 in its usual workspace, so normal motion
 *                   sees lambda = 0.01 (J# within 1e-4 of the pseudo-inverse for s_min >= 0.1);
 *                   ||J#|| <= 1 / (2 lambda) bounds the primary rate at 50 rad/s per unit twist
 *                   at lambda_min and 3.3 at lambda_max; the caps below do the rest.
 *                   sigma_min schedule bounds (§6.1.1): 0.02 .. 0.10.
 *   sigma_floor     1e-6: bounds the gain of a weak direction by floor / lambda^2 <= 0.01.
 *   rank            automatic tolerance max(m, n) eps s_0 (sigma_rank = 0).
 *   leak            LEAK_THR 1e-6 (docs/DESIGN.md §8), lambda_leak 0.05 (§4.4.7: 0 < l << 1).
 *   posture         q_rest = Franka's "ready" pose PANDA_Q_READY (panda_model.h), inside
 *                   all limits (the thesis' Table 6.2 q_rest has q4 = 0.20, outside joint 4's
 *                   [-3.0718, -0.0698]); K_post 0.08 1/s and cap 0.10 rad/s (Table 6.2).
 *   barrier         0.15 rad band, 0.3 rad/s at the limit.
 *   caps            1.0 rad/s per joint and 6 deg per tick (docs/DESIGN.md §8, Table 6.2); the
 *                   position clamp keeps 1 deg inside the hardware limits; T_c = 1 ms.
 */
#include <stddef.h>

#include "ik.h"

ik_cfg_t ik_cfg_default(void)
{
    ik_cfg_t c;
    c.task = IK_TASK_FULL;
    c.task_w_p = FW_R(1.0);
    c.task_w_w = FW_R(1.0);
    c.damp.mode = IK_DAMP_KAPPA;
    c.damp.lambda_min = FW_R(0.01);
    c.damp.lambda_max = FW_R(0.15);
    c.damp.kappa_ok = FW_R(25.0);
    c.damp.kappa_hi = FW_R(250.0);
    c.damp.sigma_lo = FW_R(0.02);
    c.damp.sigma_hi = FW_R(0.10);
    c.sigma_floor = FW_R(1e-6);
    c.sigma_rank = FW_R(0.0);
    c.leak_thr = IK_LEAK_THR;
    c.leak_frac = FW_R(0.05);
    c.post_cap = FW_R(0.10);
    c.jl_margin = FW_R(0.15);
    c.k_jl = FW_R(0.3);
    c.step_max = FW_R(0.104719755119660); /* 6 deg */
    c.pos_margin = FW_R(0.0174532925199433); /* 1 deg */
    c.dt = FW_R(0.001);
    for (uint32_t i = 0u; i < PANDA_NUM_JOINTS; i++) {
        c.joint_w[i] = FW_R(1.0);
        c.q_rest[i] = PANDA_Q_READY[i];
        c.k_post[i] = FW_R(0.08);
        c.dq_cap[i] = FW_R(1.0);
    }
    return c;
}

/* All real fields of the configuration, for the finiteness check. */
static bool cfg_all_finite(const ik_cfg_t *c)
{
    const fw_real s[11] = {c->task_w_p, c->task_w_w, c->sigma_floor, c->sigma_rank,
                           c->leak_thr, c->leak_frac, c->post_cap,   c->jl_margin,
                           c->k_jl,     c->step_max,  c->pos_margin};
    return fw_all_finite(s, 11u) && fw_isfinite(c->dt) &&
           fw_all_finite(c->joint_w, PANDA_NUM_JOINTS) &&
           fw_all_finite(c->q_rest, PANDA_NUM_JOINTS) &&
           fw_all_finite(c->k_post, PANDA_NUM_JOINTS) && fw_all_finite(c->dq_cap, PANDA_NUM_JOINTS);
}

/* Per-joint checks; NULL when all joints are fine. */
static const char *check_joints(const ik_cfg_t *c)
{
    for (uint32_t i = 0u; i < PANDA_NUM_JOINTS; i++) {
        const panda_joint_limit_t *L = &PANDA_JOINT_LIMITS[i];
        const fw_real half_range = FW_R(0.5) * (L->q_max - L->q_min);
        if (!(c->joint_w[i] > FW_R(0.0))) {
            return "joint_w[i] must be > 0";
        }
        if ((c->q_rest[i] < L->q_min) || (c->q_rest[i] > L->q_max)) {
            return "q_rest[i] must lie inside joint i's limits";
        }
        if (c->k_post[i] < FW_R(0.0)) {
            return "k_post[i] must be >= 0";
        }
        if (!(c->dq_cap[i] > FW_R(0.0)) || (c->dq_cap[i] > L->dq_max)) {
            return "dq_cap[i] must be in (0, dq_max of joint i]";
        }
        if (c->jl_margin > half_range) {
            return "jl_margin must be at most half of every joint's range";
        }
        if (c->pos_margin >= half_range) {
            return "pos_margin must be less than half of every joint's range";
        }
    }
    return NULL;
}

fw_status_t ik_cfg_check(const ik_cfg_t *cfg, const char **why)
{
    const char *reason = NULL;
    fw_status_t st = FW_ERR_ARG;
    if (cfg == NULL) {
        reason = "cfg is NULL";
    } else if (!cfg_all_finite(cfg)) {
        reason = "every configuration value must be finite";
        st = FW_ERR_NANINF;
    } else if ((cfg->task != IK_TASK_FULL) && (cfg->task != IK_TASK_TRANSLATION) &&
               (cfg->task != IK_TASK_ORIENTATION)) {
        reason = "task: unknown task";
    } else if (!(cfg->task_w_p > FW_R(0.0)) || !(cfg->task_w_w > FW_R(0.0))) {
        reason = "task_w_p and task_w_w must be > 0";
    } else if (ik_damp_cfg_check(&cfg->damp, &reason) != FW_OK) {
        st = ik_damp_cfg_check(&cfg->damp, NULL);
    } else if ((cfg->sigma_floor < FW_R(0.0)) || (cfg->sigma_rank < FW_R(0.0))) {
        reason = "sigma_floor and sigma_rank must be >= 0";
    } else if (!(cfg->damp.lambda_min > FW_R(0.0)) && !(cfg->sigma_floor > FW_R(0.0)) &&
               (cfg->damp.mode != IK_DAMP_S2)) {
        reason = "lambda_min or sigma_floor must be > 0 (else the DLS gain is unbounded)";
    } else if (!(cfg->leak_thr > FW_R(0.0))) {
        reason = "leak_thr must be > 0";
    } else if ((cfg->leak_frac < FW_R(0.0)) || (cfg->leak_frac >= FW_R(1.0))) {
        reason = "leak_frac must be in [0, 1)";
    } else if ((cfg->post_cap < FW_R(0.0)) || (cfg->jl_margin < FW_R(0.0)) ||
               (cfg->k_jl < FW_R(0.0)) || (cfg->pos_margin < FW_R(0.0))) {
        reason = "post_cap, jl_margin, k_jl and pos_margin must be >= 0";
    } else if (!(cfg->step_max > FW_R(0.0)) || (cfg->step_max > FW_R(0.5))) {
        reason = "step_max must be in (0, 0.5] rad";
    } else if (!(cfg->dt > FW_R(0.0)) || (cfg->dt > FW_R(0.1))) {
        reason = "dt must be in (0, 0.1] s";
    } else {
        reason = check_joints(cfg);
        st = (reason == NULL) ? FW_OK : FW_ERR_ARG;
    }
    if (why != NULL) {
        *why = reason;
    }
    return st;
}
