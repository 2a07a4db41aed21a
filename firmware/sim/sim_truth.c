/*
 * sim_truth.c - ground-truth clearance of the closed loop without a bus (see sim.h): the
 * person's physical body at the true joint positions of the instant against the robot's
 * physical envelope at the plant's joint positions, the same two models hostsim's SIM_TRUTH
 * uses (hostsim/truth_distance.cpp): the mannequin (upper arms RS-RE / LS-LE, forearms RE-RW /
 * LE-LW, torso ABD-SPINE as capsules, the head a sphere; radii data/cell.json
 * "mannequin_radii", each below the firmware's conservative radius) and the link envelope of
 * kin/panda_geometry.c (the collision geometry of data/panda.urdf). Neither the firmware's
 * padded proxies nor its conservative capsules, nor the tracker's latency, enter it.
 */
#include "sim.h"

#include "kin.h"
#include "panda_geometry.h"

void sim_truth_radii_default(sim_body_radii_t *r)
{
    r->upper_arm = FW_R(0.05); /* data/cell.json mannequin_radii (hostsim::default_cell()) */
    r->forearm = FW_R(0.04);
    r->torso = FW_R(0.15);
    r->head = FW_R(0.10);
}

#define SIM_BODY_PARTS 6u

fw_status_t sim_truth_clearance(const sim_body_radii_t *r, const fw_tf_t *T_W_B, const fw_real q[PANDA_NUM_JOINTS],
                                const fw_vec3_t p_W[SAFETY_NUM_SKEL_JOINTS], fw_real *d)
{
    *d = SAFETY_D_FAR;
    if (!fw_all_finite(q, PANDA_NUM_JOINTS)) {
        return FW_ERR_NANINF;
    }
    for (uint32_t j = 0u; j < SAFETY_NUM_SKEL_JOINTS; j++) {
        if (!fw_v3_isfinite(p_W[j])) {
            return FW_ERR_NANINF;
        }
    }
    const uint8_t ends[SIM_BODY_PARTS][2] = {
        {SAFETY_J_RS, SAFETY_J_RE}, {SAFETY_J_RE, SAFETY_J_RW}, {SAFETY_J_LS, SAFETY_J_LE},
        {SAFETY_J_LE, SAFETY_J_LW}, {SAFETY_J_ABD, SAFETY_J_SPINE}, {SAFETY_J_HEAD, SAFETY_J_HEAD}};
    const fw_real radius[SIM_BODY_PARTS] = {r->upper_arm, r->forearm, r->upper_arm, r->forearm, r->torso, r->head};
    kin_frames_t f;
    const kin_cfg_t kcfg = kin_cfg_default(); /* the envelope hangs on the links, not on a tool */
    fw_status_t st = kin_fk(&kcfg, q, &f);
    if (st != FW_OK) {
        return st;
    }
    fw_real best = SAFETY_D_FAR;
    for (uint32_t c = 0u; c < PANDA_NUM_LINK_CAPSULES; c++) {
        const panda_capsule_t *pc = &PANDA_LINK_CAPSULES[c];
        fw_tf_t T = *T_W_B;
        if (pc->link > 0u) {
            T = fw_tf_mul(T_W_B, &f.T_B_L[pc->link - 1u]);
        }
        const fw_vec3_t a = fw_tf_apply(&T, pc->a_L);
        const fw_vec3_t b = fw_tf_apply(&T, pc->b_L);
        for (uint32_t h = 0u; h < SIM_BODY_PARTS; h++) {
            safety_dist_t out;
            st = safety_dist_capsule_capsule(a, b, pc->radius, p_W[ends[h][0]], p_W[ends[h][1]], radius[h], &out);
            if (st != FW_OK) {
                return st;
            }
            best = fw_min(best, out.d);
        }
    }
    *d = best;
    return FW_OK;
}
