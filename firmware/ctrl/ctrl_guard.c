/* ctrl_guard.c - the last stage before the output: controlled stops and hold-last-safe
 * (docs/DESIGN.md §3, thesis §3.4.3), the joint-acceleration guard and the position integration. */
#include "ctrl_internal.h"

void ctrl_decelerate(const fw_ctrl_cfg_t *cfg, const fw_real dq_prev[FW_CTRL_NJ], fw_real dq_out[FW_CTRL_NJ])
{
    /* One uniform factor keeps the direction: every joint loses at most ddq_stop_i dt of
     * speed this tick, and the command reaches rest exactly (no jump, no reversal). */
    fw_real a = FW_R(1.0); /* fraction of the speed that may be removed this tick */
    for (uint32_t i = 0u; i < FW_CTRL_NJ; i++) {
        const fw_real v = fw_fabs(dq_prev[i]);
        if (v > FW_R(0.0)) {
            a = fw_min(a, cfg->ddq_stop[i] * cfg->dt / v);
        }
    }
    for (uint32_t i = 0u; i < FW_CTRL_NJ; i++) {
        dq_out[i] = fw_isfinite(dq_prev[i]) ? (FW_R(1.0) - a) * dq_prev[i] : FW_R(0.0);
    }
}

bool ctrl_accel_guard(const fw_ctrl_cfg_t *cfg, const fw_real dq_prev[FW_CTRL_NJ],
                      const fw_real dq_in[FW_CTRL_NJ], fw_real dq_out[FW_CTRL_NJ])
{
    bool limited = false;
    for (uint32_t i = 0u; i < FW_CTRL_NJ; i++) {
        const fw_real step = cfg->ddq_stop[i] * cfg->dt;
        const fw_real d = fw_clamp(dq_in[i] - dq_prev[i], -step, step);
        limited = limited || (d != dq_in[i] - dq_prev[i]);
        dq_out[i] = dq_prev[i] + d;
    }
    return limited;
}

void ctrl_integrate(const fw_ctrl_cfg_t *cfg, const fw_real q_ref[FW_CTRL_NJ], fw_real dq[FW_CTRL_NJ],
                    fw_real q_cmd[FW_CTRL_NJ])
{
    for (uint32_t i = 0u; i < FW_CTRL_NJ; i++) {
        const fw_real lo = PANDA_JOINT_LIMITS[i].q_min + cfg->ik.pos_margin;
        const fw_real hi = PANDA_JOINT_LIMITS[i].q_max - cfg->ik.pos_margin;
        fw_real q = q_ref[i] + cfg->dt * dq[i];
        /* never past the band, nor further outside it than the reference already is (a joint
         * outside the band may only move back in, never jump to its edge) */
        q = fw_max(q, fw_min(lo, q_ref[i]));
        q = fw_min(q, fw_max(hi, q_ref[i]));
        dq[i] = (q - q_ref[i]) / cfg->dt;
        q_cmd[i] = q;
    }
}
