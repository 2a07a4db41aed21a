/* tests/safety/test_tick.c - the whole safety chain (safety_step) as the controller calls it:
 * a person walking up to the robot stops it on the first conditioned sample at the stop radius;
 * every kind of bad input (robot state, skeleton frame, clock, target, IK, fault log, overruns,
 * configuration) ends in FAULT with its cause on that tick and never in motion; the stream going
 * quiet ends in FAULT STALE after exactly LAT_THR; S_p raises the stop radius when the robot
 * moves toward the person; no person (tracking disabled) tracks freely.
 * Timing by ticks only (T_c = 1 ms, frames every 10 ticks = 100 Hz). */
#include "test_support.h"

#include "person.h"
#include "safety.h"

#define DT_US INT64_C(1000)
#define FRAME_EVERY 10

static const fw_real Q0[PANDA_NUM_JOINTS] = {FW_R(0.0), FW_R(-0.3), FW_R(0.0), FW_R(-2.2),
                                             FW_R(0.0), FW_R(2.0), FW_R(0.785)};

typedef struct {
    safety_cfg_t cfg;
    safety_t s;
    safety_in_t in;
    safety_out_t out;
    int64_t k;          /* tick */
    uint32_t seq;
    fw_real px, py;     /* person's hip centre in W [m] */
    safety_skeleton_t frame;
} chain_t;

static void chain_init(chain_t *c)
{
    safety_cfg_default(&c->cfg, FW_R(0.001));
    c->cfg.human.T_W_S = fw_tf_identity(); /* world-frame skeletons (trace format) */
    assert_int_equal(safety_init(&c->s, &c->cfg), FW_OK);
    memset(&c->in, 0, sizeof c->in);
    memset(&c->out, 0, sizeof c->out);
    for (uint32_t i = 0; i < PANDA_NUM_JOINTS; i++) {
        c->in.q[i] = Q0[i];
    }
    c->in.target_valid = true;
    c->in.ik_ok = true;
    c->k = 0;
    c->seq = 1u;
    c->px = FW_R(0.5);
    c->py = FW_R(-2.0); /* 2 m in front of the table, on the -y side */
}

/* one tick; a fresh frame every FRAME_EVERY ticks when `frames` */
static void step(chain_t *c, bool frames)
{
    c->in.now_us = c->k * DT_US;
    c->in.frame = NULL;
    if (frames && (c->k % FRAME_EVERY) == 0) {
        fw_vec3_t p[SAFETY_NUM_SKEL_JOINTS];
        person_W(c->px, c->py, p);
        c->frame = frame_of(&c->cfg.human, p, c->seq++, c->in.now_us);
        c->in.frame = &c->frame;
    }
    assert_int_equal(safety_step(&c->s, &c->cfg, &c->in, &c->out), FW_OK);
    c->k++;
}

static void until_track(chain_t *c)
{
    int i = 0;
    do {
        step(c, true);
    } while (++i < 2000 && c->out.sup.mode != SAFETY_MODE_TRACK);
    assert_int_equal(c->out.sup.mode, SAFETY_MODE_TRACK);
    assert_true(c->out.sup.task_enabled);
}

/* TRACK or CAUTION: task motion allowed */
static void until_moving(chain_t *c)
{
    int i = 0;
    do {
        step(c, true);
    } while (++i < 2000 && !(c->out.sup.task_enabled && c->out.sup.mode != SAFETY_MODE_RECOVERY));
    assert_true(c->out.sup.task_enabled);
}

/* verifies: REQ-SUP-001, REQ-SUP-002 */
static void test_a_person_walking_up_stops_the_robot_on_the_first_sample_at_r_stop(void **state)
{
    (void)state;
    chain_t c;
    chain_init(&c);
    until_track(&c);
    bool stopped = false;
    for (int i = 0; i < 5000 && !stopped; i++) {
        c.py += FW_R(0.0012); /* 1.2 m/s toward the robot */
        step(&c, true);
        const double r_eff = 1e-6 * (double)c.out.sup.r_stop_eff_um;
        assert_true(c.out.d_cond <= c.out.dist.min.d); /* conditioning never delays */
        if ((double)c.out.d_cond <= r_eff) {
            stopped = true;
            assert_int_equal(c.out.sup.mode, SAFETY_MODE_HOLD);
            assert_int_equal(c.out.sup.cause, SAFETY_CAUSE_STOP);
            assert_false(c.out.sup.task_enabled);
            assert_true(c.out.sup.speed_scale == FW_R(0.0));
        } else {
            assert_true(c.out.sup.task_enabled); /* until that very sample */
        }
    }
    assert_true(stopped);
    /* hold-last-good between frames: the distance was measured on every tick */
    assert_true(c.out.dist.min.valid);
    printf("    stopped at d_cond = %.4f m (r_eff %.4f m), witness on link %u, human volume %u\n",
           (double)c.out.d_cond, 1e-6 * (double)c.out.sup.r_stop_eff_um, c.out.dist.min.link,
           c.out.dist.min.capsule);
}

typedef enum {
    BAD_Q_NAN, BAD_Q_RANGE, BAD_DQ_INF, BAD_DQ_RANGE, BAD_FRAME_NAN, BAD_FRAME_INVALID,
    BAD_FRAME_ORDER, BAD_FRAME_FUTURE, BAD_FRAME_MISSING, BAD_FRAME_JUMP, BAD_FRAME_RANGE,
    BAD_CLOCK, BAD_TARGET, BAD_IK, BAD_INTERNAL, BAD_COUNT
} bad_t;

static const safety_cause_t BAD_CAUSE[BAD_COUNT] = {
    SAFETY_CAUSE_ROBOT_STATE,   SAFETY_CAUSE_ROBOT_STATE,  SAFETY_CAUSE_ROBOT_STATE,
    SAFETY_CAUSE_ROBOT_STATE,   SAFETY_CAUSE_NONFINITE,    SAFETY_CAUSE_FRAME_INVALID,
    SAFETY_CAUSE_OUT_OF_ORDER,  SAFETY_CAUSE_TIME_RANGE,   SAFETY_CAUSE_MISSING_JOINT,
    SAFETY_CAUSE_BONE_JUMP,     SAFETY_CAUSE_BONE_RANGE,   SAFETY_CAUSE_TIME_RANGE,
    SAFETY_CAUSE_LOST_TARGET,   SAFETY_CAUSE_IK_FAIL,      SAFETY_CAUSE_INTERNAL,
};

static void inject(chain_t *c, bad_t b)
{
    fw_vec3_t p[SAFETY_NUM_SKEL_JOINTS];
    person_W(c->px, c->py, p);
    c->in.now_us = c->k * DT_US;
    c->frame = frame_of(&c->cfg.human, p, c->seq++, c->in.now_us);
    c->in.frame = NULL;
    switch (b) {
    case BAD_Q_NAN: c->in.q[2] = (fw_real)NAN; break;
    case BAD_Q_RANGE: c->in.q[3] = FW_R(0.5); break; /* joint 4 only goes to -0.07 rad */
    case BAD_DQ_INF: c->in.dq[0] = (fw_real)INFINITY; break;
    case BAD_DQ_RANGE: c->in.dq[1] = FW_R(10.0); break; /* 4.6 x the datasheet limit */
    case BAD_FRAME_NAN: c->frame.p_S[SAFETY_J_RW].v[0] = (fw_real)NAN; c->in.frame = &c->frame; break;
    case BAD_FRAME_INVALID: c->frame.valid = false; c->in.frame = &c->frame; break;
    case BAD_FRAME_ORDER: c->frame.seq = 1u; c->in.frame = &c->frame; break;
    case BAD_FRAME_FUTURE: c->frame.t_us += 1000000; c->in.frame = &c->frame; break;
    case BAD_FRAME_MISSING: c->frame.joint_mask &= ~(1u << SAFETY_J_HEAD); c->in.frame = &c->frame; break;
    case BAD_FRAME_JUMP:
        c->frame.p_S[SAFETY_J_LW].v[2] -= FW_R(0.2); /* forearm 0.2 m longer in one frame */
        c->in.frame = &c->frame;
        break;
    case BAD_FRAME_RANGE: c->frame.p_S[SAFETY_J_SC].v[1] = FW_R(1e6); c->in.frame = &c->frame; break;
    case BAD_CLOCK: c->in.now_us -= 5 * DT_US; break;
    case BAD_TARGET: c->in.target_valid = false; break;
    case BAD_IK: c->in.ik_ok = false; break;
    case BAD_INTERNAL: c->in.internal_fault = true; break;
    default: break;
    }
    assert_int_equal(safety_step(&c->s, &c->cfg, &c->in, &c->out), FW_OK);
    c->k++;
}

/* verifies: REQ-DAT-003, REQ-SUP-006 */
static void test_every_bad_input_ends_in_fault_with_its_cause_and_never_in_motion(void **state)
{
    (void)state;
    for (int b = 0; b < BAD_COUNT; b++) {
        chain_t c;
        chain_init(&c);
        c.py = FW_R(-1.0); /* in the caution band: repulsion active */
        c.cfg.sup.hold_policy = SAFETY_HOLD_RESHAPE;
        assert_int_equal(safety_init(&c.s, &c.cfg), FW_OK);
        until_moving(&c);
        if (b == 0) {
            printf("    person at y = -1.0 m: d = %.3f m, mode %s, |bias| %.3g rad/s\n",
                   (double)c.out.dist.min.d, safety_mode_name(c.out.sup.mode),
                   (double)fw_fabs(c.out.rep.dq_bias[0]) + (double)fw_fabs(c.out.rep.dq_bias[1]));
        }
        for (int i = 0; i < 300; i++) {
            step(&c, true);
        }
        double bias_before = 0.0;
        for (uint32_t j = 0; j < PANDA_NUM_JOINTS; j++) {
            bias_before += fabs((double)c.out.rep.dq_bias[j]);
        }
        inject(&c, (bad_t)b);
        if (c.out.sup.mode != SAFETY_MODE_FAULT || c.out.sup.cause != BAD_CAUSE[b]) {
            fail_msg("bad input %d: mode %s cause %s (data cause %s), expected FAULT %s", b,
                     safety_mode_name(c.out.sup.mode), safety_cause_name(c.out.sup.cause),
                     safety_cause_name(c.out.data_cause), safety_cause_name(BAD_CAUSE[b]));
        }
        assert_false(c.out.sup.task_enabled);
        assert_true(c.out.sup.speed_scale == FW_R(0.0) && c.out.sup.posture_gain == FW_R(0.0));
        /* the null-space bias does not grow on bad data: it decays */
        double bias_after = 0.0;
        for (uint32_t j = 0; j < PANDA_NUM_JOINTS; j++) {
            assert_true(fw_isfinite(c.out.rep.dq_bias[j]));
            bias_after += fabs((double)c.out.rep.dq_bias[j]);
        }
        assert_le(bias_after, bias_before + 1e-12);
        /* back to clean inputs: still no motion until FAULT clears, HOLD and release */
        chain_t *cc = &c;
        for (uint32_t i = 0; i < PANDA_NUM_JOINTS; i++) {
            cc->in.q[i] = Q0[i];
            cc->in.dq[i] = FW_R(0.0);
        }
        cc->in.target_valid = true;
        cc->in.ik_ok = true;
        cc->in.internal_fault = false;
        cc->k += 10; /* past any stamp of a bad frame */
        for (int i = 0; i < 60; i++) {
            step(cc, true);
            assert_false(cc->out.sup.task_enabled);
        }
        until_moving(cc);
    }
}

/* verifies: REQ-OVR-002 */
static void test_two_consecutive_overruns_fault_and_one_does_not(void **state)
{
    (void)state;
    chain_t c;
    chain_init(&c);
    until_track(&c);
    c.in.overrun = true;
    step(&c, true);
    assert_int_equal(c.out.sup.mode, SAFETY_MODE_TRACK);
    assert_true((c.out.sup.flags & SAFETY_FLAG_OVERRUN) != 0u);
    step(&c, true);
    assert_int_equal(c.out.sup.mode, SAFETY_MODE_FAULT);
    assert_int_equal(c.out.sup.cause, SAFETY_CAUSE_OVERRUN);
    assert_false(c.out.sup.task_enabled);
}

/* verifies: REQ-DAT-002 */
static void test_a_silent_stream_faults_after_exactly_lat_thr(void **state)
{
    (void)state;
    chain_t c;
    chain_init(&c);
    until_track(&c);
    while (c.k % FRAME_EVERY != 0) {
        step(&c, true);
    }
    step(&c, true); /* this tick carries the last frame, stamped now */
    const int64_t t_last = (c.k - 1) * DT_US;
    const int64_t lat_ticks = c.cfg.human.lat_thr_us / DT_US; /* 100 */
    for (int64_t i = 1; i <= lat_ticks; i++) {
        step(&c, false);
        assert_true(c.in.now_us - t_last == i * DT_US);
        if (c.out.sup.mode != SAFETY_MODE_TRACK || !c.out.sup.task_enabled) {
            fail_msg("hold-last-good ended early: %lld ticks after the last frame",
                     (long long)i);
        }
    }
    step(&c, false); /* age = LAT_THR + 1 tick */
    assert_int_equal(c.out.sup.mode, SAFETY_MODE_FAULT);
    assert_int_equal(c.out.sup.cause, SAFETY_CAUSE_STALE);
    assert_false(c.out.sup.task_enabled);
}

/* verifies: REQ-SP-002 */
static void test_moving_toward_the_person_raises_the_stop_radius_by_s_p(void **state)
{
    (void)state;
    chain_t c;
    chain_init(&c);
    c.px = FW_R(0.5);
    c.py = FW_R(-1.2);
    until_track(&c);
    /* the witness' velocity: turn joint 1 so that the arm swings toward -y (the person) */
    const fw_real w = FW_R(-0.5);
    c.in.dq[0] = w;
    step(&c, true);
    assert_true(c.out.sp.v_r > FW_R(0.0));
    assert_true(c.out.sp.S_p > c.cfg.sp.r_stop);
    assert_true((c.out.sup.flags & SAFETY_FLAG_SP_ACTIVE) != 0u);
    assert_true(c.out.sup.r_stop_eff_um > 250000);
    const fw_real v_toward = c.out.sp.v_r;
    c.in.dq[0] = -w; /* away from the person: much slower toward her (only a tangential part) */
    step(&c, true);
    printf("    joint 1 at 0.5 rad/s: v_r %.3f m/s toward the person, %.3f m/s turning away\n",
           (double)v_toward, (double)c.out.sp.v_r);
    assert_true(c.out.sp.v_r < FW_R(0.5) * v_toward);
    c.in.dq[0] = FW_R(0.0); /* at rest: the fixed radius again */
    step(&c, true);
    assert_true(c.out.sp.v_r == FW_R(0.0));
    assert_int_equal(c.out.sup.r_stop_eff_um, 250000);
}

static void test_without_a_person_the_robot_tracks_freely(void **state)
{
    (void)state;
    chain_t c;
    chain_init(&c);
    c.cfg.human.tracking_enabled = false;
    assert_int_equal(safety_init(&c.s, &c.cfg), FW_OK);
    for (int i = 0; i < 600; i++) {
        step(&c, false);
    }
    assert_int_equal(c.out.sup.mode, SAFETY_MODE_TRACK);
    assert_true(c.out.dist.min.d == SAFETY_D_FAR);
    assert_int_equal(c.out.data_cause, SAFETY_CAUSE_NONE);
}

/* verifies: REQ-SUP-009, REQ-DAT-003 */
static void test_an_inconsistent_configuration_is_refused_and_never_moves(void **state)
{
    (void)state;
    chain_t c;
    chain_init(&c);
    c.cfg.cond.dt = FW_R(0.002); /* a different period in one stage */
    assert_int_equal(safety_init(&c.s, &c.cfg), FW_ERR_ARG);
    c.in.now_us = 0;
    assert_int_equal(safety_step(&c.s, &c.cfg, &c.in, &c.out), FW_ERR_ARG);
    assert_int_equal(c.out.sup.mode, SAFETY_MODE_FAULT);
    assert_int_equal(c.out.sup.cause, SAFETY_CAUSE_CONFIG);
    assert_false(c.out.sup.task_enabled);
    chain_init(&c);
    c.cfg.sp.r_stop = FW_R(0.3); /* S_p and supervisor disagree on r_stop */
    assert_int_equal(safety_init(&c.s, &c.cfg), FW_ERR_ARG);
    chain_init(&c);
    c.cfg.sup.r_release = FW_R(0.2); /* release inside the stop band */
    assert_int_equal(safety_init(&c.s, &c.cfg), FW_ERR_ARG);
    /* each field of the chain's own checks, one at a time */
    for (int k = 0; k < 6; k++) {
        chain_init(&c);
        switch (k) {
        case 0: c.cfg.T_W_B.p.v[2] = (fw_real)NAN; break;   /* base pose not finite */
        case 1: c.cfg.dq_abs_max_scale = FW_R(0.0); break;  /* no plausible joint speed */
        case 2: c.cfg.q_tol = FW_R(-0.01); break;           /* negative joint-limit tolerance */
        case 3: c.cfg.dist.rho_r = FW_R(-0.01); break;      /* negative robot padding */
        case 4: c.cfg.dist.tau = FW_R(0.0); break;          /* smooth minimum without a scale */
        default: c.cfg.dist.tau = (fw_real)INFINITY; break;
        }
        if (safety_init(&c.s, &c.cfg) != FW_ERR_ARG) {
            fail_msg("case %d: safety_init accepted a broken configuration", k);
        }
    }
    for (int i = 0; i < 100; i++) {
        c.in.now_us = i * DT_US;
        assert_int_equal(safety_step(&c.s, &c.cfg, &c.in, &c.out), FW_ERR_ARG);
        assert_false(c.out.sup.task_enabled);
    }
}


/* verifies: REQ-SUP-012 */
static void test_inside_the_envelope_the_arm_stands_still_null_space_included(void **state)
{
    /* RESHAPE hold: posture and repulsion move the arm in the null space while the person is
     * near, and fade out over SAFETY_CONTACT_FADE as d_cond goes to 0 (campaign seed 1351) */
    (void)state;
    chain_t c;
    chain_init(&c);
    c.cfg.sup.hold_policy = SAFETY_HOLD_RESHAPE;
    assert_int_equal(safety_init(&c.s, &c.cfg), FW_OK);
    until_track(&c);
    bool reshaped = false, faded = false;
    int inside = 0;
    for (int i = 0; i < 20000 && inside < 300; i++) {
        c.py += FW_R(0.0003); /* 0.3 m/s toward the robot, into it */
        step(&c, true);
        const double d = (double)c.out.d_cond, g = (double)c.out.sup.posture_gain;
        fw_real bias = FW_R(0.0);
        for (uint32_t j = 0; j < PANDA_NUM_JOINTS; j++) {
            bias = fw_max(bias, fw_fabs(c.out.rep.dq_bias[j]));
        }
        if (c.out.sup.mode != SAFETY_MODE_HOLD) {
            continue;
        }
        if (d >= (double)SAFETY_CONTACT_FADE) {
            assert_close(g, (double)c.cfg.sup.gain_hold, 1e-12);
            reshaped = reshaped || (bias > FW_R(1e-3)); /* the null space does move out here */
        } else if (d > 0.0) {
            assert_true(g > 0.0 && g < (double)c.cfg.sup.gain_hold);
            faded = true;
        } else {
            assert_true(g == 0.0);
            inside++;
            if (inside > 200) { /* the bias' slew limit has long brought it to rest */
                assert_true(bias == FW_R(0.0));
            }
        }
    }
    assert_true(reshaped && faded && inside == 300);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_a_person_walking_up_stops_the_robot_on_the_first_sample_at_r_stop),
        cmocka_unit_test(test_inside_the_envelope_the_arm_stands_still_null_space_included),
        cmocka_unit_test(test_every_bad_input_ends_in_fault_with_its_cause_and_never_in_motion),
        cmocka_unit_test(test_two_consecutive_overruns_fault_and_one_does_not),
        cmocka_unit_test(test_a_silent_stream_faults_after_exactly_lat_thr),
        cmocka_unit_test(test_moving_toward_the_person_raises_the_stop_radius_by_s_p),
        cmocka_unit_test(test_without_a_person_the_robot_tracks_freely),
        cmocka_unit_test(test_an_inconsistent_configuration_is_refused_and_never_moves),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
