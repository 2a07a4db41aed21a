/*
 * rec_ring.h - the flight recorder's ring: a bounded, preallocated single-producer /
 * single-consumer byte ring of variable-length records (docs/DESIGN.md §13, the record).
 *
 * The tick thread (producer) only copies a record in: rec_ring_push never blocks, never
 * allocates and never waits for the consumer. When the record does not fit, the push is a
 * counted drop (the producer keeps the gap's first/last sequence number and utime, and the
 * next successful push is preceded by a gap marker in the ring, so the consumer writes the
 * gap's account at the very position of the gap). The writer thread (consumer) pops records
 * in push order.
 *
 * Memory: the caller owns the rec_ring_t and its storage (capacity bytes, a power of two).
 * Synchronisation: C11 atomics on the two positions (release on publish, acquire on read);
 * each position has exactly one writer, so no lock and no compare-exchange is needed.
 */
#ifndef REC_RING_H
#define REC_RING_H

#include <stdatomic.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#define REC_RING_MIN_BYTES 256u              /* smallest accepted capacity [bytes] */
#define REC_RING_MAX_PAYLOAD 65536u          /* largest record payload [bytes] */
#define REC_RING_KIND_GAP 0xFFFFu            /* kind of the gap marker the ring inserts */

/* One record as the consumer sees it. */
typedef struct {
    uint16_t kind;       /* caller's record kind (e.g. a channel index); REC_RING_KIND_GAP: gap */
    int64_t seq;         /* producer sequence number (0, 1, 2, ... over every push, drops included) */
    int64_t utime;       /* caller's time stamp of the record [us] */
    int64_t wall_us;     /* host wall clock at push [us] (the LCM event timestamp) */
    uint32_t len;        /* payload bytes */
    /* REC_RING_KIND_GAP only: the dropped records (count, first/last seq and utime). */
    int64_t gap_events, gap_first_seq, gap_last_seq, gap_first_utime, gap_last_utime;
} rec_ring_rec_t;

typedef struct {
    uint8_t *buf;                 /* storage, capacity bytes (caller-owned) */
    uint64_t capacity;            /* [bytes], power of two */
    _Atomic uint64_t head;        /* bytes ever written (producer-owned) */
    _Atomic uint64_t tail;        /* bytes ever consumed (consumer-owned) */
    /* producer-side counters (read by the consumer for its status messages) */
    _Atomic int64_t offered;      /* records offered (= next seq) */
    _Atomic int64_t queued;       /* records queued */
    _Atomic int64_t dropped;      /* records dropped for lack of space */
    _Atomic uint64_t high_water;  /* highest fill seen [bytes] */
    /* the open gap (producer-only) */
    int64_t gap_n, gap_first_seq, gap_last_seq, gap_first_utime, gap_last_utime;
} rec_ring_t;

/* 0, or -1 if capacity is not a power of two >= REC_RING_MIN_BYTES or buf is NULL. */
int rec_ring_init(rec_ring_t *r, uint8_t *buf, size_t capacity);
/* Producer: queue one record. Returns true if queued, false if dropped (counted, and the
 * consumer will see a gap marker before the next queued record). Never blocks. */
bool rec_ring_push(rec_ring_t *r, uint16_t kind, int64_t utime, int64_t wall_us, const void *data, uint32_t len);
/* Consumer: the next record into *rec and its payload into out (out_cap bytes). Returns 1,
 * 0 if the ring is empty, -1 if the payload does not fit out (the record is consumed). */
int rec_ring_pop(rec_ring_t *r, rec_ring_rec_t *rec, uint8_t *out, size_t out_cap);
/* Producer or consumer: bytes in use now. */
uint64_t rec_ring_used(rec_ring_t *r);

#endif /* REC_RING_H */
