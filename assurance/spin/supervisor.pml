/*
 * assurance/spin/supervisor.pml - the supervisor's transition function (safety_sup_step,
 * firmware/safety/safety_supervisor.c) as a Promela model, with its LTL properties
 * (issue 17 item 4; docs/DESIGN.md §8.8, §12.4; REQ-SUP-* in docs/requirements.md).
 *
 * Abstraction
 *   - distances: the four bands the supervisor compares against, as booleans of this tick:
 *       i_stop    d <= r_stop_eff          i_clear   d >= r_release_eff
 *       i_caution d <  r_caution in force  i_cclear  d >  r_caution + h
 *     with the only constraints every configuration and S_p give: not (stop and clear), not
 *     (caution and caution clear) (r_release_eff > r_stop_eff, h > 0);
 *   - timers: small integer counters with the firmware's comparisons (>= T), saturating at
 *     their threshold (the comparison cannot tell a larger value apart);
 *   - fault inputs: the data cause (its value, SAFETY_CAUSE_* of safety.h: sup_enums.pml is
 *     generated from the X-macro list), negative radii, the fault log, lost target, IK
 *     failure, the overrun flag; the operator ack level.
 *
 * One source: the inline sup_step below is written in a restricted subset (binary if/else with
 * mutually exclusive guards, assignments, conditional expressions) that assurance/spin/pml2c.py
 * translates line by line into C; tests/safety/test_sup_conformance.c runs that C against
 * safety_sup_step on 1e6 seeded input sequences and requires the same modes, causes, counters
 * and task_enabled. So what spin proves is about the function the firmware runs.
 *
 * Build options (spin -D...): T_REL T_CAU T_REC T_FC (timer thresholds [ticks]);
 * BROKEN_RELEASE / BROKEN_STOP: deliberately wrong models that must fail p_release / p_stop
 * (make verify checks that they do).
 */
#include "sup_enums.pml"

#ifndef T_REL
#define T_REL 3
#endif
#ifndef T_CAU
#define T_CAU 2
#endif
#ifndef T_REC
#define T_REC 3
#endif
#ifndef T_FC
#define T_FC 2
#endif
#ifndef T_RST
#define T_RST 4
#endif
/* the release dwell counter saturates at the longer of T_release and t_restart */
#define T_RELMAX ((T_RST > T_REL) -> T_RST : T_REL)
#define OVR_FAULT 2

/* supervisor state (safety_sup_state_t) */
byte mode = SAFETY_MODE_INIT;
byte cause = SAFETY_CAUSE_NONE;
byte fcause = SAFETY_CAUSE_NONE;
byte tim = 0;     /* ticks_in_mode, saturating at T_REC */
byte rel = 0;     /* release_run, saturating at T_REL */
byte cc = 0;      /* caution_run, saturating at T_CAU */
byte clean = 0;   /* clean_run, saturating at T_FC */
byte ovr = 0;     /* overrun_run, saturating at OVR_FAULT */
bool acked = false;
bool ackp = false;
byte since = T_RST; /* since_stop: ticks since the last stop, saturating at T_RST (none yet) */
bool guard = false; /* restart_guard: this stop came within T_RST ticks of the previous one */

/* configuration */
bool c_cont = false;   /* ssm == SAFETY_SSM_CONTINUOUS */
bool c_ackreq = false; /* fault_ack_required */

/* inputs of this tick */
bool i_stop = false;
bool i_clear = false;
bool i_caution = false;
bool i_cclear = false;
byte i_dc = SAFETY_CAUSE_NONE;
bool i_neg_rs = false;   /* r_stop_eff_um < 0 */
bool i_neg_rc = false;   /* r_caution_eff_um < 0 */
bool i_internal = false;
bool i_target = true;
bool i_ik = true;
bool i_overrun = false;
bool i_ack = false;

/* outputs of this tick and the step's temporaries */
byte from = SAFETY_MODE_INIT;
byte o_cause = SAFETY_CAUSE_NONE;
bool o_task = false;
byte f = SAFETY_CAUSE_NONE;
byte to = SAFETY_MODE_INIT;
byte why = SAFETY_CAUSE_NONE;
bool edge = false;

/* BEGIN sup_step (translated to C by pml2c.py: keep to the subset) */
inline sup_step()
{
    from = mode;
    /* 1. the fault condition, priority INPUT_RANGE > data > INTERNAL > LOST_TARGET > IK > OVERRUN */
    if
    :: (i_overrun) -> ovr = ((ovr < OVR_FAULT) -> (ovr + 1) : OVR_FAULT);
    :: else -> ovr = 0;
    fi;
    if
    :: ((i_dc >= SAFETY_CAUSE_COUNT) || ((i_dc != SAFETY_CAUSE_NONE) && (i_dc < SAFETY_CAUSE_FIRST_FAULT)) || i_neg_rs || (c_cont && i_neg_rc)) ->
        f = SAFETY_CAUSE_INPUT_RANGE;
    :: else ->
        if
        :: (i_dc != SAFETY_CAUSE_NONE) -> f = i_dc;
        :: else ->
            if
            :: (i_internal) -> f = SAFETY_CAUSE_INTERNAL;
            :: else ->
                if
                :: (!i_target) -> f = SAFETY_CAUSE_LOST_TARGET;
                :: else ->
                    if
                    :: (!i_ik) -> f = SAFETY_CAUSE_IK_FAIL;
                    :: else ->
                        if
                        :: (ovr >= OVR_FAULT) -> f = SAFETY_CAUSE_OVERRUN;
                        :: else -> f = SAFETY_CAUSE_NONE;
                        fi;
                    fi;
                fi;
            fi;
        fi;
    fi;
    /* 2. the dwell counters: consecutive clean ticks in the mode */
    if
    :: (f == SAFETY_CAUSE_NONE) -> clean = ((clean < T_FC) -> (clean + 1) : T_FC);
    :: else -> clean = 0;
    fi;
    if
    :: ((f == SAFETY_CAUSE_NONE) && i_clear) -> rel = ((rel < T_RELMAX) -> (rel + 1) : T_RELMAX);
    :: else -> rel = 0;
    fi;
    if
    :: ((f == SAFETY_CAUSE_NONE) && i_cclear) -> cc = ((cc < T_CAU) -> (cc + 1) : T_CAU);
    :: else -> cc = 0;
    fi;
    edge = (i_ack && !ackp);
    ackp = i_ack;
    acked = ((f == SAFETY_CAUSE_NONE) && (acked || edge));
    /* 3. the transition */
    to = from;
    why = SAFETY_CAUSE_NONE;
    if
    :: (f != SAFETY_CAUSE_NONE) ->
        fcause = f;
        if
        :: (from != SAFETY_MODE_FAULT) -> to = SAFETY_MODE_FAULT; why = f;
        :: else -> skip;
        fi;
    :: else ->
        if
        :: (from == SAFETY_MODE_INIT) ->
            to = SAFETY_MODE_HOLD;
            why = (i_stop -> SAFETY_CAUSE_STOP : SAFETY_CAUSE_INIT_DONE);
        :: else ->
            if
            :: (from == SAFETY_MODE_TRACK) ->
                if
#ifdef BROKEN_STOP
                :: (i_stop && i_caution) -> to = SAFETY_MODE_HOLD; why = SAFETY_CAUSE_STOP;
#else
                :: (i_stop) -> to = SAFETY_MODE_HOLD; why = SAFETY_CAUSE_STOP;
#endif
                :: else ->
                    if
                    :: (i_caution) -> to = SAFETY_MODE_CAUTION; why = SAFETY_CAUSE_CAUTION_ENTER;
                    :: else -> skip;
                    fi;
                fi;
            :: else ->
                if
                :: (from == SAFETY_MODE_CAUTION) ->
                    if
                    :: (i_stop) -> to = SAFETY_MODE_HOLD; why = SAFETY_CAUSE_STOP;
                    :: else ->
                        if
                        :: (cc >= T_CAU) -> to = SAFETY_MODE_TRACK; why = SAFETY_CAUSE_CAUTION_CLEAR;
                        :: else -> skip;
                        fi;
                    fi;
                :: else ->
                    if
                    :: (from == SAFETY_MODE_HOLD) ->
                        if
#ifdef BROKEN_RELEASE
                        :: ((!i_stop) && (rel >= (T_REL - 1))) -> to = SAFETY_MODE_RECOVERY; why = SAFETY_CAUSE_RELEASE;
#else
                        :: ((!i_stop) && (rel >= ((guard && (T_RST > T_REL)) -> T_RST : T_REL))) -> to = SAFETY_MODE_RECOVERY; why = SAFETY_CAUSE_RELEASE;
#endif
                        :: else -> skip;
                        fi;
                    :: else ->
                        if
                        :: (from == SAFETY_MODE_RECOVERY) ->
                            if
                            :: (i_stop) -> to = SAFETY_MODE_HOLD; why = SAFETY_CAUSE_STOP;
                            :: else ->
                                if
                                :: ((!i_clear) && (!c_cont)) -> to = SAFETY_MODE_HOLD; why = SAFETY_CAUSE_RECOVERY_ABORT;
                                :: else ->
                                    if
                                    :: ((tim + 1) >= T_REC) ->
                                        to = (i_caution -> SAFETY_MODE_CAUTION : SAFETY_MODE_TRACK);
                                        why = SAFETY_CAUSE_RECOVERY_DONE;
                                    :: else -> skip;
                                    fi;
                                fi;
                            fi;
                        :: else ->
                            /* FAULT (the mode is one of the six: SAFETY_MODE_COUNT is no state) */
                            if
                            :: ((clean >= T_FC) && ((!c_ackreq) || acked)) -> to = SAFETY_MODE_HOLD; why = SAFETY_CAUSE_FAULT_CLEARED;
                            :: else -> skip;
                            fi;
                        fi;
                    fi;
                fi;
            fi;
        fi;
    fi;
    /* 4a. the stop-go guard (docs/DESIGN.md §8.8): a stop is a task mode left for HOLD or FAULT */
    if
    :: ((to != from) && ((from == SAFETY_MODE_TRACK) || (from == SAFETY_MODE_CAUTION) || (from == SAFETY_MODE_RECOVERY)) && ((to == SAFETY_MODE_HOLD) || (to == SAFETY_MODE_FAULT))) ->
        guard = (since < T_RST);
        since = 0;
    :: else ->
        since = ((since < T_RST) -> (since + 1) : T_RST);
        guard = (guard && (!((from == SAFETY_MODE_HOLD) && (to == SAFETY_MODE_RECOVERY))));
    fi;
    /* 4. entry: the dwells restart in the new mode */
    if
    :: (to != from) ->
        mode = to;
        cause = why;
        tim = 0;
        rel = 0;
        cc = 0;
        acked = false;
        if
        :: (to != SAFETY_MODE_FAULT) -> fcause = SAFETY_CAUSE_NONE;
        :: else -> skip;
        fi;
    :: else -> tim = ((tim < T_REC) -> (tim + 1) : T_REC);
    fi;
    /* 5. outputs: the final gate */
    o_cause = ((mode != from) -> why : SAFETY_CAUSE_NONE);
    o_task = (((mode == SAFETY_MODE_TRACK) || (mode == SAFETY_MODE_CAUTION) || (mode == SAFETY_MODE_RECOVERY)) && (f == SAFETY_CAUSE_NONE) && (!i_stop));
}
/* END sup_step */

/* ---- observers: what the requirements speak of, from the raw inputs (not the model's own
 * counters) */
bool ticked = false;    /* a tick has completed: the state below is its result */
bool in_fault = false;  /* a fault input this tick (a second consecutive overrun included) */
bool prev_ovr = false;
byte obs_clear = 0;     /* consecutive fault-free ticks at d >= r_release_eff, up to T_REL */
byte obs_clean = 0;     /* consecutive fault-free ticks, up to T_FC */
bool obs_ack = false;   /* an ack rising edge on a fault-free tick of the current clean streak */
byte obs_clear_long = 0; /* the same as obs_clear, up to T_RELMAX */
byte obs_since = T_RST;  /* ticks since the last stop (task mode -> HOLD or FAULT), up to T_RST */
bool obs_guarded = false; /* the last stop came within T_RST ticks of the one before */
bool obs_ackp = false;

#define TASK_FROM ((from == SAFETY_MODE_TRACK) || (from == SAFETY_MODE_CAUTION) || (from == SAFETY_MODE_RECOVERY))
inline observe()
{
    in_fault = ((i_dc != SAFETY_CAUSE_NONE) || i_neg_rs || (c_cont && i_neg_rc) || i_internal ||
                (!i_target) || (!i_ik) || (i_overrun && prev_ovr));
    prev_ovr = i_overrun;
    if
    :: (!in_fault && i_clear) -> obs_clear = ((obs_clear < T_REL) -> (obs_clear + 1) : T_REL);
    :: else -> obs_clear = 0;
    fi;
    if
    :: (!in_fault) -> obs_clean = ((obs_clean < T_FC) -> (obs_clean + 1) : T_FC);
    :: else -> obs_clean = 0;
    fi;
    if
    :: (!in_fault && i_clear) -> obs_clear_long = ((obs_clear_long < T_RELMAX) -> (obs_clear_long + 1) : T_RELMAX);
    :: else -> obs_clear_long = 0;
    fi;
    if
    :: ((mode != from) && TASK_FROM && ((mode == SAFETY_MODE_HOLD) || (mode == SAFETY_MODE_FAULT))) ->
        obs_guarded = (obs_since < T_RST); obs_since = 0;
    :: else -> obs_since = ((obs_since < T_RST) -> (obs_since + 1) : T_RST);
    fi;
    obs_ack = ((!in_fault) && (obs_ack || (i_ack && !obs_ackp)));
    obs_ackp = i_ack;
}

active proctype supervisor()
{
    if
    :: c_cont = false;
    :: c_cont = true;
    fi;
    if
    :: c_ackreq = false;
    :: c_ackreq = true;
    fi;
    do
    :: atomic {
        ticked = false;
        /* the bands */
        if
        :: i_stop = true; i_clear = false;
        :: i_stop = false; i_clear = true;
        :: i_stop = false; i_clear = false;
        fi;
        if
        :: i_caution = true; i_cclear = false;
        :: i_caution = false; i_cclear = true;
        :: i_caution = false; i_cclear = false;
        fi;
        /* at most one fault input besides the overrun flag (their priority is the C's, checked
         * by the conformance test on every combination) */
        i_dc = SAFETY_CAUSE_NONE; i_neg_rs = false; i_neg_rc = false; i_internal = false;
        i_target = true; i_ik = true;
        if
        :: skip;
        :: i_dc = SAFETY_CAUSE_STALE;
        :: i_dc = SAFETY_CAUSE_RELEASE;   /* not a fault cause: an input out of range */
        :: i_neg_rs = true;
        :: i_neg_rc = true;
        :: i_internal = true;
        :: i_target = false;
        :: i_ik = false;
        fi;
        if
        :: i_overrun = false;
        :: i_overrun = true;
        fi;
        if
        :: i_ack = false;
        :: i_ack = true;
        fi;
        /* the step itself is deterministic: one transition of the model (d_step) */
        d_step { sup_step(); observe(); ticked = true; }
    }
    od
}

/* ---- properties (with the REQ ids of docs/requirements.md they verify) */
#define TASK_MODE ((mode == SAFETY_MODE_TRACK) || (mode == SAFETY_MODE_CAUTION) || (mode == SAFETY_MODE_RECOVERY))

/* In the stop band the task is off and the mode is HOLD (FAULT outranks it) on that very tick;
 * from any mode but FAULT, a clean stop-band tick gives HOLD.
 * verifies: REQ-SUP-001, REQ-SUP-002, REQ-VER-002 */
ltl p_stop { [] (ticked -> (i_stop -> (!o_task && ((mode == SAFETY_MODE_HOLD) || (mode == SAFETY_MODE_FAULT))))) }
ltl p_stop_hold { [] (ticked -> ((i_stop && !in_fault && (from != SAFETY_MODE_FAULT)) -> (mode == SAFETY_MODE_HOLD))) }
/* HOLD -> RECOVERY only after T_REL consecutive clean ticks at the release radius
 * verifies: REQ-SUP-003, REQ-VER-002 */
ltl p_release { [] (ticked -> (((from == SAFETY_MODE_HOLD) && (mode == SAFETY_MODE_RECOVERY)) -> (obs_clear >= T_REL))) }
/* the stop-go guard: a stop within T_RST ticks of the previous stop is released only after
 * T_RST clean ticks at the release radius (so no three stops within T_RST ticks)
 * verifies: REQ-SUP-011 */
ltl p_restart { [] (ticked -> (((from == SAFETY_MODE_HOLD) && (mode == SAFETY_MODE_RECOVERY) && obs_guarded) -> (obs_clear_long >= T_RST))) }
/* a fault input gives FAULT on the same tick
 * verifies: REQ-SUP-006, REQ-VER-002 */
ltl p_fault_entry { [] (ticked -> (in_fault -> (mode == SAFETY_MODE_FAULT))) }
/* FAULT is left only into HOLD, after T_FC clean ticks and, if required, an ack
 * verifies: REQ-SUP-007, REQ-VER-002 */
ltl p_fault_exit { [] (ticked -> (((from == SAFETY_MODE_FAULT) && (mode != SAFETY_MODE_FAULT)) -> ((mode == SAFETY_MODE_HOLD) && (obs_clean >= T_FC) && (!c_ackreq || obs_ack)))) }
/* motion only in TRACK, CAUTION, RECOVERY, never on a fault tick or in the stop band
 * verifies: REQ-SUP-001, REQ-VER-002 */
ltl p_task { [] (ticked -> (o_task -> (TASK_MODE && !in_fault && !i_stop))) }
/* monotonic escalation: RECOVERY only from HOLD; TRACK only from CAUTION or RECOVERY
 * verifies: REQ-SUP-008, REQ-VER-002 */
ltl p_escalation { [] (ticked -> (((mode == SAFETY_MODE_RECOVERY) && (from != SAFETY_MODE_RECOVERY) -> (from == SAFETY_MODE_HOLD)) && ((mode == SAFETY_MODE_TRACK) && (from != SAFETY_MODE_TRACK) -> ((from == SAFETY_MODE_CAUTION) || (from == SAFETY_MODE_RECOVERY))))) }
/* no livelock of the model: ticks keep completing */
ltl p_live { [] <> ticked }
/* every mode reachable: each of these must FAIL (the counterexample reaches the mode) */
ltl reach_init { [] (mode != SAFETY_MODE_INIT) }
ltl reach_track { [] (mode != SAFETY_MODE_TRACK) }
ltl reach_caution { [] (mode != SAFETY_MODE_CAUTION) }
ltl reach_hold { [] (mode != SAFETY_MODE_HOLD) }
ltl reach_recovery { [] (mode != SAFETY_MODE_RECOVERY) }
ltl reach_fault { [] (mode != SAFETY_MODE_FAULT) }
