/*
 * replay_check.h - reading an LCM log with integrity checks, and decoding the firmware's outputs
 * for the field-by-field comparison.
 *
 * The LCM log format has no checksum, so a damaged log is found by its structure and by the
 * checks the messages carry: every event must start right where the previous one ended (the
 * library silently skips bytes up to the next sync word), event numbers count up by one from the
 * first, timestamps do not jump (back > 1 s, forward > 1 h), channel names are printable, a known channel's payload must
 * decode as its type with exactly its encoded size (this checks the 8-byte fingerprint), and the
 * CRC-protected safety inputs (HUMAN_SKELETON, TASK_COMMAND) must pass their CRC. A flipped bit
 * in an unprotected number (a joint angle in PANDA_STATUS, a value in FW_TELEMETRY) decodes fine:
 * the replay then reports it as a divergence at that tick, with the event's file offset.
 */
#ifndef REPLAY_CHECK_H
#define REPLAY_CHECK_H

#include <lcm/eventlog.h>
#include <stddef.h>
#include <stdint.h>

typedef struct {
    lcm_eventlog_t *log;
    const char *path;  /* the log file, to explain an unreadable event */
    int64_t file_size; /* [bytes], -1 unknown */
    int64_t next_off;  /* where the next event must start [bytes] */
    int64_t next_num;  /* its event number (-1 before the first) */
    int64_t last_ts;   /* [us] timestamp of the previous event */
    int crc_check;
    int64_t jump;      /* event numbers skipped before the event just read (events cut out) */
} replay_reader_t;

void replay_reader_init(replay_reader_t *rd, lcm_eventlog_t *log, const char *path, int64_t file_size, int crc_check);
/* 1: *ev is the next good event (free it with lcm_eventlog_free_event), *off its file offset;
 * 0: clean end of file; -1: corrupt, why = "offset N: reason". */
int replay_reader_next(replay_reader_t *rd, lcm_eventlog_event_t **ev, int64_t *off, char *why, size_t why_len);

/* Decode a recorded (a) and a replayed (b) message (kind 0 PANDA_COMMAND, 1 FW_TELEMETRY) and
 * name the first differing field. Returns 1 with what filled on a difference, else 0. */
int replay_diff_bytes(int kind, const uint8_t *a, int a_len, const uint8_t *b, int b_len, int ignore_timing,
                      char *what, size_t what_len);

/* Encoded size of an hrc_lcmt_fw_telemetry [bytes] (fingerprint included). */
long replay_telemetry_size(void);

#endif
