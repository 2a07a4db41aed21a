/*
 * ik_bias.c - the secondary joint-space terms that ik_step projects into the null space
 * (§3.3.5 (i)-(iii), §6.1.1): posture toward q_rest and a smooth joint-limit barrier. The third
 * ingredient, repulsion (§4.3), is computed by firmware/safety and arrives in ik_in_t.qdot_rep.
 */
#include <stddef.h>

#include "ik.h"

fw_status_t ik_posture(const ik_cfg_t *cfg, const fw_real q[PANDA_NUM_JOINTS], fw_real gain,
                       fw_real out[PANDA_NUM_JOINTS], bool *capped)
{
    *capped = false;
    for (uint32_t i = 0u; i < PANDA_NUM_JOINTS; i++) {
        out[i] = FW_R(0.0);
    }
    if (!fw_all_finite(q, PANDA_NUM_JOINTS) || !fw_isfinite(gain)) {
        return FW_ERR_NANINF;
    }
    if (gain < FW_R(0.0)) {
        return FW_ERR_ARG;
    }
    for (uint32_t i = 0u; i < PANDA_NUM_JOINTS; i++) {
        /* §6.1.1: qdot_post = K_post (q_rest - q), per-joint capped */
        const fw_real p = (gain * cfg->k_post[i]) * (cfg->q_rest[i] - q[i]);
        out[i] = fw_clamp(p, -cfg->post_cap, cfg->post_cap);
        if (out[i] != p) {
            *capped = true;
        }
    }
    return FW_OK;
}

fw_status_t ik_joint_limit_barrier(const ik_cfg_t *cfg, const fw_real q[PANDA_NUM_JOINTS],
                                   fw_real out[PANDA_NUM_JOINTS])
{
    for (uint32_t i = 0u; i < PANDA_NUM_JOINTS; i++) {
        out[i] = FW_R(0.0);
    }
    if (!fw_all_finite(q, PANDA_NUM_JOINTS)) {
        return FW_ERR_NANINF;
    }
    const fw_real m = cfg->jl_margin;
    if (!(m > FW_R(0.0))) {
        return FW_OK; /* no band: barrier off */
    }
    for (uint32_t i = 0u; i < PANDA_NUM_JOINTS; i++) {
        const panda_joint_limit_t *L = &PANDA_JOINT_LIMITS[i];
        /* Inside the band of width m at a limit the push grows from 0 (C1: s'(0) = 0) to k_jl at
         * the limit (and stays there beyond it), directed away from that limit:
         *     b = k_jl (s((m - (q - q_min)) / m) - s((m - (q_max - q)) / m)) */
        const fw_real x_lo = (m - (q[i] - L->q_min)) / m;
        const fw_real x_hi = (m - (L->q_max - q[i])) / m;
        out[i] = cfg->k_jl * (fw_smoothstep(x_lo) - fw_smoothstep(x_hi));
    }
    return FW_OK;
}
