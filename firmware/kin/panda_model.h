/*
 * panda_model.h - the Franka Emika Panda as named constant tables (docs/DESIGN.md §5).
 *
 * Kinematics: modified (Craig) Denavit-Hartenberg,
 *     A_i = Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(q_i) Tz(d_i),   i = 1..7,
 * then the flange A_F = Tz(d_F). Source: Franka Control Interface documentation
 * ("Denavit-Hartenberg parameters"), the same numbers as thesis Table 3.2. The thesis' §3.2.6
 * prints the standard-DH matrix for them, which is wrong for these parameters (docs/DESIGN.md §12.1).
 *
 * Joint and Cartesian limits: Franka's published limits, thesis Table 3.1.
 *
 * These tables are the one definition of the robot's facts: data/panda.urdf and the Python
 * tools' tools/panda_facts.py are generated from them (tools/urdfgen, make urdf), and make test
 * fails when either is stale.
 */
#ifndef PANDA_MODEL_H
#define PANDA_MODEL_H

#include <stdint.h>
#include "fw_real.h"
#include "fw_status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define PANDA_NUM_JOINTS 7u

typedef struct {
    fw_real a_prev;     /* a_{i-1}: distance along x_{i-1} [m] */
    fw_real alpha_prev; /* alpha_{i-1}: rotation about x_{i-1} [rad] */
    fw_real d;          /* d_i: distance along z_i [m] */
} panda_mdh_t;

typedef struct {
    fw_real q_min;    /* lower position limit [rad] */
    fw_real q_max;    /* upper position limit [rad] */
    fw_real dq_max;   /* velocity limit, symmetric [rad/s] */
    fw_real ddq_max;  /* acceleration limit, symmetric [rad/s^2] */
    fw_real dddq_max; /* jerk limit, symmetric [rad/s^3] */
} panda_joint_limit_t;

typedef struct {
    fw_real v_max;     /* TCP translational speed [m/s] */
    fw_real a_max;     /* TCP translational acceleration [m/s^2] */
    fw_real j_max;     /* TCP translational jerk [m/s^3] */
    fw_real w_max;     /* TCP rotational speed [rad/s] */
    fw_real alpha_max; /* TCP rotational acceleration [rad/s^2] */
    fw_real jw_max;    /* TCP rotational jerk [rad/s^3] */
} panda_cartesian_limit_t;

extern const panda_mdh_t PANDA_MDH[PANDA_NUM_JOINTS];
extern const fw_real PANDA_D_FLANGE; /* flange offset along z_7 [m] */
extern const panda_joint_limit_t PANDA_JOINT_LIMITS[PANDA_NUM_JOINTS];
extern const panda_cartesian_limit_t PANDA_CARTESIAN_LIMITS;
/* Franka's "ready" pose (0, -pi/4, 0, -3pi/4, 0, pi/2, pi/4) [rad] (libfranka's examples start
 * there), written to 9 significant digits as the scenario files give it: the start posture of
 * the scenarios, the target image and the tests, and the IK posture reference. Inside every
 * joint's limits. */
extern const fw_real PANDA_Q_READY[PANDA_NUM_JOINTS];

/* FW_OK when every q_i is finite and inside [q_min - tol, q_max + tol];
 * FW_ERR_NANINF for a non-finite entry, FW_ERR_RANGE for an entry outside the limits. */
fw_status_t panda_check_joint_limits(const fw_real q[PANDA_NUM_JOINTS], fw_real tol_rad);

#ifdef __cplusplus
}
#endif

#endif /* PANDA_MODEL_H */
