/* assurance/eva/eva_sup_main.c - the Frama-C EVA entry point for the supervisor's transition
 * function (issue 17 item 5; docs/eva.md). Not built into the firmware.
 *
 * One call of safety_sup_step from EVERY state and input its types allow, under the
 * preconditions the firmware guarantees at the supervisor's input (docs/DESIGN.md §4: distances
 * in int32 micrometres, timers in whole ticks, converted once; the configuration is one that
 * safety_sup_cfg_make accepted):
 *   - the state: any mode value (in range or corrupted), any cause values, counters anywhere in
 *     uint32 (saturating), any ack latch;
 *   - the inputs: d_min_um any int32 but INT32_MIN (safety_dist_to_um saturates at +-(2^31-1)),
 *     r_stop_eff_um and r_caution_eff_um any int32 (negative: INPUT_RANGE), data_cause any value
 *     of its enum's underlying int, the flags 0 or 1;
 *   - the configuration: 0 < r_stop < r_release < r_caution <= 10 m, 0 < h <= 1 m, every dwell
 *     1 .. 10^6 ticks, speeds and gains finite in [0, 10] (caution_speed_min in [0, 1]); and a
 *     second call with a configuration anywhere in its types (safety_sup_cfg_check refuses it:
 *     the FAULT/CONFIG path).
 * Since the state is arbitrary, one step covers every tick of every run.
 * verifies: REQ-VER-003 */
#include "__fc_builtin.h"
#include "safety.h"

static bool any_bool(void) { return Frama_C_interval(0, 1) != 0; }

/* corrupt: a mode value outside the enum (the FAULT/INTERNAL path) or one of the six */
static void any_state(safety_sup_state_t *s, bool corrupt)
{
    s->mode = corrupt ? (safety_mode_t)Frama_C_interval((int)SAFETY_MODE_COUNT, (int)SAFETY_MODE_COUNT + 3)
                      : (safety_mode_t)Frama_C_interval(0, (int)SAFETY_MODE_COUNT - 1);
    s->cause = (safety_cause_t)Frama_C_interval(0, (int)SAFETY_CAUSE_COUNT - 1);
    s->fault_cause = (safety_cause_t)Frama_C_interval(0, (int)SAFETY_CAUSE_COUNT - 1);
    s->ticks_in_mode = Frama_C_unsigned_int_interval(0u, UINT32_MAX);
    s->release_run = Frama_C_unsigned_int_interval(0u, UINT32_MAX);
    s->caution_run = Frama_C_unsigned_int_interval(0u, UINT32_MAX);
    s->clean_run = Frama_C_unsigned_int_interval(0u, UINT32_MAX);
    s->overrun_run = Frama_C_unsigned_int_interval(0u, UINT32_MAX);
    s->since_stop = Frama_C_unsigned_int_interval(0u, UINT32_MAX);
    s->restart_guard = any_bool();
    s->acked = any_bool();
    s->ack_prev = any_bool();
    s->transitions = Frama_C_unsigned_int_interval(0u, UINT32_MAX);
}

static void any_input(safety_sup_in_t *in)
{
    in->d_min_um = Frama_C_int_interval(INT32_MIN + 1, INT32_MAX);
    in->r_stop_eff_um = Frama_C_int_interval(INT32_MIN, INT32_MAX);
    in->r_caution_eff_um = Frama_C_int_interval(INT32_MIN, INT32_MAX);
    in->data_cause = (safety_cause_t)Frama_C_interval(0, (int)SAFETY_CAUSE_COUNT + 3);
    in->target_valid = any_bool();
    in->ik_ok = any_bool();
    in->overrun = any_bool();
    in->internal_fault = any_bool();
    in->ack = any_bool();
}

static fw_real any_real(double lo, double hi) { return (fw_real)Frama_C_double_interval(lo, hi); }

static void valid_cfg(safety_sup_cfg_t *c)
{
    c->r_stop_um = Frama_C_int_interval(1, 9999998);
    c->r_release_um = Frama_C_int_interval(c->r_stop_um + 1, 9999999);
    c->r_caution_um = Frama_C_int_interval(c->r_release_um + 1, 10000000);
    c->h_caution_um = Frama_C_int_interval(1, 1000000);
    c->t_release_ticks = Frama_C_unsigned_int_interval(1u, 1000000u);
    c->t_caution_ticks = Frama_C_unsigned_int_interval(1u, 1000000u);
    c->t_rec_ticks = Frama_C_unsigned_int_interval(1u, 1000000u);
    c->t_fault_clear_ticks = Frama_C_unsigned_int_interval(1u, 1000000u);
    c->t_restart_ticks = Frama_C_unsigned_int_interval(0u, 1000000u);
    c->fault_ack_required = any_bool();
    c->hold_policy = any_bool() ? SAFETY_HOLD_RESHAPE : SAFETY_HOLD_FREEZE;
    c->caution_speed_min = any_real(0.0, 1.0);
    c->gain_track = any_real(0.0, 10.0);
    c->gain_caution = any_real(0.0, 10.0);
    c->gain_hold = any_real(0.0, 10.0);
    c->ssm = any_bool() ? SAFETY_SSM_CONTINUOUS : SAFETY_SSM_STOP_ONLY;
}

static void any_cfg(safety_sup_cfg_t *c, bool t_rec_zero)
{
    c->r_stop_um = Frama_C_int_interval(INT32_MIN, INT32_MAX);
    c->r_release_um = Frama_C_int_interval(INT32_MIN, INT32_MAX);
    c->r_caution_um = Frama_C_int_interval(INT32_MIN, INT32_MAX);
    c->h_caution_um = Frama_C_int_interval(INT32_MIN, INT32_MAX);
    c->t_release_ticks = Frama_C_unsigned_int_interval(0u, UINT32_MAX);
    c->t_caution_ticks = Frama_C_unsigned_int_interval(0u, UINT32_MAX);
    c->t_rec_ticks = t_rec_zero ? 0u : Frama_C_unsigned_int_interval(1u, UINT32_MAX);
    c->t_fault_clear_ticks = Frama_C_unsigned_int_interval(0u, UINT32_MAX);
    c->t_restart_ticks = Frama_C_unsigned_int_interval(0u, UINT32_MAX);
    c->fault_ack_required = any_bool();
    c->hold_policy = (safety_hold_policy_t)Frama_C_interval(0, 3);
    c->caution_speed_min = any_real(-1e30, 1e30);
    c->gain_track = any_real(-1e30, 1e30);
    c->gain_caution = any_real(-1e30, 1e30);
    c->gain_hold = any_real(-1e30, 1e30);
    c->ssm = (safety_ssm_t)Frama_C_interval(0, 3);
}

/* Entry points (frama-c -main NAME): a configuration make accepted, and one from anywhere. Each
 * analyses the step once per case of a split whose cases together cover every value (EVA is not
 * relational: one call over the union would lose, e.g., that a mode that passed the range check
 * is one of the six). */
int eva_sup_valid_cfg(void)
{
    safety_sup_cfg_t cfg;
    safety_sup_state_t s, n;
    safety_sup_in_t in;
    safety_sup_out_t out;
    int rc = 0;
    for (int corrupt = 0; corrupt < 2; corrupt++) {
        valid_cfg(&cfg);
        any_state(&s, corrupt != 0);
        any_input(&in);
        rc |= (int)safety_sup_step(&cfg, &s, &in, &n, &out);
    }
    return rc;
}

/* The configuration anywhere in its types: t_rec_ticks == 0 (refused by the check) and >= 1
 * apart, for the same reason. */
int eva_sup_any_cfg(void)
{
    safety_sup_cfg_t cfg;
    safety_sup_state_t s, n;
    safety_sup_in_t in;
    safety_sup_out_t out;
    int rc = 0;
    for (int k = 0; k < 4; k++) {
        any_cfg(&cfg, (k & 1) != 0);
        any_state(&s, (k & 2) != 0);
        any_input(&in);
        rc |= (int)safety_sup_step(&cfg, &s, &in, &n, &out);
    }
    return rc;
}
