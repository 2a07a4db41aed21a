/*
 * fwsim - the firmware on the kinematic plant in one process: no bus, deterministic, fast.
 * For what-if runs and parameter sweeps (issue 6).
 *
 *   fwsim --scenario FILE [--overlay FILE]... [--trace FILE] [--period 0.001] [--duration S]
 *         [--summary-json OUT] [--telemetry-csv OUT] [--ablate posture-only]
 *         [--ssm continuous|stop_only] [--print-scenario] [--quiet]
 *   fwsim --campaign-seed N [--set KEY=VALUE]... [--overlay FILE]... [--break KEY=VALUE]...
 *         [--summary-json OUT] [--telemetry-csv OUT] [--quiet]
 *
 * --overlay (repeatable, in order, at most 8): an ini fragment of scenario keys; with --scenario
 * over the scenario (fw_scenario_load_overlays, e.g. make calibrate's recommended.ini), with
 * --campaign-seed over the episode's keys (--set wins over it, as in fwcampaign).
 * --print-scenario writes the scenario as loaded, as one flat scenario text (fw_scenario_write),
 * and exits.
 *
 * --campaign-seed N runs the safety campaign's episode N (tools/fwcampaign: the same generator,
 * person, sensor effects, fault and loop as build/bin/fwcampaign, and its --set / --overlay /
 * --break scenario keys) so an episode can be looked at tick by tick; the CSV's d_true is
 * fwsim's ground truth (sim_truth.c), not the campaign oracles' (FCL).
 *
 * Options by getopt_long: a value follows its option or an '='; names spelled out in full.
 *
 * The same controller objects as the target (build/host/libfw.a), a virtual cycle counter
 * (tools/fwsim/hal_virtual.c) so the run is bit-reproducible, the person from the scenario's
 * trace file or its synthetic generator. Exit status: 0 run finished (completed or not: see the
 * summary), 2 usage or input error.
 */
#define _POSIX_C_SOURCE 200809L
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "campaign_run.h"
#include "fwsim_report.h"
#include "scenario.h"
#include "sim.h"
#include "trace_csv.h"

typedef struct {
    const char *scenario;
    const char *trace;
    const char *summary;
    const char *csv;
    double period;
    double duration;
    int ablate_posture_only;
    int quiet;
    int ssm; /* -1: the scenario's; else safety_ssm_t */
    const char *overlays[SCENARIO_OVERLAYS_MAX]; /* --overlay, in order */
    uint32_t n_overlays;
    int print_scenario;
    int campaign;                 /* --campaign-seed given */
    unsigned long long campaign_seed;
    settings_t *user;             /* --set (and, with --campaign-seed, the overlays under them) */
    settings_t *broken;           /* --break */
} options_t;

static void usage(FILE *f)
{
    fprintf(f, "usage: fwsim --scenario FILE [--overlay FILE]... [--trace FILE] [--period S] [--duration S]\n"
               "             [--summary-json OUT|-] [--telemetry-csv OUT] [--ablate posture-only]\n"
               "             [--ssm continuous|stop_only] [--print-scenario] [--quiet]\n"
               "       fwsim --campaign-seed N [--set KEY=VALUE]... [--overlay FILE]... [--break KEY=VALUE]...\n"
               "             [--summary-json OUT|-] [--telemetry-csv OUT] [--quiet]\n"
               "--overlay FILE: scenario keys over the scenario's or the episode's (repeatable, in order,\n"
               "at most 8); --print-scenario: write the scenario as loaded (one flat text) and exit.\n"
               "Runs the firmware closed loop on the kinematic plant (deterministic, no bus) and\n"
               "writes the per-tick telemetry CSV and the run summary JSON.\n");
}

/* A positive number for --period / --duration. */
static int positive(const char *name, const char *v, double *out)
{
    char *end = NULL;
    const double x = strtod(v, &end);
    if (end == v || *end != '\0' || !(x > 0.0)) {
        fprintf(stderr, "fwsim: --%s must be a positive number, not \"%s\"\n", name, v);
        return -1;
    }
    *out = x;
    return 0;
}

/* getopt_long also takes an unambiguous prefix ("--dur"); fwsim takes only full names. */
static int spelled_out(const char *typed, const char *name)
{
    const size_t n = strlen(name);
    return strncmp(typed, "--", 2) == 0 && strncmp(typed + 2, name, n) == 0 && (typed[2 + n] == '\0' || typed[2 + n] == '=');
}

enum {
    OPT_HELP = 256, OPT_QUIET, OPT_SCENARIO, OPT_TRACE, OPT_SUMMARY, OPT_CSV, OPT_PERIOD, OPT_DURATION, OPT_ABLATE, OPT_SSM,
    OPT_CAMPAIGN_SEED, OPT_SET, OPT_OVERLAY, OPT_BREAK, OPT_PRINT_SCENARIO
};

/* The text of an --overlay file into the settings. */
static int overlay(settings_t *s, const char *path)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        fprintf(stderr, "fwsim: cannot read %s\n", path);
        return -1;
    }
    static char text[65536];
    const size_t n = fread(text, 1, sizeof text - 1u, f);
    fclose(f);
    text[n] = '\0';
    char err[SETTINGS_ERR_LEN];
    if (settings_put_ini(s, path, text, err) != 0) {
        fprintf(stderr, "fwsim: %s\n", err);
        return -1;
    }
    return 0;
}

static int parse_args(int argc, char **argv, options_t *o)
{
    static const struct option longopts[] = {
        {"help", no_argument, NULL, OPT_HELP},
        {"quiet", no_argument, NULL, OPT_QUIET},
        {"scenario", required_argument, NULL, OPT_SCENARIO},
        {"trace", required_argument, NULL, OPT_TRACE},
        {"summary-json", required_argument, NULL, OPT_SUMMARY},
        {"telemetry-csv", required_argument, NULL, OPT_CSV},
        {"period", required_argument, NULL, OPT_PERIOD},
        {"duration", required_argument, NULL, OPT_DURATION},
        {"ablate", required_argument, NULL, OPT_ABLATE},
        {"ssm", required_argument, NULL, OPT_SSM},
        {"campaign-seed", required_argument, NULL, OPT_CAMPAIGN_SEED},
        {"set", required_argument, NULL, OPT_SET},
        {"overlay", required_argument, NULL, OPT_OVERLAY},
        {"break", required_argument, NULL, OPT_BREAK},
        {"print-scenario", no_argument, NULL, OPT_PRINT_SCENARIO},
        {NULL, 0, NULL, 0},
    };
    static settings_t user, broken;
    settings_init(&user);
    settings_init(&broken);
    memset(o, 0, sizeof *o);
    o->ssm = -1;
    o->user = &user;
    o->broken = &broken;
    char serr[SETTINGS_ERR_LEN];
    optind = 0; /* glibc: start afresh */
    opterr = 0; /* the messages are ours */
    for (;;) {
        const int at = (optind == 0) ? 1 : optind; /* the argument being parsed */
        int index = -1;
        const int c = getopt_long(argc, argv, "+:h", longopts, &index); /* +: no permutation */
        const char *typed = (at < argc) ? argv[at] : "";
        if (c == -1) {
            break;
        }
        if (c == '?') {
            fprintf(stderr, "fwsim: unknown option \"%s\"\n", typed);
            return -1;
        }
        if (c >= OPT_HELP && !spelled_out(typed, longopts[c - OPT_HELP].name)) {
            fprintf(stderr, "fwsim: unknown option \"%s\" (options are spelled out in full)\n", typed);
            return -1;
        }
        if (c == ':') {
            fprintf(stderr, "fwsim: %s needs a value\n", typed);
            return -1;
        }
        int rc = 0;
        switch (c) {
        case 'h':
        case OPT_HELP:
            usage(stdout);
            exit(0);
        case OPT_QUIET:
            o->quiet = 1;
            break;
        case OPT_SCENARIO:
            o->scenario = optarg;
            break;
        case OPT_TRACE:
            o->trace = optarg;
            break;
        case OPT_SUMMARY:
            o->summary = optarg;
            break;
        case OPT_CSV:
            o->csv = optarg;
            break;
        case OPT_PERIOD:
            rc = positive("period", optarg, &o->period);
            break;
        case OPT_DURATION:
            rc = positive("duration", optarg, &o->duration);
            break;
        case OPT_ABLATE:
            if (strcmp(optarg, "posture-only") != 0) {
                fprintf(stderr, "fwsim: --ablate knows only \"posture-only\", not \"%s\"\n", optarg);
                rc = -1;
            }
            o->ablate_posture_only = 1;
            break;
        case OPT_SSM:
            if (strcmp(optarg, "continuous") == 0) {
                o->ssm = (int)SAFETY_SSM_CONTINUOUS;
            } else if (strcmp(optarg, "stop_only") == 0) {
                o->ssm = (int)SAFETY_SSM_STOP_ONLY;
            } else {
                fprintf(stderr, "fwsim: --ssm is continuous or stop_only, not \"%s\"\n", optarg);
                rc = -1;
            }
            break;
        case OPT_CAMPAIGN_SEED: {
            char *end = NULL;
            o->campaign_seed = strtoull(optarg, &end, 10);
            if (end == optarg || *end != '\0' || optarg[0] == '-') {
                fprintf(stderr, "fwsim: --campaign-seed must be a non-negative integer, not \"%s\"\n", optarg);
                rc = -1;
            }
            o->campaign = 1;
            break;
        }
        case OPT_SET:
        case OPT_BREAK:
            if (settings_put_assignment((c == OPT_SET) ? o->user : o->broken, optarg, serr) != 0) {
                fprintf(stderr, "fwsim: %s\n", serr);
                rc = -1;
            }
            break;
        case OPT_OVERLAY:
            if (o->n_overlays >= SCENARIO_OVERLAYS_MAX) {
                fprintf(stderr, "fwsim: at most %u --overlay files\n", SCENARIO_OVERLAYS_MAX);
                rc = -1;
            } else {
                o->overlays[o->n_overlays++] = optarg;
            }
            break;
        case OPT_PRINT_SCENARIO:
            o->print_scenario = 1;
            break;
        default:
            rc = -1;
            break;
        }
        if (rc != 0) {
            return -1;
        }
    }
    if (o->campaign) {
        if (o->scenario != NULL || o->trace != NULL || o->period > 0.0 || o->duration > 0.0 || o->ablate_posture_only ||
            o->ssm >= 0 || o->print_scenario) {
            fprintf(stderr, "fwsim: --campaign-seed takes the scenario from the episode (--set KEY=VALUE changes it)\n");
            return -1;
        }
        /* the overlays under the --set keys (--set wins, as in fwcampaign) */
        static settings_t layered;
        settings_init(&layered);
        for (uint32_t i = 0u; i < o->n_overlays; i++) {
            if (overlay(&layered, o->overlays[i]) != 0) {
                return -1;
            }
        }
        if (settings_merge(&layered, o->user, serr) != 0) {
            fprintf(stderr, "fwsim: %s\n", serr);
            return -1;
        }
        *o->user = layered;
        return 0;
    }
    if (o->user->n > 0u || o->broken->n > 0u) {
        fprintf(stderr, "fwsim: --set and --break go with --campaign-seed\n");
        return -1;
    }
    if (optind < argc) {
        fprintf(stderr, "fwsim: unexpected argument \"%s\"\n", argv[optind]);
        return -1;
    }
    if (o->scenario == NULL) {
        fprintf(stderr, "fwsim: --scenario FILE is required\n");
        return -1;
    }
    return 0;
}

/* The person's true joint positions at time t [s] (fwsim's ground truth, sim_truth.c): the
 * synthetic person's exact pose, or the trace linearly interpolated between the two valid
 * frames around t (the firmware only gets the frames, at their times). false: none at t. */
static bool true_pose(const fw_scenario_t *sc, const trace_t *tr, double t, fw_vec3_t p_W[SAFETY_NUM_SKEL_JOINTS])
{
    if (sc->human == SCENARIO_HUMAN_SYNTHETIC) {
        sim_human_pose_W(&sc->synthetic, (fw_real)t, p_W);
        return true;
    }
    if (sc->human != SCENARIO_HUMAN_TRACE || tr->n == 0) {
        return false;
    }
    const double tl = t - (double)sc->trace_phase_s;
    size_t i = 0;
    while (i + 1 < tr->n && tr->frames[i + 1].t <= tl) {
        i++;
    }
    const trace_frame_t *a = &tr->frames[i];
    if (tl < a->t || !a->valid) {
        return false; /* before the trace, or in a gap of the tracker: not measured */
    }
    const trace_frame_t *b = (i + 1 < tr->n && tr->frames[i + 1].valid) ? &tr->frames[i + 1] : a;
    const double x = (b->t > a->t) ? (tl - a->t) / (b->t - a->t) : 0.0;
    if (i + 1 >= tr->n && tl > a->t + 0.1) {
        return false; /* the trace has ended */
    }
    for (int j = 0; j < (int)SAFETY_NUM_SKEL_JOINTS; j++) {
        p_W[j] = fw_v3((fw_real)(a->p_W[j][0] + x * (b->p_W[j][0] - a->p_W[j][0])),
                       (fw_real)(a->p_W[j][1] + x * (b->p_W[j][1] - a->p_W[j][1])),
                       (fw_real)(a->p_W[j][2] + x * (b->p_W[j][2] - a->p_W[j][2])));
    }
    return true;
}

/* --campaign-seed N: the campaign's episode N, tick by tick (telemetry CSV, summary). */
static int run_campaign_episode(const options_t *o)
{
    static campaign_run_t run;
    static settings_t firmware;
    char err[SETTINGS_ERR_LEN];
    firmware = *o->user;
    if (settings_merge(&firmware, o->broken, err) != 0) {
        fprintf(stderr, "fwsim: %s\n", err);
        return 2;
    }
    episode_t ep;
    episode_generate((uint64_t)o->campaign_seed, &ep);
    if (campaign_run_begin(&run, &ep, &firmware, err) != 0) {
        fprintf(stderr, "fwsim: campaign episode %llu: %s\n", o->campaign_seed, err);
        return 2;
    }
    FILE *csv = NULL;
    if (o->csv != NULL && (csv = fopen(o->csv, "w")) == NULL) {
        fprintf(stderr, "fwsim: cannot write %s\n", o->csv);
        return 2;
    }
    sim_metrics_t m;
    sim_metrics_init(&m, run.sc.ctrl.dt);
    sha256_t hash;
    sha256_init(&hash);
    fwsim_csv_header(csv, &hash);
    sim_body_radii_t radii;
    sim_truth_radii_default(&radii);
    campaign_tick_t tk;
    while (campaign_run_tick(&run, &tk)) {
        fw_vec3_t p_true[SAFETY_NUM_SKEL_JOINTS];
        fw_real q[FW_CTRL_NJ];
        for (uint32_t j = 0u; j < SAFETY_NUM_SKEL_JOINTS; j++) {
            p_true[j] = fw_v3((fw_real)tk.p_true[j][0], (fw_real)tk.p_true[j][1], (fw_real)tk.p_true[j][2]);
        }
        for (uint32_t i = 0u; i < FW_CTRL_NJ; i++) {
            q[i] = (fw_real)tk.q[i];
        }
        fw_real d_true = SAFETY_D_FAR;
        if (sim_truth_clearance(&radii, &run.sc.ctrl.T_W_B, q, p_true, &d_true) != FW_OK) {
            d_true = SAFETY_D_FAR;
        }
        sim_metrics_add(&m, &run.sc.ctrl, &tk.out.tel);
        sim_metrics_add_truth(&m, d_true);
        fwsim_csv_row(csv, &hash, &tk.out.tel, (double)d_true);
    }
    if (csv != NULL) {
        fclose(csv);
    }
    char hex[65];
    sha256_hex(&hash, hex);
    char name[64];
    snprintf(name, sizeof name, "campaign-seed-%llu", o->campaign_seed);
    if (o->summary != NULL && fwsim_write_summary(o->summary, name, &run.sc.ctrl, &m, hex) != 0) {
        fprintf(stderr, "fwsim: cannot write %s\n", o->summary);
        return 2;
    }
    if (!o->quiet) {
        fprintf(stderr, "fwsim: campaign episode %llu: S%u period %.3f s fault %s completed=%s holds=%u stops=%u faults=%u "
                "d_min=%.3f m d_true=%.3f m ticks=%u sha256=%.16s\n",
                o->campaign_seed, (unsigned)run.ep.scenario, run.ep.period_s, fault_kind_name(run.ep.fault),
                m.completed ? "yes" : "no", m.n_holds, m.n_stops, m.n_faults, (double)m.d_min, (double)m.d_true_min, m.ticks, hex);
    }
    return 0;
}

int main(int argc, char **argv)
{
    options_t o;
    if (parse_args(argc, argv, &o) != 0) {
        usage(stderr);
        return 2;
    }
    if (o.campaign) {
        return run_campaign_episode(&o);
    }
    static fw_scenario_t sc;
    char err[CFG_ERR_LEN];
    if (fw_scenario_load_overlays(o.scenario, o.overlays, o.n_overlays, (fw_real)o.period, &sc, err) != 0) {
        fprintf(stderr, "fwsim: %s\n", err);
        return 2;
    }
    if (o.print_scenario) {
        static char text[32768];
        if (fw_scenario_write(&sc, text, sizeof text) != 0) {
            fprintf(stderr, "fwsim: %s: the scenario does not fit in %zu bytes of text\n", o.scenario, sizeof text);
            return 2;
        }
        fputs(text, stdout);
        return 0;
    }
    if (o.ssm >= 0) {
        sc.ctrl.safety.sup.ssm = (safety_ssm_t)o.ssm; /* replaces the scenario's safety.ssm */
    }
    if (o.ablate_posture_only) {
        sc.ctrl.repulsion_enabled = false; /* posture only: no repulsion in the null space */
    }
    trace_t tr = {0, NULL};
    const char *trace_path = (o.trace != NULL) ? o.trace : ((sc.human == SCENARIO_HUMAN_TRACE) ? sc.trace : NULL);
    if (trace_path != NULL) {
        char terr[512];
        if (trace_load(trace_path, &tr, terr, sizeof terr) != 0) {
            fprintf(stderr, "fwsim: %s\n", terr);
            return 2;
        }
        sc.human = SCENARIO_HUMAN_TRACE;
        sc.ctrl.safety.human.tracking_enabled = true;
    }
    static fw_ctrl_t ctrl;
    const char *why = NULL;
    if (fw_ctrl_init(&ctrl, &sc.ctrl, &why) != FW_OK) {
        fprintf(stderr, "fwsim: %s: %s\n", o.scenario, why ? why : "controller refused the configuration");
        return 2;
    }
    FILE *csv = NULL;
    if (o.csv != NULL && (csv = fopen(o.csv, "w")) == NULL) {
        fprintf(stderr, "fwsim: cannot write %s\n", o.csv);
        return 2;
    }
    sim_plant_cfg_t pcfg = {sc.ctrl.dt, sc.servo_tau_s};
    sim_plant_t plant;
    sim_plant_init(&plant, sc.q0);
    sim_metrics_t m;
    sim_metrics_init(&m, sc.ctrl.dt);
    sha256_t hash;
    sha256_init(&hash);
    fwsim_csv_header(csv, &hash);
    const double duration = (o.duration > 0.0) ? o.duration : (double)sc.duration_s;
    const uint32_t n_ticks = (uint32_t)(duration / (double)sc.ctrl.dt + 0.5);
    uint32_t synth_seq = UINT32_MAX;
    sim_body_radii_t radii;
    sim_truth_radii_default(&radii);
    size_t next_frame = 0;
    for (uint32_t k = 0; k < n_ticks; k++) {
        const double t = (double)k * (double)sc.ctrl.dt;
        fw_ctrl_in_t in;
        safety_skeleton_t frame;
        sim_loop_input(&plant, (sc.human == SCENARIO_HUMAN_SYNTHETIC) ? &sc.synthetic : NULL, &synth_seq, k,
                       sc.ctrl.dt, &frame, &in);
        if (sc.human == SCENARIO_HUMAN_TRACE) {
            /* deliver the latest trace frame whose time (plus phase) has come */
            size_t due = next_frame;
            while (due < tr.n && tr.frames[due].t + (double)sc.trace_phase_s <= t + 1e-9) {
                due++;
            }
            if (due > next_frame) {
                trace_to_skeleton(&tr, due - 1, (double)sc.trace_phase_s, &frame);
                in.human = &frame;
                next_frame = due;
            }
        }
        /* ground truth of this instant: the robot where the firmware measured it */
        fw_vec3_t p_true[SAFETY_NUM_SKEL_JOINTS];
        fw_real d_true = SAFETY_D_FAR;
        if (true_pose(&sc, &tr, t, p_true) &&
            sim_truth_clearance(&radii, &sc.ctrl.T_W_B, plant.q, p_true, &d_true) != FW_OK) {
            d_true = SAFETY_D_FAR;
        }
        fw_ctrl_out_t out;
        (void)fw_ctrl_tick(&ctrl, &sc.ctrl, &in, &out);
        (void)sim_plant_step(&plant, &pcfg, out.q_cmd, out.dq_cmd);
        sim_metrics_add(&m, &sc.ctrl, &out.tel);
        sim_metrics_add_truth(&m, d_true);
        fwsim_csv_row(csv, &hash, &out.tel, (double)d_true);
    }
    if (csv != NULL) {
        fclose(csv);
    }
    char hex[65];
    sha256_hex(&hash, hex);
    if (o.summary != NULL && fwsim_write_summary(o.summary, o.scenario, &sc.ctrl, &m, hex) != 0) {
        fprintf(stderr, "fwsim: cannot write %s\n", o.summary);
        return 2;
    }
    if (!o.quiet) {
        fprintf(stderr, "fwsim: %s %s: ssm=%s completed=%s t=%.3f s holds=%u stops=%u approaches=%u faults=%u "
                "d_min=%.3f m d_true=%.3f m ticks=%u sha256=%.16s\n",
                sc.name, o.ablate_posture_only ? "(posture-only)" : "",
                (sc.ctrl.safety.sup.ssm == SAFETY_SSM_CONTINUOUS) ? "continuous" : "stop_only",
                m.completed ? "yes" : "no", (double)m.t_complete, m.n_holds, m.n_stops, m.n_approaches, m.n_faults,
                (double)m.d_min, (double)m.d_true_min, m.ticks, hex);
    }
    trace_free(&tr);
    return 0;
}
