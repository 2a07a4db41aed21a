/*
 * bench.h - shared pieces of the `make bench` drivers (host only: they may use libc, the heap
 * and the clock; the firmware they drive is the unmodified host double build, libfw.a).
 *
 * The workload (issue 9 item 3): scenario S4 (LSPB + person + null-space secondaries, the
 * heaviest tick) closed loop on the kinematic plant with the synthetic person, run as many
 * short episodes, each from a seeded random start posture inside the joint limits and with a
 * seeded random person (stand point, reach point, timing). The person's skeleton arrives every
 * tick (1 kHz instead of the tracker's 30 Hz), so every tick also validates a frame and
 * rebuilds the capsules: the heaviest input stream.
 */
#ifndef BENCH_H
#define BENCH_H

#include <stdbool.h>
#include <stdint.h>

#include "ctrl.h"
#include "sim.h"

/* ------------------------------------------------------------------ seeded RNG (splitmix64) */
typedef struct {
    uint64_t s;
} bench_rng_t;

void bench_rng_seed(bench_rng_t *r, uint64_t seed);
uint64_t bench_rng_u64(bench_rng_t *r);
double bench_rng_uniform(bench_rng_t *r, double lo, double hi); /* [lo, hi) */
double bench_rng_normal(bench_rng_t *r);                         /* N(0, 1) */

/* ----------------------------------------------------------------------- the S4 episode */
#define BENCH_SCENARIO 4u
#define BENCH_DT 0.001           /* T_c [s] (1 ms, Franka FCI) */
#define BENCH_EPISODE_TICKS 2000u /* ticks per episode (2 s) */

typedef struct {
    uint32_t index;              /* episode number (its seed is derived from it) */
    fw_ctrl_cfg_t cfg;
    fw_ctrl_t ctrl;
    sim_plant_cfg_t plant_cfg;
    sim_plant_t plant;
    sim_human_cfg_t human_cfg;
    uint32_t human_seq;
    safety_skeleton_t frame;
    fw_ctrl_in_t in;             /* the input of the next tick (bench_ep_input) */
    fw_ctrl_out_t out;           /* the output of the last tick */
    fw_status_t last_status;
    fw_real q0[PANDA_NUM_JOINTS]; /* start posture [rad] */
} bench_ep_t;

/* Episode `index` of the run seeded `seed`: S4 defaults at 1 ms, a random start posture
 * (uniform inside the joint limits less 10 % of each range, rejected until every link origin
 * is above the tabletop and the TCP 10 cm above it), a random person (1 kHz frames).
 * Returns false if fw_ctrl_init refused (it never should: the bench then stops). */
bool bench_ep_init(bench_ep_t *ep, uint64_t seed, uint32_t index);
/* true: every episode is adversarial (issue 15): the start posture and, every tick, the
 * person wrapped around the arm (bench_adv.h, gap BENCH_ADV_GAP) instead of the synthetic
 * person's motion; set from the environment (BENCH_ADV=1) by the drivers. */
extern bool bench_adversarial;
#define BENCH_ADV_GAP 0.02 /* [m] between each anchored joint's volume and its proxy */
/* Fill ep->in for the next tick: measured q, dq from the plant, the person's frame. */
void bench_ep_input(bench_ep_t *ep);
/* The tick itself (ep->in -> ep->out), then nothing else. */
fw_status_t bench_ep_tick(bench_ep_t *ep);
/* The plant follows ep->out. */
void bench_ep_plant(bench_ep_t *ep);

/* -------------------------------------------------------------------------- the HAL */
/* fw_hal_cycles is this bench's (bench_hal.c), in ns (rate 1e9):
 *   REAL     CLOCK_MONOTONIC, the host port's clock: the tick measures itself and may overrun
 *   STOPPED  always 0: every tick measures 0 (never an overrun; callgrind counts no clock read)
 *   REPLAY   the next tick measures exactly bench_hal_replay_next's value: a replay of a REAL
 *            run takes the same overrun decisions, so it sees bit-identical inputs */
typedef enum { BENCH_CLOCK_REAL = 0, BENCH_CLOCK_STOPPED = 1, BENCH_CLOCK_REPLAY = 2 } bench_clock_t;
void bench_hal_set(bench_clock_t mode);
void bench_hal_replay_next(uint32_t cycles);

/* ------------------------------------------------- the two timing passes (bench_passes.c) */
/* Stages of the tick as fw_ctrl_tick calls them, timed alone: kin_fk + kin_jacobian, safety_step,
 * ctrl_ssm_bound + ctrl_task_reference + ctrl_task_shape, ik_step, and their sum. */
enum { ST_KIN, ST_SAFETY, ST_TASK, ST_IK, ST_SUM, ST_N };
extern const char *const BENCH_STAGE_NAME[ST_N];

typedef struct {
    uint64_t ticks, episodes;
    uint32_t *full;        /* per tick [ns], in run order */
    uint32_t *self;        /* the tick's own HAL measurement (compute_cycles at 1e9/s) [ns] */
    uint32_t *stage[ST_N]; /* per tick [ns]; tick 0 of each episode is not timed (UINT32_MAX) */
    uint32_t *replay;      /* the full tick again, in the replay, right after its stages [ns] */
    uint64_t hash_full, hash_stage;   /* FNV-1a of the q_cmd stream of each pass */
    uint64_t overruns, bad_status;    /* full pass: ticks over budget / not FW_OK */
    uint64_t mode_hist[SAFETY_MODE_COUNT]; /* full pass: ticks per supervisor mode after the tick */
    uint64_t phase_hist[8];           /* full pass: ticks per LSPB phase */
    uint64_t sweep_hist[IK_SVD_MAX_SWEEPS + 1]; /* full pass: ticks per SVD sweep count */
    uint64_t check_ticks, check_mismatch; /* stage pass: ticks compared / stage outputs != tick's */
} bench_run_t;

/* The full pass over R->episodes episodes of `seed` after warm_episodes untimed ones (other
 * seeds), then the stage pass over the same episodes. false: fw_ctrl_init refused one. */
bool bench_run_full(bench_run_t *R, uint64_t seed, uint32_t warm_episodes);
bool bench_run_stages(bench_run_t *R, uint64_t seed, uint32_t warm_episodes);

/* --------------------------------------------------------------------- timing helpers */
uint64_t bench_now_ns(void);
/* Pin the calling thread to the last CPU it may run on; returns that CPU or -1. */
int bench_pin_last_cpu(void);

typedef struct {
    double median, p99, p999, max, min, mean;
    uint64_t n;
} bench_stats_t;

/* Sorts x in place. */
bench_stats_t bench_stats(uint32_t *x, uint64_t n);
/* Prints "<prefix>.median=..." etc. (one key=value per line, ns). */
void bench_stats_print(const char *prefix, const bench_stats_t *s);

/* FNV-1a over bytes, chained. */
uint64_t bench_fnv(uint64_t h, const void *p, uint64_t n);
#define BENCH_FNV_INIT UINT64_C(14695981039346656037)

#endif /* BENCH_H */
