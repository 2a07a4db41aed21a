/* bench_adv.h - the adversarial worst-case input set of issue 15: "every proxy within 5 cm of a
 * human volume", a person wrapped around the arm, built from the robot's own posture.
 *
 * The skeleton joints are put next to the posed proxies (bench_adv.c: right arm along one side
 * of the chain, left arm along the other, torso and head beside links 2 and 4), `gap` outside
 * both surfaces, so the frame is a valid tracker frame (all joints, plausible bone lengths)
 * that the safety chain accepts and turns into its capsules. How close that brings every
 * proxy is measured, not assumed: bench_adv_coverage is the largest, over the proxies, of the
 * distance to the nearest human volume (<= 0.05 m: every proxy within 5 cm).
 * Plain C on fw_real: the host bench and the Cortex-M7 image (bench/cm_tick_adv.c) share it. */
#ifndef BENCH_ADV_H
#define BENCH_ADV_H

#include "ctrl.h"
#include "safety.h"

/* Joints in W [m] next to the proxies of posture q (cfg's proxies, base and model). */
fw_status_t bench_adv_joints(const fw_ctrl_cfg_t *cfg, const fw_real q[PANDA_NUM_JOINTS], fw_real gap,
                             fw_vec3_t p_W[SAFETY_NUM_SKEL_JOINTS]);
/* Those joints as the tracker's frame (sensor frame S of cfg, all joints, valid); the caller
 * keeps the stamp and sequence number. */
void bench_adv_frame(const fw_ctrl_cfg_t *cfg, const fw_vec3_t p_W[SAFETY_NUM_SKEL_JOINTS],
                     safety_skeleton_t *frame);
/* max over proxies k of min over active human volumes c of d(k, c) [m]. */
fw_real bench_adv_coverage(const safety_robot_caps_t *robot, const safety_capsule_t human[SAFETY_NUM_HUMAN_CAPSULES]);

#endif /* BENCH_ADV_H */
