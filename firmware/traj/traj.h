/*
 * traj.h - TCP time laws (docs/DESIGN.md §7, thesis §3.4): the LSPB with pause/resume on one
 * progress variable s in [0, 1] (§3.4.2), the distance-shaped vector field with its terminal
 * logic (§6.1.1, §2.4.5), and the task-space caps and rate/jerk limiter (§3.4.3).
 *
 * Frames and units: B is the robot base frame; positions [m], angles [rad], s [-], time in
 * integer ticks of the control period dt [s]. Every struct is owned by the caller; nothing
 * allocates; every loop has a compile-time bound, so the work per tick has a fixed worst case.
 *
 * LSPB in one paragraph. A move from pose T0 to T1 has length D = |p1 - p0| [m] and rotation
 * angle theta = |log(R0^T R1)| [rad]. Both follow the same s: p(s) = p0 + s (p1 - p0),
 * R(s) = R0 exp(s log(R0^T R1)). The progress bounds are the tighter of translation and
 * rotation: sdot_max = min(v_max/D, w_max/theta), sddot_max = min(a_max/D, alpha_max/theta),
 * sdddot_max = min(j_max/D, jw_max/theta). The profile is an LSPB whose blends are jerk-limited
 * on the tick grid: the acceleration is a whole number of quanta q_a [1/s^2] and changes by at
 * most one quantum (<= sdddot_max dt) per tick, so ramp/blend/cruise durations are whole ticks
 * and s lands on 1 with sdot = 0 exactly at the last tick of the plan (s is set to exactly 1
 * there). Velocity and position are kept as exact integers (int64 quanta), so there is no drift
 * and s is non-decreasing by construction. Duration bound (tested over 10,000 random moves):
 *     T_lspb <= N dt <= T_dS + 6 dt <= T_lspb + 2 sddot_max / sdddot_max + 6 dt,
 * T_lspb the closed-form LSPB duration of §3.4.2 (trapezoid or triangle), T_dS the continuous
 * time-optimal jerk-limited duration (the factor 2 is 1 when the LSPB cruises for at least
 * sddot_max/sdddot_max). Pause: a jerk-limited stop at up to sddot_max (within 1/1024 of the
 * nominal peak) and sdddot_max to sdot = 0, then s is held bit-identical; the stop ends within
 * (sdot0 + max(sddot0, 0)^2/(2 J))/A + (|sddot0| + 2 A)/J + 4 ticks of the request.
 * Resume: the rest of the move is re-planned from (s, 0) with the bounds in force. A new goal
 * while held restarts from the current reference pose (s restarts at 0 on the new segment, so
 * the pose is continuous).
 *
 * Time scaling (docs/DESIGN.md §13, continuous SSM; traj_scale.c, traj_speed.c). traj_lspb_step_scaled
 * runs the progress on a scaled clock: sdot <= k sdot_ref, k in [0, 1] a level requested every
 * tick (in steps of 1/TRAJ_SCALE_LEVELS, rounded down), sdot_ref the planned rate (the peak
 * rate of the move's plan, traj_lspb_rate_ref). Every change of the cap is a speed change on
 * the same integer grid as the pause: the acceleration ramps by at most sdddot_max dt per tick
 * to at most sddot_max and back, landing exactly on the new cap, so the move's sddot_max and
 * sdddot_max hold on every tick whatever k does (raising k is limited exactly like lowering
 * it), s never decreases, and the pose is always T(s) of the planned path, bit for bit. k = 1
 * is the nominal, bit for bit; k = 0 is a pause (the same stop, then s held bit-identical). A
 * lower k is in force (sdot <= k sdot_ref) within
 *     (max(sdot0 - k sdot_ref, 0) + max(sddot0, 0)^2/(2 J))/A + (|sddot0| + 2 A)/J + 4 ticks
 * of the request (the pause bound with the speed excess for the speed; tested over 10,000 random
 * k profiles, worst 0.99 tick beyond the closed form), unless the move is already within a stop
 * of s = 1: then the nominal deceleration to s = 1 is finished, as for a pause. The end: a
 * look-ahead keeps a stop from the next tick's state inside s = 1; where it would not fit, the
 * move stops at or before s = 1 (within one tick of travel) and the exact integer rest is
 * re-planned from rest like a resume (about 0.05 s in S4), so s = 1 is reached exactly, at rest.
 */
#ifndef TRAJ_H
#define TRAJ_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "fw_real.h"
#include "fw_status.h"
#include "fw_vec3.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- configuration ranges (refused outside with FW_ERR_ARG) -------------------------------- */
#define TRAJ_DT_MIN_S FW_R(1e-5)     /* shortest accepted control period [s] */
#define TRAJ_DT_MAX_S FW_R(0.1)      /* longest accepted control period [s] */
/* Longest plan [tick] (500 s at 1 ms, 2500 s at 5 ms). Keeps every integer of a plan far
 * inside int64 (position quanta <= N^3/8). A longer move is refused with FW_ERR_RANGE. */
#define TRAJ_LSPB_MAX_TICKS 500000u
/* Below these a move has no translation / no rotation: that part does not bound s. */
#define TRAJ_MIN_LENGTH_M FW_R(1e-9)
#define TRAJ_MIN_ANGLE_RAD FW_R(1e-9)
/* Rotation matrices of goals must be orthonormal to this (max |R^T R - I| entry, det > 0). */
#define TRAJ_ROT_TOL FW_R(1e-4)
#define TRAJ_SCHED_MAX_SEGS 7u

/* =============================== pose path (traj_pose.c) ==================================== */

/* The straight line and the axis-angle slerp of one move (§3.4.2). */
typedef struct {
    fw_vec3_t p0_B;  /* start position [m], B */
    fw_vec3_t dp_B;  /* p1 - p0 [m], B */
    fw_mat3_t R0_B;  /* start orientation, B */
    fw_vec3_t w0;    /* log(R0^T R1) [rad], resolved in the start frame */
    fw_vec3_t w_B;   /* R0 w0 [rad], the same rotation vector resolved in B */
    fw_tf_t T_B_goal; /* goal pose, returned exactly at s = 1 [m, rad], B */
    fw_real D;       /* |dp| [m] */
    fw_real theta;   /* |w0| [rad] */
} traj_path_t;

/* Path from T_B_start to T_B_goal. FW_ERR_NANINF for a non-finite pose, FW_ERR_ARG for a NULL
 * pointer or a rotation that is not orthonormal (TRAJ_ROT_TOL); on error *path is the
 * zero-length path at the identity. */
fw_status_t traj_path_init(traj_path_t *path, const fw_tf_t *T_B_start, const fw_tf_t *T_B_goal);
/* Canonical path of length D_m [m] along x_B and angle theta_rad [rad] about z_B from the
 * identity (theta may exceed pi). Used by fwcli lspb and the scalar tests. */
fw_status_t traj_path_init_line(traj_path_t *path, fw_real D_m, fw_real theta_rad);
/* T_B(s) = (R0 exp(s w0), p0 + s dp); exactly T_B_goal at s = 1, exactly the start at s = 0.
 * FW_ERR_ARG (pose = start) unless 0 <= s <= 1. */
fw_status_t traj_path_pose(const traj_path_t *path, fw_real s, fw_tf_t *T_B);
/* Feed-forward twist in B: v_B = sdot dp [m/s], w_B = sdot R0 w0 [rad/s]. */
fw_status_t traj_path_twist(const traj_path_t *path, fw_real sdot, fw_vec3_t *v_B, fw_vec3_t *w_B);

/* ============================ LSPB building blocks (traj_plan.c) ============================ */

/* Bounds and period of the LSPB (§3.4.2; docs/DESIGN.md §5 lists the Panda's Cartesian limits). */
typedef struct {
    fw_real dt;        /* control period [s], TRAJ_DT_MIN_S..TRAJ_DT_MAX_S (1e-3 or 5e-3) */
    fw_real v_max;     /* translational speed bound [m/s] (> 0) */
    fw_real a_max;     /* translational acceleration bound [m/s^2] (> 0) */
    fw_real j_max;     /* translational jerk bound [m/s^3] (> 0) */
    fw_real w_max;     /* angular speed bound [rad/s] (> 0) */
    fw_real alpha_max; /* angular acceleration bound [rad/s^2] (> 0) */
    fw_real jw_max;    /* angular jerk bound [rad/s^3] (> 0) */
} traj_lspb_cfg_t;

/* Progress-space bounds of one move (§3.4.2). */
typedef struct {
    fw_real sdot_max;   /* [1/s]   min(v_max/D, w_max/theta), capped at 1/dt */
    fw_real sddot_max;  /* [1/s^2] min(a_max/D, alpha_max/theta), capped at 1/dt^2 */
    fw_real sdddot_max; /* [1/s^3] min(j_max/D, jw_max/theta), capped at 1/dt^3 */
    bool zero_length;   /* D and theta both below TRAJ_MIN_*: nothing to move */
} traj_lspb_lim_t;

/* One piece of an acceleration schedule: for i = 0..n-1 the tick applies a0 + i da quanta. */
typedef struct {
    uint32_t n; /* ticks [tick] */
    int32_t a0; /* acceleration at the first tick [quanta of q_a] */
    int32_t da; /* change per tick [quanta/tick]: -1, 0, +1 nominal, -rho..rho in a stop */
} traj_seg_t;

/* A whole acceleration schedule (nominal move or stop). */
typedef struct {
    traj_seg_t seg[TRAJ_SCHED_MAX_SEGS]; /* in execution order; n = 0 pieces are skipped */
    uint32_t nseg;  /* pieces in use */
    uint32_t ticks; /* total ticks [tick] */
    int64_t du;     /* velocity change over the schedule [quanta of q_v] */
    int64_t dw;     /* position change over the schedule from the start velocity [quanta] */
} traj_sched_t;

/* The units of one plan: s = s0 + q_s w, sdot = q_v u, sddot = q_a a for the integer
 * position w, velocity u and acceleration a (semi-implicit Euler, exact in integers:
 * u_k = u_{k-1} + a_k, w_k = w_{k-1} + u_k). */
typedef struct {
    fw_real s0;      /* progress at the start of the plan [-] */
    fw_real s1;      /* progress at its end (1) [-] */
    int64_t W;       /* position quanta from s0 to s1 */
    fw_real q_s;     /* progress per position quantum [-], (s1 - s0)/W */
    fw_real q_v;     /* sdot per velocity quantum [1/s], q_s/dt */
    fw_real q_a;     /* sddot per acceleration quantum [1/s^2], q_s/dt^2 (<= sdddot_max dt) */
    int32_t a_peak;  /* peak acceleration of the nominal profile [quanta] (= n_r) */
    int32_t a_brake; /* largest |acceleration| of a stop or speed change [quanta],
                        <= sddot_max/q_a (traj_plan_refine; a_peak in a nominal plan) */
    int32_t a_step;  /* largest change of that acceleration per tick [quanta/tick],
                        <= sdddot_max dt/q_a (1 in a nominal plan) */
    uint32_t n_r;    /* ticks of one jerk ramp [tick] */
    uint32_t n_h;    /* ticks at peak acceleration in each blend [tick] */
    uint32_t n_c;    /* cruise ticks (>= 1) [tick] */
} traj_plan_t;

/* Progress bounds of a move of length D_m [m] and angle theta_rad [rad] under cfg. */
fw_status_t traj_lspb_limits(const traj_lspb_cfg_t *cfg, fw_real D_m, fw_real theta_rad,
                             traj_lspb_lim_t *lim);
/* Rest-to-rest plan from s0 to s1 (0 <= s0 < s1 <= 1): the time-optimal continuous jerk-limited
 * LSPB (ramp tj, hold th, cruise tc) rounded up to whole ticks (n_r = max(1, ceil(tj/dt)),
 * n_h = ceil(th/dt), n_c = 1 + ceil(tc/dt)), then scaled so it lands exactly:
 * W = n_r m (l + n_c), m = n_r + n_h, l = 2 n_r - 1 + n_h, N = 2 l + n_c ticks.
 * FW_ERR_RANGE if N > TRAJ_LSPB_MAX_TICKS. */
fw_status_t traj_plan_rest_to_rest(fw_real s0, fw_real s1, const traj_lspb_lim_t *lim, fw_real dt,
                                   traj_plan_t *plan, traj_sched_t *sched);
/* Stop schedule from velocity u0 >= 0 and last acceleration a0 (quanta of plan). The stop
 * works in units refined by a power of two K (bplan = plan with q/K, W K; the caller scales
 * its u, w, a by K, which changes no value of s, sdot, sddot): it ramps the acceleration by
 * rho <= sdddot_max dt per tick to -p (p q <= sddot_max), holds, and ramps back to 0, landing
 * on u = 0 exactly with the largest p the velocity allows. FW_ERR_STATE if the state cannot
 * stop without reversing (never from a plan's own states). */
fw_status_t traj_plan_brake(const traj_plan_t *plan, const traj_lspb_lim_t *lim, fw_real dt,
                            int64_t u0, int32_t a0, traj_plan_t *bplan, traj_sched_t *sched,
                            uint32_t *K);
/* The refined units of a stop or speed change (traj_speed.c): rplan = plan with q/K, W K,
 * a_peak K, a_brake = P (P q' <= sddot_max, P >= K a_peak) and a_step = rho
 * (rho q' <= sdddot_max dt, rho >= K); K a power of two with K n_r >= 1024 (K <= 1024). */
fw_status_t traj_plan_refine(const traj_plan_t *plan, const traj_lspb_lim_t *lim, fw_real dt,
                             traj_plan_t *rplan, uint32_t *K);
/* Speed change in the (refined) units of rplan from velocity u0 >= 0 and last acceleration a0
 * (|a0| <= a_brake) to velocity u_t >= 0 at acceleration 0, as fast as a_brake and a_step
 * allow, landing on u_t exactly and never at a negative velocity (traj_speed.c; u_t = 0 is
 * the stop). FW_ERR_STATE (recorded) if no such schedule exists (never from a state of a
 * plan, a stop or a speed change). */
fw_status_t traj_plan_speed(const traj_plan_t *rplan, int64_t u0, int32_t a0, int64_t u_t,
                            traj_sched_t *sched);

/* ================================== LSPB (traj_lspb.c) ====================================== */

typedef enum {
    TRAJ_LSPB_ACCEL = 0,  /* nominal profile, sddot > 0 */
    TRAJ_LSPB_CRUISE = 1, /* nominal profile, sddot = 0 between the blends */
    TRAJ_LSPB_DECEL = 2,  /* nominal profile, sddot < 0 */
    TRAJ_LSPB_BRAKE = 3,  /* pause requested: decelerating to rest */
    TRAJ_LSPB_HOLD = 4,   /* paused at rest: s held bit-identical */
    TRAJ_LSPB_DONE = 5,   /* s == 1 exactly, at rest */
    TRAJ_LSPB_INVALID = 6 /* init failed: no motion, step returns FW_ERR_STATE */
} traj_lspb_phase_t;

typedef enum {
    TRAJ_MODE_RUN = 0,    /* executing the nominal schedule */
    TRAJ_MODE_BRAKE = 1,  /* executing a stop schedule */
    TRAJ_MODE_FINISH = 2, /* pause requested where a stop would pass s = 1: finish the nominal */
    TRAJ_MODE_HOLD = 3,   /* at rest, waiting for the pause request to drop */
    TRAJ_MODE_DONE = 4,
    TRAJ_MODE_INVALID = 5,
    TRAJ_MODE_SCALE = 6   /* time-scaled (k < 1): speed change to, then cruise at, k sdot_max */
} traj_lspb_mode_t;

/* The time scale k in [0, 1] is applied in steps of 1/TRAJ_SCALE_LEVELS, rounded down (the
 * cap is never above the request; a request that moves within a step does not re-plan). */
#define TRAJ_SCALE_LEVELS 64u

/* The LSPB state (caller-owned; read-only for the caller). */
typedef struct {
    traj_lspb_cfg_t cfg;   /* bounds in force: the next plan (resume, new goal) uses them */
    traj_path_t path;      /* s -> T_B(s) of the current move */
    traj_lspb_lim_t lim;   /* progress bounds of the current plan */
    traj_plan_t plan;      /* units of the current plan */
    traj_sched_t sched;    /* schedule being executed (nominal or stop) */
    uint32_t seg;          /* current piece of sched */
    uint32_t seg_tick;     /* ticks done in that piece [tick] */
    uint32_t ticks_left;   /* ticks until sched ends [tick] */
    int64_t u;             /* velocity [quanta of plan.q_v] */
    int64_t w;             /* position from plan.s0 [quanta of plan.q_s] */
    int32_t a;             /* acceleration applied at the last tick [quanta of plan.q_a] */
    traj_lspb_mode_t mode; /* what the next step does */
    fw_real s;             /* progress after the last tick [-] */
    fw_real sdot;          /* [1/s] */
    fw_real sddot;         /* [1/s^2] */
    uint32_t tick;         /* steps taken since init [tick] */
    uint32_t refine;       /* K of the current units relative to the plan (1: nominal units) */
    uint32_t level;        /* time-scale step of the request in force, 0..TRAJ_SCALE_LEVELS */
    int64_t u_tgt;         /* SCALE: target velocity [quanta of plan.q_v] = level cap */
    bool landing;          /* BRAKE: the stop ends the time-scaled move (not a pause) */
    fw_real rest_len;      /* HOLD after a landing: the exact rest of the move (W - w) q_s [-]
                              for its re-plan; 0 otherwise (the re-plan takes 1 - s) */
    fw_real sdot_ref;      /* the planned rate k scales: the peak rate of the move's first plan
                              (from rest at s = 0, after init or a new goal) [1/s] */
    bool ref_pending;      /* the next plan from rest is a move's first: it sets sdot_ref */
} traj_lspb_t;

/* Progress-only sample (traj_lspb_advance): what fwcli and batch tools need. */
typedef struct {
    fw_real s;           /* progress after this tick [-], in [0, 1] */
    fw_real sdot;        /* [1/s], >= 0 */
    fw_real sddot;       /* [1/s^2] over this tick: (sdot - sdot_prev)/dt */
    traj_lspb_phase_t phase;
    uint32_t tick;       /* index of this tick since init, 0 for the first step [tick] */
    uint32_t ticks_left; /* ticks left in the schedule being executed [tick] */
} traj_lspb_sample_t;

typedef struct {
    fw_real s;         /* progress after this tick [-], in [0, 1] */
    fw_real sdot;      /* [1/s], >= 0 */
    fw_real sddot;     /* [1/s^2] over this tick: (sdot - sdot_prev)/dt */
    fw_tf_t T_B_des;   /* reference TCP pose T_B(s) [m, rad], B */
    fw_vec3_t v_B;     /* feed-forward linear velocity sdot dp [m/s], B */
    fw_vec3_t w_B;     /* feed-forward angular velocity sdot R0 w0 [rad/s], B */
    traj_lspb_phase_t phase;
    uint32_t tick;       /* index of this tick since init, 0 for the first step [tick] */
    uint32_t ticks_left; /* ticks left in the schedule being executed [tick] */
} traj_lspb_out_t;

typedef struct {
    fw_tf_t T_B_start; /* start TCP pose [m, rad], B (normally the current reference) */
    fw_tf_t T_B_goal;  /* goal TCP pose [m, rad], B */
} traj_goal_t;

/* Plan the move goal->T_B_start -> goal->T_B_goal. Errors (the object is then INVALID, no
 * motion): FW_ERR_ARG NULL pointer, dt out of range, a bound <= 0, a rotation not orthonormal;
 * FW_ERR_NANINF a non-finite bound or pose; FW_ERR_RANGE a move longer than
 * TRAJ_LSPB_MAX_TICKS. A zero-length move (D and theta below TRAJ_MIN_*) is FW_OK and DONE
 * at once: s = 1, sdot = 0, the pose is the goal. */
fw_status_t traj_lspb_init(traj_lspb_t *lspb, const traj_lspb_cfg_t *cfg, const traj_goal_t *goal);
/* The same time law for a move given by D_m [m] and theta_rad [rad] (>= 0) on the canonical
 * path of traj_path_init_line. FW_ERR_ARG for negative D or theta. */
fw_status_t traj_lspb_init_line(traj_lspb_t *lspb, const traj_lspb_cfg_t *cfg, fw_real D_m,
                                fw_real theta_rad);
/* One control tick. pause_requested is a level: while it is true the profile stops (BRAKE)
 * and then holds s (HOLD). When it drops, the rest of the move is re-planned from (s, 0) with
 * the bounds in force and resumes on this same tick, once one tick at rest (sddot = 0) has
 * passed. A pause that drops while still braking lets the stop finish first. If a stop
 * cannot end before s = 1 the nominal deceleration to s = 1 is finished instead (phase BRAKE).
 * Returns FW_ERR_STATE (out: s = 0, at rest, identity pose) for an INVALID object,
 * FW_ERR_ARG for NULL pointers, and the plan error if a resume cannot be planned (it then
 * keeps holding). */
fw_status_t traj_lspb_step(traj_lspb_t *lspb, bool pause_requested, traj_lspb_out_t *out);
/* The same tick without the pose and twist (about a tenth of the work of traj_lspb_step):
 * exactly the s, sdot, sddot and phase traj_lspb_step would give. */
fw_status_t traj_lspb_advance(traj_lspb_t *lspb, bool pause_requested, traj_lspb_sample_t *out);
/* One tick on the time-scaled clock k in [0, 1] (docs/DESIGN.md §13, continuous SSM): traj_lspb_step
 * is this with k = 1, bit for bit. See "Time scaling" at the top of this file. k is a level
 * like pause_requested; k = 0 is a pause. FW_ERR_NANINF for a non-finite k and FW_ERR_ARG for
 * k outside [0, 1]: the tick still runs, with k = 0 (NaN) or k clamped into [0, 1]. */
fw_status_t traj_lspb_step_scaled(traj_lspb_t *lspb, bool pause_requested, fw_real k,
                                  traj_lspb_out_t *out);
fw_status_t traj_lspb_advance_scaled(traj_lspb_t *lspb, bool pause_requested, fw_real k,
                                     traj_lspb_sample_t *out);
/* The planned rate k scales [1/s]: the peak rate of the move's plan (<= sdot_max); a resumed
 * rest or the rest of a landing keeps it. 0 when DONE or INVALID. */
fw_real traj_lspb_rate_ref(const traj_lspb_t *lspb);
/* New goal while held (HOLD) or finished (DONE): the new move starts at the current reference
 * pose T_B(s), s restarts at 0 and the object holds until the next step without a pause
 * request. FW_ERR_STATE while moving (pause first); on any error the old move is kept. */
fw_status_t traj_lspb_set_goal(traj_lspb_t *lspb, const fw_tf_t *T_B_goal);
/* New bounds (same dt) for the next plan: a resume or a new goal. The schedule being
 * executed is not changed (pause to apply tighter bounds at once). */
fw_status_t traj_lspb_set_limits(traj_lspb_t *lspb, const traj_lspb_cfg_t *cfg);
/* Validate a configuration (the checks of init). */
fw_status_t traj_lspb_cfg_check(const traj_lspb_cfg_t *cfg);

/* A scripted pause window (traj_window.c): pause requested on ticks k0 <= k < k1. */
#define TRAJ_MAX_WINDOWS 64u
typedef struct {
    uint32_t k0; /* tick of the pause request [tick] */
    uint32_t k1; /* tick of the resume request [tick], > k0 */
} traj_window_t;
/* FW_OK if the n windows are non-empty (k0 < k1) and in order without overlap
 * (k0 >= previous k1); FW_ERR_ARG otherwise, FW_ERR_SIZE for n > TRAJ_MAX_WINDOWS. */
fw_status_t traj_windows_check(const traj_window_t *w, uint32_t n);
/* True if tick k lies in one of the windows (pause_requested for traj_lspb_step). */
bool traj_windows_active(const traj_window_t *w, uint32_t n, uint32_t k);

/* ============================= vector field (traj_vfield.c) ================================= */

typedef struct {
    fw_real dt;       /* control period [s] */
    fw_real k;        /* approach gain [1/s] (S1: 1.2) */
    fw_real v_max;    /* cruise cap [m/s] (1.2) */
    fw_real a_max;    /* braking cap [m/s^2] (1.2) */
    fw_real d_lin;    /* linearisation radius [m] (0.20) */
    fw_real r_accept; /* acceptance radius = deadband [m] (0.05) */
    fw_real t_dwell;  /* time inside r_accept before the final hold [s] (0.25) */
    fw_real t_hold;   /* final hold before completion [s] (2.0) */
    fw_real v_floor;  /* terminal speed floor outside r_accept [m/s] (0.02; 0 = off) */
    fw_real r_lock;   /* orientation lock radius [m] (0.05) */
    fw_real h_lock;   /* lock release hysteresis [m] (0.02) */
    fw_real k_w;      /* orientation gain [1/s] (0.45; 0 = no angular command) */
    fw_real w_cap;    /* per-axis angular rate cap [rad/s] (0.12) */
} traj_vfield_cfg_t;

typedef enum {
    TRAJ_VF_APPROACH = 0, /* outside r_accept: field active */
    TRAJ_VF_DWELL = 1,    /* inside r_accept, dwell running, zero linear command */
    TRAJ_VF_HOLD = 2,     /* final hold running, zero linear command */
    TRAJ_VF_DONE = 3      /* completed (latched until traj_vfield_reset), zero twist */
} traj_vfield_phase_t;

typedef struct {
    traj_vfield_cfg_t cfg;
    uint32_t n_dwell;          /* dwell length [tick] = round(t_dwell/dt) */
    uint32_t n_hold;           /* hold length [tick] = round(t_hold/dt) */
    traj_vfield_phase_t phase;
    uint32_t count;            /* ticks done in DWELL or HOLD [tick] */
    bool locked;               /* orientation lock engaged */
    fw_mat3_t R_lock_B;        /* orientation held while locked, B */
    fw_vec3_t approach_dir_B;  /* unit direction of approach at acceptance entry, B */
} traj_vfield_t;

typedef struct {
    fw_vec3_t p_B;      /* measured TCP position [m], B */
    fw_mat3_t R_B;      /* measured TCP orientation, B */
    fw_vec3_t p_tgt_B;  /* target position [m], B (may move) */
    fw_mat3_t R_tgt_B;  /* target orientation, B */
    bool hold;          /* supervisor gate: zero twist, timers frozen */
} traj_vfield_in_t;

typedef struct {
    fw_vec3_t v_B;      /* linear command [m/s], B */
    fw_vec3_t w_B;      /* angular command [rad/s], B */
    fw_real d;          /* distance to the target [m] */
    fw_real v_cap;      /* min(v_max min(1, d/d_lin), sqrt(2 a_max d)) [m/s] */
    fw_real v_des;      /* commanded speed |v_B| [m/s] */
    traj_vfield_phase_t phase;
    bool floor_active;  /* the terminal speed floor raised v_des */
    bool locked;        /* orientation lock engaged */
    bool complete;      /* phase == DONE */
} traj_vfield_out_t;

/* Defaults of §6.1.1 / Table 6.2 for period dt. */
traj_vfield_cfg_t traj_vfield_cfg_default(fw_real dt);
/* FW_ERR_ARG for bad values (dt out of range, k, v_max, a_max, d_lin, r_accept <= 0, negative
 * times, floor, radii or gains), FW_ERR_NANINF for non-finite ones; the object is then
 * DONE (zero twist). */
fw_status_t traj_vfield_init(traj_vfield_t *vf, const traj_vfield_cfg_t *cfg);
/* Re-arm for a new target (APPROACH, timers and lock cleared). */
void traj_vfield_reset(traj_vfield_t *vf);
/* One tick: v = v_des e_hat with v_des = min(k d, v_cap), raised to the floor outside
 * r_accept, never more than d/dt (no overshoot in one tick); zero inside r_accept.
 * FW_ERR_NANINF (zero twist, state unchanged) for non-finite inputs. */
fw_status_t traj_vfield_step(traj_vfield_t *vf, const traj_vfield_in_t *in, traj_vfield_out_t *out);

/* ========================== task-space caps (traj_limit.c) =================================== */

/* Direction-preserving norm cap (§3.4.3): out = gamma x, gamma = min(1, max/|x|), n <= 6.
 * *gamma (may be NULL) receives gamma. FW_ERR_NANINF / FW_ERR_ARG (out zero, gamma 0) for a
 * non-finite x, a bad n or max < 0. */
fw_status_t traj_cap_norm(const fw_real *x, uint32_t n, fw_real max, fw_real *out, fw_real *gamma);
/* Per-axis clip: out_i = clip(x_i, -max_i, max_i), n <= 6; *clipped (may be NULL) true if any
 * axis was clipped. Errors as traj_cap_norm (max_i < 0 is FW_ERR_ARG). */
fw_status_t traj_clip_axes(const fw_real *x, uint32_t n, const fw_real *max, fw_real *out,
                           bool *clipped);

typedef struct {
    fw_real v_max;       /* linear speed cap |v| [m/s] */
    fw_real w_max;       /* angular speed cap |w| [rad/s] */
    bool use_axis;       /* also clip per axis */
    fw_real v_axis[3];   /* per-axis linear caps [m/s], B */
    fw_real w_axis[3];   /* per-axis angular caps [rad/s], B */
} traj_caps_cfg_t;

/* Twist (vx vy vz wx wy wz) [m/s, rad/s]: norm caps on each block, then per-axis clips.
 * gamma[2] (may be NULL): the norm scale of the linear and angular block. */
fw_status_t traj_twist_caps(const traj_caps_cfg_t *cfg, const fw_real in[6], fw_real out[6],
                            fw_real gamma[2]);

/* ==================== acceleration / jerk rate limiter (traj_rate.c) ========================= */

typedef struct {
    uint32_t n;         /* components: 3 (one block) or 6 (linear 0..2, angular 3..5) */
    fw_real dt;         /* control period [s] */
    fw_real a_max[2];   /* per-component rate bound: [0] linear [m/s^2], [1] angular [rad/s^2] */
    bool use_jerk;      /* also bound the change of the rate (slope of slope) */
    fw_real j_max[2];   /* per-component jerk bound [m/s^3], [rad/s^3] (when use_jerk) */
} traj_rate_cfg_t;

typedef struct {
    traj_rate_cfg_t cfg;
    fw_real x[6];       /* last output [m/s or rad/s] */
    fw_real a[6];       /* last output rate (x_k - x_{k-1})/dt [m/s^2 or rad/s^2] */
    bool ready;         /* init succeeded; otherwise every step returns FW_ERR_STATE */
} traj_rate_t;

/* x0 (n values, NULL = at rest) is the output before the first step, its rate is 0.
 * FW_ERR_SIZE for n not 3 or 6, FW_ERR_ARG / FW_ERR_NANINF for a bad dt, bound or x0; the
 * limiter is then not ready and every step writes zeros and returns FW_ERR_STATE. */
fw_status_t traj_rate_init(traj_rate_t *rl, const traj_rate_cfg_t *cfg, const fw_real *x0);
/* One tick toward x_target (n values): x_k = x_{k-1} + dt a_k with |a_k| <= a_max and, with
 * use_jerk, |a_k - a_{k-1}| <= j_max dt, choosing a_k with a braking look-ahead so a constant
 * target is reached without overshoot and with a = 0 at arrival. A non-finite target
 * component is treated as 0 (decelerate to rest within the bounds) and FW_ERR_NANINF is
 * returned. *limited (may be NULL) is true if x_out != x_target. */
fw_status_t traj_rate_step(traj_rate_t *rl, const fw_real *x_target, fw_real *x_out, bool *limited);

#ifdef __cplusplus
}
#endif

#endif /* TRAJ_H */
