/*
 * sim.h - deterministic stand-ins for the world, so scenarios S1-S5 run closed loop inside the
 * tests and in fwsim without any bus: a kinematic joint plant and a synthetic person.
 *
 * Pure C like the firmware cores (no I/O, no allocation), so the same closed loop can also run
 * on the emulated target. Not part of the controller: the controller never includes sim.h.
 */
#ifndef SIM_H
#define SIM_H

#include <stdbool.h>
#include <stdint.h>

#include "fw_real.h"
#include "fw_status.h"
#include "fw_vec3.h"
#include "panda_model.h"
#include "ctrl.h"
#include "safety.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ----------------------------------------------------------------- kinematic plant */
typedef struct {
    fw_real dt;  /* step [s] (the control period) */
    fw_real tau; /* first-order servo lag [s]; 0: ideal, q_{k+1} = q_k + dt dq_cmd */
} sim_plant_cfg_t;

typedef struct {
    fw_real q[PANDA_NUM_JOINTS];  /* joint positions [rad] */
    fw_real dq[PANDA_NUM_JOINTS]; /* joint velocities over the last step [rad/s] */
} sim_plant_t;

void sim_plant_init(sim_plant_t *p, const fw_real q0[PANDA_NUM_JOINTS]);
/* tau = 0: q += dt dq_cmd. tau > 0: the servo tracks q_cmd with a first-order lag,
 * q += (dt / (tau + dt)) (q_cmd - q) (backward Euler). dq = change / dt. A non-finite command
 * leaves the plant where it is (FW_ERR_NANINF). */
fw_status_t sim_plant_step(sim_plant_t *p, const sim_plant_cfg_t *cfg, const fw_real q_cmd[PANDA_NUM_JOINTS],
                           const fw_real dq_cmd[PANDA_NUM_JOINTS]);

/* ---------------------------------------------------------- synthetic person (§2.7.1) */
/* A person standing on the -y side of the table, facing +y (toward the robot), who reaches
 * with the right hand to a point and withdraws: rest -> reach (smoothstep) -> hold -> withdraw
 * (smoothstep) -> rest. The arm keeps its bone lengths exactly (two-link arm with the elbow
 * below the shoulder-wrist line), so the tracker-plausibility checks see a real person. */
typedef struct {
    fw_vec3_t stand_W;     /* floor point under the hip centre [m, W] */
    fw_vec3_t reach_W;     /* where the right wrist goes [m, W] */
    fw_real t_reach;       /* reach starts [s] */
    fw_real d_reach;       /* reach duration [s] */
    fw_real d_hold;        /* hold at the reach point [s] */
    fw_real d_withdraw;    /* withdraw duration [s] */
    fw_real phase;         /* phase offset: the motion happens phase seconds later [s] */
    fw_real rate_hz;       /* skeleton frame rate [Hz] (30) */
    fw_tf_t T_W_S;         /* sensor frame in W: frames are written in S (p_S = T_S_W p_W) */
    uint32_t dropout_every; /* every n-th frame is flagged invalid (0: none) */
} sim_human_cfg_t;

/* Defaults: a person at y = -1.0 m reaching toward (0.42, -0.45, 1.20) m at 2-3 s, holding
 * 1 s, withdrawing by 5 s; 30 Hz; the thesis' sensor alignment. */
void sim_human_cfg_default(sim_human_cfg_t *cfg);
/* Joint positions [m, W] at time t [s]. */
void sim_human_pose_W(const sim_human_cfg_t *cfg, fw_real t, fw_vec3_t p_W[SAFETY_NUM_SKEL_JOINTS]);
/* The frame due at controller time t [s], if one is (frames at k / rate_hz): returns true and
 * fills *frame (stamp, sequence number, all joints tracked, in S) exactly on the first tick at
 * or after each frame time. `last_seq` keeps the generator's state between calls. */
bool sim_human_frame(const sim_human_cfg_t *cfg, fw_real t, fw_real dt, uint32_t *last_seq,
                     safety_skeleton_t *frame);

/* ------------------------------------------------------- ground-truth clearance */
/* The person's physical radii [m] (hostsim's mannequin, data/cell.json mannequin_radii). */
typedef struct {
    fw_real upper_arm; /* RS-RE, LS-LE capsules [m] */
    fw_real forearm;   /* RE-RW, LE-LW capsules [m] */
    fw_real torso;     /* ABD-SPINE capsule [m] */
    fw_real head;      /* sphere at HEAD [m] */
} sim_body_radii_t;

void sim_truth_radii_default(sim_body_radii_t *r);
/* True clearance [m] (signed, < 0 in contact): the person's body from the true joint
 * positions p_W [m, W] against the robot's envelope (kin/panda_geometry) at q [rad], base at
 * T_W_B (sim_truth.c). FW_ERR_NANINF for non-finite input (*d = SAFETY_D_FAR). */
fw_status_t sim_truth_clearance(const sim_body_radii_t *r, const fw_tf_t *T_W_B, const fw_real q[PANDA_NUM_JOINTS],
                                const fw_vec3_t p_W[SAFETY_NUM_SKEL_JOINTS], fw_real *d);

/* ------------------------------------------------------------- one closed-loop tick */
/* The controller's input of tick `tick`: the plant's q and dq as a fresh measurement at
 * controller time tick * dt, the person's frame if one is due (person NULL: nobody in the
 * cell; *frame holds it), target valid, no acknowledge, no new goal. */
void sim_loop_input(const sim_plant_t *plant, const sim_human_cfg_t *person, uint32_t *person_seq, uint32_t tick,
                    fw_real dt, safety_skeleton_t *frame, fw_ctrl_in_t *in);

#ifdef __cplusplus
}
#endif

#endif /* SIM_H */
