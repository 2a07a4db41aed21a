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
/* The SSM speed bound of this tick (ctrl_ssm.c). */
typedef struct {
    fw_real v_allow; /* largest allowed speed toward the person [m/s] (FW_REAL_MAX: none) */
    fw_real k;       /* time scale of the task in [0, 1] (CONTINUOUS), 1 in STOP_ONLY */
    uint8_t bind;    /* fw_ctrl_ssm_bind_t */
} ctrl_ssm_out_t;

/* Stage 5, the reference sample: the time law of cfg->task at the TCP pose T_B_tcp under the
 * supervisor's gate and the SSM bound ssm, as a raw twist [m/s, rad/s, B] (zero when it
 * fails). Fills the task fields of tel (s, sdot, phase, d_goal, p_W_des). */
fw_status_t ctrl_task_reference(fw_ctrl_t *c, const fw_ctrl_cfg_t *cfg, const fw_tf_t *T_B_tcp,
                                const safety_sup_out_t *gate, const ctrl_ssm_out_t *ssm, fw_real raw[6],
                                fw_ctrl_telemetry_t *tel);
/* Stage 6, the task twist: xdot = rate_limit(caps(eta raw)) [m/s, rad/s, B], also into tel. */
fw_status_t ctrl_task_shape(fw_ctrl_t *c, const fw_ctrl_cfg_t *cfg, const fw_real raw[6], fw_real eta,
                            fw_real xdot[6], fw_ctrl_telemetry_t *tel);
/* Largest speed [m/s] whose protective separation distance fits the separation d [m] less
 * margin [m], S_p(v) <= d - margin (ctrl_ssm.c); FW_REAL_MAX without S_p or without a person. */
fw_real ctrl_ssm_speed_limit(const fw_ctrl_cfg_t *cfg, fw_real d, fw_real margin);
/* CONTINUOUS bound (ctrl_ssm.c (1)-(2)): the largest speed toward the person [m/s] with
 * max(S_p(v), r_stop + v T_r + S_s(v)) <= d - margin at separation d [m], margin
 * r_release - r_stop; FW_REAL_MAX without a person (d >= SAFETY_D_FAR), 0 for a non-finite d.
 * *bind: fw_ctrl_ssm_bind_t of the term that binds. */
fw_real ctrl_ssm_speed_bound(const fw_ctrl_cfg_t *cfg, fw_real d, uint8_t *bind);
/* Its inverse: the separation [m] at which the bound reaches v [m/s] (+1 um rounding guard);
 * 0 for v <= 0 (never limited). */
fw_real ctrl_ssm_caution_radius(const fw_ctrl_cfg_t *cfg, fw_real v);
/* Before the safety step (CONTINUOUS): the task's speed toward each of the person's volumes
 * at k = 1, from the reference frames f (NULL: none this tick) and the volumes of the last good
 * frame, and from it each volume's caution radius for the safety step [m] (STOP_ONLY, and the
 * fixed-TCP task: r_caution for every volume, the fixed band). */
void ctrl_ssm_prepare(fw_ctrl_t *c, const fw_ctrl_cfg_t *cfg, const kin_frames_t *f,
                      fw_real r_caution_vol[SAFETY_NUM_HUMAN_CAPSULES]);
/* After the safety step: v_allow at the conditioned separation, k, the binding term; fills the
 * SSM telemetry. */
ctrl_ssm_out_t ctrl_ssm_bound(fw_ctrl_t *c, const fw_ctrl_cfg_t *cfg, const safety_out_t *so,
                              fw_ctrl_telemetry_t *tel);
/* dq decelerated toward rest by at most ddq_stop dt per joint, direction kept (hold-last-safe
 * and controlled stops, docs/DESIGN.md §3). */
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
