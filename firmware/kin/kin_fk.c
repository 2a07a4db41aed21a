/* kin_fk.c - forward kinematics of the Panda by modified DH (§3.3.1, docs/DESIGN.md §5). */
#include "kin.h"

kin_cfg_t kin_cfg_default(void)
{
    kin_cfg_t cfg;
    cfg.T_F_T = fw_tf_identity();
    return cfg;
}

fw_tf_t kin_tool_franka_hand(void)
{
    fw_tf_t t;
    t.R = fw_m3_rot_z(-FW_PI / FW_R(4.0));
    t.p = fw_v3(FW_R(0.0), FW_R(0.0), FW_R(0.1034));
    return t;
}

/* A_i = Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(q_i) Tz(d_i):
 *   R = Rx(alpha) Rz(q),  p = (a, -sin(alpha) d, cos(alpha) d). */
static fw_tf_t mdh_transform(const panda_mdh_t *dh, fw_real q)
{
    const fw_real ca = fw_cos(dh->alpha_prev);
    const fw_real sa = fw_sin(dh->alpha_prev);
    const fw_real cq = fw_cos(q);
    const fw_real sq = fw_sin(q);
    fw_tf_t t;
    t.R.m[0][0] = cq;
    t.R.m[0][1] = -sq;
    t.R.m[0][2] = FW_R(0.0);
    t.R.m[1][0] = ca * sq;
    t.R.m[1][1] = ca * cq;
    t.R.m[1][2] = -sa;
    t.R.m[2][0] = sa * sq;
    t.R.m[2][1] = sa * cq;
    t.R.m[2][2] = ca;
    t.p = fw_v3(dh->a_prev, -sa * dh->d, ca * dh->d);
    return t;
}

static bool tf_isfinite(const fw_tf_t *t) { return fw_m3_isfinite(&t->R) && fw_v3_isfinite(t->p); }

fw_status_t kin_fk(const kin_cfg_t *cfg, const fw_real q[PANDA_NUM_JOINTS], kin_frames_t *out)
{
    const fw_tf_t I = fw_tf_identity();
    if (!fw_all_finite(q, PANDA_NUM_JOINTS) || !tf_isfinite(&cfg->T_F_T)) {
        for (uint32_t i = 0u; i < PANDA_NUM_JOINTS; i++) {
            out->T_B_L[i] = I;
        }
        out->T_B_F = I;
        out->T_B_T = I;
        return FW_ERR_NANINF;
    }
    fw_tf_t T = I;
    for (uint32_t i = 0u; i < PANDA_NUM_JOINTS; i++) {
        const fw_tf_t A = mdh_transform(&PANDA_MDH[i], q[i]);
        T = fw_tf_mul(&T, &A);
        out->T_B_L[i] = T;
    }
    fw_tf_t A_F = I;
    A_F.p.v[2] = PANDA_D_FLANGE;
    out->T_B_F = fw_tf_mul(&T, &A_F);
    out->T_B_T = fw_tf_mul(&out->T_B_F, &cfg->T_F_T);
    return FW_OK;
}
