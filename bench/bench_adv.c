/* bench_adv.c - the adversarial worst-case inputs of issue 15 (see bench_adv.h): a person
 * wrapped around the arm, for the host tick timing, callgrind and the target's instruction
 * count (it is plain C on fw_real, so the Cortex-M7 image links it too). */
#include "bench_adv.h"

/* Human radii of the default model (safety_human.c) [m]. */
#define ADV_R_UPPER FW_R(0.06)
#define ADV_R_TORSO FW_R(0.17)
#define ADV_R_HEAD FW_R(0.12)
#define ADV_R_FORE FW_R(0.05)

/* Where each skeleton joint sits: next to proxy `proxy` at parameter u of its axis, on side
 * `side` (+1 / -1 of a direction perpendicular to the axis), `gap` [m] outside both surfaces. */
typedef struct {
    uint8_t joint, proxy;
    fw_real u, side, r_h;
} adv_anchor_t;

/* Right arm along one side of the chain (shoulder at link 1, elbow at link 3, wrist at
 * link 5, the hand sphere beyond it at the wrist), left arm along the other (base, link 4,
 * link 7: the hand sphere at the Franka hand), the torso capsule between links 2 and 2', the
 * head at the link-4 diagonal. SC and HC (no volume of their own) follow from the others. */
static const adv_anchor_t ADV_ANCHORS[9] = {
    {(uint8_t)SAFETY_J_RS, 1u, FW_R(0.5), FW_R(1.0), ADV_R_UPPER},
    {(uint8_t)SAFETY_J_RE, 4u, FW_R(0.5), FW_R(1.0), ADV_R_UPPER},
    {(uint8_t)SAFETY_J_RW, 9u, FW_R(0.3), FW_R(1.0), ADV_R_FORE},
    {(uint8_t)SAFETY_J_LS, 0u, FW_R(0.5), FW_R(-1.0), ADV_R_UPPER},
    {(uint8_t)SAFETY_J_LE, 6u, FW_R(0.5), FW_R(-1.0), ADV_R_UPPER},
    {(uint8_t)SAFETY_J_LW, 12u, FW_R(0.5), FW_R(-1.0), ADV_R_FORE},
    {(uint8_t)SAFETY_J_ABD, 2u, FW_R(0.5), FW_R(-1.0), ADV_R_TORSO},
    {(uint8_t)SAFETY_J_SPINE, 3u, FW_R(0.5), FW_R(1.0), ADV_R_TORSO},
    {(uint8_t)SAFETY_J_HEAD, 8u, FW_R(0.5), FW_R(-1.0), ADV_R_HEAD},
};

static fw_vec3_t perpendicular(fw_vec3_t axis)
{
    fw_vec3_t n = fw_v3_normalize(fw_v3_cross(axis, fw_v3(FW_R(0.0), FW_R(0.0), FW_R(1.0))), FW_R(1e-6));
    if (!(fw_v3_dot(n, n) > FW_R(0.5))) {
        n = fw_v3_normalize(fw_v3_cross(axis, fw_v3(FW_R(1.0), FW_R(0.0), FW_R(0.0))), FW_R(1e-6));
    }
    if (!(fw_v3_dot(n, n) > FW_R(0.5))) {
        n = fw_v3(FW_R(1.0), FW_R(0.0), FW_R(0.0)); /* a sphere proxy: any direction */
    }
    return n;
}

fw_status_t bench_adv_joints(const fw_ctrl_cfg_t *cfg, const fw_real q[PANDA_NUM_JOINTS], fw_real gap,
                             fw_vec3_t p_W[SAFETY_NUM_SKEL_JOINTS])
{
    kin_frames_t f;
    safety_robot_caps_t caps;
    fw_status_t st = kin_fk(&cfg->kin, q, &f);
    if (st == FW_OK) {
        st = safety_proxies_pose(&cfg->safety.proxies, &cfg->safety.T_W_B, &f, &caps);
    }
    if (st != FW_OK) {
        return st;
    }
    for (uint32_t i = 0u; i < 9u; i++) {
        const adv_anchor_t *an = &ADV_ANCHORS[i];
        const uint32_t k = (an->proxy < caps.n) ? an->proxy : 0u;
        const safety_capsule_t *c = &caps.cap[k];
        const fw_vec3_t axis = fw_v3_sub(c->b, c->a);
        const fw_vec3_t x = fw_v3_axpy(c->a, an->u, axis);
        const fw_real off = an->side * (c->radius + an->r_h + gap);
        p_W[an->joint] = fw_v3_axpy(x, off, perpendicular(axis));
    }
    /* SC between the shoulders (and toward the head), HC 5 cm below the abdomen */
    p_W[SAFETY_J_SC] = fw_v3_scale(fw_v3_add(fw_v3_add(p_W[SAFETY_J_RS], p_W[SAFETY_J_LS]),
                                             fw_v3_add(p_W[SAFETY_J_SPINE], p_W[SAFETY_J_HEAD])), FW_R(0.25));
    p_W[SAFETY_J_HC] = fw_v3_add(p_W[SAFETY_J_ABD], fw_v3(FW_R(0.0), FW_R(0.0), FW_R(-0.05)));
    return FW_OK;
}

void bench_adv_frame(const fw_ctrl_cfg_t *cfg, const fw_vec3_t p_W[SAFETY_NUM_SKEL_JOINTS],
                     safety_skeleton_t *frame)
{
    const fw_tf_t T_S_W = fw_tf_inverse(&cfg->safety.human.T_W_S);
    for (uint32_t j = 0u; j < SAFETY_NUM_SKEL_JOINTS; j++) {
        frame->p_S[j] = fw_tf_apply(&T_S_W, p_W[j]);
    }
    frame->valid = true;
    frame->joint_mask = (1u << SAFETY_NUM_SKEL_JOINTS) - 1u;
}

fw_real bench_adv_coverage(const safety_robot_caps_t *robot, const safety_capsule_t human[SAFETY_NUM_HUMAN_CAPSULES])
{
    fw_real worst = FW_R(-1e9);
    for (uint32_t k = 0u; k < robot->n; k++) {
        fw_real best = SAFETY_D_FAR;
        for (uint32_t c = 0u; c < SAFETY_NUM_HUMAN_CAPSULES; c++) {
            safety_dist_t d;
            if (human[c].active && (safety_dist_capsule_capsule(robot->cap[k].a, robot->cap[k].b, robot->cap[k].radius,
                                                                 human[c].a, human[c].b, human[c].radius, &d) == FW_OK)) {
                best = fw_min(best, d.d);
            }
        }
        worst = fw_max(worst, best);
    }
    return worst;
}
