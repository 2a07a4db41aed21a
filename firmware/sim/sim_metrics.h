/*
 * sim_metrics.h - per-run metrics of Tables 6.3, 6.5, 6.7, 6.8, 6.10-6.13 accumulated tick by
 * tick from the controller's telemetry (pure, bounded memory: percentiles come from a fixed
 * logarithmic histogram, so a run of any length costs the same).
 */
#ifndef SIM_METRICS_H
#define SIM_METRICS_H

#include <stdbool.h>
#include <stdint.h>

#include "ctrl.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SIM_MAX_TRANSITIONS 64u
#define SIM_MAX_APPROACHES 16u
#define SIM_HIST_BINS 200u /* log10 bins from 1e-20 to 1e0, 10 per decade */

typedef struct {
    uint32_t tick;   /* tick of the transition */
    uint8_t from;    /* safety_mode_t */
    uint8_t to;
    uint8_t cause;   /* safety_cause_t */
} sim_transition_t;

typedef struct {
    uint32_t counts[SIM_HIST_BINS + 2u]; /* [0]: <= 1e-20 (and 0), [last]: >= 1 */
    uint32_t n;
} sim_hist_t;

/* One approach (issue 19): from the tick the conditioned distance falls below r_caution to the
 * tick it rises above r_caution + h_caution (the supervisor's caution hysteresis). */
typedef struct {
    fw_real t_start;          /* first tick inside r_caution [s] */
    fw_real t_end;            /* first tick beyond r_caution + h_caution [s] (-1: open at the end) */
    uint32_t n_stops;         /* HOLD entries during the approach (stops) */
    uint32_t ticks_hold;      /* ticks in HOLD [ticks] */
    uint32_t ticks_stop_band; /* ticks with d_cond <= the effective stop radius [ticks] */
    uint32_t ticks_hold_below_release; /* ticks in HOLD with d_cond below the effective release
                                          radius: HOLD - this is the release dwell [ticks] */
    uint32_t ticks_reduced;   /* ticks at reduced speed (see sim_metrics_t) [ticks] */
    fw_real d_cond_min;       /* minimum conditioned distance [m] */
    fw_real d_true_min;       /* minimum true clearance [m] (SAFETY_D_FAR: not measured) */
} sim_approach_t;

typedef struct {
    fw_real dt;                      /* [s] */
    uint32_t ticks;                  /* ticks seen */
    bool completed;                  /* task completed */
    fw_real t_complete;              /* first tick with completed [s] (-1: never) */
    fw_real d_min;                   /* minimum raw human-robot distance [m] */
    fw_real d_cond_min;              /* minimum conditioned distance [m] */
    uint32_t n_holds;                /* entries into HOLD */
    uint32_t n_faults;               /* entries into FAULT */
    fw_real t_first_stop;            /* first HOLD entry after the start-up release [s] (-1) */
    fw_real t_first_release;         /* first HOLD -> RECOVERY after t_first_stop [s] (-1) */
    uint32_t ticks_hold;             /* ticks in HOLD [ticks] */
    uint32_t ticks_stop_band;        /* ticks with d <= effective stop radius */
    fw_real kappa_max;               /* max condition number [-] */
    fw_real sigma_min_min;           /* min smallest singular value [task units] */
    fw_real leak_post_max;           /* max post-projection leak [m/s] */
    sim_hist_t leak_pre_hist;        /* for median / p95 */
    sim_hist_t leak_post_hist;
    uint32_t speed_cap_hits;         /* ticks with uniform joint-rate scaling (IK_SAT_GAMMA) */
    uint32_t clip_hits;              /* ticks with a per-joint clip */
    uint32_t step_cap_hits;          /* ticks with the step cap bound */
    uint32_t joint_limit_hits;       /* ticks with the position clamp bound */
    uint32_t qddot_hits;             /* ticks the joint-acceleration guard bound */
    uint32_t joint_speed_binds[FW_CTRL_NJ]; /* per joint: |dq_cmd| at its cap */
    fw_real dq_peak;                 /* peak |dq_cmd|_2 [rad/s] */
    fw_real q_start[FW_CTRL_NJ];     /* first q_ref [rad] */
    fw_real q_dev_sq[FW_CTRL_NJ];    /* sum of (q - q_start)^2 [rad^2] */
    fw_real q_dev_max[FW_CTRL_NJ];   /* max |q - q_start| [rad] */
    fw_vec3_t p_start_W;             /* first TCP position [m, W] (S5 drift reference) */
    fw_vec3_t r_start_W;             /* first TCP rotation vector [rad, W] */
    fw_real drift_sq;                /* sum of |p - p_start|^2 [m^2] (S5) */
    fw_real drift_max;               /* max |p - p_start| [m] */
    fw_real orient_drift_max;        /* max orientation change [rad] */
    fw_real track_dev_max;           /* max |p - p_des| [m] (LSPB cross-track + lag) */
    uint32_t n_transitions;
    sim_transition_t transitions[SIM_MAX_TRANSITIONS]; /* the first SIM_MAX_TRANSITIONS */
    uint32_t monitors_seen;          /* OR of every tick's monitor flags */
    uint32_t n_stops;                /* HOLD entries after the start-up hold (INIT -> HOLD) */
    uint32_t ticks_reduced;          /* ticks with the task enabled and a speed limit in force:
                                        SSM k < 1 or supervisor speed_scale < 1 [ticks] */
    fw_real d_true_min;              /* minimum true clearance [m] (sim_metrics_add_truth;
                                        SAFETY_D_FAR: not measured) */
    bool in_approach;                /* an approach is open */
    uint32_t n_approaches;           /* approaches started */
    sim_approach_t approaches[SIM_MAX_APPROACHES]; /* the first SIM_MAX_APPROACHES */
} sim_metrics_t;

void sim_metrics_init(sim_metrics_t *m, fw_real dt);
void sim_metrics_add(sim_metrics_t *m, const fw_ctrl_cfg_t *cfg, const fw_ctrl_telemetry_t *t);
/* The true clearance [m] of the tick just added (fwsim: sim_truth_clearance). */
void sim_metrics_add_truth(sim_metrics_t *m, fw_real d_true);
/* pct in [0, 100] of a histogram (the upper edge of the bin holding it). */
fw_real sim_hist_percentile(const sim_hist_t *h, fw_real pct);

#ifdef __cplusplus
}
#endif

#endif /* SIM_METRICS_H */
