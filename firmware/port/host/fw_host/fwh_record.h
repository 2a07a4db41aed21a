/*
 * fwh_record.h - fw_host's flight record: a standard LCM event log (liblcm's lcm_eventlog_*)
 * of every input the port received (accepted or not, each followed by its verdict) and every
 * PANDA_COMMAND and FW_TELEMETRY it sent, in the order the tick thread handled them
 * (docs/DESIGN.md §13, the record).
 *
 * The tick thread only copies into a bounded, preallocated ring (rec_ring.h): fwh_record_put
 * never blocks and never touches the disk. A writer thread drains the ring into the file. A
 * full ring is a counted drop: the writer writes an hrc.lcmt_record_status (WHY_GAP) at the
 * position of the gap, one every second (WHY_PERIODIC), and one as the last event (WHY_FINAL).
 * The first event of the file is the run's hrc.lcmt_run_manifest.
 */
#ifndef FWH_RECORD_H
#define FWH_RECORD_H

#include <lcm/eventlog.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "rec_ring.h"

/* The channels a record holds (ring record kinds). */
typedef enum {
    FWH_REC_PANDA_STATUS = 0,
    FWH_REC_HUMAN_SKELETON,
    FWH_REC_TASK_COMMAND,
    FWH_REC_INPUT_VERDICT,
    FWH_REC_PANDA_COMMAND,
    FWH_REC_FW_TELEMETRY,
    FWH_REC_CHANNEL_COUNT
} fwh_rec_channel_t;

const char *fwh_rec_channel_name(fwh_rec_channel_t c);

#define FWH_RECORD_RING_DEFAULT (16u << 20) /* 16 MiB: about 6 s of a 1 kHz run [bytes] */

typedef struct {
    int64_t offered, queued, dropped, written; /* events (see lcmt_record_status) */
    int64_t written_bytes;                     /* payload bytes in the file */
    uint64_t ring_high_water;                  /* [bytes] */
    bool write_error;                          /* a write to the file failed */
} fwh_record_stats_t;

typedef struct {
    rec_ring_t ring;
    uint8_t *storage;          /* the ring's bytes (allocated once at open, locked by mlockall) */
    lcm_eventlog_t *log;
    pthread_t writer;
    bool writer_started;
    atomic_bool stop;          /* the tick thread is done: drain and finish */
    int stall_ms;              /* test hook: the writer waits this long before draining [ms] */
    int64_t written, written_bytes;
    int64_t last_ts;           /* [us] timestamp of the last event written (file order) */
    bool write_error;
    uint8_t *scratch;          /* writer's payload buffer (REC_RING_MAX_PAYLOAD) */
} fwh_record_t;

/* Create path, write the manifest (encoded hrc.lcmt_run_manifest) as its first event and
 * start the writer. ring_bytes: a power of two >= REC_RING_MIN_BYTES. 0, or -1 with *why. */
int fwh_record_open(fwh_record_t *r, const char *path, size_t ring_bytes, const uint8_t *manifest,
                    int manifest_len, int stall_ms, const char **why);
/* Tick thread: the record sequence number the next put will get. */
int64_t fwh_record_next_seq(fwh_record_t *r);
/* Tick thread: queue one event (utime: controller time it belongs to [us]). False: dropped
 * (counted, and recorded as a gap). */
bool fwh_record_put(fwh_record_t *r, fwh_rec_channel_t ch, int64_t utime, const void *data, int len);
/* Events dropped so far (any thread). */
int64_t fwh_record_dropped(fwh_record_t *r);
/* Stop the writer after it drained the ring, write the final RECORD_STATUS, close the file.
 * 0, or -1 if anything was dropped or could not be written (the record is incomplete). */
int fwh_record_close(fwh_record_t *r, fwh_record_stats_t *st);

#endif /* FWH_RECORD_H */
