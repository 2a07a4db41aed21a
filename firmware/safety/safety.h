/*
 * safety.h - the safety core: human capsules, robot proxies, closed-form distances, distance
 * conditioning, ISO/TS 15066 protective separation distance, repulsion and the supervisor.
 *
 * Per control tick the controller runs (§2.3.5, docs/DESIGN.md §3):
 *   safety_human_update   skeleton frame -> validation, world alignment, capsules (§4.1)
 *   safety_proxies_pose   robot proxies on the kin_fk link frames, in W (§2.2.4, §6.1.5)
 *   safety_dist_query     proxies x human capsules: global / per-group minima, witnesses (§4.2)
 *   safety_cond_step      release-side debounce and rise-rate limit (§2.3.4, docs/DESIGN.md §12.4)
 *   safety_sp_*           S_p = v_h (T_r + T_s) + v_r T_r + S_s + C + Z_d + Z_r (ISO/TS 15066)
 *   safety_sup_step       INIT TRACK CAUTION HOLD RECOVERY FAULT, pure transition (§2.5, §4.4)
 *   safety_rep_step       joint-rate bias for the null-space channel (§4.3)
 * or all of it in that order through safety_step (safety_tick.c).
 *
 * Frames: W world, B robot base, L0 = B, L1..L7 link frames of kin.h. Units: SI (m, s, rad)
 * except the supervisor, which decides on int32 micrometres and integer ticks (docs/DESIGN.md §4).
 * Every struct is owned by the caller; nothing allocates; every loop has a compile-time bound.
 * Functions that can fail return fw_status_t and leave a documented safe output.
 */
#ifndef SAFETY_H
#define SAFETY_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "fw_status.h"
#include "fw_vec3.h"
#include "kin.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- bounds and constants */
#define SAFETY_NUM_SKEL_JOINTS 11u    /* HC SC HEAD LS LE LW RS RE RW ABD SPINE (docs/DESIGN.md §8) */
#define SAFETY_NUM_BONES 10u          /* skeleton edges checked for length (safety_human.c) */
#define SAFETY_NUM_HUMAN_CAPSULES 9u  /* 5 limb/torso capsules, head, 2 hands, keep-out */
#define SAFETY_MAX_PROXIES 24u        /* robot proxies per configuration */
#define SAFETY_NUM_GROUPS 3u          /* Table 2.1: proximal, mid, distal */
#define SAFETY_DEBOUNCE_MAX 16u       /* release debounce window bound [samples] */
/* The fixed stop radius r_stop [m] (Table 4.1, §6.1.5): the one default of both the supervisor
 * (safety_sup_params_t.r_stop) and S_p (safety_sp_cfg_t.r_stop), which safety_init requires
 * equal. */
#define SAFETY_R_STOP_DEFAULT_M FW_R(0.25)
/* The stop-go guard [s] (§4.4.8, chatter avoidance; the campaign's no-chatter oracle: at most
 * two stops in any 1 s): a stop that comes within this long of the previous one is released
 * only after this long of clearance, so no three stops fit in any window of this length. */
#define SAFETY_T_RESTART_DEFAULT_S FW_R(1.0)
/* Distance reported when there is nothing to measure against (no person in the cell) [m]. */
#define SAFETY_D_FAR FW_R(100.0)
/* Contact band [m]: as the conditioned clearance d_cond falls from this to 0 (the firmware's
 * conservative volumes touch, so the person may be touching the arm), the posture gain, and
 * with it the repulsion it scales, fades to 0 by a smoothstep: inside the envelope the arm
 * stands still, null space included (docs/DESIGN.md §8.6; campaign seed 1351). */
#define SAFETY_CONTACT_FADE FW_R(0.02)
/* Claims about the default proxy table, checked by tests/safety/test_proxies.c: every point of
 * the kinematic skeleton (L1..L7 origins, flange) lies at least SKELETON_DEPTH inside a proxy,
 * and every point of the panda_geometry envelope at least ENVELOPE_MARGIN inside a proxy of
 * the same or an adjacent link. */
#define SAFETY_PROXY_SKELETON_DEPTH_M FW_R(0.06)
#define SAFETY_PROXY_ENVELOPE_MARGIN_M FW_R(0.02)

typedef enum {
    SAFETY_J_HC = 0, SAFETY_J_SC, SAFETY_J_HEAD, SAFETY_J_LS, SAFETY_J_LE, SAFETY_J_LW,
    SAFETY_J_RS, SAFETY_J_RE, SAFETY_J_RW, SAFETY_J_ABD, SAFETY_J_SPINE
} safety_joint_t;

/* Human capsule slots (§4.1.3 order: c = 1..5, head; then the optional volumes). */
typedef enum {
    SAFETY_HCAP_R_UPPER = 0, /* RS-RE */
    SAFETY_HCAP_R_FORE,      /* RE-RW */
    SAFETY_HCAP_L_UPPER,     /* LS-LE */
    SAFETY_HCAP_L_FORE,      /* LE-LW */
    SAFETY_HCAP_TORSO,       /* ABD-SPINE */
    SAFETY_HCAP_HEAD,        /* sphere at HEAD */
    SAFETY_HCAP_R_HAND,      /* optional sphere beyond RW */
    SAFETY_HCAP_L_HAND,      /* optional sphere beyond LW */
    SAFETY_HCAP_KEEPOUT      /* optional torso keep-out cylinder (§2.3.3), as its bounding capsule */
} safety_hcap_t;

typedef enum { SAFETY_GROUP_PROXIMAL = 0, SAFETY_GROUP_MID = 1, SAFETY_GROUP_DISTAL = 2 } safety_group_t;

/* Supervisor modes (docs/DESIGN.md §8, §12.3: the thesis' other names map onto these): the one list.
 * The enum, safety_mode_name, the supervisor's per-mode output table (safety_supervisor.c),
 * safety_mode_moves (the controller's final gate), the Python facts (tools/panda_facts.py) and
 * the wire check against hrc.lcmt_fw_telemetry MODE_* (fw_host) are generated from it.
 * Columns:
 *   task   task progression allowed in the mode (before the final gate: no fault, not in the
 *          stop band)
 *   speed  speed_scale law: ZERO, ONE, CAUTION (distance map), RAMP (recovery ramp x CAUTION)
 *   gain   posture_gain law: ZERO, TRACK, CAUTION, HOLD (RESHAPE policy only), RAMP
 *   moves  the controller commands the IK result (task, null-space reshaping, repulsion);
 *          false: the command decelerates to rest (hold-last-safe)
 * A new mode is a row here plus its transitions in safety_supervisor.c (the compiler asks for
 * the switch case) and MODE_<name> in lcmtypes/hrc_lcmt_fw_telemetry.lcm (fw_host asserts it). */
#define SAFETY_MODE_LIST(X)                                      \
    /*  name      task   speed    gain     moves */               \
    X(INIT,     false, ZERO,    ZERO,    false) /* first tick */  \
    X(TRACK,    true,  ONE,     TRACK,   true)                    \
    X(CAUTION,  true,  CAUTION, CAUTION, true)                    \
    X(HOLD,     false, ZERO,    HOLD,    true)                    \
    X(RECOVERY, true,  RAMP,    RAMP,    true)                    \
    X(FAULT,    false, ZERO,    ZERO,    false)

#define SAFETY_MODE_ENUM_(name, task, speed, gain, moves) SAFETY_MODE_##name,
typedef enum { SAFETY_MODE_LIST(SAFETY_MODE_ENUM_) SAFETY_MODE_COUNT } safety_mode_t;
#undef SAFETY_MODE_ENUM_

/* Why: every transition carries one, every rejected frame and every fault condition too. The
 * one list (enum, safety_cause_name, safety_cause_is_fault, the Python facts). Columns: name,
 * the stable name in logs and summaries, fault (true: a fault condition, the supervisor goes to
 * FAULT; false: the cause of a normal transition). */
#define SAFETY_CAUSE_LIST(X)                                                                     \
    X(NONE, "none", false)                                                                       \
    /* transitions */                                                                            \
    X(INIT_DONE, "init_done", false)           /* INIT -> HOLD: first clean tick */              \
    X(CAUTION_ENTER, "caution_enter", false)   /* d < r_caution */                               \
    X(CAUTION_CLEAR, "caution_clear", false)   /* d > r_caution + h for T_caution */             \
    X(STOP, "stop", false)                     /* d <= effective stop radius */                  \
    X(RELEASE, "release", false)               /* d >= effective release radius for T_release */ \
    X(RECOVERY_DONE, "recovery_done", false)   /* ramp complete */                               \
    X(RECOVERY_ABORT, "recovery_abort", false) /* d fell below the release radius in the ramp */ \
    X(FAULT_CLEARED, "fault_cleared", false)   /* FAULT -> HOLD after T_fault_clear (+ ack) */   \
    /* fault conditions */                                                                       \
    X(NO_DATA, "no_data", true)                /* no valid human frame yet */                    \
    X(STALE, "stale", true)                    /* last good frame older than LAT_THR */          \
    X(NONFINITE, "nonfinite", true)            /* NaN/Inf in human data or a distance */         \
    X(FRAME_INVALID, "frame_invalid", true)    /* the tracker flagged the frame invalid */       \
    X(MISSING_JOINT, "missing_joint", true)    /* a skeleton joint was not tracked */            \
    X(BONE_JUMP, "bone_jump", true)            /* a bone length jumped vs the last valid frame */\
    X(BONE_RANGE, "bone_range", true)          /* a bone length or joint outside its bounds */   \
    X(OUT_OF_ORDER, "out_of_order", true)      /* sequence number or stamp not increasing */     \
    X(TIME_RANGE, "time_range", true)          /* stamp in the future, or the clock went back */ \
    X(ROBOT_STATE, "robot_state", true)        /* q / dq non-finite or out of range */           \
    X(INPUT_RANGE, "input_range", true)        /* a supervisor input out of range */             \
    X(LOST_TARGET, "lost_target", true)        /* target validity withdrawn (§2.5.6) */          \
    X(IK_FAIL, "ik_fail", true)                /* IK reported failure */                         \
    X(OVERRUN, "overrun", true)                /* two consecutive tick overruns (docs/DESIGN.md §3) */    \
    X(INTERNAL, "internal", true)              /* fault log, corrupted state, failed computing */\
    X(CONFIG, "config", true)                  /* invalid configuration */

#define SAFETY_CAUSE_ENUM_(name, text, fault) SAFETY_CAUSE_##name,
typedef enum { SAFETY_CAUSE_LIST(SAFETY_CAUSE_ENUM_) SAFETY_CAUSE_COUNT } safety_cause_t;
#undef SAFETY_CAUSE_ENUM_

bool safety_cause_is_fault(safety_cause_t c);
const char *safety_cause_name(safety_cause_t c); /* "stop", "stale", ...; "?" if out of range */
const char *safety_mode_name(safety_mode_t m);   /* "INIT", "TRACK", ...; "?" if out of range */
/* The mode's "moves" column: the controller commands the IK result in this mode (false for
 * every value out of range). */
bool safety_mode_moves(safety_mode_t m);

/* ------------------------------------------------------------------ shared geometry */
/* A capsule (sphere when a == b): the points within `radius` of the segment a-b. */
typedef struct {
    fw_vec3_t a; /* segment start [m, frame of the owner: W after posing] */
    fw_vec3_t b; /* segment end [m, same frame] */
    fw_real radius; /* [m], >= 0 */
    bool active;    /* false: slot unused, ignored by every query */
} safety_capsule_t;

/* ---------------------------------------------------------- human model (safety_human.c) */
typedef struct {
    int64_t t_us;        /* capture time [us] on the controller clock */
    uint32_t seq;        /* sequence number [-], strictly increasing (serial arithmetic) */
    bool valid;          /* tracker's validity flag */
    uint32_t joint_mask; /* bit j set: joint j (safety_joint_t) was tracked */
    fw_vec3_t p_S[SAFETY_NUM_SKEL_JOINTS]; /* joint positions in the sensor frame S [m] */
} safety_skeleton_t;

typedef struct {
    bool tracking_enabled; /* false: no person in the cell (S1, S3): no capsules, no fault */
    fw_tf_t T_W_S;         /* sensor S in world W (§5.1.1: Rz(-135 deg), p0 = (-0.20,-0.40,0.705)) */
    int64_t lat_thr_us;    /* LAT_THR: the last good frame is usable while its age <= this [us] */
    int64_t future_tol_us; /* a stamp may be at most this far ahead of now [us] */
    fw_real bone_jump_max; /* max bone-length change vs the previous valid frame [m] */
    fw_real pos_abs_max;   /* max |coordinate| of a joint in W [m] */
    fw_real r_upper_arm;   /* S-E capsule radius [m] */
    fw_real r_forearm;     /* E-W capsule radius [m] */
    fw_real r_torso;       /* ABD-SPINE capsule radius [m] */
    fw_real r_head;        /* head sphere radius [m] */
    bool hand_spheres;     /* add a sphere per hand */
    fw_real r_hand;        /* hand sphere radius [m] */
    fw_real hand_offset;   /* hand centre beyond the wrist along E->W [m] */
    bool keepout;          /* add the torso keep-out volume (HC-SC axis) */
    fw_real r_keepout;     /* keep-out radius [m] (diameter 0.40 m, §2.3.3) */
} safety_human_cfg_t;

typedef struct {
    bool have_good;          /* a frame has been accepted since init */
    bool bones_ref;          /* bone_len holds a usable reference for the jump check */
    int64_t t_good_us;       /* stamp of the last accepted frame [us] */
    uint32_t seq_good;       /* its sequence number */
    int64_t now_prev_us;     /* controller time of the previous update [us] */
    bool now_primed;         /* now_prev_us is set */
    fw_vec3_t p_W[SAFETY_NUM_SKEL_JOINTS]; /* last good joints in W [m] (hold-last-good) */
    fw_real bone_len[SAFETY_NUM_BONES];    /* their bone lengths [m] */
    safety_capsule_t cap[SAFETY_NUM_HUMAN_CAPSULES]; /* capsules of the last good frame, W */
    safety_cause_t cause;    /* NONE: capsules usable now; else why not (latched until a good frame) */
    safety_cause_t rejected; /* why the frame of this update was rejected (NONE if none/accepted) */
    int64_t age_us;          /* now - t_good_us [us] (0 before the first frame) */
    bool fresh;              /* a frame was accepted in this update */
} safety_human_t;

void safety_human_cfg_default(safety_human_cfg_t *cfg);
fw_status_t safety_human_cfg_check(const safety_human_cfg_t *cfg);
fw_status_t safety_human_init(safety_human_t *h, const safety_human_cfg_t *cfg);
/* One tick: `frame` is the frame received this tick or NULL; now_us the controller time [us].
 * Returns FW_OK when h->cause == NONE (capsules usable), FW_ERR_STATE otherwise (h->cause says
 * why), FW_ERR_ARG for a NULL pointer or bad cfg (h->cause = CONFIG). A rejected frame never
 * replaces the last good one; the capsules stay those of the last good frame. */
fw_status_t safety_human_update(safety_human_t *h, const safety_human_cfg_t *cfg,
                                const safety_skeleton_t *frame, int64_t now_us);
/* Capsules from world-frame joints (used by safety_human_update; exposed for tests/tools). */
void safety_human_capsules(const safety_human_cfg_t *cfg, const fw_vec3_t p_W[SAFETY_NUM_SKEL_JOINTS],
                           safety_capsule_t cap[SAFETY_NUM_HUMAN_CAPSULES]);

/* ------------------------------------------------------ robot proxies (safety_proxies.c) */
typedef struct {
    uint8_t link;    /* 0 = base B, 1..7 = L_i (kin.h) */
    uint8_t group;   /* safety_group_t */
    fw_vec3_t a_L;   /* segment start in the link frame [m] */
    fw_vec3_t b_L;   /* segment end in the link frame [m] (== a_L: sphere) */
    fw_real radius;  /* [m] */
} safety_proxy_t;

typedef struct {
    uint32_t n;                          /* proxies in use, 1..SAFETY_MAX_PROXIES */
    safety_proxy_t p[SAFETY_MAX_PROXIES];
} safety_proxy_cfg_t;

typedef struct {
    uint32_t n;                              /* == cfg n */
    safety_capsule_t cap[SAFETY_MAX_PROXIES]; /* posed proxies in W [m] */
    uint8_t link[SAFETY_MAX_PROXIES];        /* link of each proxy */
    uint8_t group[SAFETY_MAX_PROXIES];       /* group of each proxy */
} safety_robot_caps_t;

/* The default proxy table (safety_proxies.c; a proxy more is one row there) and its length,
 * counted from the table (the build fails when it exceeds SAFETY_MAX_PROXIES). */
extern const safety_proxy_t SAFETY_DEFAULT_PROXIES[];
extern const uint32_t SAFETY_NUM_DEFAULT_PROXIES;
void safety_proxy_cfg_default(safety_proxy_cfg_t *cfg);
fw_status_t safety_proxy_cfg_check(const safety_proxy_cfg_t *cfg);
/* Proxies in W: c_W = T_W_B T_B_L c_L. On error every slot is inactive. */
fw_status_t safety_proxies_pose(const safety_proxy_cfg_t *cfg, const fw_tf_t *T_W_B,
                                const kin_frames_t *f, safety_robot_caps_t *out);

/* ------------------------------------------------ closed-form distances (safety_distance.c) */
typedef struct {
    fw_real d;    /* signed surface distance [m], < 0 when the bodies overlap */
    fw_vec3_t w1; /* witness on body 1's surface (the point itself for a point) [m] */
    fw_vec3_t w2; /* witness on body 2's surface [m]; w2 - w1 = d n */
    fw_vec3_t n;  /* unit vector from body 1's core point toward body 2's core point */
    fw_real s;    /* core closest-point parameter on body 1's segment, [0, 1] */
    fw_real t;    /* core closest-point parameter on body 2's segment, [0, 1] */
} safety_dist_t;

/* Closest points of segments a1-b1 and a2-b2 (parallel and zero-length segments included):
 * parameters s, t in [0,1] and the core distance dist [m]. */
fw_status_t safety_segment_closest(fw_vec3_t a1, fw_vec3_t b1, fw_vec3_t a2, fw_vec3_t b2,
                                   fw_real *s, fw_real *t, fw_real *dist);
/* Body 1 = point p, body 2 = capsule (a, b, r) (§4.1.4). */
fw_status_t safety_dist_point_capsule(fw_vec3_t p, fw_vec3_t a, fw_vec3_t b, fw_real r,
                                      safety_dist_t *out);
/* Body 1 = sphere (c, rs), body 2 = capsule (a, b, r). */
fw_status_t safety_dist_sphere_capsule(fw_vec3_t c, fw_real rs, fw_vec3_t a, fw_vec3_t b,
                                       fw_real r, safety_dist_t *out);
/* Body 1 = capsule (a1, b1, r1), body 2 = capsule (a2, b2, r2).
 * All three: FW_ERR_NANINF for non-finite input, FW_ERR_ARG for a negative radius; the output
 * is then d = 0 (contact: a caller that ignores the status stops) and zero vectors. */
fw_status_t safety_dist_capsule_capsule(fw_vec3_t a1, fw_vec3_t b1, fw_real r1, fw_vec3_t a2,
                                        fw_vec3_t b2, fw_real r2, safety_dist_t *out);
/* Smooth minimum -tau log sum exp(-x_i / tau) (§4.2.5), computed stably; always <= min x_i.
 * n in 1..SAFETY_MAX_PROXIES * SAFETY_NUM_HUMAN_CAPSULES. */
fw_status_t safety_smooth_min(const fw_real *x, uint32_t n, fw_real tau, fw_real *out);

/* ------------------------------------------- robot-human distance query (safety_query.c) */
typedef struct {
    fw_real rho_r; /* protective padding added to every robot proxy radius [m] (§4.2.3), >= 0 */
    fw_real tau;   /* smooth-minimum temperature [m], > 0 */
} safety_dist_cfg_t;

typedef struct {
    bool valid;        /* false: no pair (no active human capsule, or no proxy in the group) */
    fw_real d;         /* signed surface distance [m] (SAFETY_D_FAR when !valid) */
    fw_vec3_t w_rob_W; /* witness on the robot proxy surface [m, W] */
    fw_vec3_t w_hum_W; /* witness on the human capsule surface [m, W] */
    fw_vec3_t n_W;     /* unit, from the human toward the robot: repulsion direction (§4.2.6) */
    uint8_t proxy;     /* robot proxy index */
    uint8_t link;      /* its link 0..7 */
    uint8_t capsule;   /* human capsule index (safety_hcap_t) */
} safety_pair_t;

typedef struct {
    safety_pair_t min;                              /* global minimum (gating, §4.2.4) */
    fw_real d_smooth;                               /* smooth min over all pairs [m] */
    safety_pair_t group[SAFETY_NUM_GROUPS];         /* per-group minima and witnesses */
    fw_real d_group_smooth[SAFETY_NUM_GROUPS];      /* per-group smooth minima [m] */
    fw_real d_capsule[SAFETY_NUM_HUMAN_CAPSULES];   /* per human volume minimum [m] */
    uint32_t pairs;                                 /* pairs evaluated */
} safety_dist_out_t;

void safety_dist_cfg_default(safety_dist_cfg_t *cfg);
/* The query's per-pair distance (safety_query.c, step 2): signed surface distances [m] of the
 * capsule c1 (radius + pad1) to each active capsule of c2 (d[c] = 0 for inactive slots), no
 * witnesses; equal to safety_dist_capsule_capsule's d within rounding (tests/safety). On
 * non-finite input FW_ERR_NANINF, on a negative radius FW_ERR_ARG, and d = 0 everywhere. */
fw_status_t safety_dist_capsule_lanes(const safety_capsule_t *c1, fw_real pad1,
                                      const safety_capsule_t c2[SAFETY_NUM_HUMAN_CAPSULES],
                                      fw_real d[SAFETY_NUM_HUMAN_CAPSULES]);
/* Every active proxy against every active human capsule (all pairs, not just Table 2.1's:
 * the likely pairs are not the only possible ones). On error: min.d = 0, invalid witnesses. */
fw_status_t safety_dist_query(const safety_dist_cfg_t *cfg, const safety_robot_caps_t *robot,
                              const safety_capsule_t human[SAFETY_NUM_HUMAN_CAPSULES],
                              safety_dist_out_t *out);

/* ------------------------------------------------ conditioning (safety_condition.c) */
typedef struct {
    fw_real dt;          /* control period [s] */
    fw_real v_rise_max;  /* fastest allowed increase of the conditioned distance [m/s] */
    uint32_t n_debounce; /* release debounce window [samples], 1..SAFETY_DEBOUNCE_MAX */
} safety_cond_cfg_t;

typedef struct {
    bool primed;                        /* d_prev and hist are valid */
    fw_real d_prev;                     /* previous conditioned distance [m] */
    fw_real hist[SAFETY_DEBOUNCE_MAX];  /* last raw samples [m] (ring) */
    uint32_t head;                      /* next write index */
    uint32_t count;                     /* samples in hist */
} safety_cond_t;

void safety_cond_cfg_default(safety_cond_cfg_t *cfg, fw_real dt);
fw_status_t safety_cond_init(safety_cond_t *c, const safety_cond_cfg_t *cfg);
/* d = min(d_raw, min of the last n_debounce raw samples, d_prev + v_rise_max dt): never above
 * d_raw, so a stop is never delayed (docs/DESIGN.md §12.4); only the release is debounced and limited.
 * Invalid or non-finite d_raw: *d_out = 0, the filter restarts, FW_ERR_NANINF / FW_ERR_STATE. */
fw_status_t safety_cond_step(safety_cond_t *c, const safety_cond_cfg_t *cfg, fw_real d_raw,
                             bool d_valid, fw_real *d_out);

/* ----------------------------------------- protective separation distance (safety_sp.c) */
typedef struct {
    fw_real v_h;    /* human speed toward the robot [m/s] (ISO/TS 15066 default 1.6) */
    fw_real T_r;    /* reaction time: LAT_THR hold-last-good + processing [s] */
    fw_real T_s0;   /* stop-initiation latency added to the stopping time [s] */
    fw_real a_stop; /* guaranteed deceleration along the separation direction [m/s^2] */
    fw_real C;      /* intrusion distance [m] */
    fw_real Z_d;    /* human position uncertainty [m] */
    fw_real Z_r;    /* robot position uncertainty [m] */
    fw_real r_stop; /* fixed stop radius [m] (Table 4.1) */
} safety_sp_cfg_t;

typedef struct {
    fw_real v_r;   /* robot speed toward the person [m/s], >= 0 */
    fw_real T_s;   /* stopping time T_s0 + v_r / a_stop [s] */
    fw_real S_s;   /* stopping distance v_r^2 / (2 a_stop) [m] */
    fw_real S_p;   /* protective separation distance [m] */
    fw_real r_eff; /* effective stop radius max(r_stop, S_p) [m] */
} safety_sp_out_t;

void safety_sp_cfg_default(safety_sp_cfg_t *cfg);
fw_status_t safety_sp_cfg_check(const safety_sp_cfg_t *cfg);
/* S_p for a given v_r. On error: r_eff = SAFETY_D_FAR (anyone who uses it stops). */
fw_status_t safety_sp_eval(const safety_sp_cfg_t *cfg, fw_real v_r, safety_sp_out_t *out);
/* Speed of the pair's robot witness toward the person: max(0, -n . (R_W_B J_p(w) dq)). */
fw_status_t safety_sp_pair_speed(const kin_frames_t *f, const fw_tf_t *T_W_B,
                                 const fw_real dq[PANDA_NUM_JOINTS], const safety_pair_t *pair,
                                 fw_real *v_r);
/* v_r = max over the global and per-group witnesses, then safety_sp_eval. */
fw_status_t safety_sp_compute(const safety_sp_cfg_t *cfg, const kin_frames_t *f,
                              const fw_tf_t *T_W_B, const fw_real dq[PANDA_NUM_JOINTS],
                              const safety_dist_out_t *dist, safety_sp_out_t *out);

/* ----------------------------------------------------- supervisor (safety_supervisor.c) */
typedef enum { SAFETY_HOLD_FREEZE = 0, SAFETY_HOLD_RESHAPE = 1 } safety_hold_policy_t;

/* Speed and separation monitoring (docs/DESIGN.md §13). STOP_ONLY: the classic bands, CAUTION below the
 * fixed r_caution with its distance speed map, a RECOVERY ramp aborted when the separation
 * drops below the release radius. CONTINUOUS: the controller bounds the task speed every tick
 * (the largest speed whose S_p fits the separation, ctrl_ssm.c) and hands the supervisor the
 * separation below which that bound is below the task's own speed (r_caution_eff_um): CAUTION
 * is where the speed is limited (speed_scale 1 there: the bound does the slowing), HOLD stays
 * for the stop band (max(r_stop, S_p(v_r)), the protective stop) and faults, and RECOVERY
 * returns to HOLD only in the stop band (the bound keeps the speed in check above it). */
typedef enum { SAFETY_SSM_CONTINUOUS = 0, SAFETY_SSM_STOP_ONLY = 1 } safety_ssm_t;

/* Output flags. */
#define SAFETY_FLAG_TRANSITION (1u << 0) /* the mode changed this tick */
#define SAFETY_FLAG_STOP_BAND (1u << 1)  /* d <= effective stop radius */
#define SAFETY_FLAG_FAULT (1u << 2)      /* a fault condition is present this tick */
#define SAFETY_FLAG_FREEZE (1u << 3)     /* controlled stop to standstill (ISO 10218 cat. 2) */
#define SAFETY_FLAG_RESHAPE (1u << 4)    /* task frozen, null-space reshaping allowed */
#define SAFETY_FLAG_OVERRUN (1u << 5)    /* this tick follows an overrun (hold-last-safe) */
#define SAFETY_FLAG_SP_ACTIVE (1u << 6)  /* S_p > r_stop sets the stop radius */
#define SAFETY_FLAG_CAUTION_BAND (1u << 7) /* d < r_caution (CONTINUOUS: r_caution_eff) */

/* Parameters in SI units (what scenario files and fwcli give). */
typedef struct {
    fw_real dt;           /* control period [s] */
    fw_real r_stop;       /* [m] */
    fw_real r_release;    /* [m] */
    fw_real t_release;    /* release dwell [s] */
    fw_real r_caution;    /* [m] */
    fw_real h_caution;    /* caution hysteresis [m] */
    fw_real t_caution;    /* caution release dwell [s] */
    fw_real t_rec;        /* recovery ramp duration [s] */
    fw_real t_fault_clear; /* clean inputs needed to leave FAULT [s] */
    fw_real t_restart;    /* stop-go guard [s]: a stop within this long of the previous stop
                             is released only after this long of clearance (0: off) */
    bool fault_ack_required; /* FAULT also needs an ack rising edge on a clean tick */
    safety_hold_policy_t hold_policy;
    fw_real caution_speed_min; /* speed_scale at the stop radius inside the caution band [-] */
    fw_real gain_track;   /* posture_gain in TRACK [-] */
    fw_real gain_caution; /* posture_gain in CAUTION [-] */
    fw_real gain_hold;    /* posture_gain in HOLD with RESHAPE [-] */
    safety_ssm_t ssm;     /* speed and separation monitoring (default here STOP_ONLY, the
                             standalone supervisor; the controller's scenarios: CONTINUOUS) */
} safety_sup_params_t;

/* The integer configuration the transition function uses. */
typedef struct {
    int32_t r_stop_um; /* [um] */
    int32_t r_release_um; /* [um] */
    int32_t r_caution_um; /* [um] */
    int32_t h_caution_um; /* [um] */
    uint32_t t_release_ticks; /* [ticks] >= 1 */
    uint32_t t_caution_ticks; /* [ticks] >= 1 */
    uint32_t t_rec_ticks; /* [ticks] >= 1 */
    uint32_t t_fault_clear_ticks; /* [ticks] >= 1 */
    uint32_t t_restart_ticks; /* stop-go guard window and its release dwell [ticks], 0: off */
    bool fault_ack_required;
    safety_hold_policy_t hold_policy;
    fw_real caution_speed_min; /* [-] */
    fw_real gain_track; /* [-] */
    fw_real gain_caution; /* [-] */
    fw_real gain_hold; /* [-] */
    safety_ssm_t ssm;
} safety_sup_cfg_t;

typedef struct {
    int32_t d_min_um;       /* conditioned global minimum distance [um] */
    int32_t r_stop_eff_um;  /* max(r_stop, S_p) [um]; the supervisor uses max(this, cfg r_stop) */
    safety_cause_t data_cause; /* NONE if d_min_um is valid and fresh, else a fault cause */
    bool target_valid;      /* false: lost target (§2.5.6) */
    bool ik_ok;             /* false: IK failure */
    bool overrun;           /* the previous tick overran its budget */
    bool internal_fault;    /* the firmware fault log is non-empty */
    bool ack;               /* operator reset/acknowledge (level; its rising edge counts) */
    int32_t r_caution_eff_um; /* CONTINUOUS: CAUTION below this separation [um] (the task speed
                                 is limited there), >= 0; ignored in STOP_ONLY (r_caution) */
} safety_sup_in_t;

typedef struct {
    safety_mode_t mode;         /* current mode */
    safety_cause_t cause;       /* cause of the transition into mode */
    safety_cause_t fault_cause; /* latest fault condition (kept while in FAULT) */
    uint32_t ticks_in_mode;     /* ticks since entering mode (0 on the entry tick), saturating */
    uint32_t release_run;       /* consecutive ticks in mode at d >= release radius, clean */
    uint32_t caution_run;       /* consecutive ticks in mode at d > r_caution + h, clean */
    uint32_t clean_run;         /* consecutive ticks without a fault condition */
    uint32_t overrun_run;       /* consecutive overrun ticks */
    uint32_t since_stop;        /* ticks since the last stop (a moving mode -> HOLD or FAULT),
                                   saturating; UINT32_MAX before the first */
    bool restart_guard;         /* the current stop came within t_restart of the previous one:
                                   HOLD releases after max(t_release, t_restart) */
    bool acked;                 /* ack rising edge seen on a clean tick in this FAULT */
    bool ack_prev;              /* ack input of the previous tick */
    uint32_t transitions;       /* count, saturating */
} safety_sup_state_t;

typedef struct {
    safety_mode_t mode;     /* mode after this tick */
    safety_mode_t from;     /* mode before this tick */
    safety_cause_t cause;   /* transition cause this tick (NONE: no transition) */
    bool task_enabled;      /* task progression allowed (final gate: never in the stop band) */
    fw_real speed_scale;    /* task speed scale [0, 1] (0 whenever !task_enabled) */
    fw_real posture_gain;   /* null-space bias gain [-] (0 in FREEZE and FAULT) */
    uint32_t flags;         /* SAFETY_FLAG_* */
    int32_t r_stop_eff_um;  /* stop radius used [um] */
    int32_t r_release_eff_um; /* release radius used [um] */
    int32_t r_caution_eff_um; /* caution radius used [um] */
} safety_sup_out_t;

void safety_sup_params_default(safety_sup_params_t *p, fw_real dt);
/* SI -> integer config: radii rounded to the nearest um, durations to whole ticks (rounded up
 * unless within 1e-6 of a whole number). FW_ERR_ARG if anything is non-finite or inconsistent
 * (0 < r_stop < r_release < r_caution, h > 0, every duration >= 1 tick, gains >= 0). */
fw_status_t safety_sup_cfg_make(const safety_sup_params_t *p, safety_sup_cfg_t *cfg);
fw_status_t safety_sup_cfg_check(const safety_sup_cfg_t *cfg);
void safety_sup_state_init(safety_sup_state_t *s);
/* The pure transition function: (*next, *out) = f(*s, *in, *cfg). next may alias s.
 * Stop on the first sample at d <= max(r_stop, r_stop_eff); HOLD -> RECOVERY after T_release
 * consecutive ticks at d >= the release radius; FAULT on any fault condition on the same tick,
 * released into HOLD after T_fault_clear clean ticks (and an ack rising edge if configured).
 * The full table is at the top of safety_supervisor.c.
 * Bad cfg: next is FAULT/CONFIG with safe outputs and FW_ERR_ARG; a corrupted state (mode out
 * of range): FAULT/INTERNAL and FW_ERR_STATE. */
fw_status_t safety_sup_step(const safety_sup_cfg_t *cfg, const safety_sup_state_t *s,
                            const safety_sup_in_t *in, safety_sup_state_t *next,
                            safety_sup_out_t *out);
/* Metres to micrometres for the supervisor. Distances round down (closer is conservative),
 * radii round up; both saturate to +-2^31 - 1. Non-finite: FW_ERR_NANINF, *um = INT32_MIN + 1
 * for a distance, INT32_MAX for a radius. */
fw_status_t safety_dist_to_um(fw_real d_m, int32_t *um);
fw_status_t safety_radius_to_um(fw_real r_m, int32_t *um);

/* -------------------------------------------------------- repulsion (safety_repulsion.c) */
typedef enum { SAFETY_REP_LOGISTIC = 0, SAFETY_REP_RECIPROCAL = 1 } safety_rep_law_t;

typedef struct {
    safety_rep_law_t law;
    fw_real v_max;  /* speed cap V_max [m/s] */
    fw_real alpha;  /* logistic steepness [-] */
    fw_real r_if;   /* logistic inflection-range proxy [m] (v = V_max/2 at d = r_if/2) */
    fw_real k;      /* reciprocal gain [m^2/s] */
    fw_real r_act;  /* reciprocal taper distance [m] */
    fw_real eps;    /* reciprocal epsilon [m] */
    fw_real d_off;  /* speed is exactly 0 for d >= d_off [m] (no far-field creep, §6.1.5); 0: off */
    fw_real kappa[SAFETY_NUM_GROUPS];    /* per-group gain [-] */
    fw_real dq_max[PANDA_NUM_JOINTS];    /* joint-rate cap of the bias [rad/s] */
    fw_real ddq_max[PANDA_NUM_JOINTS];   /* change of the bias per second [rad/s^2] */
    fw_real dt;     /* control period [s] */
} safety_rep_cfg_t;

typedef struct {
    fw_real dq_prev[PANDA_NUM_JOINTS]; /* previous bias [rad/s] */
} safety_rep_t;

typedef struct {
    fw_real dq_bias[PANDA_NUM_JOINTS]; /* joint-rate bias for the null-space channel [rad/s] */
    fw_real nu[SAFETY_NUM_GROUPS];     /* speed law per group [m/s] */
    fw_vec3_t v_W[SAFETY_NUM_GROUPS];  /* repulsive reference per group [m/s, W] */
    fw_real cap_scale;                 /* uniform joint-rate cap scale applied, (0, 1] */
    bool slew_limited;                 /* the per-tick change limit was active */
} safety_rep_out_t;

void safety_rep_cfg_default(safety_rep_cfg_t *cfg, fw_real dt);
fw_status_t safety_rep_cfg_check(const safety_rep_cfg_t *cfg);
void safety_rep_init(safety_rep_t *r);
/* nu(d) (§4.3.2): logistic V/(1 + exp(alpha (2d/r_if - 1))) or reciprocal
 * clip(k (1/(d + eps) - 1/(r_act + eps)), 0, V); d < 0 counts as 0. Non-finite d: nu = 0. */
fw_status_t safety_rep_law(const safety_rep_cfg_t *cfg, fw_real d, fw_real *nu);
/* dq = S_q(gain * sum_g kappa_g J_g^T v_g) (§4.3.3-4.3.4), J_g the point Jacobian of group g's
 * robot witness, then the slew limit. On error the bias decays toward 0 within the slew limit. */
fw_status_t safety_rep_step(safety_rep_t *r, const safety_rep_cfg_t *cfg, const kin_frames_t *f,
                            const fw_tf_t *T_W_B, const safety_dist_out_t *dist, fw_real gain,
                            bool data_ok, safety_rep_out_t *out);

/* ------------------------------------------------------ the whole chain (safety_tick.c) */
typedef struct {
    fw_real dt;               /* control period [s] */
    fw_tf_t T_W_B;            /* robot base in W [m] */
    bool sp_enabled;          /* use max(r_stop, S_p) as the stop radius (else r_stop) */
    fw_real dq_abs_max_scale; /* |dq_i| above scale * dq_max_i is a bad robot state [-] */
    fw_real q_tol;            /* joint-limit tolerance for the robot-state check [rad] */
    safety_human_cfg_t human;
    safety_proxy_cfg_t proxies;
    safety_dist_cfg_t dist;
    safety_cond_cfg_t cond;
    safety_sp_cfg_t sp;
    safety_sup_params_t sup;
    safety_rep_cfg_t rep;
} safety_cfg_t;

typedef struct {
    bool ok;                  /* safety_init succeeded */
    kin_frames_t frames;      /* link frames of this tick's measured q (B) */
    safety_robot_caps_t robot; /* this tick's posed proxies (W) */
    safety_human_t human;
    safety_cond_t cond;
    safety_sup_cfg_t sup_cfg;
    safety_sup_state_t sup;
    safety_rep_t rep;
} safety_t;

typedef struct {
    const safety_skeleton_t *frame; /* frame received this tick, or NULL */
    int64_t now_us;                 /* controller time [us] */
    fw_real q[PANDA_NUM_JOINTS];    /* measured joint positions [rad] */
    fw_real dq[PANDA_NUM_JOINTS];   /* measured joint velocities [rad/s] */
    bool target_valid; /* see safety_sup_in_t */
    bool ik_ok;
    bool overrun;
    bool ack;
    bool internal_fault;            /* fw_fault_get().count > 0 (the caller reads the log) */
    /* CONTINUOUS SSM: per human volume (safety_hcap_t), the separation of that volume below
     * which the controller limits the task speed [m] (0: never). safety_step hands the
     * supervisor r_caution_eff = max over volumes of (this - (d_volume - d_min)): the global
     * separation below which some volume is inside its own caution radius. */
    fw_real r_caution_vol[SAFETY_NUM_HUMAN_CAPSULES];
} safety_in_t;

typedef struct {
    safety_sup_out_t sup;          /* mode, task_enabled, speed_scale, posture_gain, flags */
    safety_dist_out_t dist;        /* raw distances and witnesses */
    fw_real d_cond;                /* conditioned global minimum [m] */
    safety_sp_out_t sp;            /* protective separation distance */
    safety_rep_out_t rep;          /* repulsion bias */
    safety_cause_t data_cause;     /* first fault condition of the data path (NONE if clean) */
} safety_out_t;

void safety_cfg_default(safety_cfg_t *cfg, fw_real dt);
fw_status_t safety_init(safety_t *s, const safety_cfg_t *cfg);
/* One tick: robot-state check, FK, human update, proxies, distances, conditioning, S_p,
 * supervisor, repulsion. Any bad input ends in FAULT with its cause and task_enabled = false.
 * FW_OK when the tick ran (its outcome, FAULT included, is in out->sup); FW_ERR_ARG for a NULL
 * pointer or when safety_init failed (out->sup is then FAULT/CONFIG). */
fw_status_t safety_step(safety_t *s, const safety_cfg_t *cfg, const safety_in_t *in,
                        safety_out_t *out);

#ifdef __cplusplus
}
#endif

#endif /* SAFETY_H */
