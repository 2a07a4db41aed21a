/* replay_check.c - the checked log reader and the output decoder (see replay_check.h). */
#define _POSIX_C_SOURCE 200809L
#include "replay_check.h"

#include <inttypes.h>
#include <stdio.h>
#include <string.h>
#include <sys/types.h>

#include "drake_lcmt_panda_command.h"
#include "drake_lcmt_panda_status.h"
#include "hrc_counts.h"
#include "hrc_crc.h"
#include "hrc_lcmt_fw_telemetry.h"
#include "hrc_lcmt_human_skeleton.h"
#include "hrc_lcmt_input_verdict.h"
#include "hrc_lcmt_record_status.h"
#include "hrc_lcmt_run_manifest.h"
#include "hrc_lcmt_sim_truth.h"
#include "hrc_lcmt_task_command.h"
#include "replay_fields.h"

/* Receive timestamps of lcm-logger may step back a little (threads); a step back of more than a
 * second or forward of more than an hour is a damaged timestamp. */
#define TS_BACK_US 1000000
#define TS_JUMP_US 3600000000LL
#define EVENT_HEADER 28
#define REPLAY_SYNC 0xEDA1DA01u /* sync 4 + eventnum 8 + timestamp 8 + channel length 4 + data length 4 */

void replay_reader_init(replay_reader_t *rd, lcm_eventlog_t *log, const char *path, int64_t file_size, int crc_check)
{
    memset(rd, 0, sizeof *rd);
    rd->path = path;
    rd->log = log;
    rd->file_size = file_size;
    rd->next_num = -1;
    rd->crc_check = crc_check;
}

/* Decode as the type and re-measure: 1 if the payload is exactly one message of it. The
 * generated decoders check the fingerprint and every length against the buffer. */
#define TRY_TYPE(T, data, len)                                                                                         \
    do {                                                                                                               \
        T m_;                                                                                                          \
        if (T##_decode((data), 0, (len), &m_) < 0) {                                                                   \
            return 0;                                                                                                  \
        }                                                                                                              \
        const int size_ = T##_encoded_size(&m_);                                                                       \
        T##_decode_cleanup(&m_);                                                                                       \
        return size_ == (len);                                                                                         \
    } while (0)

static int payload_ok(const char *channel, const void *data, int len)
{
    if (strcmp(channel, "PANDA_STATUS") == 0) {
        /* the counts first: the generated decoder allocates from them (hrc_counts.h) */
        if (!hrc_counts_fit_panda_status(data, (size_t)len)) {
            return 0;
        }
        TRY_TYPE(drake_lcmt_panda_status, data, len);
    } else if (strcmp(channel, "PANDA_COMMAND") == 0) {
        if (!hrc_counts_fit_panda_command(data, (size_t)len)) {
            return 0;
        }
        TRY_TYPE(drake_lcmt_panda_command, data, len);
    } else if (strcmp(channel, "FW_TELEMETRY") == 0) {
        TRY_TYPE(hrc_lcmt_fw_telemetry, data, len);
    } else if (strcmp(channel, "HUMAN_SKELETON") == 0) {
        TRY_TYPE(hrc_lcmt_human_skeleton, data, len);
    } else if (strcmp(channel, "TASK_COMMAND") == 0) {
        TRY_TYPE(hrc_lcmt_task_command, data, len);
    } else if (strcmp(channel, "SIM_TRUTH") == 0) {
        TRY_TYPE(hrc_lcmt_sim_truth, data, len);
    } else if (strcmp(channel, "RUN_MANIFEST") == 0) {
        TRY_TYPE(hrc_lcmt_run_manifest, data, len);
    } else if (strcmp(channel, "FW_INPUT_VERDICT") == 0) {
        TRY_TYPE(hrc_lcmt_input_verdict, data, len);
    } else if (strcmp(channel, "RECORD_STATUS") == 0) {
        TRY_TYPE(hrc_lcmt_record_status, data, len);
    }
    return 1; /* a channel of someone else's: nothing to check */
}

static uint32_t be32(const uint8_t *b)
{
    return ((uint32_t)b[0] << 24) | ((uint32_t)b[1] << 16) | ((uint32_t)b[2] << 8) | (uint32_t)b[3];
}

/* The library read nothing at start (it also refuses an event whose successor has no valid
 * header): find out which header is bad, reading the file directly. */
static void explain_unreadable(const replay_reader_t *rd, int64_t start, char *why, size_t why_len)
{
    uint8_t h[EVENT_HEADER], next[4];
    FILE *f = fopen(rd->path, "rb");
    const int64_t left = rd->file_size - start;
    if (f == NULL || fseeko(f, (off_t)start, SEEK_SET) != 0 || left < EVENT_HEADER ||
        fread(h, 1, sizeof h, f) != sizeof h) {
        snprintf(why, why_len, "offset %" PRId64 ": truncated event header (%" PRId64 " bytes left)", start, left);
    } else if (be32(h) != REPLAY_SYNC) {
        snprintf(why, why_len, "offset %" PRId64 ": damaged event header (no sync word)", start);
    } else {
        const int64_t size = EVENT_HEADER + (int64_t)(int32_t)be32(h + 20) + (int64_t)(int32_t)be32(h + 24);
        if (size < EVENT_HEADER || size > left) {
            snprintf(why, why_len, "offset %" PRId64 ": truncated event (needs %" PRId64 " bytes, %" PRId64 " left)",
                     start, size, left);
        } else if (size < left && (fseeko(f, (off_t)(start + size), SEEK_SET) != 0 ||
                                   fread(next, 1, sizeof next, f) != sizeof next || be32(next) != REPLAY_SYNC)) {
            snprintf(why, why_len, "offset %" PRId64 ": damaged event header (no sync word)", start + size);
        } else {
            snprintf(why, why_len, "offset %" PRId64 ": unreadable event", start);
        }
    }
    if (f != NULL) {
        fclose(f);
    }
}

static int64_t be64(const uint8_t *b)
{
    return (int64_t)(((uint64_t)be32(b) << 32) | (uint64_t)be32(b + 4));
}

/* A forward jump of the event number is a cut (events missing) only if the numbering goes on
 * from the new number: the next event's number is one more, or this is the last event. A lone
 * changed number is damage. */
static int numbering_continues(const replay_reader_t *rd, int64_t next_off, int64_t num)
{
    uint8_t h[12];
    FILE *f = fopen(rd->path, "rb");
    int ok = (f != NULL);
    if (ok && fseeko(f, (off_t)next_off, SEEK_SET) == 0 && fread(h, 1, sizeof h, f) == sizeof h) {
        ok = (be32(h) == REPLAY_SYNC) && (be64(h + 4) == num + 1);
    } else if (ok) {
        ok = (rd->file_size >= 0 && next_off >= rd->file_size); /* the last event */
    }
    if (f != NULL) {
        fclose(f);
    }
    return ok;
}

static int printable(const char *s, int n)
{
    for (int i = 0; i < n; i++) {
        if (s[i] < 0x21 || s[i] > 0x7e) {
            return 0;
        }
    }
    return 1;
}

/* The event at the reading position, before liblcm reads it: a sync word, a channel length in
 * (0, 1000), a data length >= 0, the event inside the file and followed by the next sync word or
 * the end of the file. liblcm's reader does not free the data of an event whose successor header
 * is damaged (found by fuzz/harness/fuzz_replay_log.c: a leak per damaged event), and allocates
 * whatever length the header says, so only a well-formed event is handed to it. Reads through
 * the log's own stream and puts the position back. 1: well-formed (or the end of the file). */
static int event_well_formed(const replay_reader_t *rd, int64_t start)
{
    FILE *f = rd->log->f;
    const off_t pos = ftello(f);
    uint8_t h[EVENT_HEADER], next[4];
    const size_t got = fread(h, 1, sizeof h, f);
    int ok = 0;
    if (got == 0u && feof(f)) {
        ok = 1; /* the end of the file: liblcm says so itself */
    } else if (got == sizeof h && be32(h) == REPLAY_SYNC) {
        const int32_t cl = (int32_t)be32(h + 20), dl = (int32_t)be32(h + 24);
        const int64_t end = start + EVENT_HEADER + (int64_t)cl + (int64_t)dl;
        if (cl > 0 && cl < 1000 && dl >= 0 && (rd->file_size < 0 || end <= rd->file_size)) {
            ok = (rd->file_size >= 0 && end == rd->file_size) ||
                 (fseeko(f, (off_t)end, SEEK_SET) == 0 && fread(next, 1, sizeof next, f) == sizeof next &&
                  be32(next) == REPLAY_SYNC);
        }
    }
    clearerr(f);
    (void)fseeko(f, pos, SEEK_SET);
    return ok;
}

int replay_reader_next(replay_reader_t *rd, lcm_eventlog_event_t **ev, int64_t *off, char *why, size_t why_len)
{
    const int64_t start = rd->next_off;
    if (!event_well_formed(rd, start)) {
        explain_unreadable(rd, start, why, why_len);
        return -1;
    }
    lcm_eventlog_event_t *e = lcm_eventlog_read_next_event(rd->log);
    if (e == NULL) {
        if (rd->file_size >= 0 && start < rd->file_size) {
            explain_unreadable(rd, start, why, why_len);
            return -1;
        }
        return 0;
    }
    const int64_t end = (int64_t)ftello(rd->log->f);
    const int64_t at = end - (EVENT_HEADER + (int64_t)e->channellen + (int64_t)e->datalen);
    const char *bad = NULL;
    char buf[160];
    if (at != start) {
        snprintf(buf, sizeof buf, "%" PRId64 " bytes of garbage before the next sync word (at offset %" PRId64 ")",
                 at - start, at);
        bad = buf;
    } else if (e->eventnum < 0 || e->eventnum == INT64_MAX) {
        bad = "event number out of range";
    } else if (rd->next_num >= 0 && (e->eventnum < rd->next_num ||
                                      (e->eventnum > rd->next_num && !numbering_continues(rd, end, e->eventnum)))) {
        snprintf(buf, sizeof buf, "event number %" PRId64 ", expected %" PRId64, e->eventnum, rd->next_num);
        bad = buf;
    } else if (rd->next_num >= 0 && ((rd->last_ts >= INT64_MIN + TS_BACK_US && e->timestamp < rd->last_ts - TS_BACK_US) ||
                                      (rd->last_ts <= INT64_MAX - TS_JUMP_US && e->timestamp > rd->last_ts + TS_JUMP_US))) {
        snprintf(buf, sizeof buf, "timestamp %" PRId64 " us jumps from %" PRId64, e->timestamp, rd->last_ts);
        bad = buf;
    } else if (!printable(e->channel, e->channellen)) {
        bad = "channel name is not printable";
    } else if (!payload_ok(e->channel, e->data, e->datalen)) {
        snprintf(buf, sizeof buf, "%s payload (%d bytes) does not decode as its type", e->channel, e->datalen);
        bad = buf;
    } else if (rd->crc_check && (strcmp(e->channel, "HUMAN_SKELETON") == 0 || strcmp(e->channel, "TASK_COMMAND") == 0) &&
               hrc_crc_check(e->data, (size_t)e->datalen) != HRC_CRC_OK) {
        snprintf(buf, sizeof buf, "%s CRC-32 mismatch (use --no-crc-check if the run recorded bad frames on purpose)",
                 e->channel);
        bad = buf;
    }
    if (bad != NULL) {
        snprintf(why, why_len, "offset %" PRId64 ": event #%" PRId64 " %.40s: %s", start, e->eventnum,
                 printable(e->channel, e->channellen) ? e->channel : "?", bad);
        lcm_eventlog_free_event(e);
        return -1;
    }
    /* a forward jump of the event number: whole events are missing (cut out of the file);
     * the caller reports the log as incomplete */
    rd->jump = (rd->next_num >= 0) ? e->eventnum - rd->next_num : 0;
    rd->next_off = end;
    rd->next_num = e->eventnum + 1;
    rd->last_ts = e->timestamp;
    *ev = e;
    *off = start;
    return 1;
}

int replay_diff_bytes(int kind, const uint8_t *a, int a_len, const uint8_t *b, int b_len, int ignore_timing,
                      char *what, size_t what_len)
{
    int diff = 0;
    if (kind == 0) {
        drake_lcmt_panda_command ma, mb;
        const int oka = drake_lcmt_panda_command_decode(a, 0, a_len, &ma) >= 0;
        const int okb = drake_lcmt_panda_command_decode(b, 0, b_len, &mb) >= 0;
        if (oka && okb) {
            diff = rf_first_diff(&RF_COMMAND, &ma, &mb, 0, what, what_len);
        } else {
            snprintf(what, what_len, "(undecodable message)");
            diff = 1;
        }
        if (oka) {
            drake_lcmt_panda_command_decode_cleanup(&ma);
        }
        if (okb) {
            drake_lcmt_panda_command_decode_cleanup(&mb);
        }
    } else {
        hrc_lcmt_fw_telemetry ta, tb;
        if (hrc_lcmt_fw_telemetry_decode(a, 0, a_len, &ta) < 0 || hrc_lcmt_fw_telemetry_decode(b, 0, b_len, &tb) < 0) {
            snprintf(what, what_len, "(undecodable message)");
            return 1;
        }
        diff = rf_first_diff(&RF_TELEMETRY, &ta, &tb, ignore_timing, what, what_len);
    }
    if (!diff && !ignore_timing && (a_len != b_len || memcmp(a, b, (size_t)a_len) != 0)) {
        snprintf(what, what_len, "(bytes differ, decoded fields equal)");
        diff = 1;
    }
    return diff;
}

long replay_telemetry_size(void)
{
    hrc_lcmt_fw_telemetry m;
    memset(&m, 0, sizeof m);
    return (long)hrc_lcmt_fw_telemetry_encoded_size(&m);
}
