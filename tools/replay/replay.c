/*
 * replay - re-run the firmware on the inputs of a recorded run and compare its outputs with the
 * recorded ones bit for bit (docs/DESIGN.md §3 "Determinism", §13 "The record").
 *
 *   replay RUN_DIR | RECORD.lcmlog              verify fw_host's flight record (the default)
 *   replay --log BUS.lcmlog [--scenario FILE]   verify a bus log (lcm-logger)
 *   replay RECORD --what-if --scenario OTHER --out NEW.lcmlog
 *
 * The firmware is the host port core fw_host runs (fwh_core.c, virtual cycle counter). Its
 * configuration comes from the record's first event, the RUN_MANIFEST (scenario text, period,
 * source ids, clock); --scenario, --period and --skeleton-source override it (a bus log without
 * a manifest needs --scenario).
 *
 * Flight record (fw.lcmlog): every input is fed in record order and its recorded verdict
 * (FW_INPUT_VERDICT) is compared with the replayed one; a verdict of kind OWN_TICK replays a
 * tick without status at its recorded time; every PANDA_COMMAND / FW_TELEMETRY is compared with
 * the replayed tick's. Completeness: the verdicts' record_seq, the final RECORD_STATUS and the
 * event numbers say exactly how many events are missing.
 * Bus log: HUMAN_SKELETON, TASK_COMMAND, PANDA_STATUS fed in log order; a recorded output with
 * no replayed tick waiting is a tick fw_host ran without a status. lcm-logger drops datagrams on
 * a loaded machine, so the log is first scanned for utime gaps in its periodic channels
 * (replay_bus_scan.h, the rule of report/completeness.py): comparing stops at the earliest gap
 * and the log is incomplete; events cut out of the file and statuses whose outputs were never
 * recorded make it incomplete too.
 *
 * Exit status: 0 every tick identical (or --what-if done), 1 a divergence, 2 bad arguments or
 * scenario, 3 a corrupt or truncated log (with the event's file offset), 4 an incomplete log
 * ("log incomplete: N events missing between utime A and B").
 */
#define _POSIX_C_SOURCE 200809L
#include <getopt.h>
#include <inttypes.h>
#include <lcm/eventlog.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "fwh_core.h"
#include "fwh_hal.h"
#include "hrc_channels.h"
#include "hrc_lcmt_input_verdict.h"
#include "hrc_lcmt_record_status.h"
#include "hrc_lcmt_run_manifest.h"
#include "replay_bus_scan.h"
#include "replay_check.h"
#include "replay_fields.h"
#include "replay_match.h"

enum { EXIT_SAME = 0, EXIT_DIVERGED = 1, EXIT_USAGE = 2, EXIT_CORRUPT = 3, EXIT_INCOMPLETE = 4 };

typedef struct {
    const char *log_path, *scenario_path, *out_path, *key_path;
    int what_if, ignore_timing, crc_check, quiet;
    double period, skel_source; /* < 0: from the manifest */
    char dir_log[4096];
} opts_t;

typedef struct {
    opts_t o;
    fwh_t h;
    int64_t dt_us;
    int record;            /* the log is a flight record (it has FW_INPUT_VERDICT events) */
    lcm_eventlog_t *out;
    replay_match_t m;
    /* completeness */
    int64_t seen;          /* ring events seen (inputs, verdicts, outputs) */
    int64_t missing;       /* events known to be missing */
    int64_t gap_a, gap_b;  /* utime range of the first gap [us] */
    int gap_b_pending;     /* gap_b is the next controller time seen */
    int range_known;       /* gap_a/gap_b come from the recorder's own account */
    int64_t jump_total;    /* event numbers skipped in all (record: only a fallback count) */
    int gaps;
    int64_t recorder_dropped; /* of which the recorder said it dropped (RECORD_STATUS gaps) */
    int final_seen;
    int64_t final_offered;
    int64_t last_utime;    /* controller time of the last verdict or status [us] */
    int64_t last_input_off;
    int verdict_pending;   /* an input was fed; its verdict event comes next */
    int broken;            /* after a gap: no more comparisons (the state cannot match) */
    /* bus mode */
    replay_bus_scan_t scan; /* the log's utime gaps, known before the first tick is compared */
} replay_t;

static void usage(FILE *f)
{
    fprintf(f, "usage: replay RUN_DIR | RECORD.lcmlog [options]\n"
               "       replay --log FILE [options]\n"
               "\n"
               "Re-runs the firmware (fw_host's core, virtual cycle counter) on the recorded inputs and\n"
               "compares every PANDA_COMMAND and FW_TELEMETRY it produces with the recorded ones, bit\n"
               "for bit. RUN_DIR is a make-run directory (its fw.lcmlog is read). The configuration\n"
               "comes from the record's RUN_MANIFEST. Prints 'identical: N ticks', the first divergent\n"
               "tick and field, or 'log incomplete: N events missing between utime A and B'.\n"
               "\n"
               "  --log FILE            the log (also the positional argument)\n"
               "  --scenario FILE       scenario instead of the manifest's (needed for a log without one)\n"
               "  --what-if             re-run with --scenario without comparing (needs --out)\n"
               "  --out NEWLOG          write the recorded inputs and the replayed outputs as an LCM log\n"
               "  --ignore-timing       do not compare compute_cycles / budget_cycles (automatic for a\n"
               "                        run whose manifest says hal = real)\n"
               "  --period S            control period override (default: the manifest's)\n"
               "  --skeleton-source N   expected skeleton source_id (default: the manifest's, else 1)\n"
               "  --key FILE            the cell key of an authenticated run (default: cell.key next\n"
               "                        to the record, as make run leaves it)\n"
               "  --no-crc-check        feed CRC-failing safety inputs as recorded (a flight record\n"
               "                        holds rejected inputs, so this is its default)\n"
               "  --quiet               no progress on stderr\n"
               "\n"
               "Exit status: 0 identical (or what-if done), 1 divergence, 2 usage or scenario error,\n"
               "3 corrupt or truncated log (with the file offset of the bad event), 4 incomplete log.\n");
}

static int parse(int argc, char **argv, opts_t *o)
{
    static const struct option LONG[] = {
        {"help", no_argument, NULL, 'h'},          {"what-if", no_argument, NULL, 'w'},
        {"ignore-timing", no_argument, NULL, 'i'}, {"no-crc-check", no_argument, NULL, 'n'},
        {"quiet", no_argument, NULL, 'q'},         {"log", required_argument, NULL, 'l'},
        {"scenario", required_argument, NULL, 's'}, {"out", required_argument, NULL, 'o'},
        {"period", required_argument, NULL, 'p'},  {"skeleton-source", required_argument, NULL, 'k'},
        {"key", required_argument, NULL, 'K'},     {NULL, 0, NULL, 0},
    };
    memset(o, 0, sizeof *o);
    o->crc_check = -1; /* default depends on the log kind */
    o->period = -1.0;
    o->skel_source = -1.0;
    opterr = 0;
    int c, li = -1;
    while ((c = getopt_long(argc, argv, "", LONG, &li)) != -1) {
        char *end = NULL;
        double x = 0.0;
        switch (c) {
        case 'h': usage(stdout); exit(0);
        case 'w': o->what_if = 1; break;
        case 'i': o->ignore_timing = 1; break;
        case 'n': o->crc_check = 0; break;
        case 'q': o->quiet = 1; break;
        case 'l': o->log_path = optarg; break;
        case 's': o->scenario_path = optarg; break;
        case 'o': o->out_path = optarg; break;
        case 'K': o->key_path = optarg; break;
        case 'p':
        case 'k':
            x = strtod(optarg, &end);
            if (end == optarg || *end != '\0' || !(x >= 0.0)) {
                fprintf(stderr, "replay: error: --%s needs a non-negative number, not \"%s\"\n", LONG[li].name, optarg);
                return -1;
            }
            *((c == 'p') ? &o->period : &o->skel_source) = x;
            break;
        default:
            fprintf(stderr, "replay: error: unknown or incomplete option \"%s\" (see --help)\n", argv[optind - 1]);
            return -1;
        }
        li = -1;
    }
    if (optind < argc) {
        if (o->log_path != NULL || optind + 1 < argc) {
            fprintf(stderr, "replay: error: one log only (see --help)\n");
            return -1;
        }
        o->log_path = argv[optind];
    }
    if (o->log_path == NULL) {
        fprintf(stderr, "replay: error: a RUN_DIR or a log is required (see --help)\n");
        return -1;
    }
    struct stat st;
    if (stat(o->log_path, &st) == 0 && S_ISDIR(st.st_mode)) {
        snprintf(o->dir_log, sizeof o->dir_log, "%s/fw.lcmlog", o->log_path);
        o->log_path = o->dir_log;
    }
    if (o->what_if && (o->out_path == NULL || o->scenario_path == NULL)) {
        fprintf(stderr, "replay: error: --what-if needs --scenario FILE and --out NEWLOG\n");
        return -1;
    }
    return 0;
}

static void write_event(replay_t *r, int64_t timestamp, const char *channel, const void *data, int len)
{
    if (r->out == NULL || len <= 0) {
        return;
    }
    lcm_eventlog_event_t e;
    memset(&e, 0, sizeof e);
    e.timestamp = timestamp;
    e.channellen = (int32_t)strlen(channel);
    e.datalen = len;
    e.channel = (char *)(uintptr_t)channel;
    e.data = (void *)(uintptr_t)data;
    if (lcm_eventlog_write_event(r->out, &e) != 0) {
        fprintf(stderr, "replay: error: cannot write %s\n", r->o.out_path);
        exit(EXIT_USAGE);
    }
}

static void emit_tick(replay_t *r, const replay_tick_t *t, int64_t timestamp)
{
    write_event(r, timestamp, HRC_CHANNEL_PANDA_COMMAND, t->out.command, t->out.command_len);
    write_event(r, timestamp, HRC_CHANNEL_FW_TELEMETRY, t->out.telemetry, t->out.telemetry_len);
}

/* n events are missing between controller times utime_a and utime_b (-1: the next time seen). */
static void note_gap(replay_t *r, int64_t n, int64_t utime_a, int64_t utime_b)
{
    if (n <= 0) {
        return;
    }
    if (r->gaps == 0 && !r->range_known) {
        r->gap_a = utime_a;
        r->gap_b = utime_b;
        r->gap_b_pending = (utime_b < 0);
    }
    r->gaps++;
    r->missing += n;
    r->broken = 1;
}

/* A controller time seen after a gap closes its range. */
static void saw_utime(replay_t *r, int64_t utime)
{
    if (r->gap_b_pending) {
        r->gap_b = utime;
        r->gap_b_pending = 0;
    }
    r->last_utime = utime;
}

/* ---- configuration: the manifest, or the command line ---- */
typedef struct {
    int found, has_verdicts;
    hrc_lcmt_run_manifest man;
} probe_t;

/* The first RUN_MANIFEST and whether the log holds verdicts (a flight record), from its first
 * events. */
static void probe_log(const char *path, probe_t *p)
{
    memset(p, 0, sizeof *p);
    lcm_eventlog_t *log = lcm_eventlog_create(path, "r");
    for (int i = 0; log != NULL && i < 2000 && !(p->found && p->has_verdicts); i++) {
        lcm_eventlog_event_t *ev = lcm_eventlog_read_next_event(log);
        if (ev == NULL) {
            break;
        }
        if (!p->found && strcmp(ev->channel, HRC_CHANNEL_RUN_MANIFEST) == 0 &&
            hrc_lcmt_run_manifest_decode(ev->data, 0, ev->datalen, &p->man) >= 0) {
            p->found = 1;
        }
        p->has_verdicts |= (strcmp(ev->channel, HRC_CHANNEL_FW_INPUT_VERDICT) == 0);
        lcm_eventlog_free_event(ev);
    }
    if (log != NULL) {
        lcm_eventlog_destroy(log);
    }
}

static int configure(replay_t *r)
{
    probe_t p;
    probe_log(r->o.log_path, &p);
    r->record = p.has_verdicts;
    if (r->o.crc_check < 0) {
        r->o.crc_check = r->record ? 0 : 1; /* the record holds rejected inputs on purpose */
    }
    static fw_scenario_t sc;
    char err[CFG_ERR_LEN];
    double period = r->o.period;
    double skel = r->o.skel_source;
    int rc;
    if (p.found && strcmp(p.man.hal, "real") == 0) {
        r->o.ignore_timing = 1; /* real compute times are not reproducible */
    }
    if (period < 0.0) {
        period = p.found ? p.man.control_period : 0.0;
    }
    if (skel < 0.0) {
        skel = p.found ? (double)p.man.skeleton_source_id : 1.0;
    }
    fwh_cfg_t checks;
    fwh_cfg_default(&checks);
    checks.skeleton_source = (int32_t)skel;
    if (p.found) {
        checks.task_source = p.man.task_source_id;
        checks.cell_id = p.man.cell_id;
        checks.seq_window = (uint32_t)p.man.seq_window;
        checks.auth = (strcmp(p.man.auth, "hmac-sha256") == 0);
    }
    if (checks.auth || r->o.key_path != NULL) {
        /* the run checked tags: the replay must check the same tags to take the same decisions */
        char key_path[4200], kwhy[300];
        if (r->o.key_path != NULL) {
            snprintf(key_path, sizeof key_path, "%s", r->o.key_path);
        } else {
            snprintf(key_path, sizeof key_path, "%s", r->o.log_path);
            char *slash = strrchr(key_path, '/');
            snprintf(slash ? slash + 1 : key_path, sizeof key_path - (size_t)(slash ? slash + 1 - key_path : 0),
                     "cell.key");
        }
        if (hrc_auth_load_key(key_path, checks.key, kwhy, sizeof kwhy) != 0) {
            fprintf(stderr, "replay: error: the run authenticated its safety inputs: %s (give --key FILE)\n", kwhy);
            if (p.found) {
                hrc_lcmt_run_manifest_decode_cleanup(&p.man);
            }
            return -1;
        }
        checks.auth = true;
    }
    if (r->o.scenario_path != NULL) {
        rc = fw_scenario_load(r->o.scenario_path, (fw_real)period, &sc, err);
    } else if (p.found) {
        char name[300];
        snprintf(name, sizeof name, "%s (from the record's manifest)", p.man.scenario_name);
        rc = fw_scenario_parse(name, p.man.scenario_text, (fw_real)period, &sc, err);
    } else {
        snprintf(err, sizeof err, "%s has no RUN_MANIFEST: give --scenario FILE", r->o.log_path);
        rc = -1;
    }
    if (p.found) {
        hrc_lcmt_run_manifest_decode_cleanup(&p.man);
    }
    if (rc != 0) {
        fprintf(stderr, "replay: error: %s\n", err);
        return -1;
    }
    sc.ctrl.safety.human.T_W_S = fw_tf_identity(); /* as fw_host: skeleton messages are in W */
    const char *why = NULL;
    (void)fwh_hal_select("virtual");
    if (fwh_init(&r->h, &sc, &checks, &why) != 0) {
        fprintf(stderr, "replay: error: %s\n", why ? why : "controller refused the scenario");
        return -1;
    }
    r->dt_us = (int64_t)((double)sc.ctrl.dt * 1e6 + 0.5);
    replay_match_init(&r->m, !r->o.what_if, r->o.ignore_timing);
    if (r->o.out_path != NULL) {
        r->out = lcm_eventlog_create(r->o.out_path, "w");
        if (r->out == NULL) {
            fprintf(stderr, "replay: error: cannot create %s\n", r->o.out_path);
            return -1;
        }
    }
    return 0;
}

/* ---- flight record ---- */
static void record_verdict(replay_t *r, const lcm_eventlog_event_t *ev, int64_t off)
{
    hrc_lcmt_input_verdict v;
    if (hrc_lcmt_input_verdict_decode(ev->data, 0, ev->datalen, &v) < 0) {
        return; /* cannot happen: the reader checked the type */
    }
    if (v.record_seq > r->seen) {
        note_gap(r, v.record_seq - r->seen, r->last_utime, v.utime);
        r->seen = v.record_seq;
    }
    r->seen++;
    const int64_t utime_before = r->last_utime;
    saw_utime(r, v.utime);
    if (r->broken) {
        return;
    }
    if (v.kind == HRC_LCMT_INPUT_VERDICT_KIND_OWN_TICK) {
        replay_tick_t *t = replay_match_push(&r->m, off, HRC_CHANNEL_FW_INPUT_VERDICT);
        fwh_tick_without_status(&r->h, v.utime, &t->out);
        emit_tick(r, t, ev->timestamp);
        return;
    }
    const fwh_verdict_t *mine = &r->h.verdict;
    if (!r->verdict_pending) {
        char what[200];
        snprintf(what, sizeof what, "a verdict at offset %" PRId64 " without an input before it (after utime %" PRId64 ")",
                 off, utime_before);
        replay_match_diverge(&r->m, what);
    } else if ((int)v.kind != (int)mine->kind || v.reason != (int32_t)mine->reason || v.input_id != mine->input_id ||
               v.utime != mine->utime) {
        char what[400];
        snprintf(what, sizeof what,
                 "utime %" PRId64 ": FW_INPUT_VERDICT of the input at offset %" PRId64 ": recorded kind %d %s (id %" PRId64
                 "), replayed kind %d %s (id %" PRId64 ")",
                 v.utime, r->last_input_off, v.kind, fwh_reason_name((fwh_reason_t)v.reason), v.input_id, (int)mine->kind,
                 fwh_reason_name(mine->reason), mine->input_id);
        replay_match_diverge(&r->m, what);
    }
    r->verdict_pending = 0;
}

static void record_status(replay_t *r, const lcm_eventlog_event_t *ev)
{
    hrc_lcmt_record_status s;
    if (hrc_lcmt_record_status_decode(ev->data, 0, ev->datalen, &s) < 0) {
        return;
    }
    if (s.why == HRC_LCMT_RECORD_STATUS_WHY_GAP) {
        r->recorder_dropped += s.gap_events; /* the seq jump at the next verdict counts them */
        r->broken = 1; /* what follows may be the rest of a tick whose input was dropped */
        if (r->gaps == 0 && !r->range_known) {
            r->gap_a = s.gap_first_utime;
            r->gap_b = s.gap_last_utime;
            r->range_known = 1;
        }
    } else if (s.why == HRC_LCMT_RECORD_STATUS_WHY_FINAL) {
        r->final_seen = 1;
        r->final_offered = s.offered_events;
    }
}

/* Bus log: a tick at or after the earliest utime gap cannot be replayed (its status, or the
 * outputs it is compared with, may be the ones lcm-logger dropped); comparing stops there and
 * the gap makes the log incomplete (check_end). */
static int past_bus_gap(replay_t *r, int64_t tick_utime)
{
    if (!r->record && tick_utime > r->scan.first_a) {
        r->broken = 1;
    }
    return r->broken;
}

/* One input of the record (or of a bus log): feed it to the port. */
static void feed_input(replay_t *r, const lcm_eventlog_event_t *ev, int64_t off)
{
    const char *ch = ev->channel;
    const uint8_t *d = ev->data;
    const size_t n = (size_t)ev->datalen;
    write_event(r, ev->timestamp, ch, d, ev->datalen);
    r->seen++;
    r->last_input_off = off;
    if (r->broken) {
        return;
    }
    r->verdict_pending = 1;
    if (strcmp(ch, HRC_CHANNEL_PANDA_STATUS) == 0) {
        static fwh_out_t tmp;
        if (fwh_on_status(&r->h, d, n, &tmp) == FWH_REASON_ACCEPTED) {
            saw_utime(r, r->h.last_utime);
            if (past_bus_gap(r, r->h.last_utime)) {
                return;
            }
            replay_tick_t *t = replay_match_push(&r->m, off, HRC_CHANNEL_PANDA_STATUS);
            t->out = tmp;
            emit_tick(r, t, ev->timestamp);
        }
    } else if (strcmp(ch, HRC_CHANNEL_HUMAN_SKELETON) == 0) {
        (void)fwh_on_skeleton(&r->h, d, n);
    } else {
        (void)fwh_on_task(&r->h, d, n);
    }
}

static void feed_output(replay_t *r, int kind, const lcm_eventlog_event_t *ev, int64_t off)
{
    r->seen++;
    if (r->broken) {
        return;
    }
    replay_tick_t *t = replay_match_pending(&r->m, kind);
    if (t == NULL && r->record) {
        replay_match_diverge(&r->m, "a recorded output without a replayed tick waiting for it");
        return;
    }
    if (t == NULL) { /* bus log: fw_host ticked without a status here (its status timeout) */
        if (past_bus_gap(r, r->h.now_us + r->dt_us)) {
            return;
        }
        t = replay_match_push(&r->m, -1, "");
        fwh_tick_without_status(&r->h, r->h.now_us + r->dt_us, &t->out);
        emit_tick(r, t, ev->timestamp);
    }
    replay_match_output(&r->m, t, kind, ev, off);
}

static void dispatch(replay_t *r, const lcm_eventlog_event_t *ev, int64_t off)
{
    const char *ch = ev->channel;
    if (strcmp(ch, HRC_CHANNEL_PANDA_STATUS) == 0 || strcmp(ch, HRC_CHANNEL_HUMAN_SKELETON) == 0 ||
        strcmp(ch, HRC_CHANNEL_TASK_COMMAND) == 0) {
        feed_input(r, ev, off);
    } else if (strcmp(ch, HRC_CHANNEL_PANDA_COMMAND) == 0) {
        feed_output(r, 0, ev, off);
    } else if (strcmp(ch, HRC_CHANNEL_FW_TELEMETRY) == 0) {
        feed_output(r, 1, ev, off);
    } else if (r->record && strcmp(ch, HRC_CHANNEL_FW_INPUT_VERDICT) == 0) {
        record_verdict(r, ev, off);
    } else if (r->record && strcmp(ch, HRC_CHANNEL_RECORD_STATUS) == 0) {
        record_status(r, ev);
    } else if (!(r->o.what_if && strcmp(ch, HRC_CHANNEL_SIM_TRUTH) == 0)) {
        write_event(r, ev->timestamp, ch, ev->data, ev->datalen);
    }
}

/* After the last event: what the record's end says about completeness. */
static void check_end(replay_t *r)
{
    if (r->record && r->final_seen && r->final_offered > r->seen) {
        note_gap(r, r->final_offered - r->seen, r->last_utime, r->last_utime);
    }
    if (r->record && r->missing == 0 && r->jump_total > 0) {
        note_gap(r, r->jump_total, r->gap_a, r->last_utime); /* only writer events were cut */
    }
    if (!r->record) {
        /* bus log: the utime gaps (the scan) or, if more, the events cut out of the file; failing
         * both, statuses whose outputs never reached the recording (the last may be cut) */
        const int64_t unanswered = r->m.unanswered + (long)r->m.len - 1;
        if (r->scan.missing > 0 && r->scan.missing >= r->jump_total) {
            note_gap(r, r->scan.missing, r->scan.first_a, r->scan.first_b);
            r->gaps = r->scan.gaps;
        } else if (r->jump_total > 0) {
            note_gap(r, r->jump_total, r->gap_a, r->gap_b_pending ? r->last_utime : r->gap_b);
        } else if (unanswered > 0) {
            note_gap(r, unanswered, r->last_utime, r->last_utime);
        }
    }
}

static int report(replay_t *r, int corrupt, const char *why)
{
    if (!r->o.quiet) {
        fprintf(stderr, "replay: %ld ticks replayed, %" PRId64 " events read, %" PRId64 " missing\n", r->m.replayed,
                r->seen, r->missing);
    }
    if (r->m.diverged && !r->o.what_if) {
        printf("diverged: %s\n", r->m.first_diff);
    }
    if (corrupt) {
        printf("corrupt log: %s (%ld ticks identical before it)\n", why, r->m.identical);
        return EXIT_CORRUPT;
    }
    if (r->m.diverged && !r->o.what_if) {
        return EXIT_DIVERGED;
    }
    if (r->missing > 0 || (r->record && !r->final_seen)) {
        if (r->missing > 0) {
            printf("log incomplete: %" PRId64 " events missing between utime %" PRId64 " and %" PRId64 "%s", r->missing,
                   r->gap_a, r->gap_b, (r->gaps > 1) ? "" : "\n");
            if (r->gaps > 1) {
                printf(" (first of %d gaps)\n", r->gaps);
            }
        } else {
            printf("log incomplete: the record ends without its final RECORD_STATUS after utime %" PRId64
                   " (fw_host did not finish it, or the end was cut off)\n",
                   r->last_utime);
        }
        if (r->recorder_dropped > 0) {
            printf("the recorder itself dropped %" PRId64 " events (ring full)\n", r->recorder_dropped);
        }
        return EXIT_INCOMPLETE;
    }
    if (r->o.what_if) {
        printf("what-if: %ld ticks, wrote %s\n", r->m.replayed, r->o.out_path);
        return EXIT_SAME;
    }
    if (r->m.identical == 0) {
        printf("diverged: the log holds no PANDA_COMMAND/FW_TELEMETRY to compare\n");
        return EXIT_DIVERGED;
    }
    printf("identical: %ld ticks\n", r->m.identical);
    return EXIT_SAME;
}

int main(int argc, char **argv)
{
    static replay_t r;
    if (parse(argc, argv, &r.o) != 0) {
        return EXIT_USAGE;
    }
    if (rf_fixed_wire_size(&RF_TELEMETRY) + 8 != replay_telemetry_size()) {
        fprintf(stderr, "replay: error: internal: telemetry field table does not match the LCM type\n");
        return EXIT_USAGE;
    }
    struct stat st;
    if (stat(r.o.log_path, &st) != 0) {
        fprintf(stderr, "replay: error: cannot open %s\n", r.o.log_path);
        return EXIT_USAGE;
    }
    if (configure(&r) != 0) {
        return EXIT_USAGE;
    }
    r.scan.first_a = INT64_MAX;
    if (!r.record && replay_bus_scan(r.o.log_path, &r.scan) != 0) {
        fprintf(stderr, "replay: error: cannot read %s\n", r.o.log_path);
        return EXIT_USAGE;
    }
    lcm_eventlog_t *log = lcm_eventlog_create(r.o.log_path, "r");
    if (log == NULL) {
        fprintf(stderr, "replay: error: cannot open %s\n", r.o.log_path);
        return EXIT_USAGE;
    }
    replay_reader_t rd;
    replay_reader_init(&rd, log, r.o.log_path, (int64_t)st.st_size, r.o.crc_check);
    char why[256] = "";
    int corrupt = 0;
    long events = 0;
    for (;;) {
        int64_t off = 0;
        lcm_eventlog_event_t *ev = NULL;
        const int rc = replay_reader_next(&rd, &ev, &off, why, sizeof why);
        if (rc == 0) {
            break;
        }
        if (rc < 0) {
            corrupt = 1;
            break;
        }
        if (rd.jump > 0) { /* whole events cut out of the file */
            /* record: counted exactly by the next verdict's record_seq (or the final status);
             * bus log: counted at the end, against the utime gaps (check_end) */
            r.broken = 1;
            r.jump_total += rd.jump;
            if (r.gaps == 0 && !r.gap_b_pending) {
                r.gap_a = r.last_utime;
                r.gap_b_pending = 1;
            }
        }
        dispatch(&r, ev, off);
        lcm_eventlog_free_event(ev);
        if (!r.o.quiet && (++events % 20000) == 0) {
            fprintf(stderr, "replay: %ld events, %ld ticks\n", events, r.m.replayed);
        }
    }
    lcm_eventlog_destroy(log);
    if (!corrupt) {
        check_end(&r);
    }
    if (r.out != NULL) {
        lcm_eventlog_destroy(r.out);
    }
    return report(&r, corrupt, why);
}
