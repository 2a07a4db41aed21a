/*
 * fuzz_replay_log.c - replay's checked LCM log reader (tools/replay/replay_check.c:
 * replay_reader_next) over an arbitrary file (the input, in an in-memory file).
 *
 * Invariants: no crash, no hang (every call consumes an event or ends); the events returned
 * are contiguous (each starts where the previous ended, the first at 0), their numbers count up,
 * a known channel's payload is exactly one message of its type and a protected one passes its
 * CRC; the reader ends with 0 (clean end, only once the whole file was read) or -1 with a reason
 * that names the offset.
 */
#define _GNU_SOURCE
#include <stdio.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

#include "fuzz_check.h"
#include "hrc_crc.h"
#include "replay_check.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size > 1048576u) {
        return 0;
    }
    const int fd = memfd_create("fuzz_replay", 0);
    if (fd < 0) {
        return 0;
    }
    if (write(fd, data, size) != (ssize_t)size) {
        close(fd);
        return 0;
    }
    char path[64];
    snprintf(path, sizeof path, "/proc/self/fd/%d", fd);
    lcm_eventlog_t *log = lcm_eventlog_create(path, "r");
    FUZZ_REQUIRE(log != NULL, "cannot open the in-memory log");
    replay_reader_t rd;
    replay_reader_init(&rd, log, path, (int64_t)size, 1);
    int64_t expect_off = 0, prev_num = 0;
    int rc = 1;
    for (size_t n = 0; rc == 1; n++) {
        FUZZ_REQUIRE(n <= size / 28u + 1u, "more events than the file can hold");
        lcm_eventlog_event_t *ev = NULL;
        int64_t off = -1;
        char why[256] = "";
        rc = replay_reader_next(&rd, &ev, &off, why, sizeof why);
        if (rc == 1) {
            FUZZ_REQUIRE(ev != NULL, "event without data");
            FUZZ_REQUIRE(off == expect_off, "event at %lld, expected %lld", (long long)off, (long long)expect_off);
            FUZZ_REQUIRE(n == 0 || ev->eventnum > prev_num, "event number %lld after %lld", (long long)ev->eventnum,
                         (long long)prev_num);
            if (strcmp(ev->channel, "HUMAN_SKELETON") == 0 || strcmp(ev->channel, "TASK_COMMAND") == 0) {
                FUZZ_REQUIRE(hrc_crc_check(ev->data, (size_t)ev->datalen) == HRC_CRC_OK, "protected event, bad CRC");
            }
            expect_off = off + 28 + ev->channellen + ev->datalen;
            FUZZ_REQUIRE(expect_off <= (int64_t)size, "event past the end of the file");
            prev_num = ev->eventnum;
            lcm_eventlog_free_event(ev);
        } else if (rc == 0) {
            FUZZ_REQUIRE(expect_off == (int64_t)size, "clean end at %lld of %zu bytes", (long long)expect_off, size);
        } else {
            FUZZ_REQUIRE(rc == -1, "rc %d", rc);
            FUZZ_REQUIRE(strncmp(why, "offset ", 7) == 0, "reason without an offset: %.100s", why);
        }
    }
    lcm_eventlog_destroy(log);
    close(fd);
    return 0;
}
