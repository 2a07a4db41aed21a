/*
 * traj_speed.c - stops (pause, §3.4.2) and speed changes (time scaling, docs/DESIGN.md §13) of the LSPB
 * on the integer grid of traj_plan.c.
 *
 * Units. A stop or a speed change first refines the plan's quanta by a power of two K
 * (q' = q/K, integers times K: every value of s, sdot and sddot is the same number), so that a
 * nominal peak spans at least 1024 sub-quanta; then the acceleration may reach P sub-quanta
 * (P q' <= sddot_max) and change by rho sub-quanta per tick (rho q' <= sdddot_max dt). The
 * bounds of the move hold on every tick by construction.
 *
 * Speed change from (u0, a0) to (u_t, 0), u0, u_t >= 0 velocity quanta (a stop is u_t = 0):
 * "down" form: ramp the acceleration by -rho per tick from a0 to -p, hold -p, ramp back by +rho
 * per tick to 0, with one extra tick at -r inserted where it fits between its neighbours.
 * Landing on u_t exactly needs p h + r = E(p) = (u0 - u_t) + (sum of both ramps), 0 <= r < p;
 * E is non-increasing in p and the fastest change takes the largest p with E(p) >= 0
 * (bisection). The sum of the ramps, for peak p, n_d = ceil((a0 + p)/rho) ticks down and
 * n_u = ceil(p/rho) - 1 ticks up:
 *     sum = (n_d - 1) a0 - rho (n_d - 1) n_d / 2 - p  -  n_u p + rho n_u (n_u + 1) / 2.
 * When even the shortest ramp undershoots (E(max(0, -a0)) < 0: the target is above what the
 * velocity reaches when the acceleration is brought to 0 at once), the mirror image applies:
 * the "up" form is the down form of (u_t - u0, -a0) with every acceleration negated. Exactly
 * one of the two forms lands, so every reachable state can change to any target speed.
 */
#include "traj_internal.h"

#include "fw_fault.h"

/* Largest |acceleration| [sub-quanta] of a stop, 2^29: the jerk step (<= 2 P) and every
 * schedule value stay inside int32 and every product of the closed forms inside int64. */
#define PLAN_A_BRAKE_CAP 536870912
/* Bisection steps of the peak search over [0, 2^29]. */
#define PLAN_BISECT_ITERS 32u
/* A stop refines the units until a nominal peak spans at least this many sub-quanta. */
#define PLAN_SUBQUANTA 1024u

fw_status_t traj_plan_refine(const traj_plan_t *plan, const traj_lspb_lim_t *lim, fw_real dt,
                             traj_plan_t *rplan, uint32_t *K)
{
    FW_CHECK((plan != NULL) && (lim != NULL) && (rplan != NULL) && (K != NULL), FW_ERR_ARG);
    *rplan = *plan;
    /* Finer units, by a power of two so every product below is the same number:
     * q' = q/K exactly, integers times K exactly. K n_r >= 1024 puts the deceleration within
     * 1/1024 of the nominal peak of sddot_max. K n_r < 2048 (or K = 1) keeps every product
     * of the stop schedule below 2^50 for plans up to TRAJ_LSPB_MAX_TICKS. */
    uint32_t k = 1u;
    for (uint32_t i = 0u; (i < 10u) && (k * plan->n_r < PLAN_SUBQUANTA); i++) {
        k *= 2u;
    }
    const int64_t Ki = (int64_t)k;
    rplan->W = plan->W * Ki;
    rplan->q_s = plan->q_s / (fw_real)k;
    rplan->q_v = plan->q_v / (fw_real)k;
    rplan->q_a = plan->q_a / (fw_real)k;
    /* Peak deceleration P and jerk step rho in sub-quanta: P q' <= sddot_max,
     * rho q' <= sdddot_max dt (rho >= K: the nominal's own step). */
    const int64_t peak_nom = (int64_t)plan->a_peak * Ki;
    int64_t P = peak_nom;
    const fw_real pf = fw_floor(lim->sddot_max / rplan->q_a);
    if (pf > (fw_real)P) {
        P = (pf >= (fw_real)PLAN_A_BRAKE_CAP) ? PLAN_A_BRAKE_CAP : (int64_t)pf;
    }
    for (uint32_t i = 0u; (i < 4u) && (P > peak_nom) && ((fw_real)P * rplan->q_a > lim->sddot_max);
         i++) {
        P--;
    }
    int64_t rho = Ki;
    const int64_t rho_cap = 2 * P; /* +P -> -P in one tick at most */
    const fw_real rf = fw_floor(lim->sdddot_max * dt / rplan->q_a);
    if (rf > (fw_real)rho) {
        rho = (rf >= (fw_real)rho_cap) ? rho_cap : (int64_t)rf;
    }
    for (uint32_t i = 0u; (i < 4u) && (rho > Ki) && ((fw_real)rho * rplan->q_a > lim->sdddot_max * dt);
         i++) {
        rho--;
    }
    rplan->a_peak = (int32_t)peak_nom;
    rplan->a_brake = (int32_t)P;
    rplan->a_step = (int32_t)rho;
    *K = k;
    return FW_OK;
}

/* Sum of the ramps for peak p (sub-quanta), see the top of the file:
 * down a0 - i rho (i = 1..n_d - 1) then -p; up -p + i rho (i = 1..n_u). */
static int64_t ramps(int64_t a0, int64_t p, int64_t rho, int64_t *n_d, int64_t *n_u)
{
    *n_d = (a0 + p + rho - 1) / rho; /* ceil((a0 + p)/rho), 0 when a0 = -p */
    *n_u = (p > 0) ? ((p + rho - 1) / rho - 1) : 0;
    int64_t sum = 0;
    if (*n_d >= 1) {
        const int64_t n = *n_d - 1;
        sum += n * a0 - rho * ((n * (n + 1)) / 2) - p;
    }
    sum += -(*n_u) * p + rho * (((*n_u) * (*n_u + 1)) / 2);
    return sum;
}

/* The down form for a velocity excess e0 = u0 - u_t (may be negative when a0 > 0 carries the
 * velocity past the target) from acceleration a. FW_ERR_STATE, without a fault record, when
 * this form cannot land: the caller then tries the mirror image. */
static fw_status_t speed_down(int64_t e0, int64_t a, int64_t P, int64_t rho, traj_sched_t *sched)
{
    int64_t n_d = 0;
    int64_t n_u = 0;
    int64_t lo = (a < 0) ? -a : 0;
    if ((lo > P) || (e0 + ramps(a, lo, rho, &n_d, &n_u) < 0)) {
        return FW_ERR_STATE;
    }
    int64_t hi = P;
    for (uint32_t i = 0u; (i < PLAN_BISECT_ITERS) && (lo < hi); i++) {
        const int64_t mid = lo + (hi - lo + 1) / 2;
        if (e0 + ramps(a, mid, rho, &n_d, &n_u) >= 0) {
            lo = mid;
        } else {
            hi = mid - 1;
        }
    }
    const int64_t p = lo;
    const int64_t E = e0 + ramps(a, p, rho, &n_d, &n_u);
    const int32_t step = (int32_t)rho;
    if (p == 0) {
        /* no hold: the acceleration ramps straight to 0, which must land exactly */
        if (E != 0) {
            return FW_ERR_STATE;
        }
        traj_sched_add(sched, n_d - 1, a - rho, -step);
        return FW_OK;
    }
    const int64_t h = E / p;
    const int64_t r = E % p;
    if (h > (int64_t)(4u * TRAJ_LSPB_MAX_TICKS)) {
        return FW_ERR_STATE;
    }
    traj_sched_add(sched, n_d - 1, a - rho, -step);
    traj_sched_add(sched, h + ((n_d >= 1) ? 1 : 0), -p, 0);
    if (r > 0) {
        const int64_t is = (p - r) / rho; /* -p + is rho <= -r < -p + (is + 1) rho */
        traj_sched_add(sched, is, -p + rho, step);
        traj_sched_add(sched, 1, -r, 0);
        traj_sched_add(sched, n_u - is, -p + (is + 1) * rho, step);
    } else {
        traj_sched_add(sched, n_u, -p + rho, step);
    }
    return FW_OK;
}

fw_status_t traj_plan_speed_try(const traj_plan_t *rplan, int64_t u0, int32_t a0, int64_t u_t,
                                traj_sched_t *sched)
{
    if ((rplan == NULL) || (sched == NULL)) {
        return FW_ERR_ARG;
    }
    traj_sched_clear(sched);
    const int64_t P = (int64_t)rplan->a_brake;
    const int64_t rho = (int64_t)rplan->a_step;
    const int64_t a = (int64_t)a0;
    if ((u0 < 0) || (u_t < 0) || (rho < 1) || (P < 1) || (a < -P) || (a > P)) {
        return FW_ERR_STATE;
    }
    fw_status_t st = speed_down(u0 - u_t, a, P, rho, sched);
    if (st != FW_OK) {
        /* the up form: the down form of the mirror image, accelerations negated */
        traj_sched_clear(sched);
        st = speed_down(u_t - u0, -a, P, rho, sched);
        for (uint32_t i = 0u; i < TRAJ_SCHED_MAX_SEGS; i++) {
            sched->seg[i].a0 = -sched->seg[i].a0;
            sched->seg[i].da = -sched->seg[i].da;
        }
        /* its slowest tick is where a0 < 0 has been ramped up to 0: u0 + sum_{i=1..m} (a0 + i rho),
         * m = ceil(-a0/rho) - 1; below 0 the move would reverse (s must not decrease) */
        const int64_t m = (a < 0) ? ((-a + rho - 1) / rho - 1) : 0;
        if (u0 + m * a + rho * ((m * (m + 1)) / 2) < 0) {
            st = FW_ERR_STATE;
        }
    }
    traj_sched_totals(sched, u0);
    if ((st != FW_OK) || (sched->du != u_t - u0)) {
        traj_sched_clear(sched);
        return FW_ERR_STATE;
    }
    return FW_OK;
}

fw_status_t traj_plan_speed(const traj_plan_t *rplan, int64_t u0, int32_t a0, int64_t u_t,
                            traj_sched_t *sched)
{
    FW_CHECK((rplan != NULL) && (sched != NULL), FW_ERR_ARG);
    const fw_status_t st = traj_plan_speed_try(rplan, u0, a0, u_t, sched);
    FW_CHECK(st == FW_OK, st);
    return FW_OK;
}

fw_status_t traj_plan_brake(const traj_plan_t *plan, const traj_lspb_lim_t *lim, fw_real dt,
                            int64_t u0, int32_t a0, traj_plan_t *bplan, traj_sched_t *sched,
                            uint32_t *K)
{
    FW_CHECK((plan != NULL) && (lim != NULL) && (bplan != NULL) && (sched != NULL) && (K != NULL),
             FW_ERR_ARG);
    traj_sched_clear(sched);
    *bplan = *plan;
    *K = 1u;
    FW_CHECK((u0 >= 0) && (a0 >= -plan->a_peak) && (a0 <= plan->a_peak), FW_ERR_STATE);
    uint32_t k = 1u;
    fw_status_t st = traj_plan_refine(plan, lim, dt, bplan, &k);
    if (st != FW_OK) {
        return st;
    }
    /* §3.4.2 pause: sddot -> -sddot_max until sdot -> 0, at most rho per tick */
    st = traj_plan_speed(bplan, u0 * (int64_t)k, a0 * (int32_t)k, 0, sched);
    if (st != FW_OK) {
        return st; /* cannot stop without reversing: never from a plan's own states */
    }
    *K = k;
    return FW_OK;
}
