/* fwh_record.c - ring + writer thread of fw_host's flight record (see fwh_record.h). */
#define _POSIX_C_SOURCE 200809L
#include "fwh_record.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "hrc_channels.h"
#include "hrc_lcmt_record_status.h"

static const char *const CHANNEL_NAMES[FWH_REC_CHANNEL_COUNT] = {
    [FWH_REC_PANDA_STATUS] = HRC_CHANNEL_PANDA_STATUS,     [FWH_REC_HUMAN_SKELETON] = HRC_CHANNEL_HUMAN_SKELETON,
    [FWH_REC_TASK_COMMAND] = HRC_CHANNEL_TASK_COMMAND,     [FWH_REC_INPUT_VERDICT] = HRC_CHANNEL_FW_INPUT_VERDICT,
    [FWH_REC_PANDA_COMMAND] = HRC_CHANNEL_PANDA_COMMAND,   [FWH_REC_FW_TELEMETRY] = HRC_CHANNEL_FW_TELEMETRY,
};

const char *fwh_rec_channel_name(fwh_rec_channel_t c)
{
    return ((unsigned)c < FWH_REC_CHANNEL_COUNT) ? CHANNEL_NAMES[c] : "?";
}

static int64_t wall_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    return (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
}

static void sleep_ms(int ms)
{
    const struct timespec ts = {ms / 1000, (long)(ms % 1000) * 1000000L};
    nanosleep(&ts, NULL);
}

/* Writer thread: one event into the file. Event timestamps never step back in file order: a
 * status the writer adds while it catches up carries the time of the last event written, not
 * its own later time (the events after it were pushed before it was written). */
static void write_event(fwh_record_t *r, const char *channel, int64_t timestamp, const void *data, int32_t len)
{
    lcm_eventlog_event_t e;
    memset(&e, 0, sizeof e);
    e.timestamp = (timestamp > r->last_ts) ? timestamp : r->last_ts;
    r->last_ts = e.timestamp;
    e.channellen = (int32_t)strlen(channel);
    e.datalen = len;
    e.channel = (char *)(uintptr_t)channel;
    e.data = (void *)(uintptr_t)data;
    if (lcm_eventlog_write_event(r->log, &e) != 0) {
        r->write_error = true;
        return;
    }
    r->written++;
    r->written_bytes += len;
}

/* Writer thread: an hrc.lcmt_record_status; gap may be NULL. */
static void write_status(fwh_record_t *r, int8_t why, const rec_ring_rec_t *gap)
{
    hrc_lcmt_record_status m;
    memset(&m, 0, sizeof m);
    m.utime = wall_us();
    m.why = why;
    m.offered_events = atomic_load(&r->ring.offered);
    m.queued_events = atomic_load(&r->ring.queued);
    m.dropped_events = atomic_load(&r->ring.dropped);
    m.written_events = r->written;
    if (gap != NULL) {
        m.gap_events = gap->gap_events;
        m.gap_first_seq = gap->gap_first_seq;
        m.gap_last_seq = gap->gap_last_seq;
        m.gap_first_utime = gap->gap_first_utime;
        m.gap_last_utime = gap->gap_last_utime;
    }
    m.ring_bytes = (int64_t)r->ring.capacity;
    m.ring_high_water = (int64_t)atomic_load(&r->ring.high_water);
    m.written_bytes = r->written_bytes;
    m.write_error = r->write_error ? 1 : 0;
    uint8_t buf[256];
    const int n = hrc_lcmt_record_status_encode(buf, 0, (int)sizeof buf, &m);
    if (n > 0) {
        write_event(r, HRC_CHANNEL_RECORD_STATUS, r->last_ts, buf, n);
    } else {
        r->write_error = true;
    }
}

/* Writer thread: drain everything queued now. Returns the number of records handled. */
static int drain(fwh_record_t *r)
{
    int n = 0;
    for (;;) {
        rec_ring_rec_t rec;
        const int rc = rec_ring_pop(&r->ring, &rec, r->scratch, REC_RING_MAX_PAYLOAD);
        if (rc == 0) {
            return n;
        }
        n++;
        if (rc < 0) {
            r->write_error = true; /* cannot happen: push refuses larger payloads */
        } else if (rec.kind == REC_RING_KIND_GAP) {
            write_status(r, HRC_LCMT_RECORD_STATUS_WHY_GAP, &rec);
        } else {
            write_event(r, fwh_rec_channel_name((fwh_rec_channel_t)rec.kind), rec.wall_us, r->scratch,
                        (int32_t)rec.len);
        }
    }
}

static void *writer_main(void *arg)
{
    fwh_record_t *r = arg;
    if (r->stall_ms > 0) {
        sleep_ms(r->stall_ms); /* test hook: a writer that falls behind (slow disk, starved) */
    }
    int64_t next_status = wall_us() + 1000000;
    for (;;) {
        const bool stopping = atomic_load_explicit(&r->stop, memory_order_acquire);
        const int n = drain(r);
        const int64_t now = wall_us();
        if (now >= next_status) {
            write_status(r, HRC_LCMT_RECORD_STATUS_WHY_PERIODIC, NULL);
            if (fflush(r->log->f) != 0) {
                r->write_error = true;
            }
            next_status = now + 1000000;
        }
        if (stopping && n == 0) {
            break; /* the producer is done and everything it queued is written */
        }
        if (n == 0) {
            sleep_ms(1);
        }
    }
    /* Drops at the very end have no later record to carry their gap marker. */
    const rec_ring_t *g = &r->ring;
    if (g->gap_n > 0) {
        rec_ring_rec_t rec;
        memset(&rec, 0, sizeof rec);
        rec.gap_events = g->gap_n;
        rec.gap_first_seq = g->gap_first_seq;
        rec.gap_last_seq = g->gap_last_seq;
        rec.gap_first_utime = g->gap_first_utime;
        rec.gap_last_utime = g->gap_last_utime;
        write_status(r, HRC_LCMT_RECORD_STATUS_WHY_GAP, &rec);
    }
    write_status(r, HRC_LCMT_RECORD_STATUS_WHY_FINAL, NULL);
    return NULL;
}

int fwh_record_open(fwh_record_t *r, const char *path, size_t ring_bytes, const uint8_t *manifest,
                    int manifest_len, int stall_ms, const char **why)
{
    memset(r, 0, sizeof *r);
    atomic_init(&r->stop, false);
    r->stall_ms = stall_ms;
    r->storage = malloc(ring_bytes);
    r->scratch = malloc(REC_RING_MAX_PAYLOAD);
    if (r->storage == NULL || r->scratch == NULL) {
        *why = "out of memory for the record ring";
        return -1;
    }
    memset(r->storage, 0, ring_bytes); /* touch every page now, not in the tick */
    if (rec_ring_init(&r->ring, r->storage, ring_bytes) != 0) {
        *why = "record ring size must be a power of two of at least 256 bytes";
        return -1;
    }
    r->log = lcm_eventlog_create(path, "w");
    if (r->log == NULL) {
        *why = "cannot create the record file";
        return -1;
    }
    write_event(r, HRC_CHANNEL_RUN_MANIFEST, wall_us(), manifest, manifest_len);
    if (r->write_error) {
        *why = "cannot write the record file";
        return -1;
    }
    if (pthread_create(&r->writer, NULL, writer_main, r) != 0) {
        *why = "cannot start the record writer thread";
        return -1;
    }
    r->writer_started = true;
    return 0;
}

int64_t fwh_record_next_seq(fwh_record_t *r)
{
    return atomic_load_explicit(&r->ring.offered, memory_order_relaxed);
}

bool fwh_record_put(fwh_record_t *r, fwh_rec_channel_t ch, int64_t utime, const void *data, int len)
{
    return (len >= 0) && rec_ring_push(&r->ring, (uint16_t)ch, utime, wall_us(), data, (uint32_t)len);
}

int64_t fwh_record_dropped(fwh_record_t *r)
{
    return atomic_load_explicit(&r->ring.dropped, memory_order_relaxed);
}

int fwh_record_close(fwh_record_t *r, fwh_record_stats_t *st)
{
    if (r->writer_started) {
        atomic_store_explicit(&r->stop, true, memory_order_release);
        pthread_join(r->writer, NULL);
        r->writer_started = false;
    }
    if (r->log != NULL) {
        lcm_eventlog_destroy(r->log); /* flushes and closes */
        r->log = NULL;
    }
    fwh_record_stats_t s;
    memset(&s, 0, sizeof s);
    s.offered = atomic_load(&r->ring.offered);
    s.queued = atomic_load(&r->ring.queued);
    s.dropped = atomic_load(&r->ring.dropped);
    s.written = r->written;
    s.written_bytes = r->written_bytes;
    s.ring_high_water = atomic_load(&r->ring.high_water);
    s.write_error = r->write_error;
    if (st != NULL) {
        *st = s;
    }
    free(r->storage);
    free(r->scratch);
    r->storage = NULL;
    r->scratch = NULL;
    return (s.dropped == 0 && !s.write_error) ? 0 : -1;
}
