/*
 * replay_match.h - the replayed ticks waiting for their recorded outputs, and the comparison of
 * each recorded PANDA_COMMAND / FW_TELEMETRY with the replayed one (bit for bit, first differing
 * field named).
 */
#ifndef REPLAY_MATCH_H
#define REPLAY_MATCH_H

#include <lcm/eventlog.h>
#include <stdint.h>

#include "fwh_core.h"

#define REPLAY_QCAP 256 /* replayed ticks waiting for their recorded outputs */

typedef struct {
    fwh_out_t out;
    int64_t input_off;      /* file offset of the event that made the tick, -1: none */
    const char *input_ch;   /* its channel (PANDA_STATUS, or FW_INPUT_VERDICT for an own tick) */
    int cmd_done, tel_done; /* matched against the recorded outputs */
} replay_tick_t;

typedef struct {
    replay_tick_t q[REPLAY_QCAP];
    unsigned head, len;   /* ring of replayed ticks */
    long identical;       /* ticks whose command and telemetry both matched */
    long replayed;        /* ticks replayed */
    long unanswered;      /* ticks pushed out of the queue without their recorded outputs */
    int ignore_timing;
    int compare;          /* 0: what-if (no comparison) */
    int diverged;         /* the first divergence was found */
    char first_diff[1024];
} replay_match_t;

void replay_match_init(replay_match_t *m, int compare, int ignore_timing);
/* A replayed tick (its outputs in *t->out after the call's caller fills them). */
replay_tick_t *replay_match_push(replay_match_t *m, int64_t input_off, const char *input_ch);
/* The oldest queued tick whose command (kind 0) or telemetry (kind 1) is unmatched, or NULL. */
replay_tick_t *replay_match_pending(replay_match_t *m, int kind);
/* Compare a recorded output (kind 0 PANDA_COMMAND, 1 FW_TELEMETRY) with tick t. */
void replay_match_output(replay_match_t *m, replay_tick_t *t, int kind, const lcm_eventlog_event_t *ev, int64_t off);
/* Note a divergence found outside the output comparison (e.g. a verdict). */
void replay_match_diverge(replay_match_t *m, const char *fmt_what);

#endif /* REPLAY_MATCH_H */
