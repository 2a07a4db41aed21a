/*
 * ctrl.h - the control tick: kin, ik, traj and safety joined into the controller the thesis
 * evaluates (docs/DESIGN.md §3, §8, §9; thesis §2.6.3, §5.2).
 *
 * One call per control period:
 *     fw_ctrl_tick(&ctrl, &cfg, &in, &out);
 * runs, in this order (fw_ctrl_tick in ctrl_tick.c is this list, one stage function each):
 *    1     read inputs (robot state; the first usable one starts the controller)
 *    2     FK and Jacobian on the reference configuration; a new goal from the task stream
 *    3-4   proximity (capsules, distances, conditioning, S_p) and the supervisor gate
 *          (safety_step)
 *    5     reference sample (vector field / LSPB phase / pose lock)
 *    6     task twist (overrun gain, caps, rate limit)
 *    7-10  secondary bias + null-space projection + saturation + integration (ik_step)
 *    11    the final gate (safety-critical: is motion allowed?), joint-acceleration guard,
 *          hold-last-safe
 *    12    runtime monitors
 *    13    outputs and telemetry
 * Every stage's status lands in telemetry or a monitor bit (FW_CTRL_MON_LIST).
 *
 * The controller integrates its own reference configuration q_ref (the previous command):
 * FK, Jacobian and IK run on q_ref, so the command stream is smooth even when the measured q
 * lags the servo; the measured q and dq feed the safety path (distances, S_p, robot-state
 * checks) and the following-error monitor.
 *
 * Speed and separation monitoring (docs/DESIGN.md §13, cfg->safety.sup.ssm): CONTINUOUS bounds the task
 * speed every tick through the time scale k (ctrl_ssm.c: the largest speed whose S_p fits the
 * separation, mapped through the path speed of the TCP and the fastest proxy point toward the
 * person; the LSPB runs on the scaled clock, the vector field is scaled by the same k); HOLD is
 * the protective stop. STOP_ONLY is the stop-and-go of before (resume speed chosen at release).
 *
 * Frames: W world, B base (T_W_B), T tool centre point. Units SI. Timers in whole ticks.
 * Every struct is owned by the caller; nothing allocates; the work per tick has a fixed worst
 * case (every loop bounded at compile time in the modules it calls).
 */
#ifndef CTRL_H
#define CTRL_H

#include <stdbool.h>
#include <stdint.h>

#include "fw_real.h"
#include "fw_status.h"
#include "fw_vec3.h"
#include "ik.h"
#include "kin.h"
#include "safety.h"
#include "traj.h"

#ifdef __cplusplus
extern "C" {
#endif

#define FW_CTRL_NJ PANDA_NUM_JOINTS

/* The primary task (Table 6.1): S1/S2 vector field, S3/S4 LSPB, S5 fixed TCP. */
typedef enum {
    FW_CTRL_TASK_VFIELD = 0,
    FW_CTRL_TASK_LSPB = 1,
    FW_CTRL_TASK_FIXED_TCP = 2
} fw_ctrl_task_t;

/* Runtime monitors (§3.4.3, §3.5.5): the one list of the bits of fw_ctrl_telemetry_t.monitors.
 * FW_CTRL_MON_<name> = 1 << bit; fw_ctrl_monitor_name gives "MON_<name>", the name of the
 * wire's bit (hrc.lcmt_fw_telemetry MON_<name>: fw_host maps every bit by that name and fails
 * to compile without it); the Python facts list them too. Columns: name, bit, meaning. */
#define FW_CTRL_MON_LIST(X)                                                                    \
    X(TICK, 0, "this tick overran its compute budget")                                       \
    X(OVERRUN, 1, "this tick commands hold-last-safe (the previous one overran)")            \
    X(STREAM, 2, "human stream stale or invalid (a safety data cause)")                      \
    X(ROBOT, 3, "robot state missing, stale or invalid")                                     \
    X(IK_FAIL, 4, "ik_step failed (command = hold-last-safe)")                               \
    X(SAT_PERSIST, 5, "a limiter bound for n_sat_persist ticks in a row")                    \
    X(LEAK_EVT, 6, "post-projection leak above LEAK_THR")                                    \
    X(RESUME_OK, 7, "a HOLD -> RECOVERY -> TRACK cycle completed")                           \
    X(QDDOT, 8, "the joint-acceleration guard limited the command")                          \
    X(TRACK_ERR, 9, "|q_ref - q| above track_err_max (following error)")                     \
    X(TARGET, 10, "target invalid or unreachable")                                           \
    X(SAFETY_ERR, 11, "safety_step refused to run (no usable safety state): FAULT/CONFIG")   \
    X(TASK_ERR, 12, "the reference sample or the task twist failed: zero twist this tick")  \
    X(TASK_STOPPED, 13, "an operator STOP holds the task: standstill until a new goal")

#define FW_CTRL_MON_ENUM_(name, bit, what) FW_CTRL_MON_##name = (1u << (bit)),
enum { FW_CTRL_MON_LIST(FW_CTRL_MON_ENUM_) };
#undef FW_CTRL_MON_ENUM_
#define FW_CTRL_MON_COUNT_(name, bit, what) +1
#define FW_CTRL_MON_COUNT (0 FW_CTRL_MON_LIST(FW_CTRL_MON_COUNT_)) /* bits in the list */
#define FW_CTRL_MON_BITS_(name, bit, what) | FW_CTRL_MON_##name
#define FW_CTRL_MON_ALL (0u FW_CTRL_MON_LIST(FW_CTRL_MON_BITS_)) /* every bit in the list */

/* "MON_TICK", "MON_OVERRUN", ... for one bit FW_CTRL_MON_<name>; "?" for anything else. */
const char *fw_ctrl_monitor_name(uint32_t bit);

/* Which term binds the SSM speed bound v_allow (ctrl_ssm.c), in fw_ctrl_telemetry_t.ssm_bind:
 * with S_p(v) = v_h (T_r + T_s) + v T_r + S_s + C + Z_d + Z_r, the bound is the largest v with
 * max(S_p(v), r_stop + v T_r + S_s) <= d - margin. */
typedef enum {
    FW_CTRL_SSM_BIND_NONE = 0,      /* k = 1: the separation allows the task's full speed */
    FW_CTRL_SSM_BIND_HUMAN = 1,     /* S_p binds; its largest term is v_h (T_r + T_s) */
    FW_CTRL_SSM_BIND_REACTION = 2,  /* S_p binds; largest term v T_r (robot during the reaction) */
    FW_CTRL_SSM_BIND_STOPPING = 3,  /* S_p binds; largest term S_s (robot stopping distance) */
    FW_CTRL_SSM_BIND_MARGINS = 4,   /* S_p binds; largest term C + Z_d + Z_r */
    FW_CTRL_SSM_BIND_R_STOP = 5,    /* r_stop binds: the robot must stop outside r_stop + margin */
    FW_CTRL_SSM_BIND_NO_MOTION = 6, /* v_allow = 0: separation at or below max(r_stop, S_p(0)) + margin */
    FW_CTRL_SSM_BIND_COUNT
} fw_ctrl_ssm_bind_t;
/* (the wire type hrc.lcmt_fw_telemetry carries the same values as SSM_BIND_*: fwh_core.c) */

/* SSM values of this tick, from before the safety step to the bound after it (ctrl_ssm.c). */
typedef struct {
    fw_real v_nom;                            /* the task's fastest point speed toward the
                                                 person at k = 1 [m/s] (max over v_vol) */
    fw_real v_vol[SAFETY_NUM_HUMAN_CAPSULES]; /* the same toward each human volume [m/s] */
} fw_ctrl_ssm_state_t;

typedef struct {
    uint32_t scenario;           /* 1..5: S1..S5 (labels the run; behaviour is in the fields) */
    fw_ctrl_task_t task;         /* primary task */
    fw_real dt;                  /* control period T_c [s] (1 ms FCI rate; the thesis ran 5 ms) */
    fw_real budget_frac;         /* compute budget beta as a fraction of T_c [-] (§3.6.2: 0.6) */
    fw_real overrun_gain;        /* eta: task-twist scale on the tick after an overrun [-] (0.7) */
    fw_tf_t T_W_B;               /* robot base in the world [m] (base on the table, z = 0.75) */
    fw_vec3_t goal_p_W;          /* target TCP position [m, W] (VFIELD, LSPB) */
    bool goal_keep_orientation;  /* true: the goal orientation is the start orientation */
    fw_mat3_t goal_R_W;          /* target TCP orientation [W] when !goal_keep_orientation */
    fw_real reach_max;           /* target refused farther than this from the shoulder [m] */
    fw_real z_min_W;             /* target refused below this height [m, W] (table + margin) */
    kin_cfg_t kin;               /* tool transform */
    ik_cfg_t ik;                 /* IK (task rows, damping, caps, posture; its dt = dt) */
    traj_vfield_cfg_t vfield;    /* vector field and terminal logic (§6.1.1, §2.4.5) */
    traj_lspb_cfg_t lspb;        /* LSPB bounds (§3.4.2) */
    fw_real k_pos;               /* LSPB position loop around the feed-forward [1/s] (S3: 0.6) */
    fw_real k_rot;               /* LSPB orientation loop [1/s] */
    fw_real accept_radius;       /* LSPB completion: TCP within this of the goal [m] */
    fw_real t_dwell;             /* LSPB completion: dwell inside accept_radius [s] */
    fw_real t_hold;              /* LSPB completion: final hold after the dwell [s] */
    ik_lock_cfg_t lock;          /* S5 pose lock (§3.3.6) */
    traj_caps_cfg_t caps;        /* task twist norm caps (§3.4.3) */
    traj_rate_cfg_t rate;        /* task twist acceleration / jerk limiter (n = 6) */
    fw_real ddq_stop[FW_CTRL_NJ]; /* joint deceleration of stops and hold-last-safe [rad/s^2] */
    fw_real track_err_max;       /* following error |q_ref - q|_inf that faults [rad] */
    uint32_t n_sat_persist;      /* SAT_PERSIST after this many saturated ticks [ticks] */
    uint32_t robot_timeout_ticks; /* robot state missing this long -> FAULT [ticks] */
    bool repulsion_enabled;      /* false: the posture-only ablation (S5 comparison) */
    safety_cfg_t safety;         /* human model, proxies, distances, S_p, supervisor, repulsion */
} fw_ctrl_cfg_t;

typedef struct {
    int64_t now_us;                       /* controller time [us] (monotonic) */
    bool robot_fresh;                     /* q, dq were measured for this tick */
    fw_real q[FW_CTRL_NJ];                /* measured joint positions [rad] */
    fw_real dq[FW_CTRL_NJ];               /* measured joint velocities [rad/s] */
    const safety_skeleton_t *human;       /* skeleton frame received this tick, or NULL */
    bool target_valid;                    /* task command stream alive (false: lost target) */
    bool ack;                             /* operator acknowledge (FAULT reset), level */
    bool stop_task;                       /* operator STOP this tick: a controlled stop (category 2:
                                             the time law pauses along its path, the secondaries
                                             stop) and standstill until a new goal */
    bool new_goal;                        /* a new goal arrived this tick (ends a STOP; an LSPB
                                             in motion pauses and then starts it from rest) */
    fw_vec3_t new_goal_p_W;               /* its position [m, W] */
    bool drop_stale;                      /* the port dropped queued inputs (after an overrun) */
} fw_ctrl_in_t;

typedef struct {
    uint32_t tick;                 /* tick index since init [ticks] */
    fw_real t;                     /* tick * dt [s] */
    uint8_t mode;                  /* safety_mode_t after this tick */
    uint8_t mode_prev;             /* safety_mode_t before this tick */
    uint8_t cause;                 /* safety_cause_t of a transition this tick (0: none) */
    uint8_t fault_cause;           /* latest fault condition (safety_cause_t) */
    bool task_enabled;             /* supervisor gate */
    bool completed;                /* the task finished (target reached, dwell and hold met) */
    fw_real speed_scale;           /* supervisor speed scale [0, 1] */
    fw_real posture_gain;          /* supervisor posture gain [-] */
    uint32_t sup_flags;            /* SAFETY_FLAG_* */
    fw_real d_raw;                 /* raw minimum human-robot distance [m] (SAFETY_D_FAR: none) */
    fw_real d_min;                 /* conditioned minimum distance, the supervisor's input [m] */
    fw_real r_stop_eff;            /* effective stop radius max(r_stop, S_p) [m] */
    fw_real r_release_eff;         /* release radius the supervisor used [m] */
    fw_real S_p;                   /* ISO/TS 15066 protective separation distance [m] */
    fw_real v_r;                   /* robot speed toward the person [m/s] */
    fw_real v_allow;               /* SSM speed bound of the task at this separation [m/s] (1e3: none) */
    fw_real ssm_k;                 /* SSM time scale k in [0, 1] of the task (1: not limited; STOP_ONLY: 1) */
    uint8_t ssm_bind;              /* fw_ctrl_ssm_bind_t: the term that binds v_allow */
    fw_real v_ssm_nom;             /* fastest point speed toward the person at k = 1 [m/s] */
    fw_real r_caution_eff;         /* caution radius the supervisor used [m] (CONTINUOUS: where k < 1) */
    fw_vec3_t w_rob_W;             /* witness on the robot [m, W] */
    fw_vec3_t w_hum_W;             /* witness on the person [m, W] */
    uint8_t w_link;                /* robot link of the witness (0..7) */
    uint8_t w_capsule;             /* human capsule of the witness (safety_hcap_t) */
    fw_real s;                     /* LSPB progress [-] (VFIELD: 0) */
    fw_real sdot;                  /* LSPB progress rate [1/s] */
    uint8_t traj_phase;            /* traj_lspb_phase_t or traj_vfield_phase_t */
    fw_real d_goal;                /* TCP to goal distance [m] */
    fw_vec3_t p_W_tcp;             /* TCP position of the reference configuration [m, W] */
    fw_vec3_t r_W_tcp;             /* TCP orientation as a rotation vector [rad, W] */
    fw_vec3_t p_W_des;             /* reference TCP position (LSPB: p(s); S5: the lock) [m, W] */
    fw_real xdot[6];               /* commanded task twist after caps and rate limit [m/s, rad/s, B] */
    fw_real q_ref[FW_CTRL_NJ];     /* reference configuration FK/IK ran on [rad] */
    fw_real q_cmd[FW_CTRL_NJ];     /* commanded joint positions [rad] */
    fw_real dq_cmd[FW_CTRL_NJ];    /* commanded joint rates [rad/s] */
    fw_real sigma[6];              /* singular values of the task Jacobian [task units] */
    uint8_t n_sigma;
    fw_real kappa;                 /* condition number [-] */
    fw_real w;                     /* manipulability [-] */
    fw_real m_u;                   /* directional manipulability [-] */
    fw_real rho;                   /* joint margin rho(q) [-] */
    fw_real lambda;                /* DLS damping [task units] */
    fw_real gamma;                 /* uniform joint-rate scale [-] */
    fw_real beta;                  /* leak-clamp scale of the secondary [-] */
    fw_real leak_pre;              /* ||J qdot_bias|| [m/s or rad/s] */
    fw_real leak_post;             /* ||J N qdot_bias|| after the clamp [m/s or rad/s] */
    fw_real rep_norm;              /* |repulsion bias| [rad/s] */
    uint32_t ik_flags;             /* IK_SAT_* | IK_FLAG_* */
    uint32_t monitors;             /* FW_CTRL_MON_* */
    uint32_t compute_cycles;       /* cycles this tick took (HAL counter) [cycles] */
    uint32_t budget_cycles;        /* the budget it was held against [cycles] */
} fw_ctrl_telemetry_t;

typedef struct {
    fw_real q_cmd[FW_CTRL_NJ];   /* joint position command [rad] */
    fw_real dq_cmd[FW_CTRL_NJ];  /* joint velocity command [rad/s] */
    bool motion_allowed;         /* final gate: false in FAULT/INIT and whenever the command
                                    is a stop (hold, hold-last-safe) */
    fw_ctrl_telemetry_t tel;     /* everything a reviewer needs about this tick */
} fw_ctrl_out_t;

typedef struct {
    bool ready;                   /* fw_ctrl_init succeeded */
    bool started;                 /* the first tick has latched q_ref from the measurement */
    uint32_t tick;                /* ticks done [ticks] */
    fw_real q_ref[FW_CTRL_NJ];    /* reference configuration (the previous command) [rad] */
    fw_real dq_prev[FW_CTRL_NJ];  /* previous joint-rate command [rad/s] */
    fw_tf_t T_B_goal;             /* goal TCP pose [m, B] */
    fw_tf_t T_B_lock;             /* S5 pose lock [m, B] */
    bool goal_set;                /* goal latched (first tick) */
    ik_t ik;
    traj_lspb_t lspb;
    traj_vfield_t vfield;
    traj_rate_t rate;
    safety_t safety;
    bool ik_ok_prev;              /* the previous tick's IK succeeded */
    bool overrun_pending;         /* the previous tick overran: this one holds last safe */
    uint32_t budget_cycles;       /* beta T_c in HAL cycles */
    uint32_t sat_run;             /* consecutive ticks with a limiter bound */
    uint32_t robot_missing;       /* consecutive ticks without robot state */
    uint32_t done_count;          /* LSPB completion: ticks inside accept_radius after DONE */
    bool completed;
    bool task_stopped;            /* an operator STOP holds the task until a new goal */
    bool goal_pending;            /* a new goal waits for the LSPB to come to rest (T_B_goal) */
    bool in_resume_cycle;         /* a HOLD was entered and has not yet returned to TRACK */
    fw_ctrl_ssm_state_t ssm;      /* speed and separation monitoring between ticks */
    fw_real q_meas_last[FW_CTRL_NJ]; /* last measured q (used while the robot stream is stale) */
} fw_ctrl_t;

/* Defaults of docs/DESIGN.md §8 / Tables 4.1, 6.2, 6.6 for scenario 1..5 at period dt. */
fw_status_t fw_ctrl_cfg_default(fw_ctrl_cfg_t *cfg, uint32_t scenario, fw_real dt);
/* FW_OK, or an error with *why naming what is wrong (ranges, consistency, sub-configs). */
fw_status_t fw_ctrl_cfg_check(const fw_ctrl_cfg_t *cfg, const char **why);
/* Validate cfg (also the target: inside the workspace) and reset the state. */
fw_status_t fw_ctrl_init(fw_ctrl_t *c, const fw_ctrl_cfg_t *cfg, const char **why);
/* One control tick. Never returns motion on bad input: any error gives a stop command
 * (hold-last-safe deceleration) and, through the supervisor, FAULT with its cause. */
fw_status_t fw_ctrl_tick(fw_ctrl_t *c, const fw_ctrl_cfg_t *cfg, const fw_ctrl_in_t *in,
                         fw_ctrl_out_t *out);

#ifdef __cplusplus
}
#endif

#endif /* CTRL_H */
