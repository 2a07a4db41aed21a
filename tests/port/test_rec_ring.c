/* tests/port/test_rec_ring.c - the flight recorder's SPSC ring: order, wrap-around, counted drops
 * with a gap marker at the gap's position, refusals, and a producer/consumer thread pair that
 * loses nothing it did not count. */
#include <pthread.h>
#include <stdint.h>
#include <string.h>

#include "rec_ring.h"
#include "test_support.h"

static uint8_t storage[1u << 12];

static void payload(uint8_t *p, uint32_t len, int64_t seq)
{
    for (uint32_t i = 0; i < len; i++) {
        p[i] = (uint8_t)(seq * 31 + (int64_t)i);
    }
}

static void test_that_records_come_out_in_push_order_with_their_bytes_across_many_wraps(void **state)
{
    (void)state;
    rec_ring_t r;
    assert_int_equal(rec_ring_init(&r, storage, sizeof storage), 0);
    uint8_t in[300], out[300];
    for (int64_t seq = 0; seq < 5000; seq++) {
        const uint32_t len = (uint32_t)(seq * 7 % 300); /* odd sizes: every wrap position */
        payload(in, len, seq);
        assert_true(rec_ring_push(&r, (uint16_t)(seq % 6), 1000 * seq, seq, in, len));
        rec_ring_rec_t rec;
        assert_int_equal(rec_ring_pop(&r, &rec, out, sizeof out), 1);
        assert_int_equal(rec.seq, seq);
        assert_int_equal(rec.kind, seq % 6);
        assert_int_equal(rec.utime, 1000 * seq);
        assert_int_equal(rec.len, len);
        assert_memory_equal(out, in, len);
    }
    assert_int_equal(atomic_load(&r.dropped), 0);
    assert_int_equal(rec_ring_used(&r), 0);
}

static void test_that_a_full_ring_drops_counts_and_marks_the_gap_before_the_next_record(void **state)
{
    (void)state;
    rec_ring_t r;
    assert_int_equal(rec_ring_init(&r, storage, 1024u), 0);
    uint8_t in[200] = {0}, out[256];
    int64_t seq = 0, queued = 0;
    while (rec_ring_push(&r, 1u, 10 * seq, 0, in, sizeof in)) { /* fill it */
        seq++;
        queued++;
    }
    const int64_t first_dropped = seq++;
    assert_false(rec_ring_push(&r, 1u, 10 * seq, 0, in, sizeof in)); /* two more drops */
    seq++;
    assert_false(rec_ring_push(&r, 1u, 10 * seq, 0, in, sizeof in));
    const int64_t last_dropped = seq++;
    assert_int_equal(atomic_load(&r.dropped), 3);
    rec_ring_rec_t rec;
    for (int64_t i = 0; i < queued; i++) { /* the writer catches up */
        assert_int_equal(rec_ring_pop(&r, &rec, out, sizeof out), 1);
        assert_int_equal(rec.seq, i);
    }
    assert_true(rec_ring_push(&r, 2u, 10 * seq, 0, in, 8u));
    assert_int_equal(rec_ring_pop(&r, &rec, out, sizeof out), 1);
    assert_int_equal(rec.kind, REC_RING_KIND_GAP); /* the gap comes first, where it happened */
    assert_int_equal(rec.gap_events, 3);
    assert_int_equal(rec.gap_first_seq, first_dropped);
    assert_int_equal(rec.gap_last_seq, last_dropped);
    assert_int_equal(rec.gap_first_utime, 10 * first_dropped);
    assert_int_equal(rec.gap_last_utime, 10 * last_dropped);
    assert_int_equal(rec_ring_pop(&r, &rec, out, sizeof out), 1);
    assert_int_equal(rec.kind, 2u);
    assert_int_equal(rec.seq, last_dropped + 1); /* sequence numbers count the drops too */
    assert_int_equal(rec_ring_pop(&r, &rec, out, sizeof out), 0);
}

static void test_that_bad_sizes_and_the_reserved_kind_are_refused(void **state)
{
    (void)state;
    rec_ring_t r;
    assert_int_equal(rec_ring_init(&r, storage, 1000u), -1); /* not a power of two */
    assert_int_equal(rec_ring_init(&r, storage, 128u), -1);  /* too small */
    assert_int_equal(rec_ring_init(&r, NULL, 1024u), -1);
    assert_int_equal(rec_ring_init(&r, storage, sizeof storage), 0);
    uint8_t in[8] = {0}, out[4];
    assert_false(rec_ring_push(&r, REC_RING_KIND_GAP, 0, 0, in, 8u)); /* kind reserved for markers */
    assert_false(rec_ring_push(&r, 1u, 0, 0, in, REC_RING_MAX_PAYLOAD + 1u)); /* larger than any message */
    assert_int_equal(atomic_load(&r.dropped), 2);
    assert_true(rec_ring_push(&r, 1u, 0, 0, in, 8u));
    rec_ring_rec_t rec;
    assert_int_equal(rec_ring_pop(&r, &rec, out, sizeof out), 1); /* the gap marker */
    assert_int_equal(rec_ring_pop(&r, &rec, out, sizeof out), -1); /* payload larger than out: consumed */
    assert_int_equal(rec_ring_pop(&r, &rec, out, sizeof out), 0);
}

/* Two threads: a producer pushing 200,000 records as fast as it can into a small ring, a consumer
 * that checks every record's bytes. Every sequence number is either received or inside a gap. */
typedef struct {
    rec_ring_t r;
    atomic_bool done;
    int64_t received, gap_events, bad;
} pair_t;

#define N_PAIR 200000

static void *consumer(void *arg)
{
    pair_t *p = arg;
    uint8_t out[64], want[64];
    int64_t next = 0;
    for (;;) {
        const bool done = atomic_load(&p->done);
        rec_ring_rec_t rec;
        const int rc = rec_ring_pop(&p->r, &rec, out, sizeof out);
        if (rc == 1 && rec.kind == REC_RING_KIND_GAP) {
            p->bad += (rec.gap_first_seq != next);
            p->gap_events += rec.gap_events;
            next = rec.gap_last_seq + 1;
        } else if (rc == 1) {
            payload(want, rec.len, rec.seq);
            p->bad += (rec.seq != next) || (memcmp(out, want, rec.len) != 0);
            next = rec.seq + 1;
            p->received++;
        } else if (done) {
            break;
        }
    }
    return NULL;
}

static void test_that_a_producer_and_a_consumer_thread_lose_nothing_they_did_not_count(void **state)
{
    (void)state;
    static pair_t p;
    memset(&p, 0, sizeof p);
    static uint8_t small[1u << 10];
    assert_int_equal(rec_ring_init(&p.r, small, sizeof small), 0);
    atomic_init(&p.done, false);
    pthread_t th;
    assert_int_equal(pthread_create(&th, NULL, consumer, &p), 0);
    uint8_t in[64];
    for (int64_t seq = 0; seq < N_PAIR; seq++) {
        const uint32_t len = (uint32_t)(seq % 64);
        payload(in, len, seq);
        (void)rec_ring_push(&p.r, 1u, seq, 0, in, len);
    }
    /* one last record after the consumer drained, so a trailing gap gets its marker */
    while (rec_ring_used(&p.r) > 0u) {
    }
    payload(in, 0u, N_PAIR);
    assert_true(rec_ring_push(&p.r, 1u, N_PAIR, 0, in, 0u));
    atomic_store(&p.done, true);
    pthread_join(th, NULL);
    assert_int_equal(p.bad, 0);
    assert_int_equal(p.received + p.gap_events, N_PAIR + 1);
    assert_int_equal(p.gap_events, atomic_load(&p.r.dropped));
    assert_int_equal(p.received, atomic_load(&p.r.queued));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_that_records_come_out_in_push_order_with_their_bytes_across_many_wraps),
        cmocka_unit_test(test_that_a_full_ring_drops_counts_and_marks_the_gap_before_the_next_record),
        cmocka_unit_test(test_that_bad_sizes_and_the_reserved_kind_are_refused),
        cmocka_unit_test(test_that_a_producer_and_a_consumer_thread_lose_nothing_they_did_not_count),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
