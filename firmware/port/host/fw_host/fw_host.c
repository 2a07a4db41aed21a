/*
 * fw_host - the firmware as an LCM process: the controller between a robot (or hostsim) and
 * the bus, exactly as it would drive a real Panda through drake-franka-driver.
 *
 *   fw_host --scenario FILE [--record FILE] [options]      (fw_host --help lists them)
 *
 * Subscribes PANDA_STATUS, HUMAN_SKELETON and TASK_COMMAND; publishes PANDA_COMMAND and
 * FW_TELEMETRY once per PANDA_STATUS (lockstep: the command carries the status' utime), and
 * RUN_MANIFEST once at start. If PANDA_STATUS stops for --status-timeout, it keeps ticking on
 * its own at the control period with robot_fresh = false: the command decelerates to a hold
 * and the controller faults after its robot timeout. It exits on SIGINT/SIGTERM, or
 * --idle-exit seconds after the last status (the scenario ended).
 *
 * The flight record (--record FILE, fwh_record.h): every input received, accepted or not, with
 * its verdict, and every output sent, through a preallocated ring and a writer thread; the tick
 * never waits for the disk. A drop is counted, recorded, and makes the exit status 3.
 *
 * --hal virtual (default) makes runs bit-reproducible; --hal real measures compute time with
 * CLOCK_MONOTONIC so the overrun policy acts on real overruns, and runs the tick thread under
 * SCHED_FIFO with memory locked (--rt-priority, --cpu; fwh_rt.h).
 *
 * Exit status: 0 clean, 1 no PANDA_STATUS within --startup-timeout or the LCM bus failed,
 * 2 usage or scenario error, 3 the flight record is incomplete (drops or write errors).
 */
#define _POSIX_C_SOURCE 200809L
#include <getopt.h>
#include <lcm/lcm.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "fwh_core.h"
#include "fwh_hal.h"
#include "fwh_manifest.h"
#include "fwh_record.h"
#include "fwh_rt.h"
#include "hrc_channels.h"

static volatile sig_atomic_t g_stop = 0;

static void on_signal(int sig)
{
    (void)sig;
    g_stop = 1;
}

typedef struct {
    const char *overlays[SCENARIO_OVERLAYS_MAX];
    uint32_t n_overlays;
    const char *scenario, *url, *record, *run_id, *git_commit, *hal, *key;
    double period, status_timeout, idle_exit, startup_timeout, skel_source, cell_id, seq_window;
    int insecure;
    long record_ring, record_stall_ms;
    int rt_priority, cpu, quiet;
} opts_t;

typedef struct {
    fwh_t h;
    lcm_t *lcm;
    fwh_out_t out;
    fwh_record_t rec;
    bool recording;
    double last_status_wall; /* [s] monotonic */
    int started;
} app_t;

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* The record: the input as received (raw bytes), then its verdict. Returns the input's seq. */
static int64_t record_input(app_t *a, fwh_rec_channel_t ch, const void *data, int len)
{
    if (!a->recording) {
        return -1;
    }
    const int64_t seq = fwh_record_next_seq(&a->rec);
    (void)fwh_record_put(&a->rec, ch, a->h.now_us, data, len);
    return seq;
}

static void record_verdict(app_t *a, int64_t input_seq)
{
    if (!a->recording) {
        return;
    }
    uint8_t buf[128];
    const int64_t seq = fwh_record_next_seq(&a->rec);
    const int n = fwh_encode_verdict(&a->h, seq, (input_seq >= 0) ? input_seq : seq, buf, (int)sizeof buf);
    (void)fwh_record_put(&a->rec, FWH_REC_INPUT_VERDICT, a->h.now_us, buf, n);
}

/* A tick's outputs: on the bus first (latency), then into the record. */
static void publish(app_t *a)
{
    const fwh_out_t *o = &a->out;
    if (o->command_len > 0) {
        lcm_publish(a->lcm, HRC_CHANNEL_PANDA_COMMAND, o->command, (unsigned)o->command_len);
    }
    if (o->telemetry_len > 0) {
        lcm_publish(a->lcm, HRC_CHANNEL_FW_TELEMETRY, o->telemetry, (unsigned)o->telemetry_len);
    }
    if (a->recording) {
        (void)fwh_record_put(&a->rec, FWH_REC_PANDA_COMMAND, a->h.now_us, o->command, o->command_len);
        (void)fwh_record_put(&a->rec, FWH_REC_FW_TELEMETRY, a->h.now_us, o->telemetry, o->telemetry_len);
    }
}

static void on_status(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    (void)channel;
    app_t *a = user;
    const int64_t in_seq = record_input(a, FWH_REC_PANDA_STATUS, rbuf->data, (int)rbuf->data_size);
    const fwh_reason_t r = fwh_on_status(&a->h, rbuf->data, rbuf->data_size, &a->out);
    record_verdict(a, in_seq);
    if (r == FWH_REASON_ACCEPTED) {
        publish(a);
        a->started = 1;
        a->last_status_wall = now_s();
    }
}

static void on_skeleton(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    (void)channel;
    app_t *a = user;
    const int64_t in_seq = record_input(a, FWH_REC_HUMAN_SKELETON, rbuf->data, (int)rbuf->data_size);
    (void)fwh_on_skeleton(&a->h, rbuf->data, rbuf->data_size);
    record_verdict(a, in_seq);
}

static void on_task(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    (void)channel;
    app_t *a = user;
    const int64_t in_seq = record_input(a, FWH_REC_TASK_COMMAND, rbuf->data, (int)rbuf->data_size);
    (void)fwh_on_task(&a->h, rbuf->data, rbuf->data_size);
    record_verdict(a, in_seq);
}

static void usage(FILE *f)
{
    fprintf(f,
            "usage: fw_host --scenario FILE [options]\n"
            "\n"
            "  --scenario FILE        scenario INI (data/scenarios/*.ini)\n"
            "  --overlay FILE         scenario keys over the scenario's (repeatable, in order, at most\n"
            "                         8; e.g. make calibrate's recommended.ini); the manifest then\n"
            "                         records the scenario as run, so replay needs no overlay\n"
            "  --key FILE             the cell's key (64 hex digits, mode 600): HUMAN_SKELETON and\n"
            "                         TASK_COMMAND must carry its HMAC-SHA256 tag\n"
            "  --insecure-no-auth     development only: accept untagged safety inputs (stated in the\n"
            "                         manifest and at exit); without it, --key is required\n"
            "  --cell-id N            this cell's id: safety inputs must be addressed to it (default 1)\n"
            "  --seq-window N         largest accepted sequence step of a safety input (default %u)\n"
            "  --record FILE          write the flight record (LCM event log) to FILE\n"
            "  --record-ring BYTES    record ring size, a power of two (default %u)\n"
            "  --run-id ID            run id for the manifest (make run sets it)\n"
            "  --git-commit SHA       source commit for the manifest (\"-dirty\" suffix: local changes)\n"
            "  --period S             control period override [s] (default: the scenario's)\n"
            "  --lcm-url URL          LCM URL (default: liblcm's)\n"
            "  --skeleton-source N    expected hrc.lcmt_human_skeleton source_id (default 1)\n"
            "  --status-timeout S     tick on the own clock after S without PANDA_STATUS (default 0.02)\n"
            "  --idle-exit S          exit S after the last PANDA_STATUS (default 2)\n"
            "  --startup-timeout S    exit 1 if no PANDA_STATUS within S (default 60)\n"
            "  --hal virtual|real     cycle counter of the overrun check (default virtual)\n"
            "  --rt-priority N        SCHED_FIFO priority of the tick thread, 0 = off\n"
            "                         (default 80 with --hal real, else 0); memory is locked too\n"
            "  --cpu N                pin the tick thread to CPU N\n"
            "  --quiet                no counts at exit\n"
            "\n"
            "Exit status: 0 clean, 1 no robot or bus failure, 2 usage or scenario error,\n"
            "3 flight record incomplete (drops or write errors).\n",
            FWH_SEQ_WINDOW_DEFAULT, FWH_RECORD_RING_DEFAULT);
}

static int num_arg(const char *name, const char *v, double *out)
{
    char *end = NULL;
    const double x = (v != NULL) ? strtod(v, &end) : 0.0;
    if (v == NULL || end == v || *end != '\0' || !(x >= 0.0) || !(x < 1e12)) {
        fprintf(stderr, "fw_host: --%s needs a non-negative number, not \"%s\"\n", name, v ? v : "");
        return -1;
    }
    *out = x;
    return 0;
}

static int parse(int argc, char **argv, opts_t *o)
{
    static const struct option LONG[] = {
        {"help", no_argument, NULL, 'h'},           {"quiet", no_argument, NULL, 'q'},
        {"scenario", required_argument, NULL, 's'}, {"lcm-url", required_argument, NULL, 'u'},
        {"hal", required_argument, NULL, 'H'},      {"period", required_argument, NULL, 'p'},
        {"status-timeout", required_argument, NULL, 't'}, {"idle-exit", required_argument, NULL, 'i'},
        {"startup-timeout", required_argument, NULL, 'T'}, {"skeleton-source", required_argument, NULL, 'k'},
        {"record", required_argument, NULL, 'r'},   {"record-ring", required_argument, NULL, 'R'},
        {"record-stall-ms", required_argument, NULL, 'S'}, {"run-id", required_argument, NULL, 'I'},
        {"git-commit", required_argument, NULL, 'g'}, {"rt-priority", required_argument, NULL, 'P'},
        {"cpu", required_argument, NULL, 'c'},      {"key", required_argument, NULL, 'K'},
        {"overlay", required_argument, NULL, 'O'},
        {"insecure-no-auth", no_argument, NULL, 'N'}, {"cell-id", required_argument, NULL, 'C'},
        {"seq-window", required_argument, NULL, 'W'}, {NULL, 0, NULL, 0},
    };
    memset(o, 0, sizeof *o);
    o->status_timeout = 0.02;
    o->idle_exit = 2.0;
    o->startup_timeout = 60.0;
    o->skel_source = 1.0;
    o->cell_id = 1.0;
    o->seq_window = (double)FWH_SEQ_WINDOW_DEFAULT;
    o->record_ring = (long)FWH_RECORD_RING_DEFAULT;
    o->run_id = "";
    o->git_commit = "unknown";
    o->hal = "virtual";
    o->rt_priority = -1; /* default depends on --hal */
    o->cpu = -1;
    opterr = 0;
    int c;
    double x = 0.0;
    int li = -1;
    while ((c = getopt_long(argc, argv, "", LONG, &li)) != -1) {
        const char *name = (li >= 0) ? LONG[li].name : "";
        li = -1;
        int rc = 0;
        switch (c) {
        case 'h': usage(stdout); exit(0);
        case 'q': o->quiet = 1; break;
        case 's': o->scenario = optarg; break;
        case 'O':
            if (o->n_overlays >= SCENARIO_OVERLAYS_MAX) {
                fprintf(stderr, "fw_host: at most %u --overlay files\n", SCENARIO_OVERLAYS_MAX);
                rc = -1;
            } else {
                o->overlays[o->n_overlays++] = optarg;
            }
            break;
        case 'u': o->url = optarg; break;
        case 'r': o->record = optarg; break;
        case 'I': o->run_id = optarg; break;
        case 'g': o->git_commit = optarg; break;
        case 'H':
            o->hal = optarg;
            rc = fwh_hal_select(optarg);
            if (rc != 0) {
                fprintf(stderr, "fw_host: --hal is virtual or real, not \"%s\"\n", optarg);
            }
            break;
        case 'p': rc = num_arg(name, optarg, &o->period); break;
        case 't': rc = num_arg(name, optarg, &o->status_timeout); break;
        case 'i': rc = num_arg(name, optarg, &o->idle_exit); break;
        case 'T': rc = num_arg(name, optarg, &o->startup_timeout); break;
        case 'k': rc = num_arg(name, optarg, &o->skel_source); break;
        case 'R': rc = num_arg(name, optarg, &x); o->record_ring = (long)x; break;
        case 'S': rc = num_arg(name, optarg, &x); o->record_stall_ms = (long)x; break;
        case 'P':
            rc = num_arg(name, optarg, &x);
            o->rt_priority = (int)x;
            if (rc == 0 && x > 99.0) {
                fprintf(stderr, "fw_host: --rt-priority is 0 (off) or 1..99\n");
                rc = -1;
            }
            break;
        case 'c': rc = num_arg(name, optarg, &x); o->cpu = (int)x; break;
        case 'K': o->key = optarg; break;
        case 'N': o->insecure = 1; break;
        case 'C': rc = num_arg(name, optarg, &o->cell_id); break;
        case 'W': rc = num_arg(name, optarg, &o->seq_window); break;
        default:
            fprintf(stderr, "fw_host: unknown option or missing value: \"%s\"\n", argv[optind - 1]);
            rc = -1;
            break;
        }
        if (rc != 0) {
            usage(stderr);
            return -1;
        }
    }
    if (optind < argc) {
        fprintf(stderr, "fw_host: unexpected argument \"%s\"\n", argv[optind]);
        usage(stderr);
        return -1;
    }
    if (o->scenario == NULL) {
        fprintf(stderr, "fw_host: --scenario FILE is required\n");
        usage(stderr);
        return -1;
    }
    if (o->key == NULL && !o->insecure) {
        fprintf(stderr, "fw_host: --key FILE is required (the safety inputs are authenticated); "
                        "--insecure-no-auth runs without, for development only\n");
        return -1;
    }
    if (o->key != NULL && o->insecure) {
        fprintf(stderr, "fw_host: --key and --insecure-no-auth exclude each other\n");
        return -1;
    }
    if (!(o->seq_window >= 1.0 && o->seq_window <= 1e6) || !(o->cell_id <= 2147483647.0)) {
        fprintf(stderr, "fw_host: --seq-window is 1..1000000 frames, --cell-id 0..2147483647\n");
        return -1;
    }
    if (o->rt_priority < 0) {
        o->rt_priority = (strcmp(o->hal, "real") == 0) ? 80 : 0;
    }
    return 0;
}

/* "<kind> accepted N, rejected crc N malformed N ..." for every reason. */
static void print_kind(const fwh_t *h, const char *name, fwh_input_t kind)
{
    fprintf(stderr, "%s accepted %u, rejected", name, fwh_count(h, kind, FWH_REASON_ACCEPTED));
    for (unsigned r = 1u; r < FWH_REASON_COUNT; r++) {
        fprintf(stderr, " %s %u", fwh_reason_name((fwh_reason_t)r), fwh_count(h, kind, (fwh_reason_t)r));
    }
}

static void print_counts(const app_t *a)
{
    const fwh_t *h = &a->h;
    fprintf(stderr, "fw_host: ticks %u (without status %u), status accepted %u rejected %u; ", h->ctrl.tick,
            fwh_count(h, FWH_INPUT_OWN_TICK, FWH_REASON_ACCEPTED), fwh_count(h, FWH_INPUT_STATUS, FWH_REASON_ACCEPTED),
            fwh_rejected(h, FWH_INPUT_STATUS));
    print_kind(h, "skeleton", FWH_INPUT_SKELETON);
    fprintf(stderr, "; ");
    print_kind(h, "task", FWH_INPUT_TASK);
    fprintf(stderr, "\nfw_host: ");
    print_kind(h, "status", FWH_INPUT_STATUS);
    fprintf(stderr, "\nfw_host: safety inputs %s\n",
            h->cfg.auth ? "authenticated (HMAC-SHA256)" : "NOT authenticated (--insecure-no-auth)");
}

/* Manifest: on the bus once, and the record's first event. */
static int start_record(app_t *a, const opts_t *o, const fw_scenario_t *sc, int argc, char **argv)
{
    const size_t n_commit = strlen(o->git_commit);
    const int dirty = (n_commit > 6u) && (strcmp(o->git_commit + n_commit - 6u, "-dirty") == 0);
    static char flat[32768]; /* with overlays: the scenario as run, one text (replay reads it) */
    if (o->n_overlays > 0u && fw_scenario_write(sc, flat, sizeof flat) != 0) {
        fprintf(stderr, "fw_host: %s: the scenario as run does not fit the manifest\n", o->scenario);
        return -1;
    }
    const fwh_manifest_in_t mi = {o->run_id, o->git_commit, dirty, o->scenario, sc, &a->h.cfg, o->hal, argc, argv,
                                  (o->n_overlays > 0u) ? flat : NULL};
    uint8_t *man = NULL;
    const char *why = NULL;
    const int n = fwh_manifest_encode(&mi, &man, &why);
    if (n < 0) {
        fprintf(stderr, "fw_host: %s\n", why);
        return -1;
    }
    lcm_publish(a->lcm, HRC_CHANNEL_RUN_MANIFEST, man, (unsigned)n);
    int rc = 0;
    if (o->record != NULL) {
        if (fwh_record_open(&a->rec, o->record, (size_t)o->record_ring, man, n, (int)o->record_stall_ms, &why) != 0) {
            fprintf(stderr, "fw_host: %s: %s\n", o->record, why);
            rc = -1;
        } else {
            a->recording = true;
        }
    } else if (!o->quiet) {
        fprintf(stderr, "fw_host: warning: no flight record (--record FILE)\n");
    }
    free(man);
    return rc;
}

static int run(app_t *a, const opts_t *o, int64_t dt_us, double dt_s)
{
    const double t0 = now_s();
    double next_own_tick = 0.0;
    while (!g_stop) {
        if (lcm_handle_timeout(a->lcm, 1) < 0 && !g_stop) { /* a signal interrupts it: not a failure */
            fprintf(stderr, "fw_host: LCM receive failed\n");
            return 1;
        }
        const double now = now_s();
        if (!a->started) {
            if (now - t0 > o->startup_timeout) {
                fprintf(stderr, "fw_host: no PANDA_STATUS within %.1f s\n", o->startup_timeout);
                return 1;
            }
            continue;
        }
        const double gap = now - a->last_status_wall;
        if (gap > o->idle_exit) {
            break; /* the simulator (scenario) ended */
        }
        if (gap > o->status_timeout && now >= next_own_tick) {
            /* no robot state: tick on our own clock so the command becomes a hold */
            fwh_tick_without_status(&a->h, a->h.now_us + dt_us, &a->out);
            record_verdict(a, -1);
            publish(a);
            next_own_tick = now + dt_s;
        }
    }
    return 0;
}

int main(int argc, char **argv)
{
    opts_t o;
    if (parse(argc, argv, &o) != 0) {
        return 2;
    }
    static fw_scenario_t sc;
    char err[CFG_ERR_LEN];
    if (fw_scenario_load_overlays(o.scenario, o.overlays, o.n_overlays, (fw_real)o.period, &sc, err) != 0) {
        fprintf(stderr, "fw_host: %s\n", err);
        return 2;
    }
    /* skeleton messages are in the world frame: the scenario's sensor frame is W */
    sc.ctrl.safety.human.T_W_S = fw_tf_identity();
    static app_t a;
    const char *why = NULL;
    fwh_cfg_t checks;
    fwh_cfg_default(&checks);
    checks.skeleton_source = (int32_t)o.skel_source;
    checks.cell_id = (int32_t)o.cell_id;
    checks.seq_window = (uint32_t)o.seq_window;
    if (o.key != NULL) {
        char kwhy[300];
        if (hrc_auth_load_key(o.key, checks.key, kwhy, sizeof kwhy) != 0) {
            fprintf(stderr, "fw_host: %s\n", kwhy);
            return 2;
        }
        checks.auth = true;
    } else {
        fprintf(stderr, "fw_host: WARNING: --insecure-no-auth: safety inputs are NOT authenticated "
                        "(anyone on the bus can send a skeleton that releases a hold)\n");
    }
    if (fwh_init(&a.h, &sc, &checks, &why) != 0) {
        fprintf(stderr, "fw_host: %s: %s\n", o.scenario, why ? why : "controller refused the scenario");
        return 2;
    }
    a.lcm = lcm_create(o.url);
    if (a.lcm == NULL) {
        fprintf(stderr, "fw_host: cannot open LCM (%s)\n", o.url ? o.url : "default URL");
        return 1;
    }
    if (start_record(&a, &o, &sc, argc, argv) != 0) {
        lcm_destroy(a.lcm);
        return 2;
    }
    /* after the writer thread exists, so only the tick thread gets the real-time policy */
    if (o.rt_priority > 0 || o.cpu >= 0) {
        const fwh_rt_cfg_t rt = {o.rt_priority, o.cpu, o.rt_priority > 0};
        fwh_rt_state_t st;
        fwh_rt_apply(&rt, &st, stderr);
    }
    lcm_subscribe(a.lcm, HRC_CHANNEL_PANDA_STATUS, on_status, &a);
    lcm_subscribe(a.lcm, HRC_CHANNEL_HUMAN_SKELETON, on_skeleton, &a);
    lcm_subscribe(a.lcm, HRC_CHANNEL_TASK_COMMAND, on_task, &a);
    signal(SIGINT, on_signal);
    signal(SIGTERM, on_signal);
    const int64_t dt_us = (int64_t)((double)sc.ctrl.dt * 1e6 + 0.5);
    int rc = run(&a, &o, dt_us, (double)sc.ctrl.dt);
    if (!o.quiet) {
        print_counts(&a);
    }
    if (a.recording) {
        fwh_record_stats_t st;
        const int rrc = fwh_record_close(&a.rec, &st);
        fprintf(stderr,
                "fw_host: record %s: %lld events offered, %lld written, %lld dropped, ring high water %llu of %ld bytes%s\n",
                o.record, (long long)st.offered, (long long)st.written, (long long)st.dropped,
                (unsigned long long)st.ring_high_water, o.record_ring, st.write_error ? ", WRITE ERROR" : "");
        if (rrc != 0) {
            fprintf(stderr, "fw_host: the flight record is incomplete\n");
            rc = (rc != 0) ? rc : 3;
        }
    }
    lcm_destroy(a.lcm);
    return rc;
}
