/*
 * traj_lspb.c - the LSPB time law with pause/resume (§3.4.2, §4.4.6): one progress variable s
 * drives the pose path of traj_pose.c; the schedules come from traj_plan.c.
 *
 * Per tick (bounded work: at most TRAJ_SCHED_MAX_SEGS empty pieces skipped, one plan):
 *   RUN    pause -> stop schedule (BRAKE), or FINISH if a stop would pass s = 1
 *   BRAKE  advance; at its end u = 0 exactly -> HOLD
 *   HOLD   s held; when the pause drops (and the last tick was at rest, sddot = 0) re-plan
 *          the rest of the move from (s, 0) and advance on the same tick
 *   FINISH/RUN at the end of the nominal schedule: s = 1 exactly, DONE
 */
#include "traj_internal.h"

#include "fw_fault.h"

fw_status_t traj_lspb_cfg_check(const traj_lspb_cfg_t *cfg)
{
    FW_CHECK(cfg != NULL, FW_ERR_ARG);
    const fw_real v[7] = {cfg->dt,    cfg->v_max,     cfg->a_max, cfg->j_max,
                          cfg->w_max, cfg->alpha_max, cfg->jw_max};
    FW_CHECK(fw_all_finite(v, 7u), FW_ERR_NANINF);
    FW_CHECK((cfg->dt >= TRAJ_DT_MIN_S) && (cfg->dt <= TRAJ_DT_MAX_S), FW_ERR_ARG);
    for (uint32_t i = 1u; i < 7u; i++) {
        FW_CHECK(v[i] > FW_R(0.0), FW_ERR_ARG);
    }
    return FW_OK;
}

static void state_rest(traj_lspb_t *l, fw_real s)
{
    l->seg = 0u;
    l->seg_tick = 0u;
    l->ticks_left = 0u;
    l->u = 0;
    l->w = 0;
    l->a = 0;
    l->s = s;
    l->sdot = FW_R(0.0);
    l->sddot = FW_R(0.0);
    l->refine = 1u;
    l->u_tgt = 0;
    l->landing = false;
    l->rest_len = FW_R(0.0);
}

/* Plan the rest of the move from (s, 0) to s = 1 with the bounds in force (resume, start). */
static fw_status_t plan_from_rest(traj_lspb_t *l)
{
    traj_lspb_lim_t lim;
    fw_status_t st = traj_lspb_limits(&l->cfg, l->path.D, l->path.theta, &lim);
    if (st != FW_OK) {
        return st;
    }
    if (lim.zero_length || (l->s >= FW_R(1.0))) {
        l->lim = lim;
        state_rest(l, FW_R(1.0));
        l->mode = TRAJ_MODE_DONE;
        return FW_OK;
    }
    traj_plan_t plan;
    traj_sched_t sched;
    st = (l->rest_len > FW_R(0.0)) ? traj_plan_rest_to_end(l->s, l->rest_len, &lim, l->cfg.dt, &plan, &sched)
                                   : traj_plan_rest_to_rest(l->s, FW_R(1.0), &lim, l->cfg.dt, &plan, &sched);
    if (st != FW_OK) {
        return st;
    }
    l->lim = lim;
    l->plan = plan;
    l->sched = sched;
    if (l->ref_pending) { /* the move's plan: the rate its time scale k refers to */
        const int64_t quanta = (int64_t)plan.n_r * ((int64_t)plan.n_r + (int64_t)plan.n_h);
        l->sdot_ref = plan.q_v * (fw_real)quanta;
        l->ref_pending = false;
    }
    state_rest(l, l->s);
    l->ticks_left = sched.ticks;
    l->mode = TRAJ_MODE_RUN;
    return FW_OK;
}

static fw_status_t init_common(traj_lspb_t *l, const traj_lspb_cfg_t *cfg, fw_status_t path_st)
{
    fw_status_t st = path_st;
    if (st == FW_OK) {
        st = traj_lspb_cfg_check(cfg);
    }
    if (st == FW_OK) {
        l->cfg = *cfg;
        l->ref_pending = true;
        st = plan_from_rest(l);
    }
    if (st != FW_OK) {
        state_rest(l, FW_R(0.0));
        l->mode = TRAJ_MODE_INVALID;
    }
    return st;
}

static void lspb_clear(traj_lspb_t *l)
{
    const traj_lspb_t zero = {0};
    *l = zero;
    state_rest(l, FW_R(0.0));
    l->level = TRAJ_SCALE_LEVELS;
    l->mode = TRAJ_MODE_INVALID;
}

fw_status_t traj_lspb_init(traj_lspb_t *lspb, const traj_lspb_cfg_t *cfg, const traj_goal_t *goal)
{
    FW_CHECK(lspb != NULL, FW_ERR_ARG);
    lspb_clear(lspb);
    const fw_status_t pst = (goal == NULL)
                                ? FW_ERR_ARG
                                : traj_path_init(&lspb->path, &goal->T_B_start, &goal->T_B_goal);
    return init_common(lspb, cfg, pst);
}

fw_status_t traj_lspb_init_line(traj_lspb_t *lspb, const traj_lspb_cfg_t *cfg, fw_real D_m,
                                fw_real theta_rad)
{
    FW_CHECK(lspb != NULL, FW_ERR_ARG);
    lspb_clear(lspb);
    return init_common(lspb, cfg, traj_path_init_line(&lspb->path, D_m, theta_rad));
}

void traj_lspb_start_sched(traj_lspb_t *l, const traj_sched_t *sched, traj_lspb_mode_t mode)
{
    l->sched = *sched;
    l->seg = 0u;
    l->seg_tick = 0u;
    l->ticks_left = sched->ticks;
    l->mode = mode;
}

/* Pause requested while running: switch to the stop schedule, or finish the nominal if the
 * stop would not end before s = 1 (the nominal already lands there at rest). */
static void start_stop(traj_lspb_t *l)
{
    traj_plan_t bplan;
    traj_sched_t brake;
    uint32_t K = 1u;
    const fw_status_t st =
        traj_plan_brake(&l->plan, &l->lim, l->cfg.dt, l->u, l->a, &bplan, &brake, &K);
    const int64_t Ki = (int64_t)K;
    if ((st == FW_OK) && (l->w * Ki + brake.dw < bplan.W)) {
        l->plan = bplan; /* finer units: s, sdot and sddot keep their exact values */
        l->u *= Ki;
        l->w *= Ki;
        l->a *= (int32_t)K;
        l->refine = K;
        traj_lspb_start_sched(l, &brake, (brake.ticks == 0u) ? TRAJ_MODE_HOLD : TRAJ_MODE_BRAKE);
    } else {
        l->mode = TRAJ_MODE_FINISH;
    }
}

/* Skip the finished pieces: afterwards seg is the piece of the next tick (or nseg). */
static void skip_done_pieces(traj_lspb_t *l)
{
    for (uint32_t i = 0u; (i < TRAJ_SCHED_MAX_SEGS) && (l->seg < l->sched.nseg) &&
                          (l->seg_tick >= l->sched.seg[l->seg].n);
         i++) {
        l->seg++;
        l->seg_tick = 0u;
    }
}

int32_t traj_lspb_next_accel(const traj_lspb_t *l)
{
    uint32_t seg = l->seg;
    uint32_t seg_tick = l->seg_tick;
    for (uint32_t i = 0u; (i < TRAJ_SCHED_MAX_SEGS) && (seg < l->sched.nseg) &&
                          (seg_tick >= l->sched.seg[seg].n);
         i++) {
        seg++;
        seg_tick = 0u;
    }
    if (seg >= l->sched.nseg) {
        return 0; /* past the schedule: cruise (SCALE) or at rest */
    }
    const traj_seg_t *sg = &l->sched.seg[seg];
    return sg->a0 + sg->da * (int32_t)seg_tick;
}

/* The rest length a HOLD keeps for its re-plan: after a landing (the stop that ends a time-scaled
 * move) the exact rest (W - w) q_s [-], else 0 (the re-plan takes 1 - s). */
static fw_real hold_rest_len(const traj_lspb_t *l)
{
    const int64_t rest = l->plan.W - l->w; /* [quanta] */
    return l->landing ? ((fw_real)rest * l->plan.q_s) : FW_R(0.0);
}

/* One tick of the schedule: a_k from the current piece, u += a, w += u (exact integers). */
static void advance(traj_lspb_t *l)
{
    skip_done_pieces(l);
    int32_t a = 0;
    if (l->seg < l->sched.nseg) {
        const traj_seg_t *sg = &l->sched.seg[l->seg];
        a = sg->a0 + sg->da * (int32_t)l->seg_tick;
        l->seg_tick++;
    }
    l->a = a;
    l->u += (int64_t)a;
    l->w += l->u;
    if (l->ticks_left > 0u) {
        l->ticks_left--;
    }
    if ((l->ticks_left == 0u) && (l->mode != TRAJ_MODE_SCALE)) { /* SCALE cruises on at a = 0 */
        if ((l->mode == TRAJ_MODE_BRAKE) && !(l->landing && (l->w == l->plan.W))) {
            l->mode = TRAJ_MODE_HOLD; /* u == 0 here by construction (traj_plan_brake) */
            l->rest_len = hold_rest_len(l);
        } else {
            l->mode = TRAJ_MODE_DONE; /* u == 0 and w == W: s lands on 1 */
        }
        l->landing = false;
    }
}

static traj_lspb_phase_t phase_of(const traj_lspb_t *l)
{
    traj_lspb_phase_t ph = TRAJ_LSPB_CRUISE;
    switch (l->mode) {
    case TRAJ_MODE_RUN:
    case TRAJ_MODE_SCALE:
        if (l->a > 0) {
            ph = TRAJ_LSPB_ACCEL;
        } else if (l->a < 0) {
            ph = TRAJ_LSPB_DECEL;
        } else {
            ph = TRAJ_LSPB_CRUISE;
        }
        break;
    case TRAJ_MODE_BRAKE:
    case TRAJ_MODE_FINISH:
        ph = TRAJ_LSPB_BRAKE;
        break;
    case TRAJ_MODE_HOLD:
        ph = TRAJ_LSPB_HOLD;
        break;
    case TRAJ_MODE_DONE:
        ph = TRAJ_LSPB_DONE;
        break;
    case TRAJ_MODE_INVALID:
    default:
        ph = TRAJ_LSPB_INVALID;
        break;
    }
    return ph;
}

/* s, sdot, sddot from the integers (s = s0 + q_s w is monotone in w; exactly 1 when done). */
static void update_outputs(traj_lspb_t *l, bool moved)
{
    if (l->mode == TRAJ_MODE_DONE) {
        l->s = FW_R(1.0);
    } else if (moved) {
        const fw_real s = l->plan.s0 + l->plan.q_s * (fw_real)l->w;
        l->s = fw_clamp(s, l->plan.s0, FW_R(1.0));
    } else {
        /* HOLD: s is not recomputed, so it stays bit-identical */
    }
    l->sdot = moved ? l->plan.q_v * (fw_real)l->u : FW_R(0.0);
    l->sddot = moved ? l->plan.q_a * (fw_real)l->a : FW_R(0.0);
}

fw_status_t traj_lspb_advance(traj_lspb_t *lspb, bool pause_requested, traj_lspb_sample_t *out)
{
    return traj_lspb_advance_scaled(lspb, pause_requested, FW_R(1.0), out);
}

fw_status_t traj_lspb_advance_scaled(traj_lspb_t *lspb, bool pause_requested, fw_real k,
                                     traj_lspb_sample_t *out)
{
    FW_CHECK((lspb != NULL) && (out != NULL), FW_ERR_ARG);
    traj_lspb_t *l = lspb;
    out->tick = l->tick;
    l->tick++;
    if (l->mode == TRAJ_MODE_INVALID) {
        out->s = FW_R(0.0);
        out->sdot = FW_R(0.0);
        out->sddot = FW_R(0.0);
        out->phase = TRAJ_LSPB_INVALID;
        out->ticks_left = 0u;
        FW_FAULT(FW_ERR_STATE);
    }
    fw_status_t st_k = FW_OK;
    const uint32_t level = traj_scale_level(k, &st_k);
    const bool stop = pause_requested || (level == 0u); /* k = 0 freezes s as a pause does */
    fw_status_t st = FW_OK;
    if ((l->mode == TRAJ_MODE_RUN) && stop) {
        start_stop(l);
    } else if (l->mode == TRAJ_MODE_SCALE) {
        if (stop) {
            traj_scale_stop(l);
        } else {
            traj_scale_update(l, level);
        }
    } else if ((l->mode == TRAJ_MODE_HOLD) && !stop && (l->a == 0)) {
        st = plan_from_rest(l); /* §3.4.2 resume: rebuild from (s, 0) with the current bounds */
        if (st != FW_OK) {
            l->mode = TRAJ_MODE_HOLD;
        }
    } else {
        /* BRAKE and FINISH run to their end; DONE stays */
    }
    if ((l->mode == TRAJ_MODE_RUN) && (level < TRAJ_SCALE_LEVELS)) {
        traj_scale_enter(l, level); /* may stay RUN (the cap is above the plan), or FINISH */
    }
    l->level = level;
    const bool moving = (l->mode == TRAJ_MODE_RUN) || (l->mode == TRAJ_MODE_BRAKE) ||
                        (l->mode == TRAJ_MODE_FINISH) || (l->mode == TRAJ_MODE_SCALE);
    if (moving) {
        advance(l);
    } else {
        l->a = 0;
        l->u = 0;
    }
    update_outputs(l, moving);
    out->s = l->s;
    out->sdot = l->sdot;
    out->sddot = l->sddot;
    out->phase = phase_of(l); /* the landing tick of a move (stop) already reads DONE (HOLD) */
    out->ticks_left = l->ticks_left;
    return (st != FW_OK) ? st : st_k;
}

fw_status_t traj_lspb_step(traj_lspb_t *lspb, bool pause_requested, traj_lspb_out_t *out)
{
    return traj_lspb_step_scaled(lspb, pause_requested, FW_R(1.0), out);
}

fw_status_t traj_lspb_step_scaled(traj_lspb_t *lspb, bool pause_requested, fw_real k,
                                  traj_lspb_out_t *out)
{
    FW_CHECK((lspb != NULL) && (out != NULL), FW_ERR_ARG);
    traj_lspb_sample_t smp;
    const fw_status_t st = traj_lspb_advance_scaled(lspb, pause_requested, k, &smp);
    out->s = smp.s;
    out->sdot = smp.sdot;
    out->sddot = smp.sddot;
    out->phase = smp.phase;
    out->tick = smp.tick;
    out->ticks_left = smp.ticks_left;
    out->T_B_des = fw_tf_identity();
    out->v_B = fw_v3_zero();
    out->w_B = fw_v3_zero();
    if (smp.phase != TRAJ_LSPB_INVALID) {
        /* pose and twist are pure functions of (s, sdot): bit-identical while held */
        (void)traj_path_pose(&lspb->path, smp.s, &out->T_B_des);
        (void)traj_path_twist(&lspb->path, smp.sdot, &out->v_B, &out->w_B);
    }
    return st;
}

fw_status_t traj_lspb_set_goal(traj_lspb_t *lspb, const fw_tf_t *T_B_goal)
{
    FW_CHECK((lspb != NULL) && (T_B_goal != NULL), FW_ERR_ARG);
    FW_CHECK((lspb->mode == TRAJ_MODE_HOLD) || (lspb->mode == TRAJ_MODE_DONE), FW_ERR_STATE);
    /* §3.4.2 last paragraph: the new move starts at the current reference pose. */
    fw_tf_t T_now;
    fw_status_t st = traj_path_pose(&lspb->path, lspb->s, &T_now);
    traj_path_t path;
    if (st == FW_OK) {
        st = traj_path_init(&path, &T_now, T_B_goal);
    }
    traj_lspb_lim_t lim;
    if (st == FW_OK) {
        st = traj_lspb_limits(&lspb->cfg, path.D, path.theta, &lim);
    }
    fw_real ref = FW_R(0.0);
    if ((st == FW_OK) && !lim.zero_length) {
        traj_plan_t plan; /* validate only: the plan is rebuilt when the hold is released */
        traj_sched_t sched;
        st = traj_plan_rest_to_rest(FW_R(0.0), FW_R(1.0), &lim, lspb->cfg.dt, &plan, &sched);
        const int64_t quanta = (int64_t)plan.n_r * ((int64_t)plan.n_r + (int64_t)plan.n_h);
        ref = plan.q_v * (fw_real)quanta;
    }
    if (st != FW_OK) {
        return st;
    }
    /* Keep the last acceleration: if the stop (or the move) ended on this very tick, the hold
     * spends one tick at sddot = 0 before the new move starts, as for any resume. */
    const int32_t a_last = lspb->a;
    lspb->path = path;
    lspb->lim = lim;
    lspb->ref_pending = true; /* the plan at the release of the hold is the new move's */
    lspb->sdot_ref = ref;     /* the same plan, unless the bounds change before the release */
    state_rest(lspb, FW_R(0.0));
    lspb->a = a_last;
    lspb->mode = TRAJ_MODE_HOLD;
    return FW_OK;
}

fw_status_t traj_lspb_halt(traj_lspb_t *lspb)
{
    FW_CHECK(lspb != NULL, FW_ERR_ARG);
    traj_lspb_t *l = lspb;
    const bool moving = (l->mode == TRAJ_MODE_RUN) || (l->mode == TRAJ_MODE_BRAKE) ||
                        (l->mode == TRAJ_MODE_FINISH) || (l->mode == TRAJ_MODE_SCALE);
    if (!moving || (l->u == 0)) {
        return FW_OK; /* at rest already: nothing to stop (a plan not yet started keeps it) */
    }
    /* s stays where the last tick put it; the rest of the move is re-planned from (s, 0) on
     * release, exactly as after a pause's own stop (a landing keeps its exact rest length). */
    l->rest_len = hold_rest_len(l);
    l->landing = false;
    l->mode = TRAJ_MODE_HOLD;
    l->u = 0;
    l->a = 0;
    l->ticks_left = 0u;
    l->sdot = FW_R(0.0);
    l->sddot = FW_R(0.0);
    return FW_OK;
}

fw_status_t traj_lspb_set_limits(traj_lspb_t *lspb, const traj_lspb_cfg_t *cfg)
{
    FW_CHECK(lspb != NULL, FW_ERR_ARG);
    const fw_status_t st = traj_lspb_cfg_check(cfg);
    if (st != FW_OK) {
        return st;
    }
    FW_CHECK(lspb->mode != TRAJ_MODE_INVALID, FW_ERR_STATE);
    FW_CHECK(cfg->dt == lspb->cfg.dt, FW_ERR_ARG);
    lspb->cfg = *cfg;
    return FW_OK;
}
