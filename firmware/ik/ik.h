/*
 * ik.h - inverse kinematics core: damped SVD, DLS inverse, strict null-space projector, leak
 * guard, task-priority composition and joint-space saturation (docs/DESIGN.md §6; thesis §3.3.3 -
 * §3.3.6, §4.4.7, §4.5.4, §6.1.1).
 *
 * Per tick the controller calls
 *     ik_step(&ik, &cfg, &in, &out);
 * with the 6x7 TCP Jacobian and the task twist from the same FK (kin_fk / kin_jacobian); ik_step
 * runs, in this order:
 *     task rows + metric -> SVD -> rank, kappa, w, lambda -> qdot_task = J# xdot
 *     -> bias (posture + joint-limit barrier + repulsion) -> qdot_sec = N bias (leak clamp)
 *     -> qdot = qdot_task + qdot_sec -> uniform scaling to caps -> clip -> step cap
 *     -> q_cmd = q + dt qdot -> position clamp -> indicators.
 * The lower-level pieces (ik_svd, ik_dls_*, ik_nullspace_*, ik_saturate ...) are public so that
 * tests, fwcli and other modules can use them alone.
 *
 * Fixed worst case: every loop is bounded by FW_MAT_MAX (7) or by IK_SVD_MAX_SWEEPS; nothing
 * allocates; the same inputs give bit-identical outputs on the same build.
 *
 * Units: "task units" are those of the task Jacobian's rows after the task metric, i.e.
 * m/s per rad/s for translation rows and rad/s per rad/s for rotation rows (times sqrt(s_p),
 * sqrt(s_w)); singular values, lambda, sigma thresholds are in task units.
 */
#ifndef IK_H
#define IK_H

#include <stdbool.h>
#include <stdint.h>

#include "fw_mat.h"
#include "fw_real.h"
#include "fw_status.h"
#include "fw_vec3.h"
#include "panda_model.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ============================== SVD (ik_svd.c, ik_svd_basis.c) ============================== */

/* One-sided (Hestenes) Jacobi on the columns of G = A (m >= n) or G = A^T (m < n), cyclic
 * row-by-row pair order (1,2),(1,3)..(k-1,k), Rutishauser/Demmel-Veselic rotation formulas.
 * A pair (i, j) is rotated when |g_i . g_j| > IK_SVD_TOL * ||g_i|| ||g_j||; the iteration has
 * converged after a whole sweep without a rotation. One sweep of a 7x6 G costs 15 rotations.
 * The sweep bound makes the worst case fixed. Measured (tests/ik/test_svd_eigen.cpp and a
 * 2 x 10^5 sweep of Panda configurations, 10% of them near the singular q = 0): a Panda 6x7
 * Jacobian converges in at most 7 sweeps and the 3x7 translational block in 5, in double and in
 * float; over 5 x 10^5 random, rank-deficient, clustered and graded matrices of every shape up
 * to 7x7 the worst was 11 sweeps in double and 9 in float (rank-deficient 7x7). The bounds
 * below leave 5 and 3 sweeps of margin over that worst case. All counts include the final
 * rotation-free sweep. Worst-case work per sweep (7x7): 21 pair tests (3 dot products of
 * length 7) and up to 21 rotations of 7 + 7 rows; 15 pairs for the 6x7 Jacobian (G = J^T). */
#ifdef FW_REAL_FLOAT
#define IK_SVD_MAX_SWEEPS 12u
#else
#define IK_SVD_MAX_SWEEPS 16u
#endif
/* Relative orthogonality tolerance of the Jacobi iteration: 8 eps (about 1.8e-15 in double,
 * 9.5e-7 in float). Final columns satisfy |cos(g_i, g_j)| <= IK_SVD_TOL. */
#define IK_SVD_TOL (FW_R(8.0) * FW_EPS)

typedef struct {
    uint8_t m;               /* rows of A */
    uint8_t n;               /* columns of A */
    uint8_t k;               /* min(m, n): number of singular values */
    uint8_t sweeps;          /* Jacobi sweeps used (<= IK_SVD_MAX_SWEEPS) */
    fw_real s[FW_MAT_MAX];   /* singular values, descending, s[0..k-1] >= 0 [units of A]; rest 0 */
    fw_mat_t U;              /* m x m orthonormal: left singular vectors in columns 0..k-1, then
                                a deterministic completion of the basis */
    fw_mat_t V;              /* n x n orthonormal: right singular vectors, completed likewise */
    bool full;               /* true: U and V complete bases; false (ik_svd_thin, m < n): V has
                                only its columns 0..k-1 (the right singular vectors), rest zero */
} ik_svd_t;

/* A = U diag(s) V^T (A m x n, 1 <= m, n <= 7). Deterministic, allocation-free.
 * Returns FW_OK; FW_ERR_NOCONV when max_sweeps were used up before convergence: the result is
 * still usable (U, V orthonormal, s sorted, A ~ U S V^T up to the remaining non-orthogonality);
 * FW_ERR_SIZE / FW_ERR_NANINF / FW_ERR_RANGE (max |a_ij| > FW_REAL_MAX / 8) with s = 0 and
 * U, V identities (of size 1 if the size itself is bad). */
fw_status_t ik_svd(const fw_mat_t *A, ik_svd_t *out);
/* Same with a smaller sweep bound, 1 <= max_sweeps <= IK_SVD_MAX_SWEEPS (FW_ERR_ARG otherwise). */
fw_status_t ik_svd_bounded(const fw_mat_t *A, uint32_t max_sweeps, ik_svd_t *out);
/* Thin SVD: for m < n the same s, U and first k columns of V bit for bit as ik_svd, without
 * completing V to a full basis (columns k..n-1 zero, out->full = false); for m >= n the same as
 * ik_svd. Enough for the DLS (ik_dls_*), ik_manip_dir (U is complete) and the projector
 * N = I - V_r V_r^T; ik_step uses it (issue 15: the completion was 61 % of the 3x7 SVD). */
fw_status_t ik_svd_thin(const fw_mat_t *A, ik_svd_t *out);

/* Numerical rank: number of s_i > max(sigma_tol, max(m, n) * FW_EPS * s_0) (0 for A = 0).
 * ik_svd_rank_tol returns that effective tolerance [units of A]. */
uint32_t ik_svd_rank(const ik_svd_t *svd, fw_real sigma_tol);
fw_real ik_svd_rank_tol(const ik_svd_t *svd, fw_real sigma_tol);

/* ============================== damping and DLS (ik_dls.c) ============================== */

typedef enum {
    IK_DAMP_CONST = 0,     /* lambda = lambda_min (the constant damping, e.g. S3's 0.25) */
    IK_DAMP_KAPPA = 1,     /* §3.3.3: lambda_min -> lambda_max as kappa: kappa_ok -> kappa_hi */
    IK_DAMP_SIGMA_MIN = 2, /* §6.1.1: lambda_max -> lambda_min as sigma_min: sigma_lo -> sigma_hi */
    IK_DAMP_S2 = 3         /* §6.1.2 (S2): lambda = 0.12 + 0.003 min(kappa, 400) */
} ik_damping_t;

/* S2 rule constants (thesis S2 "adaptive DLS", translational task). */
#define IK_S2_LAMBDA0 FW_R(0.12)  /* [task units] */
#define IK_S2_SLOPE FW_R(0.003)   /* [task units per unit of kappa] */
#define IK_S2_KAPPA_CAP FW_R(400.0)
/* kappa reported for a (numerically) singular or zero Jacobian: 1/eps. */
#define IK_KAPPA_MAX (FW_R(1.0) / FW_EPS)

typedef struct {
    ik_damping_t mode;
    fw_real lambda_min; /* [task units] >= 0; the constant damping of IK_DAMP_CONST */
    fw_real lambda_max; /* [task units] >= lambda_min */
    fw_real kappa_ok;   /* [-] >= 1: below it lambda = lambda_min (IK_DAMP_KAPPA) */
    fw_real kappa_hi;   /* [-] > kappa_ok: above it lambda = lambda_max */
    fw_real sigma_lo;   /* [task units] >= 0: sigma_min below it gives lambda_max (SIGMA_MIN) */
    fw_real sigma_hi;   /* [task units] > sigma_lo: sigma_min above it gives lambda_min */
} ik_damp_cfg_t;

/* Condition number kappa = s_0 / s_{k-1} of a factorization; IK_KAPPA_MAX when s_{k-1} is at or
 * below the automatic rank tolerance max(m, n) eps s_0 (numerically singular) and for A = 0, so
 * a singular Jacobian gets the strongest damping (the thesis' "smallest nonzero singular value"
 * would make kappa drop exactly at a singularity). */
fw_real ik_svd_kappa(const ik_svd_t *svd);

/* Damping from the schedule (§3.3.3, §6.1.1, S2); kappa [-], sigma_min [task units].
 * FW_ERR_ARG (lambda = 0) for a bad schedule (ik_damp_cfg_check), FW_ERR_NANINF for
 * non-finite inputs. */
fw_status_t ik_damping(const ik_damp_cfg_t *cfg, fw_real kappa, fw_real sigma_min,
                       fw_real *lambda);
fw_status_t ik_damp_cfg_check(const ik_damp_cfg_t *cfg, const char **why);

/* DLS factors f_i = s~_i / (s~_i^2 + lambda^2), s~_i = max(s_i, sigma_floor) (§3.3.3's floor),
 * for i < rank; f_i = 0 for i >= rank (directions below the rank tolerance belong to the null
 * space, so J# N = 0). lambda >= 0, sigma_floor >= 0; with lambda = sigma_floor = 0 this is the
 * rank-truncated Moore-Penrose inverse. FW_ERR_ARG for bad arguments, FW_ERR_RANGE if a factor
 * overflows (f = 0 then). */
fw_status_t ik_dls_factors(const ik_svd_t *svd, uint32_t rank, fw_real lambda,
                           fw_real sigma_floor, fw_real f[FW_MAT_MAX]);
/* J# = V diag(f) U^T (n x m) (§3.3.3). */
fw_status_t ik_dls_inverse(const ik_svd_t *svd, uint32_t rank, fw_real lambda,
                           fw_real sigma_floor, fw_mat_t *J_pinv);
/* qdot = J# xdot without forming J# (xdot: m entries, qdot: n). Zero on error. */
fw_status_t ik_dls_apply(const ik_svd_t *svd, uint32_t rank, fw_real lambda, fw_real sigma_floor,
                         const fw_vec_t *xdot, fw_vec_t *qdot);

/* Directional manipulability along the twist direction u = xdot / ||xdot|| (§3.3.4):
 * m_u = 1 / ||J^+ u|| = (sum_i (u_i . u)^2 / s_i^2)^(-1/2) with the undamped inverse, s_i below
 * the rank tolerance counted as that tolerance (so m_u -> 0 when u points into a singular
 * direction). With the damped J#_lambda the thesis' formula would grow without bound at a
 * singularity, the opposite of what it is meant to flag. 0 for xdot = 0 or A = 0. */
fw_status_t ik_manip_dir(const ik_svd_t *svd, fw_real rank_tol, const fw_vec_t *xdot,
                         fw_real *m_u);

/* ========================== null space and leak guard (ik_nullspace.c) ====================== */

/* LEAK_THR (§3.3.5, §4.5.4, docs/DESIGN.md §8 defaults) [task twist units: m/s, rad/s]. */
#define IK_LEAK_THR FW_R(1e-6)

/* Exact projector onto the numerical null space from the SVD (docs/DESIGN.md §12.2):
 * N = I - V_r V_r^T = sum_{i >= rank} v_i v_i^T (n x n), computed in the first form from the r
 * right singular vectors only (so a thin SVD will do); exactly symmetric. */
fw_status_t ik_nullspace_projector(const ik_svd_t *svd, uint32_t rank, fw_mat_t *N);

/* ||J v||_2 (J m x n, v n entries) [task units]. */
fw_status_t ik_leak(const fw_mat_t *J, const fw_vec_t *v, fw_real *leak);

typedef struct {
    fw_real leak_pre;  /* ||J qdot_bias|| before projection [task units] */
    fw_real leak_proj; /* ||J N qdot_bias|| after projection, before the clamp [task units] */
    fw_real leak_post; /* ||J qdot_sec|| after the clamp, <= thr [task units] */
    fw_real thr;       /* the threshold that was enforced [task units] */
    fw_real beta;      /* scale applied to N qdot_bias, in [0, 1] [-] */
} ik_leak_t;

/* Effective leak threshold: leak_thr, or with the fractional cap of §4.4.7 active
 * min(leak_thr, max(leak_frac ||xdot_task||, roundoff)), where roundoff = 8 n eps ||J||_F
 * ||N qdot_bias|| is the rounding level of J N qdot_bias (a leak that small is numerical residue
 * of an exact projection, not a priority violation; without this floor xdot_task = 0 would
 * switch every secondary off). */
fw_real ik_leak_threshold(fw_real leak_thr, fw_real leak_frac, bool frac_active,
                          fw_real xdot_norm, fw_real roundoff);

/* qdot_sec = beta N qdot_bias with beta = min(1, thr / (||J N qdot_bias|| + delta)),
 * delta = 1e-3 thr (§4.5.4); the post-clamp leak is recomputed and, if rounding left it above
 * thr, beta is reduced again (at most twice, then qdot_sec = 0), so leak_post <= thr always.
 * J: m x n task Jacobian (the one the leak is judged in), N: n x n projector (any, exact or
 * not), thr > 0. On error qdot_sec = 0 and beta = 0. */
fw_status_t ik_leak_clamp(const fw_mat_t *J, const fw_mat_t *N, const fw_vec_t *qdot_bias,
                          fw_real thr, fw_vec_t *qdot_sec, ik_leak_t *info);

/* ================================ the controller-facing step ================================ */

typedef enum {
    IK_TASK_FULL = 0,        /* 6x7 pose task: rows (vx vy vz wx wy wz) */
    IK_TASK_TRANSLATION = 1, /* 3x7 translational task (J_lin, S1..S4): rows vx vy vz */
    IK_TASK_ORIENTATION = 2  /* orientation-only lock of §3.3.6: S = diag(0 I3, I3), J <- S J;
                                the three zero rows are dropped (same J#, same N, and kappa is
                                that of the rotational block instead of infinite) */
} ik_task_t;

/* Saturation and health flags in ik_out_t.flags (bit set = that limiter bound this tick). */
#define IK_SAT_GAMMA (1u << 0)   /* uniform joint-rate scaling gamma < 1 (§3.3.3) */
#define IK_SAT_CLIP (1u << 1)    /* per-joint clip changed a rate (never after gamma: a guard) */
#define IK_SAT_STEP (1u << 2)    /* per-tick step cap scaled the command */
#define IK_SAT_POS (1u << 3)     /* position clamp to [q_min + margin, q_max - margin] bound */
#define IK_SAT_LEAK (1u << 4)    /* leak clamp scaled the secondary, beta < 1 (§3.3.5) */
#define IK_SAT_POSTURE (1u << 5) /* the posture term hit its per-joint cap */
#define IK_FLAG_RANK (1u << 8)   /* task Jacobian rank-deficient (rank < task rows) */
#define IK_FLAG_FLOOR (1u << 9)  /* some s_i (i < rank) was raised to sigma_floor */
#define IK_FLAG_DAMP_MAX (1u << 10) /* lambda at lambda_max (kappa >= kappa_hi / sigma <= lo) */
#define IK_FLAG_NOCONV (1u << 11)   /* the SVD hit IK_SVD_MAX_SWEEPS (result still used) */

typedef struct {
    ik_task_t task;                      /* primary task rows */
    fw_real task_w_p;                    /* s_p: task metric on translation rows [-] > 0 (§3.3.4) */
    fw_real task_w_w;                    /* s_w: task metric on rotation rows [-] > 0 (§3.3.4) */
    fw_real joint_w[PANDA_NUM_JOINTS];   /* joint weights W > 0 [-] (§4.5.2; 1 = unweighted;
                                            larger = that joint moves less) */
    ik_damp_cfg_t damp;                  /* damping schedule [task units] */
    fw_real sigma_floor;                 /* singular-value floor [task units] >= 0 (§3.3.3) */
    fw_real sigma_rank;                  /* explicit rank threshold [task units] >= 0; the rank
                                            tolerance is max(this, 7 eps s_0) */
    fw_real leak_thr;                    /* LEAK_THR [task units] > 0 (§3.3.5), default 1e-6 */
    fw_real leak_frac;                   /* lambda_leak [-] in [0, 1) (§4.4.7) */
    fw_real q_rest[PANDA_NUM_JOINTS];    /* posture reference [rad], inside the joint limits */
    fw_real k_post[PANDA_NUM_JOINTS];    /* posture gain [1/s] >= 0 (0 = joint not pulled) */
    fw_real post_cap;                    /* per-joint cap of the posture term [rad/s] >= 0 */
    fw_real jl_margin;                   /* width of the joint-limit barrier band [rad] >= 0 */
    fw_real k_jl;                        /* barrier rate at (and beyond) a limit [rad/s] >= 0 */
    fw_real dq_cap[PANDA_NUM_JOINTS];    /* joint-rate caps [rad/s], 0 < cap <= Franka dq_max */
    fw_real step_max;                    /* per-tick step cap |q_cmd - q| [rad] > 0 */
    fw_real pos_margin;                  /* position clamp margin inside the limits [rad] >= 0 */
    fw_real dt;                          /* control period T_c [s], 0 < dt <= 0.1 */
} ik_cfg_t;

typedef struct {
    fw_real q[PANDA_NUM_JOINTS];         /* measured joint positions [rad] */
    fw_mat_t J;                          /* 6x7 TCP Jacobian (kin_jacobian), rows vx vy vz
                                            [m/rad] wx wy wz [rad/rad], frame B or T */
    fw_real xdot[6];                     /* task twist (v [m/s], w [rad/s]) in J's frame; rows
                                            outside the task are ignored */
    fw_real qdot_rep[PANDA_NUM_JOINTS];  /* repulsion joint-rate proposal [rad/s] (§4.3), added
                                            to the bias and projected with it */
    fw_real posture_gain;                /* supervisor posture gain multiplier [-] >= 0 */
    bool leak_frac_active;               /* apply the fractional leak cap (§4.4.7, RECOVERY) */
} ik_in_t;

typedef struct {
    fw_real q_cmd[PANDA_NUM_JOINTS];     /* commanded position q + dt qdot_cmd [rad] */
    fw_real qdot_cmd[PANDA_NUM_JOINTS];  /* commanded rate after all limiters [rad/s] */
    fw_real qdot_raw[PANDA_NUM_JOINTS];  /* qdot_task + qdot_sec before saturation [rad/s] */
    fw_real qdot_task[PANDA_NUM_JOINTS]; /* primary J# xdot [rad/s] */
    fw_real qdot_bias[PANDA_NUM_JOINTS]; /* posture + barrier + repulsion, unprojected [rad/s] */
    fw_real qdot_sec[PANDA_NUM_JOINTS];  /* projected, leak-clamped secondary [rad/s] */
    fw_real sigma[6];                    /* singular values of the weighted task J [task units] */
    uint8_t n_sigma;                     /* task rows (6 or 3) = number of sigma */
    uint8_t rank;                        /* numerical rank of the weighted task J */
    uint8_t svd_sweeps;                  /* Jacobi sweeps used */
    fw_real kappa;                       /* condition number (capped at IK_KAPPA_MAX) [-] */
    fw_real w;                           /* Yoshikawa manipulability prod(sigma) [task units^m] */
    fw_real m_u;                         /* directional manipulability along xdot [task units] */
    fw_real rho;                         /* joint margin rho(q) (kin_joint_margin) [-] */
    fw_real lambda;                      /* damping used [task units] */
    fw_real rank_tol;                    /* rank tolerance used [task units] */
    fw_real gamma;                       /* total uniform scale (rate caps x step cap) [-] */
    fw_real beta;                        /* leak-clamp scale of the secondary [-] */
    fw_real leak_pre;                    /* ||J_task qdot_bias|| [m/s, rad/s] */
    fw_real leak_post;                   /* ||J_task qdot_sec|| after the clamp [m/s, rad/s] */
    fw_real leak_thr;                    /* leak threshold enforced this tick [m/s, rad/s] */
    uint32_t flags;                      /* IK_SAT_* | IK_FLAG_* */
} ik_out_t;

/* Workspace and state: owned by the caller, initialised by ik_init. */
typedef struct {
    bool initialised;    /* ik_init succeeded */
    uint32_t ticks;      /* ik_step calls since ik_init [ticks] */
    fw_status_t last;    /* status of the last ik_step */
    fw_mat_t Jt;         /* weighted task Jacobian W_t^1/2 S J W_q^-1/2 [task units] */
    ik_svd_t svd;        /* its SVD */
    fw_mat_t N;          /* joint-weighted exact null-space projector W_q^-1/2 N~ W_q^1/2 [-] */
} ik_t;

/* Defaults (docs/DESIGN.md §8 / thesis Table 6.2 where given; the rest chosen and argued in
 * ik_cfg.c): full pose task, kappa schedule 0.01 -> 0.15 over kappa 25 -> 250, joint caps
 * 1.0 rad/s, step cap 6 deg/tick, LEAK_THR 1e-6, T_c = 1 ms. */
ik_cfg_t ik_cfg_default(void);
/* FW_OK, or FW_ERR_NANINF / FW_ERR_ARG with *why (if why != NULL) naming the offending field. */
fw_status_t ik_cfg_check(const ik_cfg_t *cfg, const char **why);
/* Check cfg and clear the workspace. FW_ERR_ARG/NANINF: ik stays uninitialised. */
fw_status_t ik_init(ik_t *ik, const ik_cfg_t *cfg);
/* One tick. On any error (bad cfg, not initialised, non-finite or mis-sized input) the command is
 * "no motion": qdot_cmd = 0 and q_cmd = q (q_cmd = 0 if q itself is not finite; the caller then
 * holds its last safe command), indicators zero, and the status says why. An SVD that hit its
 * sweep bound is not an error: the command is computed and IK_FLAG_NOCONV is set. */
fw_status_t ik_step(ik_t *ik, const ik_cfg_t *cfg, const ik_in_t *in, ik_out_t *out);

/* ============================ secondary terms (ik_bias.c) ============================ */

/* Posture term (§3.3.5 (i), §6.1.1): p_i = clamp(gain k_post_i (q_rest_i - q_i), +-post_cap)
 * [rad/s]; *capped set if a component was clipped. */
fw_status_t ik_posture(const ik_cfg_t *cfg, const fw_real q[PANDA_NUM_JOINTS], fw_real gain,
                       fw_real out[PANDA_NUM_JOINTS], bool *capped);
/* Joint-limit barrier (§3.3.5 (ii)): b_i = k_jl (s((m - d_lo)/m) - s((m - d_hi)/m)) [rad/s],
 * d_lo = q - q_min, d_hi = q_max - q, m = jl_margin, s = fw_smoothstep: zero farther than m from
 * both limits, C1, pushing away from the nearer limit, k_jl at and beyond a limit. */
fw_status_t ik_joint_limit_barrier(const ik_cfg_t *cfg, const fw_real q[PANDA_NUM_JOINTS],
                                   fw_real out[PANDA_NUM_JOINTS]);

/* ============================ saturation (ik_saturate.c) ============================ */

/* Uniform scaling (§3.3.3): gamma = min(1, min_i cap_i / |qdot_i|), qdot <- gamma qdot; gamma
 * is rounded down so that every |gamma qdot_i| <= cap_i exactly. n <= 7, caps > 0; out may
 * alias qdot. On error gamma = 0 and out = 0 (out is not written for FW_ERR_SIZE). */
fw_status_t ik_uniform_scale(const fw_real *qdot, const fw_real *cap, uint32_t n, fw_real *out,
                             fw_real *gamma);

/* The limiter chain after composition: uniform scaling to dq_cap, per-joint clip, step cap
 * (uniform: |dt qdot_i| <= step_max), q_cmd = q + dt qdot, position clamp to
 * [q_min + pos_margin, q_max - pos_margin] (a joint already inside the margin band may not move
 * further toward its limit, and is never pulled back by more than the step cap), then
 * qdot_out = the rate actually commanded. Sets IK_SAT_* bits in *flags (ORed). */
fw_status_t ik_saturate(const ik_cfg_t *cfg, const fw_real q[PANDA_NUM_JOINTS],
                        const fw_real qdot_in[PANDA_NUM_JOINTS], fw_real qdot_out[PANDA_NUM_JOINTS],
                        fw_real q_cmd[PANDA_NUM_JOINTS], fw_real *gamma, uint32_t *flags);

/* ======================== lock twist for the fixed-TCP regime (ik_lock.c) ===================== */

typedef struct {
    fw_real k_p;     /* K_p^lock [1/s] >= 0 */
    fw_real k_w;     /* K_w^lock [1/s] >= 0 */
    fw_real v_max;   /* v_max^lock [m/s] >= 0 */
    fw_real w_max;   /* w_max^lock [rad/s] >= 0 */
    fw_real pos_tol; /* POS_TOL [m] > 0 */
    fw_real rot_tol; /* ROT_TOL [rad] > 0 */
} ik_lock_cfg_t;

#define IK_LOCK_POS_VIOLATION (1u << 0) /* ||e_p|| > POS_TOL */
#define IK_LOCK_ROT_VIOLATION (1u << 1) /* ||e_w|| > ROT_TOL */

/* §3.3.6: e = pose error of T (current TCP) to T_lock (kin_pose_error, base frame),
 * xdot_lock = [sat(K_p e_p; v_max); sat(K_w e_w; w_max)] (sat: norm clamp, direction kept);
 * for IK_TASK_ORIENTATION the translational part is zeroed (S = diag(0 I3, I3)), for
 * IK_TASK_TRANSLATION the rotational part. *violation gets IK_LOCK_* bits (position drift is
 * reported in every variant). On error xdot = 0. */
fw_status_t ik_lock_twist(const ik_lock_cfg_t *cfg, ik_task_t task, const fw_tf_t *T_lock,
                          const fw_tf_t *T, fw_real xdot[6], uint32_t *violation);

#ifdef __cplusplus
}
#endif

#endif /* IK_H */
