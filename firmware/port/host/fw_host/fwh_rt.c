/* fwh_rt.c - SCHED_FIFO, mlockall and affinity for fw_host's tick thread (see fwh_rt.h). */
#define _GNU_SOURCE
#include "fwh_rt.h"

#include <errno.h>
#include <pthread.h>
#include <sched.h>
#include <string.h>
#include <sys/mman.h>

void fwh_rt_apply(const fwh_rt_cfg_t *cfg, fwh_rt_state_t *st, FILE *log)
{
    memset(st, 0, sizeof *st);
    if (cfg->lock_memory) {
        if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
            st->locked = 1;
            fprintf(log, "fw_host: real time: memory locked (mlockall)\n");
        } else {
            fprintf(log, "fw_host: real time: warning: mlockall failed (%s); page faults may delay ticks\n",
                    strerror(errno));
        }
    }
    if (cfg->cpu >= 0) {
        cpu_set_t set;
        CPU_ZERO(&set);
        CPU_SET((unsigned)cfg->cpu, &set);
        const int rc = pthread_setaffinity_np(pthread_self(), sizeof set, &set);
        if (rc == 0) {
            st->pinned = 1;
            fprintf(log, "fw_host: real time: tick thread pinned to CPU %d\n", cfg->cpu);
        } else {
            fprintf(log, "fw_host: real time: warning: cannot pin to CPU %d (%s)\n", cfg->cpu, strerror(rc));
        }
    }
    if (cfg->priority > 0) {
        struct sched_param p;
        memset(&p, 0, sizeof p);
        p.sched_priority = cfg->priority;
        const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p);
        if (rc == 0) {
            st->fifo = 1;
            fprintf(log, "fw_host: real time: tick thread SCHED_FIFO priority %d\n", cfg->priority);
        } else {
            fprintf(log, "fw_host: real time: warning: SCHED_FIFO %d refused (%s); running with normal scheduling "
                         "(needs root or CAP_SYS_NICE, e.g. an rtprio limit in /etc/security/limits.conf)\n",
                    cfg->priority, strerror(rc));
        }
    }
}
