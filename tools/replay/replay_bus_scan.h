/* replay_bus_scan.h - completeness of a bus log (lcm-logger) before it is replayed.
 *
 * lcm-logger records UDP datagrams; on a loaded machine it drops some, and its own event numbers
 * stay continuous (it numbers what it wrote). A bus log's gaps are therefore found the way
 * tools/report/completeness.py check_bus finds them: by the utime steps of the periodic channels
 * (PANDA_STATUS, PANDA_COMMAND, FW_TELEMETRY, SIM_TRUTH), a step above 1.5 periods being
 * round(step / period) - 1 missing events, the period being the channel's median positive step.
 * The scan runs before the replay so that a gap is known before the ticks around it are
 * compared: a tick whose status (or output) was dropped cannot be replayed, and comparing it
 * would report a divergence the firmware never had. */
#ifndef REPLAY_BUS_SCAN_H
#define REPLAY_BUS_SCAN_H

#include <stdint.h>

typedef struct {
    int64_t missing;     /* events missing by the utime steps, summed over the periodic channels */
    int gaps;            /* utime steps above 1.5 periods */
    int64_t first_a;     /* utime before the earliest gap [us]; INT64_MAX without a gap */
    int64_t first_b;     /* utime after it [us] */
} replay_bus_scan_t;

/* Scan the log at path. Returns 0, or -1 if it cannot be read (the replay proper reports why). */
int replay_bus_scan(const char *path, replay_bus_scan_t *out);

#endif
