/*
 * safety_supervisor.c - the one supervisor state machine (§2.5, §4.4; docs/DESIGN.md §8 and §12.3-12.4).
 *
 * A pure function (next, out) = f(state, in, cfg) over integer micrometres and ticks. Each tick:
 *   1. fault conditions (priority FAULT > HOLD > CAUTION > TRACK): bad data (any upstream
 *      cause: stale, non-finite, invalid, out of order ...), an input out of range, the fault
 *      log, lost target, IK failure, a second consecutive overrun;
 *   2. the bands, with r_stop_eff = max(r_stop, S_p) and the release radius kept the same
 *      distance above it, r_release_eff = max(r_release, r_stop_eff + (r_release - r_stop)):
 *        stop     d <= r_stop_eff           (entered on this very sample: no dwell, docs/DESIGN.md §12.4)
 *        clear    d >= r_release_eff
 *        caution  d <  r_caution,   caution clear  d > r_caution + h
 *                 (SSM CONTINUOUS: r_caution_eff from the controller instead of r_caution: the
 *                 separation below which the task speed is limited, docs/DESIGN.md §13)
 *   3. the transition of the current mode (switch on the enum, table of per-mode outputs):
 *        any      -> FAULT     fault condition                                    (cause)
 *        INIT     -> HOLD      first clean tick                                   INIT_DONE/STOP
 *        TRACK    -> HOLD      stop;  TRACK -> CAUTION  caution                   STOP/CAUTION_ENTER
 *        CAUTION  -> HOLD      stop;  CAUTION -> TRACK  caution clear for T_caution ticks
 *        HOLD     -> RECOVERY  clear for T_release consecutive ticks in HOLD      RELEASE
 *        RECOVERY -> HOLD      stop, or no longer clear (the ramp is aborted)     STOP/RECOVERY_ABORT
 *                              (SSM CONTINUOUS: stop only; above the stop band the
 *                              controller's speed bound keeps the motion safe)
 *        RECOVERY -> TRACK|CAUTION  after T_rec ticks of ramp                     RECOVERY_DONE
 *        FAULT    -> HOLD      T_fault_clear consecutive clean ticks (+ an ack rising edge
 *                              on a clean tick when fault_ack_required)           FAULT_CLEARED
 *      so every way back to motion runs through HOLD's release dwell and the RECOVERY ramp
 *      (monotonic escalation), and every de-escalation needs a dwell counted in whole ticks in
 *      the mode it leaves (hysteresis + dwell: no chatter).
 *   4. outputs: task_enabled from the mode table AND'ed with "no fault and not in the stop
 *      band" (the final gate); speed_scale 1 in TRACK, a smooth distance map in CAUTION, the
 *      septic ramp in RECOVERY, 0 otherwise (SSM CONTINUOUS: 1 in CAUTION and the plain ramp in
 *      RECOVERY; the controller's speed bound k does the slowing).
 * With SSM CONTINUOUS the supervisor and the controller's bound agree: the controller computes
 * r_caution_eff from the same S_p and margins as its bound k, so d < r_caution_eff (CAUTION)
 * exactly where k < 1 (plus a 1 um rounding guard); TRACK always has k = 1.
 * FAULT release: a FAULT is a hold (task disabled, no reshaping: the data cannot be trusted).
 * It clears into HOLD once the inputs have been clean for T_fault_clear (default LAT_THR, as
 * §2.5.3 asks "integrity restored for T_stale"), and if configured only after an operator ack;
 * HOLD then applies the normal release conditions (docs/DESIGN.md §3: "released only after a clean tick
 * and the normal release conditions").
 */
#include "safety.h"

#include "fw_fault.h"

#define OVERRUNS_TO_FAULT 2u /* docs/DESIGN.md §3: two consecutive overruns -> FAULT */

typedef enum { SPEED_ZERO = 0, SPEED_ONE, SPEED_CAUTION, SPEED_RAMP } speed_kind_t;
typedef enum { GAIN_ZERO = 0, GAIN_TRACK, GAIN_CAUTION, GAIN_HOLD, GAIN_RAMP } gain_kind_t;

typedef struct {
    bool task;          /* task progression allowed in this mode (before the final gate) */
    speed_kind_t speed; /* speed_scale law */
    gain_kind_t gain;   /* posture_gain law */
} mode_row_t;

/* Per-mode outputs (§2.5.3): the task, speed and gain columns of SAFETY_MODE_LIST (safety.h). */
#define MODE_ROW_(name, task, speed, gain, moves) {(task), SPEED_##speed, GAIN_##gain},
static const mode_row_t MODE_TABLE[SAFETY_MODE_COUNT] = {SAFETY_MODE_LIST(MODE_ROW_)};
#undef MODE_ROW_

static uint32_t sat_inc(uint32_t x) { return (x < UINT32_MAX) ? (x + 1u) : x; }

void safety_sup_state_init(safety_sup_state_t *s)
{
    if (s == NULL) {
        return;
    }
    s->mode = SAFETY_MODE_INIT;
    s->cause = SAFETY_CAUSE_NONE;
    s->fault_cause = SAFETY_CAUSE_NONE;
    s->ticks_in_mode = 0u;
    s->release_run = 0u;
    s->caution_run = 0u;
    s->clean_run = 0u;
    s->overrun_run = 0u;
    s->acked = false;
    s->ack_prev = false;
    s->transitions = 0u;
}

/* The fault condition of this tick (NONE if clean); also advances the overrun counter. */
static safety_cause_t fault_condition(const safety_sup_cfg_t *cfg, const safety_sup_in_t *in,
                                      safety_sup_state_t *n)
{
    n->overrun_run = in->overrun ? sat_inc(n->overrun_run) : 0u;
    const uint32_t dc = (uint32_t)in->data_cause;
    if ((dc >= (uint32_t)SAFETY_CAUSE_COUNT) ||
        ((in->data_cause != SAFETY_CAUSE_NONE) && !safety_cause_is_fault(in->data_cause)) ||
        (in->r_stop_eff_um < 0) ||
        ((cfg->ssm == SAFETY_SSM_CONTINUOUS) && (in->r_caution_eff_um < 0))) {
        return SAFETY_CAUSE_INPUT_RANGE;
    }
    if (in->data_cause != SAFETY_CAUSE_NONE) {
        return in->data_cause;
    }
    if (in->internal_fault) {
        return SAFETY_CAUSE_INTERNAL;
    }
    if (!in->target_valid) {
        return SAFETY_CAUSE_LOST_TARGET;
    }
    if (!in->ik_ok) {
        return SAFETY_CAUSE_IK_FAIL;
    }
    if (n->overrun_run >= OVERRUNS_TO_FAULT) {
        return SAFETY_CAUSE_OVERRUN;
    }
    return SAFETY_CAUSE_NONE;
}

typedef struct {
    int64_t d;          /* [um] */
    int64_t r_stop;     /* effective stop radius [um] */
    int64_t r_release;  /* effective release radius [um] */
    int64_t r_caution;  /* caution radius in force [um] */
    bool stop, clear, caution, caution_clear;
} bands_t;

static bands_t bands_of(const safety_sup_cfg_t *cfg, const safety_sup_in_t *in)
{
    bands_t b;
    b.d = (int64_t)in->d_min_um;
    b.r_stop = (in->r_stop_eff_um > cfg->r_stop_um) ? (int64_t)in->r_stop_eff_um
                                                    : (int64_t)cfg->r_stop_um;
    const int64_t rel = b.r_stop + ((int64_t)cfg->r_release_um - (int64_t)cfg->r_stop_um);
    b.r_release = (rel > (int64_t)cfg->r_release_um) ? rel : (int64_t)cfg->r_release_um;
    b.stop = (b.d <= b.r_stop); /* safety: at or below the stop radius, on this sample */
    b.clear = (b.d >= b.r_release);
    b.r_caution = (cfg->ssm == SAFETY_SSM_CONTINUOUS) ? (int64_t)in->r_caution_eff_um
                                                      : (int64_t)cfg->r_caution_um;
    b.caution = (b.d < b.r_caution);
    b.caution_clear = (b.d > (b.r_caution + (int64_t)cfg->h_caution_um));
    return b;
}

/* The transition of mode `from` on a clean tick (no fault condition). */
static safety_mode_t transition(const safety_sup_cfg_t *cfg, const safety_sup_state_t *s,
                                const safety_sup_state_t *n, const bands_t *b, safety_cause_t *why)
{
    safety_mode_t to = s->mode;
    switch (s->mode) {
    case SAFETY_MODE_INIT:
        to = SAFETY_MODE_HOLD;
        *why = b->stop ? SAFETY_CAUSE_STOP : SAFETY_CAUSE_INIT_DONE;
        break;
    case SAFETY_MODE_TRACK:
        if (b->stop) {
            to = SAFETY_MODE_HOLD;
            *why = SAFETY_CAUSE_STOP;
        } else if (b->caution) {
            to = SAFETY_MODE_CAUTION;
            *why = SAFETY_CAUSE_CAUTION_ENTER;
        } else {
            /* stay */
        }
        break;
    case SAFETY_MODE_CAUTION:
        if (b->stop) {
            to = SAFETY_MODE_HOLD;
            *why = SAFETY_CAUSE_STOP;
        } else if (n->caution_run >= cfg->t_caution_ticks) {
            to = SAFETY_MODE_TRACK;
            *why = SAFETY_CAUSE_CAUTION_CLEAR;
        } else {
            /* stay */
        }
        break;
    case SAFETY_MODE_HOLD:
        if (!b->stop && (n->release_run >= cfg->t_release_ticks)) {
            to = SAFETY_MODE_RECOVERY;
            *why = SAFETY_CAUSE_RELEASE;
        }
        break;
    case SAFETY_MODE_RECOVERY:
        if (b->stop) {
            to = SAFETY_MODE_HOLD;
            *why = SAFETY_CAUSE_STOP;
        } else if (!b->clear && (cfg->ssm == SAFETY_SSM_STOP_ONLY)) {
            to = SAFETY_MODE_HOLD; /* §2.5.6: conditions failed during the ramp */
            *why = SAFETY_CAUSE_RECOVERY_ABORT;
        } else if (sat_inc(s->ticks_in_mode) >= cfg->t_rec_ticks) {
            to = b->caution ? SAFETY_MODE_CAUTION : SAFETY_MODE_TRACK;
            *why = SAFETY_CAUSE_RECOVERY_DONE;
        } else {
            /* stay: the ramp continues */
        }
        break;
    case SAFETY_MODE_FAULT:
        if ((n->clean_run >= cfg->t_fault_clear_ticks) && (!cfg->fault_ack_required || n->acked)) {
            to = SAFETY_MODE_HOLD;
            *why = SAFETY_CAUSE_FAULT_CLEARED;
        }
        break;
    case SAFETY_MODE_COUNT:
    default:
        to = SAFETY_MODE_FAULT; /* unreachable: the mode was range-checked */
        *why = SAFETY_CAUSE_INTERNAL;
        break;
    }
    return to;
}

/* Septic smoothstep s(x) = x^4 (35 - 84 x + 70 x^2 - 20 x^3): C3 (zero velocity, acceleration
 * and jerk at both ends), 0 -> 1. Evaluated as 1 - s(1 - x) on the upper half (s is point
 * symmetric about (1/2, 1/2)) so that it stays monotone in float near x = 1. */
static fw_real septic_half(fw_real u)
{
    const fw_real u2 = u * u;
    return u2 * u2 * (FW_R(35.0) + u * (FW_R(-84.0) + u * (FW_R(70.0) - FW_R(20.0) * u)));
}

static fw_real septic(fw_real x)
{
    const fw_real u = fw_clamp(x, FW_R(0.0), FW_R(1.0));
    return (u <= FW_R(0.5)) ? septic_half(u) : (FW_R(1.0) - septic_half(FW_R(1.0) - u));
}

/* CAUTION speed map (§2.5.3): caution_speed_min at the stop radius, 1 at r_caution, smooth. */
static fw_real caution_speed(const safety_sup_cfg_t *cfg, const bands_t *b)
{
    const fw_real lo = (fw_real)b->r_stop;
    const fw_real hi = (fw_real)cfg->r_caution_um;
    if (!(hi > lo)) {
        return cfg->caution_speed_min;
    }
    const fw_real sm = fw_smoothstep(((fw_real)b->d - lo) / (hi - lo));
    return cfg->caution_speed_min + (FW_R(1.0) - cfg->caution_speed_min) * sm;
}

static int32_t clamp_i32(int64_t x) { return (x > (int64_t)INT32_MAX) ? INT32_MAX : (int32_t)x; }

static void outputs(const safety_sup_cfg_t *cfg, const safety_sup_state_t *n, safety_mode_t from,
                    safety_cause_t why, safety_cause_t fault, const bands_t *b,
                    const safety_sup_in_t *in, safety_sup_out_t *out)
{
    const mode_row_t *row = &MODE_TABLE[n->mode];
    const bool reshape = (cfg->hold_policy == SAFETY_HOLD_RESHAPE);
    const fw_real ramp = septic((fw_real)n->ticks_in_mode / (fw_real)cfg->t_rec_ticks);
    const fw_real g_hold = reshape ? cfg->gain_hold : FW_R(0.0);
    out->mode = n->mode;
    out->from = from;
    out->cause = (n->mode != from) ? why : SAFETY_CAUSE_NONE;
    /* safety: the final gate - never task motion on a fault or inside the stop band */
    out->task_enabled = row->task && (fault == SAFETY_CAUSE_NONE) && !b->stop;
    const bool ssm = (cfg->ssm == SAFETY_SSM_CONTINUOUS); /* the controller's bound slows */
    fw_real speed = FW_R(0.0);
    switch (row->speed) {
    case SPEED_ONE: speed = FW_R(1.0); break;
    case SPEED_CAUTION: speed = ssm ? FW_R(1.0) : caution_speed(cfg, b); break;
    case SPEED_RAMP: speed = ssm ? ramp : (ramp * caution_speed(cfg, b)); break;
    case SPEED_ZERO:
    default: speed = FW_R(0.0); break;
    }
    out->speed_scale = out->task_enabled ? speed : FW_R(0.0);
    fw_real gain = FW_R(0.0);
    switch (row->gain) {
    case GAIN_TRACK: gain = cfg->gain_track; break;
    case GAIN_CAUTION: gain = cfg->gain_caution; break;
    case GAIN_HOLD: gain = g_hold; break;
    case GAIN_RAMP: gain = g_hold + (cfg->gain_track - g_hold) * ramp; break;
    case GAIN_ZERO:
    default: gain = FW_R(0.0); break;
    }
    out->posture_gain = (fault == SAFETY_CAUSE_NONE) ? gain : FW_R(0.0);
    uint32_t fl = 0u;
    fl |= (n->mode != from) ? SAFETY_FLAG_TRANSITION : 0u;
    fl |= b->stop ? SAFETY_FLAG_STOP_BAND : 0u;
    fl |= (fault != SAFETY_CAUSE_NONE) ? SAFETY_FLAG_FAULT : 0u;
    fl |= in->overrun ? SAFETY_FLAG_OVERRUN : 0u;
    fl |= (b->r_stop > (int64_t)cfg->r_stop_um) ? SAFETY_FLAG_SP_ACTIVE : 0u;
    fl |= b->caution ? SAFETY_FLAG_CAUTION_BAND : 0u;
    if (!out->task_enabled) {
        fl |= ((n->mode == SAFETY_MODE_HOLD) && reshape) ? SAFETY_FLAG_RESHAPE : SAFETY_FLAG_FREEZE;
    }
    out->flags = fl;
    out->r_stop_eff_um = clamp_i32(b->r_stop);
    out->r_release_eff_um = clamp_i32(b->r_release);
    out->r_caution_eff_um = clamp_i32(b->r_caution);
}

static void safe_outputs(safety_mode_t from, safety_cause_t why, safety_sup_out_t *out)
{
    out->mode = SAFETY_MODE_FAULT;
    out->from = from;
    out->cause = why;
    out->task_enabled = false;
    out->speed_scale = FW_R(0.0);
    out->posture_gain = FW_R(0.0);
    out->flags = SAFETY_FLAG_FAULT | SAFETY_FLAG_FREEZE | SAFETY_FLAG_TRANSITION;
    out->r_stop_eff_um = INT32_MAX;
    out->r_release_eff_um = INT32_MAX;
    out->r_caution_eff_um = INT32_MAX;
}

fw_status_t safety_sup_step(const safety_sup_cfg_t *cfg, const safety_sup_state_t *s,
                            const safety_sup_in_t *in, safety_sup_state_t *next,
                            safety_sup_out_t *out)
{
    FW_CHECK((s != NULL) && (in != NULL) && (next != NULL) && (out != NULL), FW_ERR_ARG);
    safety_sup_state_t n = *s; /* next may alias s */
    const safety_mode_t from = s->mode;
    const bool cfg_ok = (cfg != NULL) && (safety_sup_cfg_check(cfg) == FW_OK);
    const bool mode_ok = ((uint32_t)from < (uint32_t)SAFETY_MODE_COUNT);
    if (!cfg_ok || !mode_ok) {
        /* no trustworthy configuration or state: FAULT, everything off */
        const safety_cause_t why = cfg_ok ? SAFETY_CAUSE_INTERNAL : SAFETY_CAUSE_CONFIG;
        safety_sup_state_init(&n);
        n.mode = SAFETY_MODE_FAULT;
        n.cause = why;
        n.fault_cause = why;
        n.transitions = mode_ok ? sat_inc(s->transitions) : 1u;
        *next = n;
        safe_outputs(mode_ok ? from : SAFETY_MODE_FAULT, why, out);
        return cfg_ok ? FW_ERR_STATE : FW_ERR_ARG;
    }
    const safety_cause_t fault = fault_condition(cfg, in, &n);
    const bands_t b = bands_of(cfg, in);
    const bool clean = (fault == SAFETY_CAUSE_NONE);
    n.clean_run = clean ? sat_inc(s->clean_run) : 0u;
    n.release_run = (clean && b.clear) ? sat_inc(s->release_run) : 0u;
    n.caution_run = (clean && b.caution_clear) ? sat_inc(s->caution_run) : 0u;
    const bool ack_edge = in->ack && !s->ack_prev;
    n.ack_prev = in->ack;
    n.acked = clean && (s->acked || ack_edge);

    safety_cause_t why = SAFETY_CAUSE_NONE;
    safety_mode_t to = from;
    if (!clean) {
        n.fault_cause = fault;
        if (from != SAFETY_MODE_FAULT) {
            to = SAFETY_MODE_FAULT; /* safety: FAULT preempts every mode on this tick */
            why = fault;
        }
    } else {
        to = transition(cfg, s, &n, &b, &why);
    }
    if (to != from) {
        n.mode = to;
        n.cause = why;
        n.ticks_in_mode = 0u;
        n.release_run = 0u; /* dwells count in the mode being left: restart on entry */
        n.caution_run = 0u;
        n.acked = false;
        n.transitions = sat_inc(s->transitions);
        if (to != SAFETY_MODE_FAULT) {
            n.fault_cause = SAFETY_CAUSE_NONE;
        }
    } else {
        n.ticks_in_mode = sat_inc(s->ticks_in_mode);
    }
    *next = n;
    outputs(cfg, &n, from, why, fault, &b, in, out);
    return FW_OK;
}
