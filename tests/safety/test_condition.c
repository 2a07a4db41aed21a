/* tests/safety/test_condition.c - distance conditioning (§2.3.4 with docs/DESIGN.md §12.4): the
 * conditioned distance is never above the raw one (so a stop is never delayed), follows a
 * falling distance on the same sample, rejects short upward spikes, rises no faster than
 * v_rise_max, and restarts safely after invalid input. The filter only takes minima and adds
 * v_rise dt, so both builds are checked exactly (values are compared as fw_real). */
#include "test_support.h"

#include "safety.h"

static void cfg_make(safety_cond_cfg_t *c, uint32_t n, fw_real v)
{
    safety_cond_cfg_default(c, FW_R(0.001));
    c->n_debounce = n;
    c->v_rise_max = v;
}

static void test_conditioned_distance_is_never_above_the_raw_distance(void **state)
{
    (void)state;
    test_rng_t rng;
    test_rng_seed(&rng, 12345u);
    uint64_t checked = 0u;
    for (int s = 0; s < 20000; s++) {
        safety_cond_cfg_t cfg;
        cfg_make(&cfg, 1u + test_rng_below(&rng, SAFETY_DEBOUNCE_MAX),
                 (fw_real)test_rng_uniform(&rng, 0.1, 5.0));
        safety_cond_t c;
        assert_int_equal(safety_cond_init(&c, &cfg), FW_OK);
        fw_real raw = (fw_real)test_rng_uniform(&rng, 0.0, 1.0), prev_d = FW_R(1e9);
        for (int k = 0; k < 100; k++) {
            switch (test_rng_below(&rng, 4u)) {
            case 0: raw += (fw_real)(test_rng_normal(&rng) * 0.01); break;              /* walk */
            case 1: raw = (fw_real)test_rng_uniform(&rng, -0.1, 1.0); break;             /* jump */
            case 2: raw -= (fw_real)test_rng_uniform(&rng, 0.0, 0.02); break;            /* approach */
            default: raw = FW_R(0.25) + (fw_real)(1e-6 * (double)test_rng_below(&rng, 3u)); break;
            }
            const bool valid = test_rng_below(&rng, 200u) != 0u;
            fw_real d = FW_R(-1.0);
            const fw_status_t st = safety_cond_step(&c, &cfg, raw, valid, &d);
            assert_int_equal(st, valid ? FW_OK : FW_ERR_STATE);
            if (valid && !(d <= raw)) { /* (an invalid sample gives 0 and an error status) */
                fail_msg("sequence %d tick %d: conditioned %.17g > raw %.17g", s, k, (double)d, (double)raw);
            }
            /* a sample at or below the current conditioned value passes unchanged: no lag */
            if (valid && raw <= prev_d) {
                checked++;
                if (!(d == raw)) {
                    fail_msg("sequence %d tick %d: raw %.17g <= previous %.17g but conditioned %.17g",
                             s, k, (double)raw, (double)prev_d, (double)d);
                }
            }
            prev_d = valid ? d : FW_R(1e9);
        }
    }
    assert_true(checked > 100000u);
}

static void test_a_monotone_approach_passes_through_without_any_lag(void **state)
{
    (void)state;
    safety_cond_cfg_t cfg;
    cfg_make(&cfg, 5u, FW_R(1.0));
    safety_cond_t c;
    assert_int_equal(safety_cond_init(&c, &cfg), FW_OK);
    for (int k = 0; k < 500; k++) {
        const fw_real raw = FW_R(0.6) - FW_R(0.001) * (fw_real)k; /* 1 m/s toward the robot */
        fw_real d;
        assert_int_equal(safety_cond_step(&c, &cfg, raw, true, &d), FW_OK);
        assert_true(d == raw);
    }
}

static void test_an_upward_spike_shorter_than_the_window_is_ignored(void **state)
{
    (void)state;
    safety_cond_cfg_t cfg;
    cfg_make(&cfg, 3u, FW_R(1000.0)); /* rise limit out of the way: 1 m per tick */
    safety_cond_t c;
    assert_int_equal(safety_cond_init(&c, &cfg), FW_OK);
    fw_real d;
    for (int k = 0; k < 5; k++) {
        assert_int_equal(safety_cond_step(&c, &cfg, FW_R(0.3), true, &d), FW_OK);
    }
    /* a 2-sample glitch to 2 m (a limb lost by the tracker) does not release anything */
    assert_int_equal(safety_cond_step(&c, &cfg, FW_R(2.0), true, &d), FW_OK);
    assert_true(d == FW_R(0.3));
    assert_int_equal(safety_cond_step(&c, &cfg, FW_R(2.0), true, &d), FW_OK);
    assert_true(d == FW_R(0.3));
    assert_int_equal(safety_cond_step(&c, &cfg, FW_R(0.29), true, &d), FW_OK);
    assert_true(d == FW_R(0.29));
    /* a sustained rise is followed after n_debounce samples */
    for (int k = 0; k < 2; k++) {
        assert_int_equal(safety_cond_step(&c, &cfg, FW_R(0.5), true, &d), FW_OK);
        assert_true(d == FW_R(0.29));
    }
    assert_int_equal(safety_cond_step(&c, &cfg, FW_R(0.5), true, &d), FW_OK);
    assert_true(d == FW_R(0.5));
}

static void test_the_rise_is_limited_to_v_rise_max_dt_per_tick(void **state)
{
    (void)state;
    safety_cond_cfg_t cfg;
    cfg_make(&cfg, 1u, FW_R(2.0)); /* 2 mm per 1 ms tick */
    safety_cond_t c;
    assert_int_equal(safety_cond_init(&c, &cfg), FW_OK);
    fw_real d, prev;
    assert_int_equal(safety_cond_step(&c, &cfg, FW_R(0.25), true, &prev), FW_OK);
    int ticks = 0;
    do {
        assert_int_equal(safety_cond_step(&c, &cfg, FW_R(0.35), true, &d), FW_OK);
        assert_le(d - prev, 0.002 + TOL(1e-15, 1e-7));
        assert_true(d >= prev);
        prev = d;
        ticks++;
    } while (d < FW_R(0.35) && ticks < 1000);
    assert_true(ticks == 50 || ticks == 51); /* 0.10 m at 2 mm per tick (+1 for rounding of the sum) */
}

static void test_invalid_or_non_finite_input_restarts_the_filter_with_zero_out(void **state)
{
    (void)state;
    safety_cond_cfg_t cfg;
    cfg_make(&cfg, 4u, FW_R(1.0));
    safety_cond_t c;
    assert_int_equal(safety_cond_init(&c, &cfg), FW_OK);
    fw_real d;
    assert_int_equal(safety_cond_step(&c, &cfg, FW_R(0.4), true, &d), FW_OK);
    assert_int_equal(safety_cond_step(&c, &cfg, (fw_real)NAN, true, &d), FW_ERR_NANINF);
    assert_true(d == FW_R(0.0));
    assert_int_equal(safety_cond_step(&c, &cfg, (fw_real)INFINITY, true, &d), FW_ERR_NANINF);
    assert_true(d == FW_R(0.0));
    assert_int_equal(safety_cond_step(&c, &cfg, FW_R(0.4), false, &d), FW_ERR_STATE);
    assert_true(d == FW_R(0.0));
    /* the restart takes the raw value (still never above it) */
    assert_int_equal(safety_cond_step(&c, &cfg, FW_R(0.9), true, &d), FW_OK);
    assert_true(d == FW_R(0.9));
    /* bad configurations */
    safety_cond_cfg_t bad = cfg;
    bad.n_debounce = 0u;
    assert_int_equal(safety_cond_step(&c, &bad, FW_R(0.5), true, &d), FW_ERR_ARG);
    assert_true(d == FW_R(0.0));
    bad = cfg;
    bad.n_debounce = SAFETY_DEBOUNCE_MAX + 1u;
    assert_int_equal(safety_cond_init(&c, &bad), FW_ERR_ARG);
    bad = cfg;
    bad.v_rise_max = FW_R(0.0);
    assert_int_equal(safety_cond_init(&c, &bad), FW_ERR_ARG);
    bad = cfg;
    bad.dt = (fw_real)NAN;
    assert_int_equal(safety_cond_init(&c, &bad), FW_ERR_ARG);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_conditioned_distance_is_never_above_the_raw_distance),
        cmocka_unit_test(test_a_monotone_approach_passes_through_without_any_lag),
        cmocka_unit_test(test_an_upward_spike_shorter_than_the_window_is_ignored),
        cmocka_unit_test(test_the_rise_is_limited_to_v_rise_max_dt_per_tick),
        cmocka_unit_test(test_invalid_or_non_finite_input_restarts_the_filter_with_zero_out),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
