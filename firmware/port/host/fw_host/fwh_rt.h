/*
 * fwh_rt.h - real-time scheduling of fw_host's tick thread on a Linux host, as libfranka asks
 * for FCI: SCHED_FIFO at a given priority, all memory locked (mlockall) so no page fault lands
 * in a tick, and an optional CPU affinity. Each step that the host refuses (no CAP_SYS_NICE,
 * RLIMIT_MEMLOCK too small, no such CPU) is reported and skipped: the process goes on with
 * what it got, and says so.
 */
#ifndef FWH_RT_H
#define FWH_RT_H

#include <stdio.h>

typedef struct {
    int priority; /* SCHED_FIFO priority 1..99; 0: leave the scheduling alone */
    int cpu;      /* pin the tick thread to this CPU; -1: no affinity */
    int lock_memory; /* 1: mlockall(MCL_CURRENT | MCL_FUTURE) */
} fwh_rt_cfg_t;

typedef struct {
    int fifo;         /* 1 if SCHED_FIFO was set */
    int locked;       /* 1 if memory is locked */
    int pinned;       /* 1 if the affinity was set */
} fwh_rt_state_t;

/* Apply cfg to the calling thread; one line per step to log (stderr), warnings included. */
void fwh_rt_apply(const fwh_rt_cfg_t *cfg, fwh_rt_state_t *st, FILE *log);

#endif /* FWH_RT_H */
