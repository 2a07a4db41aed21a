/*
 * traj_scale.c - the LSPB on a time-scaled clock (docs/DESIGN.md §13, continuous SSM): the progress rate
 * is capped at k times the planned rate (the peak rate of the move's plan, traj_lspb_rate_ref),
 * k in [0, 1] requested every tick, and every change of the cap is a jerk-limited speed change
 * within the move's sddot_max and sdddot_max (traj_speed.c).
 *
 * Per tick, in the refined integer units of traj_speed.c (exact: no drift, s non-decreasing):
 *   RUN   -> SCALE   k < 1 and the nominal would exceed the cap: speed change from
 *                    the nominal state (u, a) to the cap; if even a stop from here would pass
 *                    s = 1, the nominal deceleration to s = 1 is finished instead (FINISH, as
 *                    for a pause);
 *   SCALE            a new cap re-plans the speed change from the current (u, a) (down at once;
 *                    up at once too, within the same bounds); between changes it cruises at
 *                    a = 0. Before every tick the stop from the state after that tick must
 *                    still end at or before s = 1 (look-ahead); the first tick where it would
 *                    not, the move stops now instead ("landing": it ends at or before s = 1,
 *                    within one tick of travel), and the rest of the move is re-planned from
 *                    rest and run exactly as a resume after a pause. So s = 1 is reached
 *                    exactly, at rest, as in the nominal;
 *   SCALE -> BRAKE   pause or k = 0: the stop of a pause (it always fits, by the look-ahead).
 * The path is untouched: the pose is T(s) of traj_pose.c at every k.
 */
#include "traj_internal.h"

#include "fw_fault.h"

/* Lower targets tried when a speed change to the cap cannot land exactly (never seen; the
 * search is bounded and a lower target is always on the safe side). */
#define SCALE_TARGET_TRIES 4

/* The time-scale step of a request: floor(k TRAJ_SCALE_LEVELS), k clamped into [0, 1], 0 for
 * NaN. *st: FW_ERR_NANINF / FW_ERR_ARG for a non-finite / out-of-range k. */
uint32_t traj_scale_level(fw_real k, fw_status_t *st)
{
    *st = FW_OK;
    if (!fw_isfinite(k)) {
        *st = FW_ERR_NANINF;
        return (k > FW_R(0.0)) ? TRAJ_SCALE_LEVELS : 0u; /* +Inf is "no limit", NaN a stop */
    }
    if ((k < FW_R(0.0)) || (k > FW_R(1.0))) {
        *st = FW_ERR_ARG;
    }
    if (!(k > FW_R(0.0))) {
        return 0u;
    }
    if (k >= FW_R(1.0)) {
        return TRAJ_SCALE_LEVELS;
    }
    return (uint32_t)fw_floor(k * (fw_real)TRAJ_SCALE_LEVELS); /* < LEVELS: k < 1 */
}

/* The plan's own peak velocity n_r (n_r + n_h) [quanta of the current units]. */
static int64_t peak_quanta(const traj_lspb_t *l)
{
    return (int64_t)l->plan.n_r * ((int64_t)l->plan.n_r + (int64_t)l->plan.n_h) * (int64_t)l->refine;
}

/* The cap [quanta of the current units] of time-scale step `level`: floor((level / LEVELS)
 * sdot_ref / q_v), with cap q_v <= (level / LEVELS) sdot_ref. */
static int64_t cap_quanta(const traj_lspb_t *l, uint32_t level)
{
    const fw_real v = ((fw_real)level / (fw_real)TRAJ_SCALE_LEVELS) * l->sdot_ref;
    const fw_real x = fw_floor(v / l->plan.q_v);
    int64_t c = (x >= FW_R(4.0e18)) ? INT64_C(4000000000000000000) : (int64_t)fw_max(x, FW_R(0.0));
    for (uint32_t i = 0u; (i < 4u) && (c > 0) && ((fw_real)c * l->plan.q_v > v); i++) {
        c--;
    }
    return c;
}

/* The helpers below share one scratch schedule `sc` of the caller (every entry point declares
 * one), so no two schedules sit on one chain of stack frames. */

/* Position quanta a stop from (u, a) travels; false if none can be planned. */
static bool stop_distance(const traj_plan_t *pl, int64_t u, int32_t a, traj_sched_t *sc, int64_t *dw)
{
    if (traj_plan_speed_try(pl, u, a, 0, sc) != FW_OK) {
        return false;
    }
    *dw = sc->dw;
    return true;
}

/* The stop that ends the time-scaled move at or before s = 1 (landing) or pauses it. */
static void stop_now(traj_lspb_t *l, bool landing, traj_sched_t *sc)
{
    if (traj_plan_speed(&l->plan, l->u, l->a, 0, sc) != FW_OK) {
        /* cannot happen (every state of a speed change can stop); the fault is recorded and
         * the supervisor holds; keep the schedule in force */
        return;
    }
    l->landing = landing;
    traj_lspb_start_sched(l, sc, (sc->ticks == 0u) ? TRAJ_MODE_HOLD : TRAJ_MODE_BRAKE);
    if ((sc->ticks == 0u) && landing) { /* already at rest: the landing is over */
        l->mode = (l->w == l->plan.W) ? TRAJ_MODE_DONE : TRAJ_MODE_HOLD;
        l->rest_len = (fw_real)(l->plan.W - l->w) * l->plan.q_s;
        l->landing = false;
    }
}

/* Look-ahead: if after the next tick a stop could no longer end at or before s = 1, stop now
 * (the stop from the current state fits: this check held on the tick before). */
static void lookahead(traj_lspb_t *l, traj_sched_t *sc)
{
    const int32_t a1 = traj_lspb_next_accel(l);
    const int64_t u1 = l->u + (int64_t)a1;
    const int64_t w1 = l->w + u1;
    int64_t dw = 0;
    if (!stop_distance(&l->plan, u1, a1, sc, &dw) || (w1 + dw > l->plan.W)) {
        stop_now(l, true, sc);
    }
}

/* Speed change from the current state to the cap c (or a little below it). */
static bool retarget(traj_lspb_t *l, int64_t c, traj_sched_t *sc)
{
    for (int64_t i = 0; (i < SCALE_TARGET_TRIES) && (c - i >= 0); i++) {
        if (traj_plan_speed_try(&l->plan, l->u, l->a, c - i, sc) == FW_OK) {
            traj_lspb_start_sched(l, sc, TRAJ_MODE_SCALE);
            l->u_tgt = c - i;
            return true;
        }
    }
    return false;
}

void traj_scale_enter(traj_lspb_t *l, uint32_t level)
{
    if ((l->refine != 1u) || (level >= TRAJ_SCALE_LEVELS) || (cap_quanta(l, level) >= peak_quanta(l))) {
        return; /* the nominal stays at or below the cap (a resumed rest, the rest of a landing) */
    }
    traj_plan_t rp;
    traj_sched_t sc;
    uint32_t K = 1u;
    if (traj_plan_refine(&l->plan, &l->lim, l->cfg.dt, &rp, &K) != FW_OK) {
        return;
    }
    const int64_t Ki = (int64_t)K;
    int64_t dw = 0;
    if (!stop_distance(&rp, l->u * Ki, l->a * (int32_t)K, &sc, &dw) || (l->w * Ki + dw >= rp.W)) {
        l->mode = TRAJ_MODE_FINISH; /* within a stop of s = 1: the nominal lands as fast */
        return;
    }
    l->plan = rp; /* finer units: s, sdot and sddot keep their exact values */
    l->u *= Ki;
    l->w *= Ki;
    l->a *= (int32_t)K;
    l->refine = K;
    l->u_tgt = -1;
    if (!retarget(l, cap_quanta(l, level), &sc)) {
        stop_now(l, false, &sc); /* no speed change lands (never seen): stop as for a pause */
        return;
    }
    lookahead(l, &sc);
}

void traj_scale_update(traj_lspb_t *l, uint32_t level)
{
    traj_sched_t sc;
    const int64_t c = cap_quanta(l, level);
    if (c < 1) {
        stop_now(l, false, &sc); /* a cap below one quantum is a stop */
        return;
    }
    if ((c != l->u_tgt) && !retarget(l, c, &sc) && (c < l->u_tgt)) {
        stop_now(l, false, &sc); /* a lower cap that no speed change reaches: stop (never seen) */
        return;
    }
    lookahead(l, &sc);
}

void traj_scale_stop(traj_lspb_t *l)
{
    traj_sched_t sc;
    stop_now(l, false, &sc);
}

fw_real traj_lspb_rate_ref(const traj_lspb_t *l)
{
    if ((l == (const traj_lspb_t *)0) || (l->mode == TRAJ_MODE_DONE) || (l->mode == TRAJ_MODE_INVALID)) {
        return FW_R(0.0);
    }
    return l->sdot_ref;
}
