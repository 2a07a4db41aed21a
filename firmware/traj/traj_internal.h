/* traj_internal.h - schedule helpers shared by traj_plan.c (rest-to-rest plans) and
 * traj_speed.c (stops and speed changes), and the LSPB pieces shared by traj_lspb.c and
 * traj_scale.c (not a public API). */
#ifndef TRAJ_INTERNAL_H
#define TRAJ_INTERNAL_H

#include "traj.h"

/* Empty schedule (every piece zero, totals zero). */
void traj_sched_clear(traj_sched_t *sc);
/* Append n ticks of a0, a0 + da, ... (nothing if n <= 0 or the schedule is full). */
void traj_sched_add(traj_sched_t *sc, int64_t n, int64_t a0, int32_t da);
/* ticks, du and dw of a schedule started at velocity u0. */
void traj_sched_totals(traj_sched_t *sc, int64_t u0);

/* traj_plan_speed without a fault record when no schedule lands (traj_speed.c): the
 * time-scaled mode tries alternatives. */
fw_status_t traj_plan_speed_try(const traj_plan_t *rplan, int64_t u0, int32_t a0, int64_t u_t,
                                traj_sched_t *sched);

/* traj_plan_rest_to_rest from s0 to 1 over the length L given (the exact integer remainder of
 * a landing, (W - w) q_s: the same on every build, where 1 - s carries the rounding of s). */
fw_status_t traj_plan_rest_to_end(fw_real s0, fw_real L, const traj_lspb_lim_t *lim, fw_real dt,
                                  traj_plan_t *plan, traj_sched_t *sched);

/* LSPB state helpers (traj_lspb.c) used by the time-scaled mode (traj_scale.c). */
/* Start executing sched from its first piece. */
void traj_lspb_start_sched(traj_lspb_t *l, const traj_sched_t *sched, traj_lspb_mode_t mode);
/* The acceleration the next tick of the schedule applies [quanta], without advancing. */
int32_t traj_lspb_next_accel(const traj_lspb_t *l);

/* Time-scaled mode (traj_scale.c). The step of a request: floor(k TRAJ_SCALE_LEVELS), k
 * clamped into [0, 1], 0 for NaN; *st FW_ERR_NANINF / FW_ERR_ARG for a non-finite /
 * out-of-range k. */
uint32_t traj_scale_level(fw_real k, fw_status_t *st);
/* Called once per tick before the advance. */
void traj_scale_enter(traj_lspb_t *l, uint32_t level);
void traj_scale_update(traj_lspb_t *l, uint32_t level);
/* A stop (pause, k = 0) from the time-scaled mode; it always fits before s = 1. */
void traj_scale_stop(traj_lspb_t *l);

#endif /* TRAJ_INTERNAL_H */
