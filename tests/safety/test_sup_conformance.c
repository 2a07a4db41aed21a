/* tests/safety/test_sup_conformance.c - the spin model is the code: safety_sup_step (C) and the
 * Promela model's transition function (assurance/spin/supervisor.pml, translated to C by
 * assurance/spin/pml2c.py into sup_model_gen.h, committed; make verify checks it is current)
 * are driven with the same 1e6 seeded input sequences and must agree on every tick: mode,
 * transition cause, fault cause, task_enabled, the ack latch and every dwell counter (the
 * model's counters saturate at their threshold, so the C counter is compared as min(c, T)).
 *
 * The model sees the distances as the four bands of docs/DESIGN.md §8.8; the test computes them from
 * the concrete inputs by those formulas (restated here, not read back from the C):
 *   r_stop_eff    = max(r_stop, in.r_stop_eff)
 *   r_release_eff = max(r_release, r_stop_eff + (r_release - r_stop))
 *   stop  d <= r_stop_eff    clear  d >= r_release_eff
 *   caution  d < r_c    caution clear  d > r_c + h    (r_c = r_caution, or in.r_caution_eff in
 *                                                      CONTINUOUS SSM)
 * The generator must reach every edge of the mode graph with every cause it can carry (checked
 * at the end), so a generator that never leaves HOLD cannot pass for conformance.
 * verifies: REQ-VER-001
 * A mismatch prints the sequence's seed, configuration and last ticks. */
#include "test_support.h"

#include <string.h>

#include "safety.h"

#ifndef CONF_NSEQ
#if defined(__SANITIZE_ADDRESS__) || defined(__OPTIMIZE__) == 0
#define CONF_NSEQ 100000 /* the sanitizer and -O0 (coverage) builds: a tenth, same seeds */
#else
#define CONF_NSEQ 1000000
#endif
#endif
#define CONF_LEN 64
#define CONF_SEED 0x5eed17u

/* The model's constants: the thresholds of the sequence's configuration (the model takes them
 * as compile-time constants; here they are the variables of the current sequence). */
static int32_t g_t_rel, g_t_cau, g_t_rec, g_t_fc, g_t_rst;
#define T_REL g_t_rel
#define T_CAU g_t_cau
#define T_REC g_t_rec
#define T_FC g_t_fc
#define T_RST g_t_rst
#define T_RELMAX ((T_RST > T_REL) ? T_RST : T_REL)
#define OVR_FAULT 2
#define SAFETY_CAUSE_FIRST_FAULT SAFETY_CAUSE_NO_DATA
#include "sup_model_gen.h"

typedef struct {
    int32_t d, r_stop_in, r_caution_in;
    int32_t cause; /* any value, out-of-range ones included */
    bool target, ik, overrun, internal, ack;
} conf_in_t;

static int32_t rnd_i(test_rng_t *r, int32_t lo, int32_t hi)
{
    return lo + (int32_t)test_rng_below(r, (uint32_t)(hi - lo + 1));
}

static int32_t min_i(int32_t a, int32_t b) { return a < b ? a : b; }
static int64_t max_i64(int64_t a, int64_t b) { return a > b ? a : b; }

static void random_cfg(test_rng_t *r, safety_sup_cfg_t *c)
{
    safety_sup_params_t p;
    safety_sup_params_default(&p, FW_R(0.001));
    assert_int_equal(safety_sup_cfg_make(&p, c), FW_OK);
    c->r_stop_um = rnd_i(r, 50000, 300000);
    c->r_release_um = c->r_stop_um + rnd_i(r, 1, 60000);
    c->r_caution_um = c->r_release_um + rnd_i(r, 1, 200000);
    c->h_caution_um = rnd_i(r, 1, 50000);
    c->t_release_ticks = (uint32_t)rnd_i(r, 1, 6);
    c->t_caution_ticks = (uint32_t)rnd_i(r, 1, 6);
    c->t_rec_ticks = (uint32_t)rnd_i(r, 1, 8);
    c->t_fault_clear_ticks = (uint32_t)rnd_i(r, 1, 6);
    c->t_restart_ticks = (uint32_t)rnd_i(r, 0, 12); /* the stop-go guard, 0: off */
    c->fault_ack_required = test_rng_below(r, 2u) == 0u;
    c->hold_policy = test_rng_below(r, 2u) ? SAFETY_HOLD_RESHAPE : SAFETY_HOLD_FREEZE;
    c->ssm = test_rng_below(r, 2u) ? SAFETY_SSM_CONTINUOUS : SAFETY_SSM_STOP_ONLY;
    assert_int_equal(safety_sup_cfg_check(c), FW_OK);
}

/* One tick's inputs: distances held for runs near the thresholds (so the dwells complete),
 * rare fault inputs of every kind, overrun bursts and ack pulses. */
static void random_tick(test_rng_t *r, const safety_sup_cfg_t *c, int32_t *level, conf_in_t *t,
                        uint32_t fault_rate)
{
    const int32_t thr[6] = {c->r_stop_um, c->r_release_um, c->r_caution_um,
                            c->r_caution_um + c->h_caution_um, c->r_stop_um / 2,
                            c->r_caution_um + 300000};
    if (test_rng_below(r, 6u) == 0u) {
        *level = thr[test_rng_below(r, 6u)] + rnd_i(r, -2, 2);
    }
    t->d = *level;
    t->r_stop_in = (test_rng_below(r, 4u) == 0u) ? rnd_i(r, c->r_stop_um, c->r_caution_um) : 0;
    t->r_caution_in = rnd_i(r, 0, c->r_caution_um + 100000);
    if (test_rng_below(r, 400u) == 0u) {
        t->r_stop_in = -rnd_i(r, 1, 1000);
    }
    if (test_rng_below(r, 400u) == 0u) {
        t->r_caution_in = -rnd_i(r, 1, 1000);
    }
    t->cause = SAFETY_CAUSE_NONE;
    if (test_rng_below(r, 1000u) < fault_rate) {
        t->cause = rnd_i(r, 0, (int32_t)SAFETY_CAUSE_COUNT + 2);
    }
    t->target = test_rng_below(r, 1000u) >= fault_rate / 2u;
    t->ik = test_rng_below(r, 1000u) >= fault_rate / 2u;
    t->internal = test_rng_below(r, 1000u) < fault_rate / 2u;
    t->overrun = test_rng_below(r, 1000u) < fault_rate * 3u;
    t->ack = test_rng_below(r, 3u) == 0u;
}

static void model_inputs(const safety_sup_cfg_t *c, const conf_in_t *t, sup_model_t *m)
{
    const int64_t r_stop = max_i64(c->r_stop_um, t->r_stop_in);
    const int64_t r_rel = max_i64(c->r_release_um, r_stop + ((int64_t)c->r_release_um - c->r_stop_um));
    const int64_t r_c = (c->ssm == SAFETY_SSM_CONTINUOUS) ? t->r_caution_in : c->r_caution_um;
    m->i_stop = t->d <= r_stop;
    m->i_clear = t->d >= r_rel;
    m->i_caution = t->d < r_c;
    m->i_cclear = t->d > r_c + c->h_caution_um;
    m->i_dc = t->cause;
    m->i_neg_rs = t->r_stop_in < 0;
    m->i_neg_rc = t->r_caution_in < 0;
    m->i_internal = t->internal;
    m->i_target = t->target;
    m->i_ik = t->ik;
    m->i_overrun = t->overrun;
    m->i_ack = t->ack;
}

static void c_inputs(const conf_in_t *t, safety_sup_in_t *in)
{
    memset(in, 0, sizeof(*in));
    in->d_min_um = t->d;
    in->r_stop_eff_um = t->r_stop_in;
    in->r_caution_eff_um = t->r_caution_in;
    in->data_cause = (safety_cause_t)t->cause;
    in->target_valid = t->target;
    in->ik_ok = t->ik;
    in->overrun = t->overrun;
    in->internal_fault = t->internal;
    in->ack = t->ack;
}

/* The first field where C and model differ, or NULL. */
static const char *differs(const safety_sup_state_t *s, const safety_sup_out_t *o, const sup_model_t *m)
{
    if ((int32_t)s->mode != m->mode) return "mode";
    if ((int32_t)s->cause != m->cause) return "cause";
    if ((int32_t)s->fault_cause != m->fcause) return "fault_cause";
    if ((int32_t)o->cause != m->o_cause) return "out.cause";
    if ((int32_t)o->task_enabled != m->o_task) return "task_enabled";
    if ((int32_t)s->acked != m->acked) return "acked";
    if ((int32_t)s->ack_prev != m->ackp) return "ack_prev";
    if (min_i((int32_t)s->ticks_in_mode, T_REC) != m->tim) return "ticks_in_mode";
    if (min_i((int32_t)s->release_run, T_RELMAX) != m->rel) return "release_run";
    if ((int32_t)(s->since_stop < (uint32_t)T_RST ? s->since_stop : (uint32_t)T_RST) != m->since) return "since_stop";
    if ((int32_t)s->restart_guard != m->guard) return "restart_guard";
    if (min_i((int32_t)s->caution_run, T_CAU) != m->cc) return "caution_run";
    if (min_i((int32_t)s->clean_run, T_FC) != m->clean) return "clean_run";
    if (min_i((int32_t)s->overrun_run, OVR_FAULT) != m->ovr) return "overrun_run";
    return NULL;
}

static void dump(uint64_t seed, const safety_sup_cfg_t *c, const conf_in_t *ins, int k)
{
    printf("CONFORMANCE FAILURE: sequence seed 0x%llx, tick %d\n", (unsigned long long)seed, k);
    printf("  cfg: r_stop %d r_release %d r_caution %d h %d um; T_rel %u T_cau %u T_rec %u T_fc %u T_rst %u; "
           "ack_required %d ssm %d\n",
           c->r_stop_um, c->r_release_um, c->r_caution_um, c->h_caution_um, c->t_release_ticks,
           c->t_caution_ticks, c->t_rec_ticks, c->t_fault_clear_ticks, c->t_restart_ticks, c->fault_ack_required,
           (int)c->ssm);
    for (int j = (k > 12) ? k - 12 : 0; j <= k; j++) {
        const conf_in_t *t = &ins[j];
        printf("  %3d d=%7d r_stop_in=%7d r_c_in=%7d cause=%d tgt=%d ik=%d ovr=%d int=%d ack=%d\n", j,
               t->d, t->r_stop_in, t->r_caution_in, t->cause, t->target, t->ik, t->overrun,
               t->internal, t->ack);
    }
}

static void test_model_and_code_agree(void **state)
{
    (void)state;
    /* the model's range test assumes the fault causes are one run from FIRST_FAULT on */
    for (int c = 0; c < (int)SAFETY_CAUSE_COUNT; c++) {
        assert_int_equal(safety_cause_is_fault((safety_cause_t)c), c >= SAFETY_CAUSE_FIRST_FAULT);
    }
    static uint64_t edges[SAFETY_MODE_COUNT][SAFETY_MODE_COUNT][SAFETY_CAUSE_COUNT];
    memset(edges, 0, sizeof(edges));
    conf_in_t ins[CONF_LEN];
    uint64_t ticks = 0u;
    for (uint32_t q = 0u; q < (uint32_t)CONF_NSEQ; q++) {
        const uint64_t seed = ((uint64_t)CONF_SEED << 32) ^ q;
        test_rng_t r;
        test_rng_seed(&r, seed);
        safety_sup_cfg_t cfg;
        random_cfg(&r, &cfg);
        g_t_rel = (int32_t)cfg.t_release_ticks;
        g_t_cau = (int32_t)cfg.t_caution_ticks;
        g_t_rec = (int32_t)cfg.t_rec_ticks;
        g_t_fc = (int32_t)cfg.t_fault_clear_ticks;
        g_t_rst = (int32_t)cfg.t_restart_ticks;
        const uint32_t fr = test_rng_below(&r, 3u);
        const uint32_t fault_rate = (fr == 0u) ? 0u : ((fr == 1u) ? 10u : 80u); /* per mille */
        safety_sup_state_t s;
        safety_sup_state_init(&s);
        sup_model_t m;
        memset(&m, 0, sizeof(m));
        m.mode = SAFETY_MODE_INIT;
        m.since = g_t_rst; /* no stop yet: "long ago" */
        m.c_cont = cfg.ssm == SAFETY_SSM_CONTINUOUS;
        m.c_ackreq = cfg.fault_ack_required;
        int32_t level = cfg.r_caution_um + 300000;
        for (int k = 0; k < CONF_LEN; k++) {
            random_tick(&r, &cfg, &level, &ins[k], fault_rate);
            safety_sup_in_t in;
            c_inputs(&ins[k], &in);
            safety_sup_out_t out;
            const safety_mode_t from = s.mode;
            assert_int_equal(safety_sup_step(&cfg, &s, &in, &s, &out), FW_OK);
            model_inputs(&cfg, &ins[k], &m);
            sup_model_step(&m);
            const char *what = differs(&s, &out, &m);
            if (what != NULL) {
                dump(seed, &cfg, ins, k);
                fail_msg("C and model differ in %s at tick %d of seed 0x%llx: C mode %s cause %s, model "
                         "mode %d cause %d", what, k, (unsigned long long)seed, safety_mode_name(s.mode),
                         safety_cause_name(s.cause), (int)m.mode, (int)m.cause);
            }
            if (s.mode != from) {
                edges[from][s.mode][s.cause]++;
            }
            ticks++;
        }
    }
    /* every edge of the mode graph with every cause it carries (docs/DESIGN.md §8.8) was driven */
    static const struct {
        safety_mode_t a, b;
        safety_cause_t why;
    } NEED[] = {
        {SAFETY_MODE_INIT, SAFETY_MODE_HOLD, SAFETY_CAUSE_INIT_DONE},
        {SAFETY_MODE_INIT, SAFETY_MODE_HOLD, SAFETY_CAUSE_STOP},
        {SAFETY_MODE_TRACK, SAFETY_MODE_HOLD, SAFETY_CAUSE_STOP},
        {SAFETY_MODE_TRACK, SAFETY_MODE_CAUTION, SAFETY_CAUSE_CAUTION_ENTER},
        {SAFETY_MODE_CAUTION, SAFETY_MODE_HOLD, SAFETY_CAUSE_STOP},
        {SAFETY_MODE_CAUTION, SAFETY_MODE_TRACK, SAFETY_CAUSE_CAUTION_CLEAR},
        {SAFETY_MODE_HOLD, SAFETY_MODE_RECOVERY, SAFETY_CAUSE_RELEASE},
        {SAFETY_MODE_RECOVERY, SAFETY_MODE_HOLD, SAFETY_CAUSE_STOP},
        {SAFETY_MODE_RECOVERY, SAFETY_MODE_HOLD, SAFETY_CAUSE_RECOVERY_ABORT},
        {SAFETY_MODE_RECOVERY, SAFETY_MODE_TRACK, SAFETY_CAUSE_RECOVERY_DONE},
        {SAFETY_MODE_RECOVERY, SAFETY_MODE_CAUTION, SAFETY_CAUSE_RECOVERY_DONE},
        {SAFETY_MODE_FAULT, SAFETY_MODE_HOLD, SAFETY_CAUSE_FAULT_CLEARED},
    };
    for (size_t i = 0; i < sizeof(NEED) / sizeof(NEED[0]); i++) {
        if (edges[NEED[i].a][NEED[i].b][NEED[i].why] == 0u) {
            fail_msg("the generator never drove %s -> %s (%s)", safety_mode_name(NEED[i].a),
                     safety_mode_name(NEED[i].b), safety_cause_name(NEED[i].why));
        }
    }
    for (int c = SAFETY_CAUSE_FIRST_FAULT; c < (int)SAFETY_CAUSE_CONFIG; c++) {
        uint64_t n = 0u;
        for (int a = 0; a < (int)SAFETY_MODE_FAULT; a++) {
            n += edges[a][SAFETY_MODE_FAULT][c];
        }
        if (n == 0u) {
            fail_msg("the generator never drove a mode into FAULT with cause %s",
                     safety_cause_name((safety_cause_t)c));
        }
    }
    printf("conformance: %d sequences, %llu ticks: C and model agree on every tick\n", CONF_NSEQ,
           (unsigned long long)ticks);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_model_and_code_agree),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
