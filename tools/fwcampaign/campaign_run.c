/* campaign_run.c - one episode closed loop in-process (see campaign_run.h). */
#include "campaign_run.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define SCENARIO_TEXT_LEN 8192u

int episode_settings(const episode_t *ep, settings_t *s, char err[SETTINGS_ERR_LEN])
{
    char v[160];
    settings_init(s);
    snprintf(v, sizeof v, "%u", (unsigned)ep->scenario);
    int rc = settings_put(s, "scenario.id", v, err);
    snprintf(v, sizeof v, "campaign episode %llu", (unsigned long long)ep->seed);
    rc |= settings_put(s, "scenario.name", v, err);
    snprintf(v, sizeof v, "%.17g", ep->duration_s);
    rc |= settings_put(s, "scenario.duration_s", v, err);
    snprintf(v, sizeof v, "%.17g", ep->period_s);
    rc |= settings_put(s, "timing.period_s", v, err);
    if (ep->scenario <= 4u) {
        snprintf(v, sizeof v, "%.17g, %.17g, %.17g", ep->goal_W[0], ep->goal_W[1], ep->goal_W[2]);
        rc |= settings_put(s, "primary_task.goal_W_m", v, err);
    }
    rc |= settings_put(s, "human.source", "synthetic", err);
    return (rc != 0) ? -1 : 0;
}

static int load(campaign_run_t *r, const settings_t *layers, char err[SETTINGS_ERR_LEN])
{
    static char text[SCENARIO_TEXT_LEN];
    if (settings_to_ini(layers, text, sizeof text) != 0) {
        snprintf(err, SETTINGS_ERR_LEN, "scenario text longer than %u bytes", SCENARIO_TEXT_LEN);
        return -1;
    }
    char e[CFG_ERR_LEN];
    if (fw_scenario_parse("episode", text, 0.0, &r->sc, e) != 0) {
        snprintf(err, SETTINGS_ERR_LEN, "%s", e);
        return -1;
    }
    return 0;
}

int campaign_run_begin(campaign_run_t *r, const episode_t *ep, const settings_t *user, char err[SETTINGS_ERR_LEN])
{
    memset(r, 0, sizeof *r);
    r->ep = *ep;
    static settings_t layers;
    if (episode_settings(&r->ep, &layers, err) != 0 || settings_merge(&layers, user, err) != 0) {
        return -1;
    }
    /* A drawn goal the firmware refuses as outside its workspace is pulled toward a central
     * one, in fixed steps (deterministic); a user's goal is never changed. */
    int rc = load(r, &layers, err);
    static const double centre[3] = {0.45, 0.0, 1.20};
    for (int step = 1; rc != 0 && step <= 4 && r->ep.scenario <= 4u && strstr(err, "invalid scenario") != NULL; step++) {
        for (int i = 0; i < 3; i++) {
            r->ep.goal_W[i] = ep->goal_W[i] + 0.25 * step * (centre[i] - ep->goal_W[i]);
        }
        if (episode_settings(&r->ep, &layers, err) != 0 || settings_merge(&layers, user, err) != 0) {
            return -1;
        }
        rc = load(r, &layers, err);
    }
    if (rc != 0) {
        return -1;
    }
    r->ep.scenario = r->sc.ctrl.scenario; /* as run (a --set scenario.id wins) */
    r->ep.period_s = (double)r->sc.ctrl.dt;
    r->ep.duration_s = (double)r->sc.duration_s;
    const char *why = NULL;
    if (fw_ctrl_init(&r->ctrl, &r->sc.ctrl, &why) != FW_OK) {
        snprintf(err, SETTINGS_ERR_LEN, "controller refused the scenario: %s", (why != NULL) ? why : "?");
        return -1;
    }
    r->pcfg.dt = r->sc.ctrl.dt;
    r->pcfg.tau = r->sc.servo_tau_s;
    sim_plant_init(&r->plant, r->sc.q0);
    r->n_ticks = (uint32_t)(r->ep.duration_s / r->ep.period_s + 0.5);
    r->fault_tick = (uint32_t)(r->ep.fault_t_s / r->ep.period_s + 0.5);
    r->sensor_rng.s = ep->seed * UINT64_C(0xD1B54A32D192ED03) + UINT64_C(0x8BB84B93962EACC9);
    r->last_t_deliver = -1.0;
    for (uint32_t i = 0u; i < FW_CTRL_NJ; i++) {
        r->q_stale[i] = (double)r->plant.q[i];
    }
    return 0;
}

/* The injected skeleton-stream stop: frames captured in [t_f, t_f + d) are never sent. */
static bool stream_stopped_at(const episode_t *ep, double t)
{
    if (ep->fault != FAULT_STALE_STREAM || t < ep->fault_t_s) {
        return false;
    }
    return (ep->fault_d_s <= 0.0) || (t < ep->fault_t_s + ep->fault_d_s);
}

/* Capture every frame due by time t and queue it with its delivery time and effects. */
static void capture_frames(campaign_run_t *r, double t)
{
    const episode_t *ep = &r->ep;
    const fw_tf_t T_S_W = fw_tf_inverse(&r->sc.ctrl.safety.human.T_W_S);
    for (;;) {
        const double t_nom = (double)r->next_capture / ep->rate_hz;
        if (t_nom > t + 0.01) {
            return; /* jitter is below 0.01 s: no later frame can be due */
        }
        /* the draws of a frame are made once, in frame order */
        campaign_rng_t probe = r->sensor_rng;
        const double t_c = fmax(0.0, t_nom + campaign_rng_uniform(&probe, -ep->jitter_s, ep->jitter_s));
        if (t_c > t) {
            return; /* not yet captured; the same draw is made again next tick */
        }
        r->sensor_rng = probe;
        const uint32_t n = r->next_capture++;
        double t_d = t_c + ep->latency_s + campaign_rng_uniform(&r->sensor_rng, 0.0, ep->latency_jit_s);
        const bool drop = campaign_rng_uniform(&r->sensor_rng, 0.0, 1.0) < ep->p_drop;
        const bool invalid = campaign_rng_uniform(&r->sensor_rng, 0.0, 1.0) < ep->p_invalid;
        const bool nan_joint = campaign_rng_uniform(&r->sensor_rng, 0.0, 1.0) < ep->p_nan;
        const uint32_t nan_j = campaign_rng_below(&r->sensor_rng, PERSON_NUM_JOINTS);
        if (drop || stream_stopped_at(ep, t_c)) {
            continue;
        }
        if (t_d < r->last_t_deliver) {
            t_d = r->last_t_deliver; /* the transport keeps the order */
        }
        r->last_t_deliver = t_d;
        if (r->n_pend >= CAMPAIGN_PENDING) {
            /* the oldest queued frame is superseded */
            memmove(&r->pend[0], &r->pend[1], (CAMPAIGN_PENDING - 1u) * sizeof r->pend[0]);
            r->n_pend--;
        }
        pending_frame_t *pf = &r->pend[r->n_pend++];
        pf->t_capture = t_c;
        pf->t_deliver = t_d;
        double p_W[PERSON_NUM_JOINTS][3];
        person_pose_W(ep, t_c, p_W);
        for (uint32_t j = 0u; j < PERSON_NUM_JOINTS; j++) {
            const fw_vec3_t w = fw_v3((fw_real)p_W[j][0], (fw_real)p_W[j][1], (fw_real)p_W[j][2]);
            pf->frame.p_S[j] = fw_tf_apply(&T_S_W, w);
        }
        if (nan_joint) {
            pf->frame.p_S[nan_j].v[1] = (fw_real)NAN;
        }
        pf->frame.t_us = (int64_t)llround(t_c * 1e6);
        pf->frame.seq = n;
        pf->frame.joint_mask = (1u << PERSON_NUM_JOINTS) - 1u;
        pf->frame.valid = !invalid;
    }
}

bool campaign_run_tick(campaign_run_t *r, campaign_tick_t *tk)
{
    if (r->k >= r->n_ticks) {
        return false;
    }
    const episode_t *ep = &r->ep;
    const uint32_t k = r->k;
    const double dt = ep->period_s;
    memset(tk, 0, sizeof *tk);
    tk->k = k;
    tk->t = (double)k * dt;
    for (uint32_t i = 0u; i < FW_CTRL_NJ; i++) {
        tk->q[i] = (double)r->plant.q[i];
    }
    person_pose_W(ep, tk->t, tk->p_true);
    /* the person through the sensor: the latest queued frame whose delivery time has come
     * (earlier ones due on the same tick are superseded: one frame per tick) */
    fw_ctrl_in_t in;
    sim_loop_input(&r->plant, NULL, NULL, k, r->sc.ctrl.dt, &r->delivered, &in);
    capture_frames(r, tk->t);
    uint32_t due = 0u;
    while (due < r->n_pend && r->pend[due].t_deliver <= tk->t + 1e-9) {
        due++;
    }
    if (due > 0u) {
        r->delivered = r->pend[due - 1u].frame;
        tk->frame = true;
        tk->frame_t_capture = r->pend[due - 1u].t_capture;
        tk->frame_clean = r->delivered.valid;
        for (uint32_t j = 0u; j < PERSON_NUM_JOINTS; j++) {
            tk->frame_clean = tk->frame_clean && fw_v3_isfinite(r->delivered.p_S[j]);
        }
        in.human = &r->delivered;
        memmove(&r->pend[0], &r->pend[due], (r->n_pend - due) * sizeof r->pend[0]);
        r->n_pend -= due;
    }
    tk->stream_stopped = stream_stopped_at(ep, tk->t);
    /* faults of the robot side and the clock */
    const uint32_t since = (k >= r->fault_tick) ? k - r->fault_tick : UINT32_MAX;
    bool overrun = false;
    switch (ep->fault) {
    case FAULT_OVERRUN_SINGLE:
        overrun = (since == 0u);
        tk->fault_active = overrun;
        break;
    case FAULT_OVERRUN_DOUBLE:
        overrun = (since <= 1u);
        tk->fault_active = overrun;
        break;
    case FAULT_STALE_STREAM:
        tk->fault_active = tk->stream_stopped;
        break;
    case FAULT_NAN_ROBOT:
        if (since < ep->fault_n) {
            in.q[(ep->seed % 7u)] = (fw_real)NAN;
            tk->fault_active = true;
            tk->robot_input_bad = true;
        }
        break;
    case FAULT_LOSS_1:
    case FAULT_LOSS_20:
    case FAULT_LOSS_100: {
        const uint32_t n = (ep->fault == FAULT_LOSS_1) ? 1u : ((ep->fault == FAULT_LOSS_20) ? 20u : 100u);
        if (since < n) {
            in.robot_fresh = false;
            for (uint32_t i = 0u; i < FW_CTRL_NJ; i++) {
                in.q[i] = (fw_real)r->q_stale[i];
                in.dq[i] = (fw_real)r->dq_stale[i];
            }
            tk->fault_active = true;
            tk->robot_input_bad = true;
        }
        break;
    }
    case FAULT_NONE:
    case FAULT_KIND_COUNT:
    default:
        break;
    }
    if (!tk->robot_input_bad) {
        for (uint32_t i = 0u; i < FW_CTRL_NJ; i++) {
            r->q_stale[i] = (double)in.q[i];
            r->dq_stale[i] = (double)in.dq[i];
        }
    }
    campaign_hal_overrun(overrun);
    (void)fw_ctrl_tick(&r->ctrl, &r->sc.ctrl, &in, &tk->out);
    campaign_hal_overrun(false);
    (void)sim_plant_step(&r->plant, &r->pcfg, tk->out.q_cmd, tk->out.dq_cmd);
    r->k++;
    return true;
}
