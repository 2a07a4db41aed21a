/* tests/safety/test_supervisor_props.c - properties of the supervisor over 100,000 seeded
 * random sequences (random configurations; distances dithering by a few micrometres around
 * every threshold, piecewise-constant runs of about the dwell lengths, random walks; injected
 * faults, overrun bursts, ack pulses and S_p stop radii). Checked on every tick:
 *  1. task_enabled is never true when d <= the effective stop radius, and then the mode is HOLD
 *     on that same tick (or FAULT when a fault is present or the machine already was in FAULT);
 *  2. a fault condition gives FAULT on that same tick, with the cause of the highest priority;
 *  3. HOLD -> RECOVERY only after T_release consecutive ticks in HOLD at d >= the effective
 *     release radius, with no fault;
 *  4. only the transitions of the state graph occur (monotonic escalation), each with a cause,
 *     and every de-escalation only after its dwell in the mode it leaves;
 *  5. no transition pair repeats faster than its dwell: the gap between two occurrences of
 *     A -> B is at least the shortest cycle through A -> B when every edge costs
 *     max(1, its dwell) ticks (computed here by Floyd-Warshall on the graph);
 *  6. outputs are in range: speed_scale in [0,1] and 0 unless task_enabled, task_enabled only in
 *     TRACK/CAUTION/RECOVERY, posture_gain >= 0 and 0 in FAULT;
 *  7. with ack required, FAULT -> HOLD only after an ack rising edge on a clean tick;
 *  8. the stop-go guard: a stop (TRACK, CAUTION or RECOVERY -> HOLD or FAULT) within
 *     t_restart ticks of the previous stop is released (HOLD -> RECOVERY) only after
 *     max(T_release, t_restart) ticks of clearance, so no three stops lie within t_restart
 *     ticks (t_restart > 0).
 * A failing sequence is printed (seed, configuration, the last ticks) before the test fails.
 * The supervisor is integer logic, so the float build checks the same things exactly.
 * verifies: REQ-SUP-001, REQ-SUP-002, REQ-SUP-003, REQ-SUP-005, REQ-SUP-006, REQ-SUP-007, REQ-SUP-008 */
#include "test_support.h"

#include "safety.h"

#define NSEQ 100000
#define MAXLEN 400
#define NM SAFETY_MODE_COUNT

typedef struct {
    int32_t d, r_in;
    safety_cause_t cause;
    bool target, ik, overrun, internal, ack;
} tick_in_t;

typedef struct {
    safety_sup_cfg_t cfg;
    int len;
    tick_in_t in[MAXLEN];
    safety_sup_out_t out[MAXLEN];
} seq_t;

static seq_t g_seq; /* large: static */
static uint64_t g_pair_count[NM][NM];

static void dump_and_fail(const seq_t *s, int idx, int k, const char *what)
{
    const safety_sup_cfg_t *c = &s->cfg;
    printf("FAILING SEQUENCE %d at tick %d: %s\n", idx, k, what);
    printf("  cfg: r_stop %d r_release %d r_caution %d h %d um; T_release %u T_caution %u T_rec %u "
           "T_fault_clear %u t_restart %u ticks; ack_required %d policy %d\n",
           c->r_stop_um, c->r_release_um, c->r_caution_um, c->h_caution_um, c->t_release_ticks,
           c->t_caution_ticks, c->t_rec_ticks, c->t_fault_clear_ticks, c->t_restart_ticks,
           c->fault_ack_required,
           (int)c->hold_policy);
    const int k0 = (k > 40) ? k - 40 : 0;
    for (int j = k0; j <= k && j < s->len; j++) {
        const tick_in_t *t = &s->in[j];
        const safety_sup_out_t *o = &s->out[j];
        printf("  %4d d=%7d r_in=%7d data=%-13s tgt=%d ik=%d ovr=%d int=%d ack=%d -> %-8s %-14s "
               "task=%d v=%.3f\n",
               j, t->d, t->r_in, safety_cause_name(t->cause), t->target, t->ik, t->overrun,
               t->internal, t->ack, safety_mode_name(o->mode), safety_cause_name(o->cause),
               o->task_enabled, (double)o->speed_scale);
    }
    fail_msg("supervisor property violated in sequence %d at tick %d: %s", idx, k, what);
}

/* ------------------------------------------------------------------ the test's own model */
static bool edge_allowed(safety_mode_t a, safety_mode_t b)
{
    static const bool E[NM][NM] = {
        /*            INIT   TRACK  CAUT   HOLD   RECOV  FAULT */
        /* INIT  */ {false, false, false, true, false, true},
        /* TRACK */ {false, false, true, true, false, true},
        /* CAUT  */ {false, true, false, true, false, true},
        /* HOLD  */ {false, false, false, false, true, true},
        /* RECOV */ {false, true, true, true, false, true},
        /* FAULT */ {false, false, false, true, false, false},
    };
    return E[a][b];
}

static uint32_t edge_dwell(const safety_sup_cfg_t *c, safety_mode_t a, safety_mode_t b)
{
    if (a == SAFETY_MODE_CAUTION && b == SAFETY_MODE_TRACK) return c->t_caution_ticks;
    if (a == SAFETY_MODE_HOLD && b == SAFETY_MODE_RECOVERY) return c->t_release_ticks;
    if (a == SAFETY_MODE_RECOVERY && (b == SAFETY_MODE_TRACK || b == SAFETY_MODE_CAUTION)) return c->t_rec_ticks;
    if (a == SAFETY_MODE_FAULT && b == SAFETY_MODE_HOLD) return c->t_fault_clear_ticks;
    return 0u;
}

/* min_gap[a][b]: shortest cycle through edge a->b, edges costing max(1, dwell) */
static void min_gaps(const safety_sup_cfg_t *c, uint64_t gap[NM][NM])
{
    const uint64_t INF = UINT64_MAX / 4u;
    uint64_t D[NM][NM];
    for (int i = 0; i < NM; i++) {
        for (int j = 0; j < NM; j++) {
            D[i][j] = edge_allowed(i, j) ? (uint64_t)(edge_dwell(c, i, j) > 1u ? edge_dwell(c, i, j) : 1u) : INF;
        }
    }
    for (int k = 0; k < NM; k++) {
        for (int i = 0; i < NM; i++) {
            for (int j = 0; j < NM; j++) {
                if (D[i][k] + D[k][j] < D[i][j]) {
                    D[i][j] = D[i][k] + D[k][j];
                }
            }
        }
    }
    for (int a = 0; a < NM; a++) {
        for (int b = 0; b < NM; b++) {
            const uint64_t w = edge_allowed(a, b) ? (edge_dwell(c, a, b) > 1u ? edge_dwell(c, a, b) : 1u) : INF;
            gap[a][b] = (w >= INF || D[b][a] >= INF) ? INF : w + D[b][a];
        }
    }
}

/* the fault condition of a tick in priority order (independent of the implementation) */
static safety_cause_t expected_fault(const tick_in_t *t, uint32_t overrun_run)
{
    if ((uint32_t)t->cause >= (uint32_t)SAFETY_CAUSE_COUNT || t->r_in < 0 ||
        (t->cause != SAFETY_CAUSE_NONE && !safety_cause_is_fault(t->cause))) {
        return SAFETY_CAUSE_INPUT_RANGE;
    }
    if (t->cause != SAFETY_CAUSE_NONE) return t->cause;
    if (t->internal) return SAFETY_CAUSE_INTERNAL;
    if (!t->target) return SAFETY_CAUSE_LOST_TARGET;
    if (!t->ik) return SAFETY_CAUSE_IK_FAIL;
    if (overrun_run >= 2u) return SAFETY_CAUSE_OVERRUN;
    return SAFETY_CAUSE_NONE;
}

/* ------------------------------------------------------------------------ generation */
static int32_t rnd_i(test_rng_t *r, int32_t lo, int32_t hi)
{
    return lo + (int32_t)test_rng_below(r, (uint32_t)(hi - lo + 1));
}

static void random_cfg(test_rng_t *r, safety_sup_cfg_t *c)
{
    safety_sup_params_t p;
    safety_sup_params_default(&p, FW_R(0.001));
    assert_int_equal(safety_sup_cfg_make(&p, c), FW_OK);
    if (test_rng_below(r, 8u) != 0u) { /* mostly random, sometimes the defaults */
        c->r_stop_um = rnd_i(r, 50000, 300000);
        c->r_release_um = c->r_stop_um + rnd_i(r, 1, 60000);
        c->r_caution_um = c->r_release_um + rnd_i(r, 1, 200000);
        c->h_caution_um = rnd_i(r, 1, 50000);
        c->t_release_ticks = (uint32_t)rnd_i(r, 1, 25);
        c->t_caution_ticks = (uint32_t)rnd_i(r, 1, 25);
        c->t_rec_ticks = (uint32_t)rnd_i(r, 1, 40);
        c->t_fault_clear_ticks = (uint32_t)rnd_i(r, 1, 25);
        c->t_restart_ticks = test_rng_below(r, 4u) ? (uint32_t)rnd_i(r, 1, 120) : 0u;
    }
    c->fault_ack_required = test_rng_below(r, 3u) == 0u;
    c->hold_policy = test_rng_below(r, 2u) ? SAFETY_HOLD_RESHAPE : SAFETY_HOLD_FREEZE;
    assert_int_equal(safety_sup_cfg_check(c), FW_OK);
}

static const safety_cause_t DATA_CAUSES[] = {
    SAFETY_CAUSE_STALE, SAFETY_CAUSE_NONFINITE, SAFETY_CAUSE_FRAME_INVALID, SAFETY_CAUSE_BONE_JUMP,
    SAFETY_CAUSE_OUT_OF_ORDER, SAFETY_CAUSE_NO_DATA, SAFETY_CAUSE_ROBOT_STATE,
    SAFETY_CAUSE_STOP /* not a fault cause: must read as INPUT_RANGE */, (safety_cause_t)200,
};

static void random_sequence(test_rng_t *r, seq_t *s)
{
    const safety_sup_cfg_t *c = &s->cfg;
    s->len = 20 + (int)test_rng_below(r, 180u);
    const int32_t thr[5] = {c->r_stop_um, c->r_release_um, c->r_caution_um,
                            c->r_caution_um + c->h_caution_um, c->r_stop_um / 2};
    const uint32_t style = test_rng_below(r, 4u);
    const uint32_t pf = test_rng_below(r, 3u); /* fault rate class: none, rare, frequent */
    const uint32_t fault_per_mille = (pf == 0u) ? 0u : ((pf == 1u) ? 3u : 40u);
    const bool sp_active = test_rng_below(r, 3u) == 0u;
    int32_t r_in = 0;
    int32_t level = thr[test_rng_below(r, 5u)];
    int run = 0;
    double walk = (double)rnd_i(r, 0, 600000);
    for (int k = 0; k < s->len; k++) {
        tick_in_t *t = &s->in[k];
        int32_t d = 0;
        switch (style) {
        case 0: /* dither by a few micrometres around one threshold, with rare jumps */
            if (test_rng_below(r, 50u) == 0u) {
                level = thr[test_rng_below(r, 5u)];
            }
            d = level + rnd_i(r, -3, 3);
            break;
        case 1: /* piecewise constant runs of about the dwell lengths, just either side */
            if (run <= 0) {
                level = thr[test_rng_below(r, 5u)] + rnd_i(r, -2, 2);
                run = (int)test_rng_below(r, 2u * c->t_release_ticks + 3u) + 1;
            }
            run--;
            d = level;
            break;
        case 2: /* random walk with mm steps */
            walk += test_rng_normal(r) * 3000.0;
            walk = fmin(fmax(walk, -50000.0), 700000.0);
            d = (int32_t)walk;
            break;
        default: /* Gaussian noise of 1 um .. 10 mm around a threshold */
            d = level + (int32_t)(test_rng_normal(r) * pow(10.0, (double)test_rng_below(r, 5u)));
            break;
        }
        t->d = d;
        if (sp_active && test_rng_below(r, 20u) == 0u) {
            r_in = c->r_stop_um + rnd_i(r, -20000, 150000);
        }
        t->r_in = sp_active ? r_in : 0;
        t->cause = SAFETY_CAUSE_NONE;
        t->target = true;
        t->ik = true;
        t->internal = false;
        t->overrun = (k > 0) && s->in[k - 1].overrun && test_rng_below(r, 2u) == 0u;
        t->ack = c->fault_ack_required && test_rng_below(r, 6u) == 0u;
        if (test_rng_below(r, 1000u) < fault_per_mille) {
            switch (test_rng_below(r, 7u)) {
            case 0: t->cause = DATA_CAUSES[test_rng_below(r, 9u)]; break;
            case 1: t->target = false; break;
            case 2: t->ik = false; break;
            case 3: t->overrun = true; break;
            case 4: t->internal = true; break;
            case 5: t->r_in = -1 - rnd_i(r, 0, 1000); break;
            default: t->cause = SAFETY_CAUSE_STALE; break;
            }
        }
    }
}

/* ----------------------------------------------------------------------------- check */
static void run_and_check(seq_t *s, int idx, uint64_t *transitions, uint64_t *holds_checked)
{
    const safety_sup_cfg_t *c = &s->cfg;
    uint64_t gap[NM][NM];
    min_gaps(c, gap);
    int64_t last_pair[NM][NM];
    for (int a = 0; a < NM; a++) {
        for (int b = 0; b < NM; b++) {
            last_pair[a][b] = -1; /* never occurred */
        }
    }
    safety_sup_state_t st;
    safety_sup_state_init(&st);
    safety_mode_t mode = SAFETY_MODE_INIT;
    int entry = 0;           /* tick at which `mode` was entered */
    int clear_run = 0;       /* consecutive clean ticks at d >= release radius since HOLD entry */
    int ack_ok = 0;          /* an ack rising edge on a clean tick since the last fault */
    bool ack_prev = false;
    uint32_t overrun_run = 0u;
    int64_t stop_at[2] = {-1000000, -1000000}; /* ticks of the last two stops (newest first) */
    bool guarded = false;                      /* the newest stop came within t_restart */
    for (int k = 0; k < s->len; k++) {
        const tick_in_t *t = &s->in[k];
        safety_sup_in_t in = {t->d, t->r_in, t->cause, t->target, t->ik, t->overrun, t->internal, t->ack, 0 /* r_caution_eff_um: unused with ssm = stop_only */};
        safety_sup_out_t *o = &s->out[k];
        if (safety_sup_step(c, &st, &in, &st, o) != FW_OK) {
            dump_and_fail(s, idx, k, "step returned an error on a valid configuration");
        }
        overrun_run = t->overrun ? overrun_run + 1u : 0u;
        const safety_cause_t ef = expected_fault(t, overrun_run);
        const int64_t r_eff = (t->r_in > c->r_stop_um) ? t->r_in : c->r_stop_um;
        const int64_t r_rel_a = r_eff + (c->r_release_um - c->r_stop_um);
        const int64_t r_rel = (r_rel_a > c->r_release_um) ? r_rel_a : c->r_release_um;
        const bool stop = (int64_t)t->d <= r_eff;
        const bool clean = (ef == SAFETY_CAUSE_NONE);
        const bool edge = t->ack && !ack_prev;
        ack_prev = t->ack;
        /* 1. stop band: no task, HOLD on this tick (FAULT if faulted or already in FAULT) */
        if (stop) {
            (*holds_checked)++;
            if (o->task_enabled || o->speed_scale != FW_R(0.0)) {
                dump_and_fail(s, idx, k, "task enabled inside the stop band");
            }
            const bool ok_mode = (o->mode == SAFETY_MODE_HOLD) ||
                                 (o->mode == SAFETY_MODE_FAULT && (!clean || mode == SAFETY_MODE_FAULT));
            if (!ok_mode) {
                dump_and_fail(s, idx, k, "stop band without HOLD on the same tick");
            }
        }
        /* 2. a fault condition: FAULT on this tick, with the expected cause */
        if (!clean) {
            if (o->mode != SAFETY_MODE_FAULT) {
                dump_and_fail(s, idx, k, "fault condition without FAULT on the same tick");
            }
            if (mode != SAFETY_MODE_FAULT && o->cause != ef) {
                dump_and_fail(s, idx, k, "FAULT entered with the wrong cause");
            }
            ack_ok = 0;
        } else if (edge) {
            ack_ok = 1;
        }
        if (mode == SAFETY_MODE_HOLD) { /* release clearance counts in HOLD after its entry */
            clear_run = (clean && (int64_t)t->d >= r_rel) ? clear_run + 1 : 0;
        }
        /* 6. outputs */
        if (!(o->speed_scale >= FW_R(0.0) && o->speed_scale <= FW_R(1.0)) ||
            (!o->task_enabled && o->speed_scale != FW_R(0.0)) ||
            (o->task_enabled && !(o->mode == SAFETY_MODE_TRACK || o->mode == SAFETY_MODE_CAUTION ||
                                  o->mode == SAFETY_MODE_RECOVERY)) ||
            !(o->posture_gain >= FW_R(0.0)) ||
            (o->mode == SAFETY_MODE_FAULT && o->posture_gain != FW_R(0.0))) {
            dump_and_fail(s, idx, k, "output out of range");
        }
        if (o->mode != mode) {
            (*transitions)++;
            /* 4. the graph, a cause, and the dwell of de-escalations */
            if (!edge_allowed(mode, o->mode) || o->cause == SAFETY_CAUSE_NONE || o->from != mode) {
                dump_and_fail(s, idx, k, "transition not in the state graph, or without a cause");
            }
            if ((uint32_t)(k - entry) < edge_dwell(c, mode, o->mode)) {
                dump_and_fail(s, idx, k, "de-escalation before its dwell");
            }
            /* 3. release: T_release clean ticks at d >= r_release_eff in HOLD */
            if (mode == SAFETY_MODE_HOLD && o->mode == SAFETY_MODE_RECOVERY &&
                clear_run < (int)c->t_release_ticks) {
                dump_and_fail(s, idx, k, "HOLD -> RECOVERY without T_release of clearance");
            }
            /* 8. the stop-go guard */
            const bool task_mode = (mode == SAFETY_MODE_TRACK) || (mode == SAFETY_MODE_CAUTION) ||
                                   (mode == SAFETY_MODE_RECOVERY);
            if (task_mode && (o->mode == SAFETY_MODE_HOLD || o->mode == SAFETY_MODE_FAULT)) {
                if (c->t_restart_ticks > 0u && (k - stop_at[1]) <= (int64_t)c->t_restart_ticks) {
                    dump_and_fail(s, idx, k, "three stops within t_restart ticks");
                }
                guarded = (k - stop_at[0]) < (int64_t)c->t_restart_ticks;
                stop_at[1] = stop_at[0];
                stop_at[0] = k;
            }
            if (mode == SAFETY_MODE_HOLD && o->mode == SAFETY_MODE_RECOVERY) {
                if (guarded && clear_run < (int)c->t_restart_ticks) {
                    dump_and_fail(s, idx, k, "a stop soon after another released before t_restart");
                }
                guarded = false;
            }
            /* 7. ack */
            if (mode == SAFETY_MODE_FAULT && c->fault_ack_required && !ack_ok) {
                dump_and_fail(s, idx, k, "FAULT released without an ack");
            }
            /* 5. pair repetition */
            if (last_pair[mode][o->mode] >= 0 &&
                (uint64_t)(k - last_pair[mode][o->mode]) < gap[mode][o->mode]) {
                dump_and_fail(s, idx, k, "transition pair repeated faster than its dwell");
            }
            last_pair[mode][o->mode] = k;
            g_pair_count[mode][o->mode]++;
            mode = o->mode;
            entry = k;
            clear_run = 0;
            if (mode == SAFETY_MODE_FAULT) {
                ack_ok = 0;
            }
        } else if (o->cause != SAFETY_CAUSE_NONE || (o->flags & SAFETY_FLAG_TRANSITION)) {
            dump_and_fail(s, idx, k, "cause or transition flag without a transition");
        }
    }
}

static void test_supervisor_properties_hold_on_100k_random_sequences(void **state)
{
    (void)state;
    test_rng_t rng;
    uint64_t transitions = 0u, holds = 0u, ticks = 0u;
    for (int i = 0; i < NSEQ; i++) {
        test_rng_seed(&rng, 0x5e0000u + (uint64_t)i); /* one seed per sequence: reproducible */
        random_cfg(&rng, &g_seq.cfg);
        random_sequence(&rng, &g_seq);
        run_and_check(&g_seq, i, &transitions, &holds);
        ticks += (uint64_t)g_seq.len;
    }
    printf("    %d sequences, %llu ticks, %llu transitions, %llu stop-band ticks checked\n", NSEQ,
           (unsigned long long)ticks, (unsigned long long)transitions, (unsigned long long)holds);
    /* the generator really exercises the machine: every edge of the graph, many times */
    for (int a = 0; a < NM; a++) {
        for (int b = 0; b < NM; b++) {
            if (edge_allowed(a, b) && g_pair_count[a][b] < 100u) {
                fail_msg("transition %s -> %s occurred only %llu times", safety_mode_name(a),
                         safety_mode_name(b), (unsigned long long)g_pair_count[a][b]);
            }
        }
    }
    printf("    fewest occurrences of an edge: RECOVERY->CAUTION %llu, FAULT->HOLD %llu\n",
           (unsigned long long)g_pair_count[SAFETY_MODE_RECOVERY][SAFETY_MODE_CAUTION],
           (unsigned long long)g_pair_count[SAFETY_MODE_FAULT][SAFETY_MODE_HOLD]);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_supervisor_properties_hold_on_100k_random_sequences),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
