/*
 * safety_proxies.c - the robot's safety proxies: capsules rigidly attached to the link frames
 * (§2.2.4, §6.1.5: about 15 link-attached volumes), grouped proximal -> distal (Table 2.1).
 *
 * Why the default table covers the robot. Each proxy is built on one capsule of the Panda's
 * physical envelope (firmware/kin/panda_geometry.c, same link frame): the same segment, or a
 * longer one containing it, with the radius enlarged by at least 0.02 m. A capsule (a, b, r)
 * lies inside a capsule (c, d, R) when dist(a, cd) + r <= R and dist(b, cd) + r <= R (the
 * distance to a segment is convex along a segment), so every envelope capsule is contained
 * with a margin of R - r - max(dist) >= 0.02 m = SAFETY_PROXY_ENVELOPE_MARGIN_M. The 0.02 m
 * margin absorbs the difference between the envelope and the real castings (cables, screw
 * heads, the flange adapter) and the FK calibration error of a real arm (mm level).
 * Two proxies are added beyond the envelope:
 *   - the L4 "diagonal" along the kinematic segment from joint 4 to the wrist centre (the
 *     envelope's forearm capsule is offset from it by 0.0825 m), so that the kinematic skeleton
 *     L1..L7, F is everywhere at least SAFETY_PROXY_SKELETON_DEPTH_M = 0.06 m inside a proxy;
 *   - the Franka hand (the standard tool, docs/DESIGN.md §5), a capsule across the gripper width in L7
 *     coordinates: the hand frame is the flange rotated by -45 deg about z, so the hand's y axis
 *     is (sin 45, cos 45, 0) in L7; the capsule spans +-0.06 m along it at z = 0.107 + 0.045 m
 *     with radius 0.075 m, which covers the hand body (about 0.20 x 0.07 x 0.07 m) and the
 *     fingertips at the TCP (0.1034 m beyond the flange). Without a hand it only adds margin.
 * Both claims are checked by tests/safety/test_proxies.c at random configurations.
 */
#include "safety.h"

#include "fw_fault.h"

#define PROXY(link, group, ax, ay, az, bx, by, bz, r)                                  \
    {                                                                                  \
        (link), (group), {{FW_R(ax), FW_R(ay), FW_R(az)}}, {{FW_R(bx), FW_R(by), FW_R(bz)}}, \
            FW_R(r)                                                                    \
    }

#define G_PROX ((uint8_t)SAFETY_GROUP_PROXIMAL)
#define G_MID ((uint8_t)SAFETY_GROUP_MID)
#define G_DIST ((uint8_t)SAFETY_GROUP_DISTAL)

/* Coordinates in the link frame [m]; "env" names the panda_geometry capsule it contains. */
const safety_proxy_t SAFETY_DEFAULT_PROXIES[] = {
    /* group proximal: base, links 1-2 (Table 2.1 "Link 1-2", plus the fixed base) */
    PROXY(0u, G_PROX, 0.0, 0.0, 0.08, 0.0, 0.0, 0.14, 0.11),     /* env base housing r 0.09 */
    PROXY(1u, G_PROX, 0.0, 0.0, -0.19, 0.0, 0.0, -0.05, 0.09),   /* env shoulder column r 0.07 */
    PROXY(2u, G_PROX, 0.0, 0.0, -0.07, 0.0, 0.0, 0.07, 0.09),    /* env joint 2 housing r 0.07 */
    PROXY(2u, G_PROX, 0.0, 0.0, 0.0, 0.0, -0.16, 0.0, 0.085),    /* env upper arm lower r 0.065 */
    /* group mid: links 3-5 (Table 2.1 "Link 3-5") */
    PROXY(3u, G_MID, 0.0, 0.0, -0.20, 0.0, 0.0, -0.02, 0.085),   /* env upper arm upper r 0.065 */
    PROXY(3u, G_MID, 0.0, 0.0, -0.03, 0.0825, 0.0, 0.0, 0.085),  /* env elbow bridge r 0.065 */
    PROXY(4u, G_MID, 0.0, 0.0, -0.07, 0.0, 0.0, 0.07, 0.09),     /* env joint 4 housing r 0.07 */
    PROXY(4u, G_MID, 0.0, 0.0, 0.0, -0.0825, 0.10, 0.0, 0.085),  /* env forearm bridge r 0.065 */
    PROXY(4u, G_MID, 0.0, 0.0, 0.0, -0.0825, 0.384, 0.0, 0.08),  /* diagonal joint 4 -> wrist */
    PROXY(5u, G_MID, 0.0, 0.0, -0.27, 0.0, 0.0, -0.04, 0.08),    /* env forearm r 0.06 */
    /* group distal: links 6-7 and the tool (Table 2.1 "Link 7 / Tool") */
    PROXY(6u, G_DIST, 0.0, 0.0, -0.06, 0.0, 0.0, 0.03, 0.085),   /* env wrist housing r 0.065 */
    PROXY(6u, G_DIST, 0.0, 0.0, 0.0, 0.088, 0.0, 0.0, 0.075),    /* env wrist bridge r 0.055 */
    PROXY(7u, G_DIST, 0.0, 0.0, -0.04, 0.0, 0.0, 0.107, 0.075),  /* env joint 7 (0.055) + plate */
    PROXY(7u, G_DIST, -0.0424, -0.0424, 0.152, 0.0424, 0.0424, 0.152, 0.075), /* Franka hand */
};

/* The table's length, from the table itself: a new proxy is one row above. */
#define N_DEFAULT ((uint32_t)(sizeof SAFETY_DEFAULT_PROXIES / sizeof SAFETY_DEFAULT_PROXIES[0]))
_Static_assert((N_DEFAULT >= 1u) && (N_DEFAULT <= SAFETY_MAX_PROXIES),
               "the default proxy table must fit safety_proxy_cfg_t (SAFETY_MAX_PROXIES)");
const uint32_t SAFETY_NUM_DEFAULT_PROXIES = N_DEFAULT;

void safety_proxy_cfg_default(safety_proxy_cfg_t *cfg)
{
    if (cfg == NULL) {
        return;
    }
    cfg->n = N_DEFAULT;
    for (uint32_t i = 0u; i < SAFETY_MAX_PROXIES; i++) {
        if (i < N_DEFAULT) {
            cfg->p[i] = SAFETY_DEFAULT_PROXIES[i];
        } else {
            cfg->p[i] = SAFETY_DEFAULT_PROXIES[0]; /* unused slot, ignored (i >= n) */
        }
    }
}

fw_status_t safety_proxy_cfg_check(const safety_proxy_cfg_t *cfg)
{
    FW_CHECK(cfg != NULL, FW_ERR_ARG);
    if ((cfg->n == 0u) || (cfg->n > SAFETY_MAX_PROXIES)) {
        return FW_ERR_SIZE;
    }
    for (uint32_t i = 0u; i < cfg->n; i++) {
        const safety_proxy_t *p = &cfg->p[i];
        if (!fw_v3_isfinite(p->a_L) || !fw_v3_isfinite(p->b_L) || !fw_isfinite(p->radius)) {
            return FW_ERR_NANINF;
        }
        if ((p->link > PANDA_NUM_JOINTS) || (p->group >= SAFETY_NUM_GROUPS) ||
            !(p->radius > FW_R(0.0)) || (p->radius > FW_R(1.0))) {
            return FW_ERR_ARG;
        }
    }
    return FW_OK;
}

fw_status_t safety_proxies_pose(const safety_proxy_cfg_t *cfg, const fw_tf_t *T_W_B,
                                const kin_frames_t *f, safety_robot_caps_t *out)
{
    FW_CHECK((cfg != NULL) && (T_W_B != NULL) && (f != NULL) && (out != NULL), FW_ERR_ARG);
    out->n = 0u;
    const fw_status_t st = safety_proxy_cfg_check(cfg);
    /* the slots this call does not fill (all of them on error) are cleared: inactive */
    for (uint32_t i = (st == FW_OK) ? cfg->n : 0u; i < SAFETY_MAX_PROXIES; i++) {
        out->cap[i].a = fw_v3_zero();
        out->cap[i].b = fw_v3_zero();
        out->cap[i].radius = FW_R(0.0);
        out->cap[i].active = false;
        out->link[i] = 0u;
        out->group[i] = 0u;
    }
    if (st != FW_OK) {
        return st;
    }
    /* T_W_L = T_W_B T_B_L once per link (link 0 is the base frame itself), not once per proxy:
     * the same products, so the same bits, for 8 links instead of up to 24 proxies */
    fw_tf_t T_W_L[PANDA_NUM_JOINTS + 1u];
    T_W_L[0] = *T_W_B;
    for (uint32_t l = 1u; l <= PANDA_NUM_JOINTS; l++) {
        T_W_L[l] = fw_tf_mul(T_W_B, &f->T_B_L[l - 1u]);
    }
    bool finite = true;
    for (uint32_t i = 0u; i < cfg->n; i++) {
        const safety_proxy_t *p = &cfg->p[i];
        const fw_tf_t *T = &T_W_L[p->link]; /* link <= PANDA_NUM_JOINTS: safety_proxy_cfg_check */
        out->cap[i].a = fw_tf_apply(T, p->a_L);
        out->cap[i].b = fw_tf_apply(T, p->b_L);
        out->cap[i].radius = p->radius;
        out->cap[i].active = true;
        out->link[i] = p->link;
        out->group[i] = p->group;
        finite = finite && fw_v3_isfinite(out->cap[i].a) && fw_v3_isfinite(out->cap[i].b);
    }
    if (!finite) {
        for (uint32_t i = 0u; i < SAFETY_MAX_PROXIES; i++) {
            out->cap[i].active = false;
        }
        return FW_ERR_NANINF;
    }
    out->n = cfg->n;
    return FW_OK;
}
