/* rec_ring.c - bounded SPSC byte ring of the flight recorder (see rec_ring.h). */
#include "rec_ring.h"

#include <string.h>

/* In-ring layout of a record: this header, then len payload bytes, padded to 8 bytes. */
typedef struct {
    uint16_t kind;
    uint16_t pad;
    uint32_t len;
    int64_t seq;
    int64_t utime;
    int64_t wall_us;
} hdr_t;

/* Payload of a gap marker. */
typedef struct {
    int64_t n, first_seq, last_seq, first_utime, last_utime;
} gap_t;

static uint64_t rec_size(uint32_t len)
{
    return ((uint64_t)sizeof(hdr_t) + (uint64_t)len + 7u) & ~(uint64_t)7u;
}

int rec_ring_init(rec_ring_t *r, uint8_t *buf, size_t capacity)
{
    if (r == NULL || buf == NULL || capacity < REC_RING_MIN_BYTES || (capacity & (capacity - 1u)) != 0u) {
        return -1;
    }
    memset(r, 0, sizeof *r);
    r->buf = buf;
    r->capacity = (uint64_t)capacity;
    atomic_init(&r->head, 0u);
    atomic_init(&r->tail, 0u);
    atomic_init(&r->offered, 0);
    atomic_init(&r->queued, 0);
    atomic_init(&r->dropped, 0);
    atomic_init(&r->high_water, 0u);
    return 0;
}

/* Copy n bytes to/from ring position pos (modulo capacity), in at most two pieces. */
static void ring_write(rec_ring_t *r, uint64_t pos, const void *src, uint64_t n)
{
    const uint64_t at = pos & (r->capacity - 1u);
    const uint64_t first = (n < r->capacity - at) ? n : (r->capacity - at);
    memcpy(r->buf + at, src, (size_t)first);
    if (n > first) {
        memcpy(r->buf, (const uint8_t *)src + first, (size_t)(n - first));
    }
}

static void ring_read(const rec_ring_t *r, uint64_t pos, void *dst, uint64_t n)
{
    const uint64_t at = pos & (r->capacity - 1u);
    const uint64_t first = (n < r->capacity - at) ? n : (r->capacity - at);
    memcpy(dst, r->buf + at, (size_t)first);
    if (n > first) {
        memcpy((uint8_t *)dst + first, r->buf, (size_t)(n - first));
    }
}

/* Write one record at *pos and advance it (the caller has checked the space). */
static void put(rec_ring_t *r, uint64_t *pos, const hdr_t *h, const void *data)
{
    ring_write(r, *pos, h, sizeof *h);
    if (h->len > 0u) {
        ring_write(r, *pos + sizeof *h, data, h->len);
    }
    *pos += rec_size(h->len);
}

bool rec_ring_push(rec_ring_t *r, uint16_t kind, int64_t utime, int64_t wall_us, const void *data, uint32_t len)
{
    const int64_t seq = atomic_fetch_add_explicit(&r->offered, 1, memory_order_relaxed);
    const uint64_t head = atomic_load_explicit(&r->head, memory_order_relaxed); /* ours */
    const uint64_t tail = atomic_load_explicit(&r->tail, memory_order_acquire);
    const uint64_t used = head - tail;
    const uint64_t need = rec_size(len) + ((r->gap_n > 0) ? rec_size((uint32_t)sizeof(gap_t)) : 0u);
    if (len > REC_RING_MAX_PAYLOAD || kind == REC_RING_KIND_GAP || used + need > r->capacity) {
        /* a counted drop: extend the open gap */
        if (r->gap_n == 0) {
            r->gap_first_seq = seq;
            r->gap_first_utime = utime;
        }
        r->gap_n++;
        r->gap_last_seq = seq;
        r->gap_last_utime = utime;
        atomic_fetch_add_explicit(&r->dropped, 1, memory_order_relaxed);
        return false;
    }
    uint64_t pos = head;
    if (r->gap_n > 0) {
        const gap_t g = {r->gap_n, r->gap_first_seq, r->gap_last_seq, r->gap_first_utime, r->gap_last_utime};
        const hdr_t gh = {REC_RING_KIND_GAP, 0u, (uint32_t)sizeof g, r->gap_first_seq, r->gap_first_utime, wall_us};
        put(r, &pos, &gh, &g);
        r->gap_n = 0;
    }
    const hdr_t h = {kind, 0u, len, seq, utime, wall_us};
    put(r, &pos, &h, data);
    atomic_store_explicit(&r->head, pos, memory_order_release); /* publish both records */
    atomic_fetch_add_explicit(&r->queued, 1, memory_order_relaxed);
    const uint64_t fill = pos - tail;
    if (fill > atomic_load_explicit(&r->high_water, memory_order_relaxed)) {
        atomic_store_explicit(&r->high_water, fill, memory_order_relaxed);
    }
    return true;
}

int rec_ring_pop(rec_ring_t *r, rec_ring_rec_t *rec, uint8_t *out, size_t out_cap)
{
    const uint64_t tail = atomic_load_explicit(&r->tail, memory_order_relaxed); /* ours */
    const uint64_t head = atomic_load_explicit(&r->head, memory_order_acquire);
    if (head == tail) {
        return 0;
    }
    hdr_t h;
    ring_read(r, tail, &h, sizeof h);
    memset(rec, 0, sizeof *rec);
    rec->kind = h.kind;
    rec->seq = h.seq;
    rec->utime = h.utime;
    rec->wall_us = h.wall_us;
    rec->len = h.len;
    int rc = 1;
    if (h.kind == REC_RING_KIND_GAP) {
        gap_t g;
        ring_read(r, tail + sizeof h, &g, sizeof g);
        rec->gap_events = g.n;
        rec->gap_first_seq = g.first_seq;
        rec->gap_last_seq = g.last_seq;
        rec->gap_first_utime = g.first_utime;
        rec->gap_last_utime = g.last_utime;
        rec->len = 0u;
    } else if ((size_t)h.len > out_cap) {
        rc = -1;
    } else if (h.len > 0u) {
        ring_read(r, tail + sizeof h, out, h.len);
    }
    atomic_store_explicit(&r->tail, tail + rec_size(h.len), memory_order_release);
    return rc;
}

uint64_t rec_ring_used(rec_ring_t *r)
{
    const uint64_t tail = atomic_load_explicit(&r->tail, memory_order_acquire);
    const uint64_t head = atomic_load_explicit(&r->head, memory_order_acquire);
    return head - tail;
}
