/*
 * traj_plan.c - LSPB building blocks (§3.4.2): progress-space bounds and the whole-tick
 * jerk-limited rest-to-rest plan. Stops and speed changes are in traj_speed.c.
 *
 * Discrete model (thesis §3.4.2, "discrete-time realization"): at tick k the acceleration
 * a_k is applied, sdot_k = sdot_{k-1} + dt a_k, s_k = s_{k-1} + dt sdot_k, with
 * |a_k - a_{k-1}| <= j dt. Here a_k = q_a * (integer), so with q_v = q_a dt and q_s = q_v dt the
 * velocity u and position w are exact integers: u_k = u_{k-1} + a_k, w_k = w_{k-1} + u_k.
 * The nominal acceleration moves by at most one quantum per tick, and q_a <= sdddot_max dt:
 * the jerk bound holds on every tick by construction, and plans end on exact integers (no
 * drift). A stop or speed change refines the quantum by a power of two K (exact: every value
 * of s, sdot and sddot is unchanged) and then moves by rho <= sdddot_max dt / q' sub-quanta
 * per tick (traj_speed.c).
 */
#include "traj_internal.h"

#include "fw_fault.h"

/* Rounding of the continuous solution is repaired by at most this many single-tick bumps. */
#define PLAN_FIXUP_ITERS 8u

fw_status_t traj_lspb_limits(const traj_lspb_cfg_t *cfg, fw_real D_m, fw_real theta_rad,
                             traj_lspb_lim_t *lim)
{
    FW_CHECK(lim != NULL, FW_ERR_ARG);
    lim->sdot_max = FW_R(0.0);
    lim->sddot_max = FW_R(0.0);
    lim->sdddot_max = FW_R(0.0);
    lim->zero_length = true;
    const fw_status_t st = traj_lspb_cfg_check(cfg);
    if (st != FW_OK) {
        return st;
    }
    FW_CHECK(fw_isfinite(D_m) && fw_isfinite(theta_rad), FW_ERR_NANINF);
    FW_CHECK((D_m >= FW_R(0.0)) && (theta_rad >= FW_R(0.0)), FW_ERR_ARG);
    const fw_real dt = cfg->dt;
    /* Caps: a bound beyond what a one-tick move needs changes nothing but could overflow the
     * float arithmetic below (A^3, J^2). Capped values are tighter, so the bounds still hold. */
    fw_real v = FW_R(1.0) / dt;
    fw_real a = v / dt;
    fw_real j = a / dt;
    /* §3.4.2: sdot_max = min(v_max/D, w_max/theta), likewise for sddot and the jerk. */
    if (D_m > TRAJ_MIN_LENGTH_M) {
        v = fw_min(v, cfg->v_max / D_m);
        a = fw_min(a, cfg->a_max / D_m);
        j = fw_min(j, cfg->j_max / D_m);
        lim->zero_length = false;
    }
    if (theta_rad > TRAJ_MIN_ANGLE_RAD) {
        v = fw_min(v, cfg->w_max / theta_rad);
        a = fw_min(a, cfg->alpha_max / theta_rad);
        j = fw_min(j, cfg->jw_max / theta_rad);
        lim->zero_length = false;
    }
    lim->sdot_max = v;
    lim->sddot_max = a;
    lim->sdddot_max = j;
    return FW_OK;
}

/* Continuous time-optimal rest-to-rest profile over L with bounds V, A, J: jerk ramps of tj,
 * a hold of th at the peak acceleration J tj, and a cruise of tc (the double-S form of the
 * jerk-limited LSPB). Peak speed V' = J tj (tj + th), distance L = V' (2 tj + th + tc). */
static void continuous_profile(fw_real L, fw_real V, fw_real A, fw_real J, fw_real *tj,
                               fw_real *th, fw_real *tc)
{
    fw_real r;
    fw_real h;
    if (V * J >= A * A) { /* the acceleration bound is reached on the way to V */
        r = A / J;
        h = V / A - r;
    } else { /* V is reached before A: triangular acceleration */
        r = fw_sqrt(V / J);
        h = FW_R(0.0);
    }
    fw_real c = L / V - (FW_R(2.0) * r + h);
    if (c < FW_R(0.0)) { /* V not reached: no cruise (the LSPB's triangular case) */
        c = FW_R(0.0);
        r = A / J;
        if (L >= FW_R(2.0) * A * r * r) { /* L >= 2 A^3/J^2: A still reached */
            /* L = A (r + h)(2 r + h)  =>  h = (sqrt(r^2 + 4 L/A) - 3 r)/2 */
            h = FW_R(0.5) * (fw_sqrt(r * r + FW_R(4.0) * L / A) - FW_R(3.0) * r);
        } else { /* L = 2 J r^3 */
            r = fw_exp(fw_log(L / (FW_R(2.0) * J)) / FW_R(3.0));
            h = FW_R(0.0);
        }
    }
    *tj = r;
    *th = fw_max(h, FW_R(0.0));
    *tc = c;
}

/* Advance velocity u and position w over one piece in closed form:
 * sum_{i=0}^{n-1} (a0 + i da) = n a0 + da n(n-1)/2, and the position gains
 * n u + a0 n(n+1)/2 + da (n-1) n (n+1)/6. Exact in int64 for the plan sizes allowed. */
static void seg_advance(const traj_seg_t *sg, int64_t *u, int64_t *w)
{
    const int64_t n = (int64_t)sg->n;
    const int64_t a0 = (int64_t)sg->a0;
    const int64_t da = (int64_t)sg->da;
    *w += n * (*u) + a0 * ((n * (n + 1)) / 2) + da * (((n - 1) * n * (n + 1)) / 6);
    *u += n * a0 + da * ((n * (n - 1)) / 2);
}

void traj_sched_clear(traj_sched_t *sc)
{
    for (uint32_t i = 0u; i < TRAJ_SCHED_MAX_SEGS; i++) {
        sc->seg[i].n = 0u;
        sc->seg[i].a0 = 0;
        sc->seg[i].da = 0;
    }
    sc->nseg = 0u;
    sc->ticks = 0u;
    sc->du = 0;
    sc->dw = 0;
}

void traj_sched_add(traj_sched_t *sc, int64_t n, int64_t a0, int32_t da)
{
    if ((sc->nseg < TRAJ_SCHED_MAX_SEGS) && (n > 0)) {
        traj_seg_t *sg = &sc->seg[sc->nseg];
        sg->n = (uint32_t)n;
        sg->a0 = (int32_t)a0;
        sg->da = da;
        sc->nseg++;
    }
}

/* Totals of a schedule started at velocity u0: ticks, du, dw. */
void traj_sched_totals(traj_sched_t *sc, int64_t u0)
{
    int64_t u = u0;
    int64_t w = 0;
    uint32_t ticks = 0u;
    for (uint32_t i = 0u; i < TRAJ_SCHED_MAX_SEGS; i++) {
        if (i < sc->nseg) {
            seg_advance(&sc->seg[i], &u, &w);
            ticks += sc->seg[i].n;
        }
    }
    sc->ticks = ticks;
    sc->du = u - u0;
    sc->dw = w;
}

/* Scale a plan with counts (n_r, n_h, n_c) to land exactly on L: W = n_r m (l + n_c). */
static void plan_scale(traj_plan_t *pl, fw_real L, fw_real dt)
{
    const int64_t nr = (int64_t)pl->n_r;
    const int64_t m = nr + (int64_t)pl->n_h;
    const int64_t l = 2 * nr - 1 + (int64_t)pl->n_h;
    pl->W = nr * m * (l + (int64_t)pl->n_c);
    pl->q_s = L / (fw_real)pl->W;
    pl->q_v = pl->q_s / dt;
    pl->q_a = pl->q_v / dt;
    pl->a_peak = (int32_t)pl->n_r;
}

static uint32_t plan_ticks(const traj_plan_t *pl)
{
    return 2u * (2u * pl->n_r - 1u + pl->n_h) + pl->n_c;
}

/* Whole ticks from a continuous duration; false if beyond the plan limit. */
static bool ticks_ceil(fw_real t, fw_real dt, uint32_t *n)
{
    const fw_real x = fw_ceil(fw_max(t, FW_R(0.0)) / dt);
    if (!(x <= (fw_real)TRAJ_LSPB_MAX_TICKS)) {
        return false;
    }
    *n = (uint32_t)x;
    return true;
}

/* The plan over length L from s0 to s1 (L = s1 - s0, or the exact remainder of a landing). */
static fw_status_t plan_len(fw_real s0, fw_real s1, fw_real L, const traj_lspb_lim_t *lim, fw_real dt,
                            traj_plan_t *plan, traj_sched_t *sched)
{
    const fw_real V = lim->sdot_max;
    const fw_real A = lim->sddot_max;
    const fw_real J = lim->sdddot_max;
    FW_CHECK(fw_isfinite(V) && fw_isfinite(A) && fw_isfinite(J), FW_ERR_NANINF);
    FW_CHECK((V > FW_R(0.0)) && (A > FW_R(0.0)) && (J > FW_R(0.0)), FW_ERR_ARG);
    fw_real tj;
    fw_real th;
    fw_real tc;
    continuous_profile(L, V, A, J, &tj, &th, &tc);
    plan->s0 = s0;
    plan->s1 = s1;
    /* Round every phase up to whole ticks: the continuous peaks only shrink when the phases
     * are stretched at fixed distance, so the rounded plan is feasible; one extra cruise tick
     * makes up for the "- 1" in l and gives the sddot sign change a zero tick in between. */
    uint32_t n_r = 0u;
    uint32_t n_h = 0u;
    uint32_t n_c = 0u;
    if (!ticks_ceil(tj, dt, &n_r) || !ticks_ceil(th, dt, &n_h) || !ticks_ceil(tc, dt, &n_c)) {
        FW_FAULT(FW_ERR_RANGE);
    }
    plan->n_r = (n_r < 1u) ? 1u : n_r;
    plan->n_h = n_h;
    plan->n_c = n_c + 1u;
    bool ok = false;
    for (uint32_t it = 0u; (it < PLAN_FIXUP_ITERS) && !ok; it++) {
        FW_CHECK(plan_ticks(plan) <= TRAJ_LSPB_MAX_TICKS, FW_ERR_RANGE);
        plan_scale(plan, L, dt);
        const int64_t u_peak = (int64_t)plan->n_r * ((int64_t)plan->n_r + (int64_t)plan->n_h);
        const bool ok_j = plan->q_a <= J * dt;
        const bool ok_a = plan->q_a * (fw_real)plan->n_r <= A;
        const bool ok_v = plan->q_v * (fw_real)u_peak <= V;
        ok = ok_j && ok_a && ok_v;
        /* Only rounding of the continuous solution gets here; each bump shrinks the peaks. */
        if (!ok_j) {
            plan->n_r++;
        } else if (!ok_a) {
            plan->n_h++;
        } else if (!ok_v) {
            plan->n_c++;
        } else {
            /* feasible: the loop ends */
        }
    }
    FW_CHECK(ok, FW_ERR_NOCONV);
    plan->a_brake = plan->a_peak; /* set by traj_plan_refine for a stop or speed change */
    plan->a_step = 1;              /* the nominal moves its acceleration by one quantum */
    /* Schedule: ramp up, hold, ramp down, cruise, and the mirror image. */
    const int64_t nr = (int64_t)plan->n_r;
    const int64_t nh = (int64_t)plan->n_h;
    traj_sched_add(sched, nr, 1, 1);            /* 1, 2, ..., n_r */
    traj_sched_add(sched, nh, nr, 0);           /* n_r held */
    traj_sched_add(sched, nr - 1, nr - 1, -1);  /* n_r - 1, ..., 1 */
    traj_sched_add(sched, (int64_t)plan->n_c, 0, 0);
    traj_sched_add(sched, nr, -1, -1);          /* -1, ..., -n_r */
    traj_sched_add(sched, nh, -nr, 0);
    traj_sched_add(sched, nr - 1, -(nr - 1), 1); /* -(n_r - 1), ..., -1 */
    traj_sched_totals(sched, 0);
    FW_CHECK((sched->du == 0) && (sched->dw == plan->W) && (sched->ticks == plan_ticks(plan)),
             FW_ERR_STATE);
    return FW_OK;
}

fw_status_t traj_plan_rest_to_rest(fw_real s0, fw_real s1, const traj_lspb_lim_t *lim, fw_real dt,
                                   traj_plan_t *plan, traj_sched_t *sched)
{
    FW_CHECK((lim != NULL) && (plan != NULL) && (sched != NULL), FW_ERR_ARG);
    traj_sched_clear(sched);
    FW_CHECK(fw_isfinite(s0) && fw_isfinite(s1) && fw_isfinite(dt), FW_ERR_NANINF);
    FW_CHECK((s0 >= FW_R(0.0)) && (s1 <= FW_R(1.0)) && (s0 < s1) && (dt > FW_R(0.0)), FW_ERR_ARG);
    return plan_len(s0, s1, s1 - s0, lim, dt, plan, sched);
}

fw_status_t traj_plan_rest_to_end(fw_real s0, fw_real L, const traj_lspb_lim_t *lim, fw_real dt,
                                  traj_plan_t *plan, traj_sched_t *sched)
{
    FW_CHECK((lim != NULL) && (plan != NULL) && (sched != NULL), FW_ERR_ARG);
    traj_sched_clear(sched);
    FW_CHECK(fw_isfinite(s0) && fw_isfinite(L) && fw_isfinite(dt), FW_ERR_NANINF);
    FW_CHECK((s0 >= FW_R(0.0)) && (s0 < FW_R(1.0)) && (L > FW_R(0.0)) && (L <= FW_R(1.0)) && (dt > FW_R(0.0)),
             FW_ERR_ARG);
    return plan_len(s0, FW_R(1.0), L, lim, dt, plan, sched);
}
