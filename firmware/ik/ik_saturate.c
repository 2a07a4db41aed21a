/*
 * ik_saturate.c - the limiter chain after task-priority composition (§3.3.3, §6.1.1 "servo-aware
 * execution"; docs/DESIGN.md §6):
 *     uniform scaling to the joint-rate caps -> per-joint clip -> per-tick step cap
 *     -> q_cmd = q + dt qdot -> position clamp with margin.
 * Uniform scaling keeps the direction of qdot, so the primary task is slowed, not bent; the
 * step cap is applied the same way. Only the final position clamp acts per joint.
 */
#include <stddef.h>

#include "ik.h"

/* out may alias qdot: qdot is read completely before out is written. */
fw_status_t ik_uniform_scale(const fw_real *qdot, const fw_real *cap, uint32_t n, fw_real *out,
                             fw_real *gamma)
{
    *gamma = FW_R(0.0);
    if ((n < 1u) || (n > FW_MAT_MAX)) {
        return FW_ERR_SIZE; /* out is not written: its length is unknown */
    }
    fw_status_t st = FW_OK;
    fw_real g = FW_R(1.0);
    if (!fw_all_finite(qdot, n) || !fw_all_finite(cap, n)) {
        st = FW_ERR_NANINF;
    } else {
        for (uint32_t i = 0u; i < n; i++) {
            const fw_real a = fw_fabs(qdot[i]);
            if (!(cap[i] > FW_R(0.0))) {
                st = FW_ERR_ARG;
            } else if (a > cap[i]) {
                g = fw_min(g, cap[i] / a); /* §3.3.3: gamma = min(1, min_i cap_i / |qdot_i|) */
            } else {
                /* within its cap */
            }
        }
    }
    if (st != FW_OK) {
        for (uint32_t i = 0u; i < n; i++) {
            out[i] = FW_R(0.0);
        }
        return st;
    }
    if (g < FW_R(1.0)) {
        /* Round gamma down by 2 eps so that the rounded products gamma |qdot_i| stay <= cap_i
         * (the thesis' +epsilon in the denominator, made exact). */
        g *= (FW_R(1.0) - (FW_R(2.0) * FW_EPS));
    }
    for (uint32_t i = 0u; i < n; i++) {
        out[i] = g * qdot[i];
    }
    *gamma = g;
    return FW_OK;
}

fw_status_t ik_saturate(const ik_cfg_t *cfg, const fw_real q[PANDA_NUM_JOINTS],
                        const fw_real qdot_in[PANDA_NUM_JOINTS], fw_real qdot_out[PANDA_NUM_JOINTS],
                        fw_real q_cmd[PANDA_NUM_JOINTS], fw_real *gamma, uint32_t *flags)
{
    const uint32_t n = PANDA_NUM_JOINTS;
    fw_real qd[PANDA_NUM_JOINTS];
    fw_real g_rate = FW_R(0.0);
    for (uint32_t i = 0u; i < n; i++) {
        qdot_out[i] = FW_R(0.0);
        q_cmd[i] = fw_isfinite(q[i]) ? q[i] : FW_R(0.0);
    }
    *gamma = FW_R(0.0);
    if (!fw_all_finite(q, n)) {
        return FW_ERR_NANINF;
    }
    if (!(cfg->dt > FW_R(0.0)) || !(cfg->step_max > FW_R(0.0))) {
        return FW_ERR_ARG;
    }
    /* 1. uniform scaling to the per-joint caps (direction preserved) */
    fw_status_t st = ik_uniform_scale(qdot_in, cfg->dq_cap, n, qd, &g_rate);
    if (st != FW_OK) {
        return st;
    }
    if (g_rate < FW_R(1.0)) {
        *flags |= IK_SAT_GAMMA;
    }
    /* 2. per-joint clip: a guard, it never binds after step 1 */
    for (uint32_t i = 0u; i < n; i++) {
        const fw_real c = fw_clamp(qd[i], -cfg->dq_cap[i], cfg->dq_cap[i]);
        if (c != qd[i]) {
            *flags |= IK_SAT_CLIP;
        }
        qd[i] = c;
    }
    /* 3. per-tick step cap |dt qdot_i| <= step_max, as a uniform scale of the step */
    fw_real step[PANDA_NUM_JOINTS];
    fw_real step_cap[PANDA_NUM_JOINTS];
    for (uint32_t i = 0u; i < n; i++) {
        step[i] = cfg->dt * qd[i];
        step_cap[i] = cfg->step_max;
    }
    fw_real g_step = FW_R(1.0);
    st = ik_uniform_scale(step, step_cap, n, step, &g_step);
    if (st != FW_OK) {
        return st;
    }
    if (g_step < FW_R(1.0)) {
        *flags |= IK_SAT_STEP;
        for (uint32_t i = 0u; i < n; i++) {
            qd[i] *= g_step;
        }
    }
    /* 4. integrate, 5. position clamp to [q_min + margin, q_max - margin]; a joint already in the
     * margin band (or beyond) keeps its position as the bound instead of being pulled back. */
    for (uint32_t i = 0u; i < n; i++) {
        const panda_joint_limit_t *L = &PANDA_JOINT_LIMITS[i];
        const fw_real lo = fw_min(q[i], L->q_min + cfg->pos_margin);
        const fw_real hi = fw_max(q[i], L->q_max - cfg->pos_margin);
        const fw_real target = q[i] + step[i];
        q_cmd[i] = fw_clamp(target, lo, hi);
        if (q_cmd[i] != target) {
            *flags |= IK_SAT_POS;
            qd[i] = (q_cmd[i] - q[i]) / cfg->dt;
        }
        qdot_out[i] = qd[i];
    }
    *gamma = g_rate * g_step;
    return FW_OK;
}
