/* sim_metrics.c - per-run metrics accumulated from telemetry (see sim_metrics.h). */
#include "sim_metrics.h"

#include <stddef.h>

#include "fw_so3.h"

static void hist_add(sim_hist_t *h, fw_real x)
{
    uint32_t bin = 0u;
    if (x >= FW_R(1.0)) {
        bin = SIM_HIST_BINS + 1u;
    } else if (x > FW_R(1e-20)) {
        /* 10 bins per decade: bin = 1 + floor(10 (log10 x + 20)) */
        const fw_real b = FW_R(10.0) * (fw_log(x) / fw_log(FW_R(10.0)) + FW_R(20.0));
        const fw_real c = fw_clamp(fw_floor(b), FW_R(0.0), (fw_real)SIM_HIST_BINS - FW_R(1.0));
        bin = 1u + (uint32_t)c;
    } else {
        /* x <= 1e-20 (or NaN): bin 0 */
    }
    h->counts[bin]++;
    h->n++;
}

fw_real sim_hist_percentile(const sim_hist_t *h, fw_real pct)
{
    if (h->n == 0u) {
        return FW_R(0.0);
    }
    const fw_real target = pct / FW_R(100.0) * (fw_real)h->n;
    uint32_t acc = 0u;
    for (uint32_t b = 0u; b < SIM_HIST_BINS + 2u; b++) {
        acc += h->counts[b];
        if ((fw_real)acc >= target) {
            if (b == 0u) {
                return FW_R(1e-20);
            }
            /* upper edge of bin b: 10^((b)/10 - 20) */
            return fw_exp(((fw_real)b / FW_R(10.0) - FW_R(20.0)) * fw_log(FW_R(10.0)));
        }
    }
    return FW_R(1.0);
}

void sim_metrics_init(sim_metrics_t *m, fw_real dt)
{
    const sim_metrics_t zero = {0};
    *m = zero;
    m->dt = dt;
    m->t_complete = FW_R(-1.0);
    m->t_first_stop = FW_R(-1.0);
    m->t_first_release = FW_R(-1.0);
    m->d_min = SAFETY_D_FAR;
    m->d_cond_min = SAFETY_D_FAR;
    m->sigma_min_min = FW_REAL_MAX;
    m->d_true_min = SAFETY_D_FAR;
}

static sim_approach_t *open_approach(sim_metrics_t *m)
{
    if (!m->in_approach || (m->n_approaches == 0u) || (m->n_approaches > SIM_MAX_APPROACHES)) {
        return NULL;
    }
    return &m->approaches[m->n_approaches - 1u];
}

/* Approaches: in below r_caution, out above r_caution + h_caution (the supervisor's hysteresis),
 * with the stops, hold, stop-band and reduced-speed ticks that fall inside. */
static void add_approach(sim_metrics_t *m, const fw_ctrl_cfg_t *cfg, const fw_ctrl_telemetry_t *t, bool stop,
                         bool reduced)
{
    const fw_real r_in = cfg->safety.sup.r_caution;
    const fw_real r_out = r_in + cfg->safety.sup.h_caution;
    if (!m->in_approach && (t->d_min < r_in)) {
        m->in_approach = true;
        if (m->n_approaches < SIM_MAX_APPROACHES) {
            sim_approach_t *a = &m->approaches[m->n_approaches];
            const sim_approach_t zero = {0};
            *a = zero;
            a->t_start = t->t;
            a->t_end = FW_R(-1.0);
            a->d_cond_min = SAFETY_D_FAR;
            a->d_true_min = SAFETY_D_FAR;
        }
        m->n_approaches++;
    } else if (m->in_approach && (t->d_min > r_out)) {
        sim_approach_t *a = open_approach(m);
        if (a != NULL) {
            a->t_end = t->t;
        }
        m->in_approach = false;
    } else {
        /* no change */
    }
    sim_approach_t *a = open_approach(m);
    if (a != NULL) {
        a->n_stops += stop ? 1u : 0u;
        a->ticks_hold += (t->mode == (uint8_t)SAFETY_MODE_HOLD) ? 1u : 0u;
        a->ticks_stop_band += ((t->sup_flags & SAFETY_FLAG_STOP_BAND) != 0u) ? 1u : 0u;
        a->ticks_hold_below_release +=
            ((t->mode == (uint8_t)SAFETY_MODE_HOLD) && (t->d_min < t->r_release_eff)) ? 1u : 0u;
        a->ticks_reduced += reduced ? 1u : 0u;
        a->d_cond_min = fw_min(a->d_cond_min, t->d_min);
    }
}

void sim_metrics_add_truth(sim_metrics_t *m, fw_real d_true)
{
    if (!fw_isfinite(d_true)) {
        return;
    }
    m->d_true_min = fw_min(m->d_true_min, d_true);
    sim_approach_t *a = open_approach(m);
    if (a != NULL) {
        a->d_true_min = fw_min(a->d_true_min, d_true);
    }
}

static void add_transition(sim_metrics_t *m, const fw_ctrl_telemetry_t *t)
{
    if (t->mode == t->mode_prev) {
        return;
    }
    if (m->n_transitions < SIM_MAX_TRANSITIONS) {
        sim_transition_t *x = &m->transitions[m->n_transitions];
        x->tick = t->tick;
        x->from = t->mode_prev;
        x->to = t->mode;
        x->cause = t->cause;
    }
    m->n_transitions++;
    if (t->mode == (uint8_t)SAFETY_MODE_HOLD) {
        m->n_holds++;
        /* the start-up HOLD (INIT -> HOLD) is not a stop */
        if ((t->mode_prev != (uint8_t)SAFETY_MODE_INIT) && (m->t_first_stop < FW_R(0.0))) {
            m->t_first_stop = t->t;
        }
    }
    if (t->mode == (uint8_t)SAFETY_MODE_FAULT) {
        m->n_faults++;
    }
    if ((t->mode == (uint8_t)SAFETY_MODE_RECOVERY) && (m->t_first_stop >= FW_R(0.0)) &&
        (m->t_first_release < FW_R(0.0))) {
        m->t_first_release = t->t;
    }
}

void sim_metrics_add(sim_metrics_t *m, const fw_ctrl_cfg_t *cfg, const fw_ctrl_telemetry_t *t)
{
    if (m->ticks == 0u) {
        for (uint32_t i = 0u; i < FW_CTRL_NJ; i++) {
            m->q_start[i] = t->q_ref[i];
        }
        m->p_start_W = t->p_W_tcp;
        m->r_start_W = t->r_W_tcp;
    }
    m->ticks++;
    add_transition(m, t);
    /* a stop: an entry into HOLD other than the start-up hold */
    const bool stop = (t->mode != t->mode_prev) && (t->mode == (uint8_t)SAFETY_MODE_HOLD) &&
                      (t->mode_prev != (uint8_t)SAFETY_MODE_INIT);
    const bool reduced = t->task_enabled && ((t->ssm_k < FW_R(1.0)) || (t->speed_scale < FW_R(1.0)));
    m->n_stops += stop ? 1u : 0u;
    m->ticks_reduced += reduced ? 1u : 0u;
    add_approach(m, cfg, t, stop, reduced);
    if (t->completed && !m->completed) {
        m->completed = true;
        m->t_complete = t->t;
    }
    m->d_min = fw_min(m->d_min, t->d_raw);
    m->d_cond_min = fw_min(m->d_cond_min, t->d_min);
    m->ticks_hold += (t->mode == (uint8_t)SAFETY_MODE_HOLD) ? 1u : 0u;
    m->ticks_stop_band += ((t->sup_flags & SAFETY_FLAG_STOP_BAND) != 0u) ? 1u : 0u;
    m->kappa_max = fw_max(m->kappa_max, t->kappa);
    if (t->n_sigma > 0u) {
        m->sigma_min_min = fw_min(m->sigma_min_min, t->sigma[t->n_sigma - 1u]);
    }
    m->leak_post_max = fw_max(m->leak_post_max, t->leak_post);
    hist_add(&m->leak_pre_hist, t->leak_pre);
    hist_add(&m->leak_post_hist, t->leak_post);
    m->speed_cap_hits += ((t->ik_flags & IK_SAT_GAMMA) != 0u) ? 1u : 0u;
    m->clip_hits += ((t->ik_flags & IK_SAT_CLIP) != 0u) ? 1u : 0u;
    m->step_cap_hits += ((t->ik_flags & IK_SAT_STEP) != 0u) ? 1u : 0u;
    m->joint_limit_hits += ((t->ik_flags & IK_SAT_POS) != 0u) ? 1u : 0u;
    m->qddot_hits += ((t->monitors & FW_CTRL_MON_QDDOT) != 0u) ? 1u : 0u;
    m->monitors_seen |= t->monitors;
    fw_real dq2 = FW_R(0.0);
    for (uint32_t i = 0u; i < FW_CTRL_NJ; i++) {
        const fw_real dev = t->q_ref[i] - m->q_start[i];
        m->q_dev_sq[i] += dev * dev;
        m->q_dev_max[i] = fw_max(m->q_dev_max[i], fw_fabs(dev));
        dq2 += t->dq_cmd[i] * t->dq_cmd[i];
        const fw_real cap = cfg->ik.dq_cap[i];
        m->joint_speed_binds[i] += (fw_fabs(t->dq_cmd[i]) >= cap * (FW_R(1.0) - FW_R(1e-9))) ? 1u : 0u;
    }
    m->dq_peak = fw_max(m->dq_peak, fw_sqrt(dq2));
    const fw_real drift = fw_v3_norm(fw_v3_sub(t->p_W_tcp, m->p_start_W));
    m->drift_sq += drift * drift;
    m->drift_max = fw_max(m->drift_max, drift);
    const fw_mat3_t R0 = fw_so3_exp(m->r_start_W);
    const fw_mat3_t R = fw_so3_exp(t->r_W_tcp);
    const fw_mat3_t dR = fw_m3_mul_t(&R0, &R);
    m->orient_drift_max = fw_max(m->orient_drift_max, fw_v3_norm(fw_so3_log(&dR)));
    m->track_dev_max = fw_max(m->track_dev_max, fw_v3_norm(fw_v3_sub(t->p_W_tcp, t->p_W_des)));
}
