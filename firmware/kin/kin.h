/*
 * kin.h - Panda forward kinematics, Jacobians, pose error and kinematic health indicators.
 *
 * Frames (docs/DESIGN.md §4): B robot base, L1..L7 link frames (modified DH: frame i sits on
 * joint i and z_i is its axis), F flange, T tool centre point. T_B_T = T_B_F T_F_T with a
 * configurable tool transform T_F_T (identity by default; the Franka hand is
 * kin_tool_franka_hand()).
 *
 * Thesis sections: FK and pose error §3.3.1, geometric Jacobian §3.2.7 / §3.3.2,
 * manipulability and joint margin §3.3.4.
 */
#ifndef KIN_H
#define KIN_H

#include "fw_mat.h"
#include "fw_status.h"
#include "fw_vec3.h"
#include "panda_model.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Link index of the flange in kin_point_jacobian (rigidly attached to link 7). */
#define KIN_LINK_FLANGE 8u

typedef struct {
    fw_tf_t T_F_T; /* tool (TCP) in the flange frame [m, rad] */
} kin_cfg_t;

typedef struct {
    fw_tf_t T_B_L[PANDA_NUM_JOINTS]; /* link frames L1..L7 in the base frame (index 0 = L1) */
    fw_tf_t T_B_F;                   /* flange in the base frame */
    fw_tf_t T_B_T;                   /* TCP in the base frame */
} kin_frames_t;

typedef enum {
    KIN_FRAME_BASE = 0, /* twist resolved in B: rows (vx vy vz wx wy wz) at the TCP */
    KIN_FRAME_TOOL = 1  /* the same twist resolved in T: blkdiag(R_B_T^T, R_B_T^T) J_B */
} kin_frame_t;

/* Identity tool: the TCP is the flange. */
kin_cfg_t kin_cfg_default(void);
/* The Franka hand: 0.1034 m along z_F and -45 deg about z_F (docs/DESIGN.md §5). */
fw_tf_t kin_tool_franka_hand(void);

/* All link frames, flange and TCP at q [rad]. FW_ERR_NANINF (frames set to identity) if q or the
 * tool transform is not finite. Joint limits are not checked here (panda_check_joint_limits). */
fw_status_t kin_fk(const kin_cfg_t *cfg, const fw_real q[PANDA_NUM_JOINTS], kin_frames_t *out);

/* Geometric Jacobian at the TCP, 6x7: column i = [z_i x (p_T - p_i); z_i] in B (§3.2.7),
 * or its tool-frame version. */
fw_status_t kin_jacobian(const kin_frames_t *f, kin_frame_t frame, fw_mat_t *J);

/* Translational Jacobian (3x7, base frame) of the point p_B [m, in B] rigidly attached to link
 * `link` (1..7, or KIN_LINK_FLANGE): columns 1..link are z_i x (p - p_i), the rest zero.
 * FW_ERR_ARG for a bad link index, FW_ERR_NANINF for a non-finite point. */
fw_status_t kin_point_jacobian(const kin_frames_t *f, uint32_t link, fw_vec3_t p_B, fw_mat_t *Jp);

/* Pose error (§3.3.1): e[0..2] = p_des - p [m], e[3..5] = log(R_des R^T) [rad] in B, with the
 * rotation part scaled down to at most max_angle_rad (<= pi: inside the injectivity radius of
 * log, so the error direction is well defined). */
fw_status_t kin_pose_error(const fw_tf_t *T_des, const fw_tf_t *T, fw_real max_angle_rad,
                           fw_real e[6]);

/* Yoshikawa manipulability w = sqrt(det(J J^T)) for an m x n Jacobian with m <= n (§3.3.4). */
fw_status_t kin_manipulability(const fw_mat_t *J, fw_real *w);

/* Joint-margin factor (§3.3.4):
 * rho(q) = min_i min((q_max,i - q_i), (q_i - q_min,i)) / (q_max,i - q_min,i), in [0, 0.5]
 * inside the limits, negative outside. */
fw_status_t kin_joint_margin(const fw_real q[PANDA_NUM_JOINTS], fw_real *rho);

#ifdef __cplusplus
}
#endif

#endif /* KIN_H */
