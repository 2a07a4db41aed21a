/*
 * campaign_episode.h - one campaign episode, drawn from one integer (issue 13): the scenario
 * S1-S5 with a random goal, the control period, a person script (1-3 approaches), the sensor
 * effects between the true person and the firmware, and at most one injected fault.
 *
 * episode_generate(seed) is a pure function of the seed (own splitmix64 generator, no libc
 * rand, no I/O): the same seed gives the same episode on every machine and in every chunk.
 * Units SI, frame W (world, floor under the robot base, z up; the person on the -y side).
 */
#ifndef CAMPAIGN_EPISODE_H
#define CAMPAIGN_EPISODE_H

#include <stdbool.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* splitmix64 (Steele, Lea, Flood 2014): state += golden gamma, then the mix. */
typedef struct {
    uint64_t s;
} campaign_rng_t;

uint64_t campaign_rng_next(campaign_rng_t *r);
double campaign_rng_uniform(campaign_rng_t *r, double lo, double hi); /* [lo, hi) */
uint32_t campaign_rng_below(campaign_rng_t *r, uint32_t n);           /* 0 .. n-1 */

#define CAMPAIGN_MAX_APPROACHES 3u

typedef enum {
    APPROACH_REACH_TCP = 0,   /* right hand toward the TCP (between its start and the goal) */
    APPROACH_REACH_ELBOW = 1, /* right hand toward the elbow (link 4) */
    APPROACH_REACH_BASE = 2,  /* right hand toward the base (link 1) */
    APPROACH_WALK_BY = 3,     /* the whole body walks past along x, closer to the robot */
    APPROACH_LEAN_HOLD = 4,   /* the body leans in toward the robot, holds, leans back */
    APPROACH_WITHDRAW = 5,    /* the hand starts reached in (at the TCP) and withdraws */
    APPROACH_KIND_COUNT
} approach_kind_t;

const char *approach_kind_name(approach_kind_t k); /* "reach_tcp", ... */

typedef struct {
    approach_kind_t kind;
    double t0_s;          /* start [s] */
    double speed_mps;     /* peak hand / body speed of the motion [m/s] (smoothstep peak) */
    double d_move_s;      /* duration of the move in (and of the move out) [s] */
    double d_hold_s;      /* hold at the far point [s] */
    double target_W[3];   /* reach: wrist goal [m, W]; walk-by: x from target_W[0] to [1] at
                             y = target_W[2]; lean: target_W[0] = lean depth along +y [m] */
} approach_t;

typedef enum {
    FAULT_NONE = 0,
    FAULT_OVERRUN_SINGLE = 1, /* one tick over its compute budget (HAL clock) */
    FAULT_OVERRUN_DOUBLE = 2, /* two consecutive ticks over budget */
    FAULT_STALE_STREAM = 3,   /* the skeleton stream stops (for fault_d_s, or to the end) */
    FAULT_NAN_ROBOT = 4,      /* a NaN in the measured joint positions for fault_n ticks */
    FAULT_LOSS_1 = 5,         /* robot-state messages lost for 1 tick */
    FAULT_LOSS_20 = 6,        /* ... for 20 ticks */
    FAULT_LOSS_100 = 7,       /* ... for 100 ticks */
    FAULT_KIND_COUNT
} fault_kind_t;

const char *fault_kind_name(fault_kind_t f); /* "none", "overrun_single", ... */

typedef struct {
    uint64_t seed;
    /* scenario */
    uint32_t scenario;       /* 1..5 */
    double period_s;         /* 0.001, 0.002 or 0.005 */
    double duration_s;       /* episode length [s] */
    double goal_W[3];        /* goal TCP position [m, W] (S1-S4) */
    /* person */
    bool fast;               /* speeds drawn from 1.6-2.5 m/s (outside the ISO/TS 15066 v_h) */
    double stand_W[2];       /* floor point under the hip centre [m, W] (x, y) */
    uint32_t n_approaches;   /* 1..3 */
    approach_t ap[CAMPAIGN_MAX_APPROACHES];
    /* sensor effects */
    double rate_hz;          /* skeleton frames [Hz] (30) */
    double jitter_s;         /* capture-time jitter, uniform +-jitter [s] */
    double latency_s;        /* base capture-to-delivery latency [s] */
    double latency_jit_s;    /* extra latency uniform in [0, latency_jit_s] [s] */
    double p_drop;           /* probability a frame is not delivered [-] */
    double p_invalid;        /* probability a frame is flagged invalid by the tracker [-] */
    double p_nan;            /* probability a frame carries a NaN joint [-] */
    /* fault */
    fault_kind_t fault;
    double fault_t_s;        /* onset [s] */
    double fault_d_s;        /* stale stream: how long (<= 0: to the end) [s] */
    uint32_t fault_n;        /* NaN robot state: ticks [-] */
} episode_t;

void episode_generate(uint64_t seed, episode_t *ep);

#ifdef __cplusplus
}
#endif

#endif /* CAMPAIGN_EPISODE_H */
