/*
 * bench_tick.c - host timing and instruction counts of the control tick (make bench, items 1
 * and 3 of issue 9). Prints key=value lines that bench/report.py turns into bench/results.md.
 *
 *   bench_tick time [TICKS [SEED]]   full tick (fw_ctrl_tick) timed with CLOCK_MONOTONIC around
 *                                    each call, then the stages timed alone on the same inputs
 *   bench_tick callgrind EPISODES MEASURE_PER_EPISODE [SEED]
 *                                    under valgrind --tool=callgrind --collect-atstart=no
 *                                    --toggle-collect=bench_tick_measured: one profile dump per
 *                                    measured tick (tick 0 of every episode + a seeded random
 *                                    subset of the others), one "cg ..." line per dump
 *   bench_tick smoke                 a few short episodes: the driver runs, the replay of the
 *                                    stages matches the tick (make test; prints N passed)
 *
 * The two timing passes are in bench_passes.c.
 */
#define _GNU_SOURCE
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <valgrind/callgrind.h>

#include "bench.h"
#include "bench_adv.h"

/* Entries of src (n per tick, run order) other than UINT32_MAX, optionally without the first
 * tick of each episode, copied into dst; returns how many. */
static uint64_t gather(const uint32_t *src, uint64_t n, uint32_t *dst, bool skip_start)
{
    uint64_t m = 0;
    for (uint64_t i = 0; i < n; i++) {
        if (src[i] != UINT32_MAX && !(skip_start && (i % BENCH_EPISODE_TICKS) == 0)) {
            dst[m++] = src[i];
        }
    }
    return m;
}

/* Indices of the n largest entries of x (descending). */
static int top_ticks(const uint32_t *x, uint64_t len, uint64_t *idx, int n)
{
    int have = 0;
    for (uint64_t i = 0; i < len; i++) {
        int pos = have;
        while (pos > 0 && x[idx[pos - 1]] < x[i]) {
            pos--;
        }
        if (pos >= n) {
            continue;
        }
        const int last = (have < n) ? have : n - 1;
        for (int j = last; j > pos; j--) {
            idx[j] = idx[j - 1];
        }
        idx[pos] = i;
        have = (have < n) ? have + 1 : n;
    }
    return have;
}

static void print_stats_of(const char *name, const uint32_t *src, uint64_t n, uint32_t *tmp, bool skip_start)
{
    const uint64_t m = gather(src, n, tmp, skip_start);
    const bench_stats_t s = bench_stats(tmp, m);
    bench_stats_print(name, &s);
}

static int cmd_time(uint64_t ticks, uint64_t seed)
{
    bench_run_t R;
    memset(&R, 0, sizeof R);
    R.episodes = (ticks + BENCH_EPISODE_TICKS - 1) / BENCH_EPISODE_TICKS;
    R.ticks = R.episodes * BENCH_EPISODE_TICKS;
    R.full = calloc(R.ticks, sizeof(uint32_t));
    R.self = calloc(R.ticks, sizeof(uint32_t));
    R.replay = calloc(R.ticks, sizeof(uint32_t));
    uint32_t *filtered = calloc(R.ticks, sizeof(uint32_t));
    const uint64_t n_clk = 200000;
    uint32_t *tmp = calloc((R.ticks > n_clk) ? R.ticks : n_clk, sizeof(uint32_t));
    bool ok = R.full && R.self && R.replay && filtered && tmp;
    for (int s = 0; s < ST_N; s++) {
        R.stage[s] = calloc(R.ticks, sizeof(uint32_t));
        ok = ok && R.stage[s];
    }
    if (!ok) {
        fprintf(stderr, "bench_tick: out of memory\n");
        return 1;
    }
    printf("pinned_cpu=%d\n", bench_pin_last_cpu());
    printf("seed=%llu\nepisodes=%llu\nepisode_ticks=%u\nticks=%llu\n", (unsigned long long)seed,
           (unsigned long long)R.episodes, BENCH_EPISODE_TICKS, (unsigned long long)R.ticks);
    printf("sizeof_ctrl=%zu\n", sizeof(fw_ctrl_t));

    /* what one timing pair costs (two clock_gettime calls back to back) */
    for (uint64_t i = 0; i < n_clk; i++) {
        const uint64_t t0 = bench_now_ns();
        const uint64_t t1 = bench_now_ns();
        tmp[i] = (uint32_t)(t1 - t0);
    }
    const bench_stats_t cs = bench_stats(tmp, n_clk);
    bench_stats_print("clock_pair", &cs);

    const uint32_t warm = (R.episodes < 20u) ? (uint32_t)R.episodes : 20u;
    printf("warm_episodes=%u\n", warm);
    const uint64_t t_start = bench_now_ns();
    if (!bench_run_full(&R, seed, warm) || !bench_run_stages(&R, seed, warm)) {
        fprintf(stderr, "bench_tick: fw_ctrl_init refused an episode\n");
        return 1;
    }
    printf("wall_s=%.2f\n", (double)(bench_now_ns() - t_start) * 1e-9);
    printf("bad_status=%llu\noverruns=%llu\n", (unsigned long long)R.bad_status, (unsigned long long)R.overruns);
    printf("same_inputs=%s\n", R.hash_full == R.hash_stage ? "yes" : "no");
    printf("replay_ticks=%llu\nreplay_mismatch=%llu\n", (unsigned long long)R.check_ticks,
           (unsigned long long)R.check_mismatch);
    for (int m = 0; m < SAFETY_MODE_COUNT; m++) {
        printf("mode.%s=%llu\n", safety_mode_name((safety_mode_t)m), (unsigned long long)R.mode_hist[m]);
    }
    static const char *const PH[8] = {"ACCEL", "CRUISE", "DECEL", "BRAKE", "HOLD", "DONE", "INVALID", "?"};
    for (int p = 0; p < 7; p++) {
        printf("phase.%s=%llu\n", PH[p], (unsigned long long)R.phase_hist[p]);
    }
    for (uint32_t s = 0; s <= IK_SVD_MAX_SWEEPS; s++) {
        if (R.sweep_hist[s] != 0u) {
            printf("sweeps.%u=%llu\n", s, (unsigned long long)R.sweep_hist[s]);
        }
    }

    /* the five slowest full ticks, and the same ticks' stages in the replay */
    uint64_t top[5];
    const int n_top = top_ticks(R.full, R.ticks, top, 5);
    for (int r = 0; r < n_top; r++) {
        const uint64_t b = top[r];
        const unsigned long long e = (unsigned long long)(b / BENCH_EPISODE_TICKS);
        const unsigned long long k = (unsigned long long)(b % BENCH_EPISODE_TICKS);
        if (R.stage[ST_SUM][b] == UINT32_MAX) {
            printf("slowest.%d=%u ns: episode %llu tick %llu (start tick: stages not replayed)\n", r, R.full[b], e, k);
        } else {
            printf("slowest.%d=%u ns: episode %llu tick %llu; same inputs replayed: stages %u ns "
                   "(kin %u, safety %u, task %u, ik %u)\n",
                   r, R.full[b], e, k, R.stage[ST_SUM][b], R.stage[ST_KIN][b], R.stage[ST_SAFETY][b],
                   R.stage[ST_TASK][b], R.stage[ST_IK][b]);
        }
    }
    print_stats_of("full", R.full, R.ticks, tmp, false);
    print_stats_of("full_nostart", R.full, R.ticks, tmp, true);
    print_stats_of("self", R.self, R.ticks, tmp, false);
    print_stats_of("replay", R.replay, R.ticks, tmp, false);
    /* Two measurements of the same work on the same inputs: OS preemption and interrupts rarely
     * hit both, so min(first, replay) per tick filters them out (the replay runs with warm
     * caches: the stages just touched the same data, so it is a slight underestimate). */
    for (uint64_t i = 0; i < R.ticks; i++) {
        filtered[i] = (R.full[i] < R.replay[i]) ? R.full[i] : R.replay[i];
    }
    print_stats_of("filtered", filtered, R.ticks, tmp, false);
    uint64_t top_f[5];
    const int n_top_f = top_ticks(filtered, R.ticks, top_f, 5);
    for (int r = 0; r < n_top_f; r++) {
        const uint64_t b = top_f[r];
        printf("filtered_slowest.%d=%u ns: episode %llu tick %llu (first pass %u ns, replay %u ns)\n", r, filtered[b],
               (unsigned long long)(b / BENCH_EPISODE_TICKS), (unsigned long long)(b % BENCH_EPISODE_TICKS), R.full[b],
               R.replay[b]);
    }
    free(filtered);
    free(R.replay);
    for (int s = 0; s < ST_N; s++) {
        print_stats_of(BENCH_STAGE_NAME[s], R.stage[s], R.ticks, tmp, false);
    }
    free(tmp);
    free(R.full);
    free(R.self);
    for (int s = 0; s < ST_N; s++) {
        free(R.stage[s]);
    }
    return 0;
}

/* ------------------------------------------------------------------- bench_tick callgrind */
void bench_tick_measured(bench_ep_t *ep);

/* The one function callgrind collects in (--toggle-collect=bench_tick_measured): the tick. */
__attribute__((noinline)) void bench_tick_measured(bench_ep_t *ep)
{
    ep->last_status = fw_ctrl_tick(&ep->ctrl, &ep->cfg, &ep->in, &ep->out);
}

static int cmd_callgrind(uint32_t episodes, uint32_t measure, uint64_t seed)
{
    static bench_ep_t ep;
    bench_hal_set(BENCH_CLOCK_STOPPED); /* no clock reads in the counts, no overruns */
    bench_rng_t pick;
    bench_rng_seed(&pick, seed ^ UINT64_C(0xc0ffee));
    uint32_t n = 0;
    for (uint32_t e = 0; e < episodes; e++) {
        if (!bench_ep_init(&ep, seed, e)) {
            fprintf(stderr, "bench_tick: fw_ctrl_init refused episode %u\n", e);
            return 1;
        }
        for (uint32_t k = 0; k < BENCH_EPISODE_TICKS; k++) {
            bench_ep_input(&ep);
            const bool measured = (k == 0u) || (bench_rng_u64(&pick) % BENCH_EPISODE_TICKS < measure - 1u);
            if (measured) {
                const uint32_t mode_before = (uint32_t)ep.ctrl.safety.sup.mode;
                bench_tick_measured(&ep);
                char name[48];
                snprintf(name, sizeof name, "e%u.k%u", e, k);
                CALLGRIND_DUMP_STATS_AT(name);
                const fw_ctrl_telemetry_t *t = &ep.out.tel;
                printf("cg e%u.k%u status=%d mode=%s from=%s phase=%u sweeps=%u rank=%u ik_flags=0x%x "
                       "sup_flags=0x%x monitors=0x%x d_min=%.4f human=%d cover=%.4f\n",
                       e, k, (int)ep.last_status, safety_mode_name((safety_mode_t)t->mode),
                       safety_mode_name((safety_mode_t)mode_before), t->traj_phase, ep.ctrl.ik.svd.sweeps,
                       (unsigned)(t->n_sigma), t->ik_flags, t->sup_flags, t->monitors, t->d_raw,
                       ep.in.human != NULL, bench_adv_coverage(&ep.ctrl.safety.robot, ep.ctrl.safety.human.cap));
                n++;
            } else {
                (void)bench_ep_tick(&ep);
            }
            bench_ep_plant(&ep);
        }
    }
    printf("cg_measured=%u\n", n);
    return 0;
}

/* ------------------------------------------------------------------------ bench_tick smoke */
static int g_pass, g_fail;

static void check(bool ok, const char *what)
{
    printf("%s %s\n", ok ? "ok  " : "FAIL", what);
    ok ? g_pass++ : g_fail++;
}

static int cmd_smoke(void)
{
    bench_run_t R;
    memset(&R, 0, sizeof R);
    R.episodes = 3;
    R.ticks = R.episodes * BENCH_EPISODE_TICKS;
    static uint32_t full[3 * BENCH_EPISODE_TICKS], self[3 * BENCH_EPISODE_TICKS], tmp[3 * BENCH_EPISODE_TICKS];
    static uint32_t replay[3 * BENCH_EPISODE_TICKS];
    static uint32_t st[ST_N][3 * BENCH_EPISODE_TICKS];
    R.full = full;
    R.self = self;
    R.replay = replay;
    for (int s = 0; s < ST_N; s++) {
        R.stage[s] = st[s];
    }
    check(bench_run_full(&R, 42u, 1u), "the full pass initialises and runs 3 S4 episodes");
    check(bench_run_stages(&R, 42u, 1u), "the stage pass replays them");
    check(R.bad_status == 0u, "every tick returns FW_OK");
    check(R.mode_hist[SAFETY_MODE_TRACK] + R.mode_hist[SAFETY_MODE_RECOVERY] > 0u,
          "the supervisor releases the motion (RECOVERY or TRACK ticks)");
    check(R.check_ticks == R.ticks - R.episodes && R.check_mismatch == 0u,
          "the stages timed alone give the tick's own outputs, every replayed tick");
    check(R.hash_full == R.hash_stage, "the replay (same overrun decisions) commands the bit-identical q_cmd stream");
    const uint64_t m = gather(R.full, R.ticks, tmp, false);
    const bench_stats_t s = bench_stats(tmp, m);
    check(m == R.ticks && s.median > 0.0 && s.median < 1e6, "full-tick times are measured (0 < median < 1 ms)");
    /* the adversarial set: the frames are accepted (no fault), every tick runs */
    bench_run_t A;
    memset(&A, 0, sizeof A);
    A.episodes = 1;
    A.ticks = BENCH_EPISODE_TICKS;
    A.full = full;
    A.self = self;
    A.replay = replay;
    for (int s = 0; s < ST_N; s++) {
        A.stage[s] = st[s];
    }
    bench_adversarial = true;
    const bool adv_ok = bench_run_full(&A, 42u, 0u);
    bench_adversarial = false;
    check(adv_ok && A.bad_status == 0u && A.mode_hist[SAFETY_MODE_FAULT] == 0u &&
              A.mode_hist[SAFETY_MODE_HOLD] == A.ticks,
          "an adversarial episode (person wrapped around the arm): every frame accepted, HOLD throughout");
    printf("bench-smoke: %d passed, %d failed\n", g_pass, g_fail);
    return g_fail == 0 ? 0 : 1;
}

static uint64_t arg_u64(const char *s, uint64_t def)
{
    if (s == NULL) {
        return def;
    }
    char *end = NULL;
    const unsigned long long v = strtoull(s, &end, 10);
    return (end != s && *end == '\0') ? (uint64_t)v : def;
}

int main(int argc, char **argv)
{
    const char *cmd = (argc > 1) ? argv[1] : "";
    const char *adv = getenv("BENCH_ADV");
    bench_adversarial = (adv != NULL) && (strcmp(adv, "1") == 0);
    if (strcmp(cmd, "smoke") != 0) {
        printf("adversarial=%d\n", bench_adversarial ? 1 : 0);
    }
    if (strcmp(cmd, "time") == 0) {
        return cmd_time(arg_u64(argc > 2 ? argv[2] : NULL, 1000000u), arg_u64(argc > 3 ? argv[3] : NULL, 1u));
    }
    if (strcmp(cmd, "callgrind") == 0) {
        const uint64_t e = arg_u64(argc > 2 ? argv[2] : NULL, 20u);
        const uint64_t m = arg_u64(argc > 3 ? argv[3] : NULL, 60u);
        if (e == 0 || m == 0 || m > BENCH_EPISODE_TICKS) {
            fprintf(stderr, "bench_tick callgrind: EPISODES >= 1, 1 <= MEASURE <= %u\n", BENCH_EPISODE_TICKS);
            return 2;
        }
        return cmd_callgrind((uint32_t)e, (uint32_t)m, arg_u64(argc > 4 ? argv[4] : NULL, 1u));
    }
    if (strcmp(cmd, "smoke") == 0) {
        return cmd_smoke();
    }
    fprintf(stderr, "usage: bench_tick time [TICKS [SEED]] | callgrind [EPISODES [MEASURE [SEED]]] | smoke\n");
    return 2;
}
