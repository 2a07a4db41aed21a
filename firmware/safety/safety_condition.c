/*
 * safety_condition.c - conditioning of the global minimum distance (§2.3.4, §2.4.1).
 *
 * The thesis debounces and rate-limits the distance in both directions. A filter that slows a
 * falling distance delays the stop, so here (docs/DESIGN.md §12.4) both act on the release side only:
 *
 *   d_cond(k) = min( d_raw(k),                                 never above the raw value
 *                    min_{j < N} d_raw(k - j),                 release debounce (N samples)
 *                    d_cond(k - 1) + v_rise_max * dt )         rise-rate limit
 *
 * so d_cond(k) <= d_raw(k) on every tick: a falling distance passes through on the same tick
 * (no reaction time added), an isolated upward spike (a limb briefly lost by the tracker and
 * "far away") is ignored for N - 1 ticks, and the conditioned distance can grow no faster than
 * v_rise_max. Downward spikes pass: they can cause a spurious stop, never a missed one.
 */
#include "safety.h"

#include "fw_fault.h"

void safety_cond_cfg_default(safety_cond_cfg_t *cfg, fw_real dt)
{
    if (cfg == NULL) {
        return;
    }
    cfg->dt = dt;
    cfg->v_rise_max = FW_R(2.0); /* [m/s]: above the 1.6 m/s of a walking person (ISO 13855) */
    cfg->n_debounce = 3u;        /* 3 samples: a single-sample outlier never releases */
}

static fw_status_t cfg_check(const safety_cond_cfg_t *cfg)
{
    if (!fw_isfinite(cfg->dt) || !(cfg->dt > FW_R(0.0)) || !fw_isfinite(cfg->v_rise_max) ||
        !(cfg->v_rise_max > FW_R(0.0)) || (cfg->n_debounce == 0u) ||
        (cfg->n_debounce > SAFETY_DEBOUNCE_MAX)) {
        return FW_ERR_ARG;
    }
    return FW_OK;
}

static void restart(safety_cond_t *c)
{
    c->primed = false;
    c->d_prev = FW_R(0.0);
    for (uint32_t i = 0u; i < SAFETY_DEBOUNCE_MAX; i++) {
        c->hist[i] = FW_R(0.0);
    }
    c->head = 0u;
    c->count = 0u;
}

fw_status_t safety_cond_init(safety_cond_t *c, const safety_cond_cfg_t *cfg)
{
    FW_CHECK(c != NULL, FW_ERR_ARG);
    restart(c);
    if ((cfg == NULL) || (cfg_check(cfg) != FW_OK)) {
        return FW_ERR_ARG;
    }
    return FW_OK;
}

fw_status_t safety_cond_step(safety_cond_t *c, const safety_cond_cfg_t *cfg, fw_real d_raw,
                             bool d_valid, fw_real *d_out)
{
    FW_CHECK((c != NULL) && (d_out != NULL), FW_ERR_ARG);
    *d_out = FW_R(0.0); /* safe output on every error path: contact */
    if ((cfg == NULL) || (cfg_check(cfg) != FW_OK)) {
        restart(c);
        return FW_ERR_ARG;
    }
    if (!fw_isfinite(d_raw)) {
        restart(c);
        return FW_ERR_NANINF;
    }
    if (!d_valid) {
        restart(c); /* after a gap the filter restarts from the raw value (still <= raw) */
        return FW_ERR_STATE;
    }
    if ((c->head >= cfg->n_debounce) || (c->count > cfg->n_debounce)) {
        restart(c); /* the window changed (or the state is corrupt): start over */
    }
    /* ring of the last n_debounce raw samples, this one included */
    c->hist[c->head] = d_raw;
    c->head = (c->head + 1u) % cfg->n_debounce;
    if (c->count < cfg->n_debounce) {
        c->count++;
    }
    fw_real d = d_raw; /* safety: the result is never above the raw distance */
    for (uint32_t i = 0u; i < c->count; i++) {
        d = fw_min(d, c->hist[i]); /* release debounce */
    }
    if (c->primed) {
        d = fw_min(d, c->d_prev + cfg->v_rise_max * cfg->dt); /* rise-rate limit */
    }
    c->d_prev = d;
    c->primed = true;
    *d_out = d;
    return FW_OK;
}
