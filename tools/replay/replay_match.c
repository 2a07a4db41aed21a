/* replay_match.c - queue of replayed ticks and output comparison (see replay_match.h). */
#define _POSIX_C_SOURCE 200809L
#include "replay_match.h"

#include <inttypes.h>
#include <stdio.h>
#include <string.h>

#include "hrc_lcmt_fw_telemetry.h"
#include "replay_check.h"

void replay_match_init(replay_match_t *m, int compare, int ignore_timing)
{
    memset(m, 0, sizeof *m);
    m->compare = compare;
    m->ignore_timing = ignore_timing;
}

replay_tick_t *replay_match_push(replay_match_t *m, int64_t input_off, const char *input_ch)
{
    if (m->len == REPLAY_QCAP) {
        m->head = (m->head + 1u) % REPLAY_QCAP; /* the run never answered that one in the log */
        m->len--;
        m->unanswered++;
    }
    replay_tick_t *t = &m->q[(m->head + m->len) % REPLAY_QCAP];
    m->len++;
    t->input_off = input_off;
    t->input_ch = input_ch;
    t->cmd_done = 0;
    t->tel_done = 0;
    m->replayed++;
    return t;
}

replay_tick_t *replay_match_pending(replay_match_t *m, int kind)
{
    for (unsigned i = 0; i < m->len; i++) {
        replay_tick_t *t = &m->q[(m->head + i) % REPLAY_QCAP];
        if (!(kind == 0 ? t->cmd_done : t->tel_done)) {
            return t;
        }
    }
    return NULL;
}

static void pop_done(replay_match_t *m)
{
    while (m->len > 0 && m->q[m->head].cmd_done && m->q[m->head].tel_done) {
        m->head = (m->head + 1u) % REPLAY_QCAP;
        m->len--;
        m->identical += m->diverged ? 0 : 1;
    }
}

void replay_match_diverge(replay_match_t *m, const char *what)
{
    if (!m->diverged) {
        snprintf(m->first_diff, sizeof m->first_diff, "%s", what);
        m->diverged = 1;
    }
}

static void note_divergence(replay_match_t *m, const replay_tick_t *t, const char *channel, const char *what, int64_t off)
{
    hrc_lcmt_fw_telemetry tel;
    long long tick = -1, utime = -1;
    if (hrc_lcmt_fw_telemetry_decode(t->out.telemetry, 0, t->out.telemetry_len, &tel) >= 0) {
        tick = (long long)tel.tick;
        utime = (long long)tel.utime;
    }
    char input[64] = "no status (fw_host's own tick)";
    if (t->input_off >= 0) {
        snprintf(input, sizeof input, "input %s at offset %" PRId64, t->input_ch, t->input_off);
    }
    char buf[1024];
    snprintf(buf, sizeof buf, "tick %lld (utime %lld): %s.%s (recorded event at offset %" PRId64 "; %s)", tick, utime,
             channel, what, off, input);
    replay_match_diverge(m, buf);
}

void replay_match_output(replay_match_t *m, replay_tick_t *t, int kind, const lcm_eventlog_event_t *ev, int64_t off)
{
    if (kind == 0) {
        t->cmd_done = 1;
    } else {
        t->tel_done = 1;
    }
    if (!m->diverged && m->compare) {
        char what[400];
        const uint8_t *rec = ev->data;
        const uint8_t *rep = (kind == 0) ? t->out.command : t->out.telemetry;
        const int rep_len = (kind == 0) ? t->out.command_len : t->out.telemetry_len;
        const int same = (rep_len == ev->datalen) && memcmp(rec, rep, (size_t)rep_len) == 0;
        if ((!same || (kind == 1 && m->ignore_timing)) &&
            replay_diff_bytes(kind, rec, ev->datalen, rep, rep_len, m->ignore_timing, what, sizeof what)) {
            note_divergence(m, t, kind == 0 ? "PANDA_COMMAND" : "FW_TELEMETRY", what, off);
        }
    }
    pop_done(m);
}
