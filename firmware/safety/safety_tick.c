/*
 * safety_tick.c - the safety chain of one control tick, in the order of §2.3.5 / docs/DESIGN.md §3:
 *
 *   robot state check -> FK -> human frame (validate, align, capsules, hold-last-good)
 *   -> proxies in W -> distances -> conditioning -> S_p -> supervisor -> repulsion bias
 *
 * Every stage that cannot produce a trustworthy value sets the data cause (the first one wins)
 * and the supervisor turns it into FAULT on the same tick; distances are still computed from
 * the last good capsules where possible, for the log.
 */
#include "safety.h"

#include "fw_fault.h"

void safety_cfg_default(safety_cfg_t *cfg, fw_real dt)
{
    if (cfg == NULL) {
        return;
    }
    cfg->dt = dt;
    cfg->T_W_B = fw_tf_identity();
    cfg->T_W_B.p = fw_v3(FW_R(0.0), FW_R(0.0), FW_R(0.75)); /* base on the tabletop (docs/DESIGN.md §9) */
    cfg->sp_enabled = true;
    cfg->dq_abs_max_scale = FW_R(1.5); /* |dq| beyond 1.5 x the datasheet limit is not real */
    cfg->q_tol = FW_R(0.05);           /* [rad] beyond the joint limits is not real either */
    safety_human_cfg_default(&cfg->human);
    safety_proxy_cfg_default(&cfg->proxies);
    safety_dist_cfg_default(&cfg->dist);
    safety_cond_cfg_default(&cfg->cond, dt);
    safety_sp_cfg_default(&cfg->sp);
    safety_sup_params_default(&cfg->sup, dt);
    safety_rep_cfg_default(&cfg->rep, dt);
}

static fw_status_t tick_cfg_check(const safety_cfg_t *cfg)
{
    const fw_tf_t *T = &cfg->T_W_B;
    if (!fw_isfinite(cfg->dt) || !(cfg->dt > FW_R(0.0)) || !fw_m3_isfinite(&T->R) ||
        !fw_v3_isfinite(T->p) || !fw_isfinite(cfg->dq_abs_max_scale) ||
        !(cfg->dq_abs_max_scale > FW_R(0.0)) || !fw_isfinite(cfg->q_tol) ||
        (cfg->q_tol < FW_R(0.0))) {
        return FW_ERR_ARG;
    }
    /* one period and one stop radius for every stage */
    if ((cfg->cond.dt != cfg->dt) || (cfg->rep.dt != cfg->dt) || (cfg->sup.dt != cfg->dt) ||
        (cfg->sp.r_stop != cfg->sup.r_stop)) {
        return FW_ERR_ARG;
    }
    if ((safety_human_cfg_check(&cfg->human) != FW_OK) ||
        (safety_proxy_cfg_check(&cfg->proxies) != FW_OK) ||
        (safety_sp_cfg_check(&cfg->sp) != FW_OK) || (safety_rep_cfg_check(&cfg->rep) != FW_OK) ||
        !fw_isfinite(cfg->dist.rho_r) || (cfg->dist.rho_r < FW_R(0.0)) ||
        !fw_isfinite(cfg->dist.tau) || !(cfg->dist.tau > FW_R(0.0))) {
        return FW_ERR_ARG;
    }
    return FW_OK;
}

fw_status_t safety_init(safety_t *s, const safety_cfg_t *cfg)
{
    FW_CHECK(s != NULL, FW_ERR_ARG);
    s->ok = false;
    for (uint32_t i = 0u; i < PANDA_NUM_JOINTS; i++) {
        s->frames.T_B_L[i] = fw_tf_identity();
    }
    s->frames.T_B_F = fw_tf_identity();
    s->frames.T_B_T = fw_tf_identity();
    s->robot.n = 0u;
    for (uint32_t k = 0u; k < SAFETY_MAX_PROXIES; k++) {
        s->robot.cap[k].a = fw_v3_zero();
        s->robot.cap[k].b = fw_v3_zero();
        s->robot.cap[k].radius = FW_R(0.0);
        s->robot.cap[k].active = false;
        s->robot.link[k] = 0u;
        s->robot.group[k] = 0u;
    }
    safety_sup_state_init(&s->sup);
    safety_rep_init(&s->rep);
    safety_sup_params_t bad;
    safety_sup_params_default(&bad, FW_R(0.0)); /* dt = 0: leaves an all-zero (invalid) cfg */
    (void)safety_sup_cfg_make((cfg == NULL) ? &bad : &cfg->sup, &s->sup_cfg);
    fw_status_t st = (cfg == NULL) ? FW_ERR_ARG : tick_cfg_check(cfg);
    if (st == FW_OK) {
        st = safety_human_init(&s->human, &cfg->human);
    }
    if (st == FW_OK) {
        st = safety_cond_init(&s->cond, &cfg->cond);
    }
    if (st == FW_OK) {
        st = safety_sup_cfg_make(&cfg->sup, &s->sup_cfg);
    }
    s->ok = (st == FW_OK);
    return s->ok ? FW_OK : FW_ERR_ARG;
}

static safety_cause_t first(safety_cause_t current, safety_cause_t c)
{
    return (current != SAFETY_CAUSE_NONE) ? current : c;
}

/* q, dq finite and physically possible (a garbage status message must not move the robot). */
static bool robot_state_ok(const safety_cfg_t *cfg, const safety_in_t *in)
{
    if (!fw_all_finite(in->q, PANDA_NUM_JOINTS) || !fw_all_finite(in->dq, PANDA_NUM_JOINTS)) {
        return false;
    }
    if (panda_check_joint_limits(in->q, cfg->q_tol) != FW_OK) {
        return false;
    }
    for (uint32_t i = 0u; i < PANDA_NUM_JOINTS; i++) {
        if (fw_fabs(in->dq[i]) > cfg->dq_abs_max_scale * PANDA_JOINT_LIMITS[i].dq_max) {
            return false;
        }
    }
    return true;
}

/* Geometry stages: FK, human, proxies, distances. Returns the data cause so far. */
static safety_cause_t geometry(safety_t *s, const safety_cfg_t *cfg, const safety_in_t *in,
                               safety_out_t *out, bool *geom_ok)
{
    kin_frames_t *f = &s->frames;
    safety_cause_t cause = robot_state_ok(cfg, in) ? SAFETY_CAUSE_NONE : SAFETY_CAUSE_ROBOT_STATE;
    const kin_cfg_t kcfg = kin_cfg_default(); /* proxies hang on the links, not on the tool */
    const bool fk_ok = (kin_fk(&kcfg, in->q, f) == FW_OK);
    cause = first(cause, fk_ok ? SAFETY_CAUSE_NONE : SAFETY_CAUSE_ROBOT_STATE);
    (void)safety_human_update(&s->human, &cfg->human, in->frame, in->now_us);
    cause = first(cause, s->human.cause);
    *geom_ok = false;
    if (fk_ok) {
        fw_status_t st = safety_proxies_pose(&cfg->proxies, &cfg->T_W_B, f, &s->robot);
        if (st == FW_OK) {
            st = safety_dist_query(&cfg->dist, &s->robot, s->human.cap, &out->dist);
        }
        *geom_ok = (st == FW_OK);
        cause = first(cause, *geom_ok ? SAFETY_CAUSE_NONE : SAFETY_CAUSE_NONFINITE);
    }
    return cause;
}

/* Distances of a tick that could not measure: contact, no witnesses. */
static void dist_unknown(safety_dist_out_t *d)
{
    safety_pair_t p;
    p.valid = false;
    p.d = FW_R(0.0);
    p.w_rob_W = fw_v3_zero();
    p.w_hum_W = fw_v3_zero();
    p.n_W = fw_v3_zero();
    p.proxy = 0u;
    p.link = 0u;
    p.capsule = 0u;
    d->min = p;
    d->d_smooth = FW_R(0.0);
    for (uint32_t g = 0u; g < SAFETY_NUM_GROUPS; g++) {
        d->group[g] = p;
        d->d_group_smooth[g] = FW_R(0.0);
    }
    for (uint32_t c = 0u; c < SAFETY_NUM_HUMAN_CAPSULES; c++) {
        d->d_capsule[c] = FW_R(0.0);
    }
    d->pairs = 0u;
}

/* 1 at d >= SAFETY_CONTACT_FADE, smoothstep(d / SAFETY_CONTACT_FADE) below, 0 at d <= 0 and
 * for a non-finite d (every comparison with NaN is false). */
static fw_real contact_fade(fw_real d)
{
    fw_real f = FW_R(0.0);
    if (d >= SAFETY_CONTACT_FADE) {
        f = FW_R(1.0);
    } else if (d > FW_R(0.0)) {
        f = fw_smoothstep(d / SAFETY_CONTACT_FADE);
    } else {
        f = FW_R(0.0);
    }
    return f;
}

/* The global separation below which some human volume is inside its own caution radius
 * (SSM CONTINUOUS, safety_in_t.r_caution_vol): max_v (r_v - (d_v - d_min)), >= 0. */
static fw_real caution_radius(const safety_in_t *in, const safety_dist_out_t *d)
{
    fw_real r = FW_R(0.0);
    for (uint32_t v = 0u; v < SAFETY_NUM_HUMAN_CAPSULES; v++) {
        if ((in->r_caution_vol[v] > FW_R(0.0)) && (d->d_capsule[v] < SAFETY_D_FAR)) {
            r = fw_max(r, in->r_caution_vol[v] - (d->d_capsule[v] - d->min.d));
        }
    }
    return fw_isfinite(r) ? r : SAFETY_D_FAR;
}

fw_status_t safety_step(safety_t *s, const safety_cfg_t *cfg, const safety_in_t *in,
                        safety_out_t *out)
{
    FW_CHECK((s != NULL) && (in != NULL) && (out != NULL), FW_ERR_ARG);
    const bool usable = s->ok && (cfg != NULL);
    bool geom_ok = false;
    safety_cause_t cause = SAFETY_CAUSE_CONFIG;
    out->d_cond = FW_R(0.0);
    dist_unknown(&out->dist);
    (void)safety_sp_eval(NULL, FW_R(0.0), &out->sp); /* safe defaults: r_eff = SAFETY_D_FAR */
    if (usable) {
        cause = geometry(s, cfg, in, out, &geom_ok);
        /* conditioning: only a clean, current distance enters the filter */
        const fw_status_t cst = safety_cond_step(&s->cond, &cfg->cond, out->dist.min.d,
                                                 (cause == SAFETY_CAUSE_NONE) && geom_ok,
                                                 &out->d_cond);
        cause = first(cause, (cst == FW_OK) ? SAFETY_CAUSE_NONE : SAFETY_CAUSE_NONFINITE);
        /* protective separation distance from the witnesses' speed toward the person */
        fw_status_t sst = FW_OK;
        if (cfg->sp_enabled && geom_ok) {
            sst = safety_sp_compute(&cfg->sp, &s->frames, &cfg->T_W_B, in->dq, &out->dist, &out->sp);
        } else {
            sst = safety_sp_eval(&cfg->sp, FW_R(0.0), &out->sp);
            out->sp.r_eff = cfg->sp.r_stop; /* S_p off: the fixed radius */
        }
        cause = first(cause, (sst == FW_OK) ? SAFETY_CAUSE_NONE : SAFETY_CAUSE_ROBOT_STATE);
    }
    safety_sup_in_t sup_in;
    (void)safety_dist_to_um(out->d_cond, &sup_in.d_min_um);   /* rounds down */
    (void)safety_radius_to_um(out->sp.r_eff, &sup_in.r_stop_eff_um); /* rounds up */
    /* SSM CONTINUOUS: rounds up; non-finite: INT32_MAX, everything is caution */
    (void)safety_radius_to_um(geom_ok ? caution_radius(in, &out->dist) : FW_R(0.0), &sup_in.r_caution_eff_um);
    sup_in.data_cause = cause;
    sup_in.target_valid = in->target_valid;
    sup_in.ik_ok = in->ik_ok;
    sup_in.overrun = in->overrun;
    sup_in.internal_fault = in->internal_fault;
    sup_in.ack = in->ack;
    out->data_cause = cause;
    (void)safety_sup_step(&s->sup_cfg, &s->sup, &sup_in, &s->sup, &out->sup);
    /* contact band: no null-space motion where the envelopes touch. The campaign's seed 1351
     * (S2, RESHAPE hold) had the repulsion move the arm at 0.011 m/s while a person walked into
     * the hand; the fade keeps the null-space velocity from stepping (SAFETY_CONTACT_FADE). */
    out->sup.posture_gain *= contact_fade(out->d_cond);
    /* repulsion: only from clean data, scaled by the supervisor's posture gain */
    const fw_status_t rst = usable ? safety_rep_step(&s->rep, &cfg->rep, &s->frames, &cfg->T_W_B,
                                                     &out->dist, out->sup.posture_gain,
                                                     geom_ok && (cause == SAFETY_CAUSE_NONE),
                                                     &out->rep)
                                   : safety_rep_step(&s->rep, NULL, NULL, NULL, NULL,
                                                     FW_R(0.0), false, &out->rep);
    (void)rst; /* a failed repulsion only zeroes the bias; the mode is not affected */
    return usable ? FW_OK : FW_ERR_ARG;
}
