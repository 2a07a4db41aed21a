/* tests/safety/test_human.c - skeleton frames: world alignment, the capsule set, every
 * validation cause, hold-last-good up to exactly LAT_THR (also under random arrival gaps and
 * latencies), re-seeding of the bone reference after a lost track, clock errors, config checks.
 * Positions: 1e-12 m (double) / 1e-6 m (float); all timing is integer microseconds. */
#include "test_support.h"

#include <string.h>

#include "person.h"
#include "safety.h"

#define TOL_P TOL(1e-12, 1e-6)
#define DT_US INT64_C(1000)

static void setup(safety_human_cfg_t *cfg, safety_human_t *h)
{
    safety_human_cfg_default(cfg);
    assert_int_equal(safety_human_init(h, cfg), FW_OK);
    assert_int_equal(h->cause, SAFETY_CAUSE_NO_DATA);
}

static double vdist(fw_vec3_t a, fw_vec3_t b) { return (double)fw_v3_norm(fw_v3_sub(a, b)); }

static void test_default_alignment_is_the_thesis_mocap_transform(void **state)
{
    (void)state;
    safety_human_cfg_t cfg;
    safety_human_cfg_default(&cfg);
    /* §5.1.1: p_W = Rz(-135 deg) p + (-0.20, -0.40, 0.705); (1, 0, 0) -> (-0.9071, -1.1071, 0.705) */
    const fw_vec3_t p = fw_tf_apply(&cfg.T_W_S, fw_v3(FW_R(1.0), FW_R(0.0), FW_R(0.0)));
    assert_close(p.v[0], -0.20 - sqrt(0.5), TOL_P);
    assert_close(p.v[1], -0.40 - sqrt(0.5), TOL_P);
    assert_close(p.v[2], 0.705, TOL_P);
    const fw_vec3_t q = fw_tf_apply(&cfg.T_W_S, fw_v3(FW_R(0.0), FW_R(1.0), FW_R(2.0)));
    assert_close(q.v[0], -0.20 + sqrt(0.5), TOL_P); /* Rz(-135) (0,1,0) = (sin 135, cos 135, 0) */
    assert_close(q.v[1], -0.40 - sqrt(0.5), TOL_P);
    assert_close(q.v[2], 0.705 + 2.0, TOL_P);
}

static void test_a_valid_frame_gives_the_capsules_of_section_4_1_3(void **state)
{
    (void)state;
    safety_human_cfg_t cfg;
    safety_human_t h;
    setup(&cfg, &h);
    fw_vec3_t pw[SAFETY_NUM_SKEL_JOINTS];
    person_W(FW_R(0.3), FW_R(-0.6), pw);
    const safety_skeleton_t f = frame_of(&cfg, pw, 1u, 0);
    assert_int_equal(safety_human_update(&h, &cfg, &f, 0), FW_OK);
    assert_true(h.fresh);
    const struct {
        safety_hcap_t c;
        int a, b;
        double r;
    } want[] = {{SAFETY_HCAP_R_UPPER, SAFETY_J_RS, SAFETY_J_RE, 0.06},
                {SAFETY_HCAP_R_FORE, SAFETY_J_RE, SAFETY_J_RW, 0.05},
                {SAFETY_HCAP_L_UPPER, SAFETY_J_LS, SAFETY_J_LE, 0.06},
                {SAFETY_HCAP_L_FORE, SAFETY_J_LE, SAFETY_J_LW, 0.05},
                {SAFETY_HCAP_TORSO, SAFETY_J_ABD, SAFETY_J_SPINE, 0.17},
                {SAFETY_HCAP_HEAD, SAFETY_J_HEAD, SAFETY_J_HEAD, 0.12}};
    for (size_t i = 0; i < sizeof want / sizeof want[0]; i++) {
        const safety_capsule_t *c = &h.cap[want[i].c];
        assert_true(c->active);
        assert_le(vdist(c->a, pw[want[i].a]), TOL_P);
        assert_le(vdist(c->b, pw[want[i].b]), TOL_P);
        assert_close(c->radius, want[i].r, TOL(1e-15, 1e-7));
    }
    /* hand: 0.09 m beyond the wrist along elbow -> wrist, radius 0.12 (RE->RW is +y here) */
    const safety_capsule_t *rh = &h.cap[SAFETY_HCAP_R_HAND];
    assert_true(rh->active);
    assert_le(vdist(rh->a, fw_v3_add(pw[SAFETY_J_RW], fw_v3(FW_R(0.0), FW_R(0.09), FW_R(0.0)))), TOL_P);
    assert_close(rh->radius, 0.12, TOL(1e-15, 1e-7));
    assert_false(h.cap[SAFETY_HCAP_KEEPOUT].active); /* off by default */
    /* with the keep-out on: the 0.40 m diameter torso zone on HC-SC */
    cfg.keepout = true;
    safety_capsule_t cap[SAFETY_NUM_HUMAN_CAPSULES];
    safety_human_capsules(&cfg, pw, cap);
    assert_true(cap[SAFETY_HCAP_KEEPOUT].active);
    assert_close(cap[SAFETY_HCAP_KEEPOUT].radius, 0.20, TOL(1e-15, 1e-7));
    assert_le(vdist(cap[SAFETY_HCAP_KEEPOUT].a, pw[SAFETY_J_HC]), TOL_P);
    assert_le(vdist(cap[SAFETY_HCAP_KEEPOUT].b, pw[SAFETY_J_SC]), TOL_P);
    cfg.hand_spheres = false;
    safety_human_capsules(&cfg, pw, cap);
    assert_false(cap[SAFETY_HCAP_R_HAND].active || cap[SAFETY_HCAP_L_HAND].active);
}

/* accept a first good frame at t = 0, then present `bad` at t = 1 ms: expect `cause` */
static void expect_rejected(safety_skeleton_t bad, safety_cause_t cause)
{
    safety_human_cfg_t cfg;
    safety_human_t h;
    setup(&cfg, &h);
    fw_vec3_t pw[SAFETY_NUM_SKEL_JOINTS];
    person_W(FW_R(0.3), FW_R(-0.6), pw);
    const safety_skeleton_t good = frame_of(&cfg, pw, 10u, 0);
    assert_int_equal(safety_human_update(&h, &cfg, &good, 0), FW_OK);
    const safety_capsule_t before = h.cap[SAFETY_HCAP_R_FORE];
    assert_int_equal(safety_human_update(&h, &cfg, &bad, DT_US), FW_ERR_STATE);
    if (h.cause != cause || h.rejected != cause) {
        fail_msg("expected cause %s, got %s (rejected %s)", safety_cause_name(cause),
                 safety_cause_name(h.cause), safety_cause_name(h.rejected));
    }
    /* the rejected frame never replaces the last good one */
    assert_le(vdist(h.cap[SAFETY_HCAP_R_FORE].b, before.b), 0.0);
    assert_false(h.fresh);
    /* the cause stays latched on the following ticks, until a good frame arrives */
    assert_int_equal(safety_human_update(&h, &cfg, NULL, 2 * DT_US), FW_ERR_STATE);
    assert_int_equal(h.cause, cause);
    const safety_skeleton_t good2 = frame_of(&cfg, pw, 20u, 3 * DT_US);
    assert_int_equal(safety_human_update(&h, &cfg, &good2, 3 * DT_US), FW_OK);
    assert_int_equal(h.cause, SAFETY_CAUSE_NONE);
}

static void test_every_kind_of_bad_frame_is_rejected_with_its_cause(void **state)
{
    (void)state;
    safety_human_cfg_t cfg;
    safety_human_cfg_default(&cfg);
    fw_vec3_t pw[SAFETY_NUM_SKEL_JOINTS];
    person_W(FW_R(0.3), FW_R(-0.6), pw);
    const safety_skeleton_t ok = frame_of(&cfg, pw, 11u, DT_US);
    safety_skeleton_t f;
    f = ok; f.p_S[SAFETY_J_LE].v[1] = (fw_real)NAN;
    expect_rejected(f, SAFETY_CAUSE_NONFINITE);
    f = ok; f.p_S[SAFETY_J_HEAD].v[2] = (fw_real)INFINITY;
    expect_rejected(f, SAFETY_CAUSE_NONFINITE);
    f = ok; f.joint_mask &= ~(1u << SAFETY_J_RW);
    expect_rejected(f, SAFETY_CAUSE_MISSING_JOINT);
    f = ok; f.valid = false;
    expect_rejected(f, SAFETY_CAUSE_FRAME_INVALID);
    f = ok; f.seq = 9u; /* older sequence number */
    expect_rejected(f, SAFETY_CAUSE_OUT_OF_ORDER);
    f = ok; f.t_us = 0; /* same stamp as the previous frame */
    expect_rejected(f, SAFETY_CAUSE_OUT_OF_ORDER);
    f = ok; f.t_us = DT_US + cfg.future_tol_us + 1; /* from the future */
    expect_rejected(f, SAFETY_CAUSE_TIME_RANGE);
    f = ok; f.t_us = -5;
    expect_rejected(f, SAFETY_CAUSE_OUT_OF_ORDER);
    /* out of range: a 1 m forearm, a joint 50 m away */
    fw_vec3_t p2[SAFETY_NUM_SKEL_JOINTS];
    memcpy(p2, pw, sizeof p2);
    p2[SAFETY_J_RW] = fw_v3_add(pw[SAFETY_J_RE], fw_v3(FW_R(0.0), FW_R(1.0), FW_R(0.0)));
    expect_rejected(frame_of(&cfg, p2, 11u, DT_US), SAFETY_CAUSE_BONE_RANGE);
    memcpy(p2, pw, sizeof p2);
    for (int j = 0; j < (int)SAFETY_NUM_SKEL_JOINTS; j++) {
        p2[j].v[0] += FW_R(50.0);
    }
    expect_rejected(frame_of(&cfg, p2, 11u, DT_US), SAFETY_CAUSE_BONE_RANGE);
    /* a plausible but jumped bone: the right upper arm 0.15 m longer than a tick ago */
    memcpy(p2, pw, sizeof p2);
    const fw_vec3_t up = fw_v3_normalize(fw_v3_sub(pw[SAFETY_J_RE], pw[SAFETY_J_RS]), FW_R(1e-9));
    p2[SAFETY_J_RE] = fw_v3_axpy(pw[SAFETY_J_RE], FW_R(0.15), up);
    p2[SAFETY_J_RW] = fw_v3_axpy(pw[SAFETY_J_RW], FW_R(0.15), up);
    expect_rejected(frame_of(&cfg, p2, 11u, DT_US), SAFETY_CAUSE_BONE_JUMP);
}

static void test_small_bone_changes_duplicates_and_sequence_wrap_are_accepted(void **state)
{
    (void)state;
    safety_human_cfg_t cfg;
    safety_human_t h;
    setup(&cfg, &h);
    fw_vec3_t pw[SAFETY_NUM_SKEL_JOINTS];
    person_W(FW_R(0.3), FW_R(-0.6), pw);
    safety_skeleton_t f = frame_of(&cfg, pw, 0xFFFFFFFFu, 0);
    assert_int_equal(safety_human_update(&h, &cfg, &f, 0), FW_OK);
    /* 5 cm longer forearm: tracking noise, accepted; the sequence number wraps to 0 */
    pw[SAFETY_J_RW] = fw_v3_add(pw[SAFETY_J_RW], fw_v3(FW_R(0.0), FW_R(0.05), FW_R(0.0)));
    f = frame_of(&cfg, pw, 0u, DT_US);
    assert_int_equal(safety_human_update(&h, &cfg, &f, DT_US), FW_OK);
    assert_true(h.fresh);
    /* a resent frame (same sequence number) is ignored: not fresh, not a fault */
    assert_int_equal(safety_human_update(&h, &cfg, &f, 2 * DT_US), FW_OK);
    assert_false(h.fresh);
    assert_int_equal(h.rejected, SAFETY_CAUSE_NONE);
}

static void test_hold_last_good_lasts_exactly_lat_thr(void **state)
{
    (void)state;
    safety_human_cfg_t cfg;
    safety_human_t h;
    setup(&cfg, &h);
    fw_vec3_t pw[SAFETY_NUM_SKEL_JOINTS];
    person_W(FW_R(0.3), FW_R(-0.6), pw);
    const safety_skeleton_t f = frame_of(&cfg, pw, 1u, 0);
    assert_int_equal(safety_human_update(&h, &cfg, &f, 0), FW_OK);
    assert_true(cfg.lat_thr_us == INT64_C(100000)); /* LAT_THR = 0.1 s = 100 ticks of 1 ms */
    const int64_t n = cfg.lat_thr_us / DT_US;
    for (int64_t k = 1; k <= n; k++) {
        assert_int_equal(safety_human_update(&h, &cfg, NULL, k * DT_US), FW_OK);
        assert_true(h.cap[SAFETY_HCAP_TORSO].active); /* the last good capsules are kept */
    }
    assert_int_equal(safety_human_update(&h, &cfg, NULL, (n + 1) * DT_US), FW_ERR_STATE);
    assert_int_equal(h.cause, SAFETY_CAUSE_STALE);
    assert_true(h.age_us == (n + 1) * DT_US);
}

static void test_staleness_is_exact_under_random_gaps_and_latencies(void **state)
{
    (void)state;
    test_rng_t rng;
    test_rng_seed(&rng, 77u);
    for (int s = 0; s < 300; s++) {
        safety_human_cfg_t cfg;
        safety_human_t h;
        setup(&cfg, &h);
        fw_vec3_t pw[SAFETY_NUM_SKEL_JOINTS];
        person_W(FW_R(0.3), FW_R(-0.6), pw);
        uint32_t seq = 1u;
        int64_t t_good = -1, next = 0;
        bool latched = false;
        for (int64_t k = 0; k < 2000; k++) {
            const int64_t now = k * DT_US;
            const safety_skeleton_t *fp = NULL;
            safety_skeleton_t f;
            if (k == next) {
                /* a frame captured 0..30 ms ago (sometimes older than LAT_THR) */
                const int64_t lat = (int64_t)test_rng_below(&rng, 30000u) +
                                    ((test_rng_below(&rng, 20u) == 0u) ? 100000 : 0);
                f = frame_of(&cfg, pw, seq++, now - lat);
                fp = &f;
                next = k + 1 + (int64_t)test_rng_below(&rng, 140u);
            }
            (void)safety_human_update(&h, &cfg, fp, now);
            /* the model: accepted iff in order, >= 0 and not older than LAT_THR on arrival; a
             * rejected frame makes the data unusable until the next accepted one */
            if (fp != NULL) {
                if (fp->t_us >= 0 && fp->t_us > t_good && now - fp->t_us <= cfg.lat_thr_us) {
                    t_good = fp->t_us;
                    latched = false;
                } else {
                    latched = true;
                }
            }
            const bool usable = (t_good >= 0) && (now - t_good <= cfg.lat_thr_us) && !latched;
            if (usable != (h.cause == SAFETY_CAUSE_NONE)) {
                fail_msg("seq %d tick %lld: age %lld us, cause %s (rejected %s)", s, (long long)k,
                         (long long)(now - t_good), safety_cause_name(h.cause),
                         safety_cause_name(h.rejected));
            }
            /* and past LAT_THR without a rejection, the cause is STALE, not anything else */
            if (!latched && t_good >= 0 && now - t_good > cfg.lat_thr_us) {
                assert_int_equal(h.cause, SAFETY_CAUSE_STALE);
            }
        }
    }
}

static void test_after_a_lost_track_the_next_frame_reseeds_the_bone_reference(void **state)
{
    (void)state;
    safety_human_cfg_t cfg;
    safety_human_t h;
    setup(&cfg, &h);
    fw_vec3_t pw[SAFETY_NUM_SKEL_JOINTS], p2[SAFETY_NUM_SKEL_JOINTS];
    person_W(FW_R(0.3), FW_R(-0.6), pw);
    safety_skeleton_t f = frame_of(&cfg, pw, 1u, 0);
    assert_int_equal(safety_human_update(&h, &cfg, &f, 0), FW_OK);
    /* a different person: forearm 0.15 m longer */
    memcpy(p2, pw, sizeof p2);
    p2[SAFETY_J_RW] = fw_v3_add(pw[SAFETY_J_RW], fw_v3(FW_R(0.0), FW_R(0.15), FW_R(0.0)));
    f = frame_of(&cfg, p2, 2u, 50000);
    assert_int_equal(safety_human_update(&h, &cfg, &f, 50000), FW_ERR_STATE);
    assert_int_equal(h.cause, SAFETY_CAUSE_BONE_JUMP);
    /* past LAT_THR the track is lost; the same frame is then a fresh start */
    assert_int_equal(safety_human_update(&h, &cfg, NULL, 100001), FW_ERR_STATE);
    f = frame_of(&cfg, p2, 3u, 150000);
    assert_int_equal(safety_human_update(&h, &cfg, &f, 150000), FW_OK);
    assert_true(h.fresh);
}

static void test_tracking_disabled_gives_no_capsules_and_no_fault(void **state)
{
    (void)state;
    safety_human_cfg_t cfg;
    safety_human_t h;
    setup(&cfg, &h);
    cfg.tracking_enabled = false;
    assert_int_equal(safety_human_update(&h, &cfg, NULL, 5 * DT_US), FW_OK);
    assert_int_equal(h.cause, SAFETY_CAUSE_NONE);
    for (uint32_t c = 0; c < SAFETY_NUM_HUMAN_CAPSULES; c++) {
        assert_false(h.cap[c].active);
    }
}

static void test_a_clock_running_backwards_or_negative_is_a_time_fault(void **state)
{
    (void)state;
    safety_human_cfg_t cfg;
    safety_human_t h;
    setup(&cfg, &h);
    fw_vec3_t pw[SAFETY_NUM_SKEL_JOINTS];
    person_W(FW_R(0.3), FW_R(-0.6), pw);
    safety_skeleton_t f = frame_of(&cfg, pw, 1u, 10000);
    assert_int_equal(safety_human_update(&h, &cfg, &f, 10000), FW_OK);
    assert_int_equal(safety_human_update(&h, &cfg, NULL, 9000), FW_ERR_STATE);
    assert_int_equal(h.cause, SAFETY_CAUSE_TIME_RANGE);
    setup(&cfg, &h);
    assert_int_equal(safety_human_update(&h, &cfg, NULL, -1), FW_ERR_STATE);
    assert_int_equal(h.cause, SAFETY_CAUSE_TIME_RANGE);
}

static void test_bad_human_config_is_refused(void **state)
{
    (void)state;
    safety_human_cfg_t cfg;
    safety_human_t h;
    safety_human_cfg_default(&cfg);
    safety_human_cfg_t bad = cfg;
    bad.T_W_S.R.m[0][0] = FW_R(2.0); /* not a rotation */
    assert_int_equal(safety_human_init(&h, &bad), FW_ERR_ARG);
    assert_int_equal(h.cause, SAFETY_CAUSE_CONFIG);
    bad = cfg;
    bad.r_forearm = FW_R(-0.05);
    assert_int_equal(safety_human_cfg_check(&bad), FW_ERR_ARG);
    bad = cfg;
    bad.lat_thr_us = 0;
    assert_int_equal(safety_human_cfg_check(&bad), FW_ERR_ARG);
    bad = cfg;
    bad.T_W_S.p.v[2] = (fw_real)NAN;
    assert_int_equal(safety_human_cfg_check(&bad), FW_ERR_NANINF);
    assert_int_equal(safety_human_init(&h, &cfg), FW_OK);
    assert_int_equal(safety_human_update(&h, &bad, NULL, 0), FW_ERR_ARG);
    assert_int_equal(h.cause, SAFETY_CAUSE_CONFIG);
}

/* Tracking switched on at run time (after running without a person) with no frame yet is
 * NO_DATA, a fault cause, not "nobody there": the supervisor must not treat it as clean. */
static void test_tracking_switched_on_without_a_frame_is_no_data(void **state)
{
    (void)state;
    safety_human_cfg_t cfg;
    safety_human_cfg_default(&cfg);
    static safety_human_t h;
    cfg.tracking_enabled = false;
    assert_int_equal(safety_human_init(&h, &cfg), FW_OK);
    assert_int_equal(safety_human_update(&h, &cfg, NULL, 1000), FW_OK);
    assert_int_equal(h.cause, SAFETY_CAUSE_NONE); /* nobody in the cell */
    cfg.tracking_enabled = true;
    assert_int_equal(safety_human_update(&h, &cfg, NULL, 2000), FW_ERR_STATE);
    assert_int_equal(h.cause, SAFETY_CAUSE_NO_DATA);
    assert_true(h.age_us == 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_default_alignment_is_the_thesis_mocap_transform),
        cmocka_unit_test(test_a_valid_frame_gives_the_capsules_of_section_4_1_3),
        cmocka_unit_test(test_every_kind_of_bad_frame_is_rejected_with_its_cause),
        cmocka_unit_test(test_small_bone_changes_duplicates_and_sequence_wrap_are_accepted),
        cmocka_unit_test(test_hold_last_good_lasts_exactly_lat_thr),
        cmocka_unit_test(test_staleness_is_exact_under_random_gaps_and_latencies),
        cmocka_unit_test(test_after_a_lost_track_the_next_frame_reseeds_the_bone_reference),
        cmocka_unit_test(test_tracking_disabled_gives_no_capsules_and_no_fault),
        cmocka_unit_test(test_a_clock_running_backwards_or_negative_is_a_time_fault),
        cmocka_unit_test(test_bad_human_config_is_refused),
        cmocka_unit_test(test_tracking_switched_on_without_a_frame_is_no_data),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
