/* ctrl_internal.h - stages of the tick shared by the ctrl_*.c files (not a public API). */
#ifndef CTRL_INTERNAL_H
#define CTRL_INTERNAL_H

#include "ctrl.h"

/* The goal pose in B for a world position, keeping R_B (or the configured orientation). */
fw_tf_t ctrl_goal_pose_B(const fw_ctrl_cfg_t *cfg, fw_vec3_t goal_p_W, const fw_mat3_t *R_B_keep);
/* FW_OK when goal_p_W is inside the checked workspace (reach from the shoulder, height). */
fw_status_t ctrl_goal_check(const fw_ctrl_cfg_t *cfg, fw_vec3_t goal_p_W);
/* Start the time law of cfg->task from the TCP pose T_B_tcp toward c->T_B_goal. */
fw_status_t ctrl_task_start(fw_ctrl_t *c, const fw_ctrl_cfg_t *cfg, const fw_tf_t *T_B_tcp);
/* Stage 5, the reference sample: the time law of cfg->task at the TCP pose T_B_tcp under the
 * supervisor's gate, as a raw twist [m/s, rad/s, B] (zero when it fails). Fills the task fields
 * of tel (s, sdot, phase, d_goal, p_W_des). */
fw_status_t ctrl_task_reference(fw_ctrl_t *c, const fw_ctrl_cfg_t *cfg, const fw_tf_t *T_B_tcp,
                                const safety_sup_out_t *gate, fw_real v_allow, fw_real raw[6],
                                fw_ctrl_telemetry_t *tel);
/* Stage 6, the task twist: xdot = rate_limit(caps(eta raw)) [m/s, rad/s, B], also into tel. */
fw_status_t ctrl_task_shape(fw_ctrl_t *c, const fw_ctrl_cfg_t *cfg, const fw_real raw[6], fw_real eta,
                            fw_real xdot[6], fw_ctrl_telemetry_t *tel);
/* Stages 5 and 6 in one call (the tick calls them one by one; bench/ times them together). */
fw_status_t ctrl_task_twist(fw_ctrl_t *c, const fw_ctrl_cfg_t *cfg, const fw_tf_t *T_B_tcp,
                            const safety_sup_out_t *gate, fw_real v_allow, fw_real eta, fw_real xdot[6],
                            fw_ctrl_telemetry_t *tel);
/* Largest TCP speed [m/s] whose protective separation distance fits the separation d [m] less
 * margin [m] (ctrl_ssm.c); FW_REAL_MAX without S_p or without a person. */
fw_real ctrl_ssm_speed_limit(const fw_ctrl_cfg_t *cfg, fw_real d, fw_real margin);
/* dq decelerated toward rest by at most ddq_stop dt per joint, direction kept (hold-last-safe
 * and controlled stops, DESIGN section 3). */
void ctrl_decelerate(const fw_ctrl_cfg_t *cfg, const fw_real dq_prev[FW_CTRL_NJ], fw_real dq_out[FW_CTRL_NJ]);
/* Joint-acceleration guard: dq_out = dq_prev + clip(dq_in - dq_prev, +-ddq_stop dt).
 * Returns true if it limited anything. */
bool ctrl_accel_guard(const fw_ctrl_cfg_t *cfg, const fw_real dq_prev[FW_CTRL_NJ],
                      const fw_real dq_in[FW_CTRL_NJ], fw_real dq_out[FW_CTRL_NJ]);
/* q_cmd = q_ref + dt dq clamped to the joint limits less ik.pos_margin; dq is then the rate
 * actually commanded. */
void ctrl_integrate(const fw_ctrl_cfg_t *cfg, const fw_real q_ref[FW_CTRL_NJ], fw_real dq[FW_CTRL_NJ],
                    fw_real q_cmd[FW_CTRL_NJ]);

#endif /* CTRL_INTERNAL_H */
