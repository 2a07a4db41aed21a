/*
 * safety_sup_cfg.c - supervisor parameters (SI) -> the integer configuration (um, ticks), its
 * validation, and the metre -> micrometre conversions used at the supervisor's input.
 *
 * Defaults (docs/DESIGN.md §8, Table 4.1 and our choices):
 *   r_stop 0.25 m (SAFETY_R_STOP_DEFAULT_M), r_release 0.28 m, release dwell 0.05 s
 *                                                                   (Table 4.1, §6.1.5)
 *   r_caution 0.40 m: the caution band starts 0.15 m outside the stop band, i.e. about 0.1 s
 *     at the 1.6 m/s of a walking person before the stop radius;
 *   h_caution 0.03 m: the same width as the stop/release hysteresis, and well above one tick's
 *     worth of distance change (2 m/s * 1 ms = 2 mm, §2.5.7);
 *   t_caution 0.10 s: longer than the conditioning window (3 ticks) and the tracker period;
 *   t_rec 0.5 s: the recovery ramp (septic, so jerk-limited);
 *   t_fault_clear 0.1 s = LAT_THR (§2.5.3: "integrity restored for T_stale");
 *   fault_ack_required false (data faults clear by themselves, as in §2.5.1); a cell that wants
 *     a latched FAULT sets it;
 *   hold_policy FREEZE (the conservative one; scenarios choose RESHAPE, docs/DESIGN.md §8);
 *   caution_speed_min 0.3, posture gains 1.0 (track), 1.5 (caution, hold with RESHAPE).
 */
#include "safety.h"

#include "fw_fault.h"

#define UM_PER_M FW_R(1e6)
#define I32_MAX_R FW_R(2147483647.0) /* 2^31 in the float build: the comparisons below still hold */

void safety_sup_params_default(safety_sup_params_t *p, fw_real dt)
{
    if (p == NULL) {
        return;
    }
    p->dt = dt;
    p->r_stop = SAFETY_R_STOP_DEFAULT_M;
    p->r_release = FW_R(0.28);
    p->t_release = FW_R(0.05);
    p->r_caution = FW_R(0.40);
    p->h_caution = FW_R(0.03);
    p->t_caution = FW_R(0.10);
    p->t_rec = FW_R(0.5);
    p->t_fault_clear = FW_R(0.1);
    p->fault_ack_required = false;
    p->hold_policy = SAFETY_HOLD_FREEZE;
    p->caution_speed_min = FW_R(0.3);
    p->gain_track = FW_R(1.0);
    p->gain_caution = FW_R(1.5);
    p->gain_hold = FW_R(1.5);
    p->ssm = SAFETY_SSM_STOP_ONLY; /* the supervisor alone has no speed bound to agree with */
}

/* x [um] already rounded to a whole number: saturate into int32. */
static int32_t sat_i32(fw_real x)
{
    if (x >= I32_MAX_R) {
        return INT32_MAX;
    }
    if (x <= -I32_MAX_R) {
        return INT32_MIN + 1;
    }
    return (int32_t)x;
}

fw_status_t safety_dist_to_um(fw_real d_m, int32_t *um)
{
    FW_CHECK(um != NULL, FW_ERR_ARG);
    if (!fw_isfinite(d_m)) {
        *um = INT32_MIN + 1; /* safety: an unknown distance reads as deep contact */
        return FW_ERR_NANINF;
    }
    *um = sat_i32(fw_floor(d_m * UM_PER_M)); /* round down: closer is conservative */
    return FW_OK;
}

fw_status_t safety_radius_to_um(fw_real r_m, int32_t *um)
{
    FW_CHECK(um != NULL, FW_ERR_ARG);
    if (!fw_isfinite(r_m)) {
        *um = INT32_MAX; /* safety: an unknown stop radius covers everything */
        return FW_ERR_NANINF;
    }
    *um = sat_i32(fw_ceil(r_m * UM_PER_M)); /* round up: larger is conservative */
    return FW_OK;
}

/* A configured radius [m] -> um, nearest (a design value, not a measurement). */
static bool radius_um(fw_real r_m, int32_t *um)
{
    if (!fw_isfinite(r_m) || !(r_m > FW_R(0.0)) || !(r_m < FW_R(1000.0))) {
        return false;
    }
    *um = (int32_t)fw_floor(r_m * UM_PER_M + FW_R(0.5));
    return true;
}

/* A duration [s] -> whole ticks >= 1: the nearest whole number when t/dt is within 1e-6 of it
 * (0.05 / 0.001 is 50, not 51), else rounded up (a longer dwell is the conservative side). */
static bool ticks_of(fw_real t_s, fw_real dt, uint32_t *ticks)
{
    if (!fw_isfinite(t_s) || !(t_s > FW_R(0.0))) {
        return false;
    }
    const fw_real x = t_s / dt;
    if (!fw_isfinite(x) || !(x < FW_R(1e9))) {
        return false;
    }
    const fw_real r = fw_floor(x + FW_R(0.5));
    fw_real n = (fw_fabs(x - r) <= FW_R(1e-6) * fw_max(FW_R(1.0), r)) ? r : fw_ceil(x);
    n = fw_max(n, FW_R(1.0));
    *ticks = (uint32_t)n;
    return true;
}

static bool gain_ok(fw_real g) { return fw_isfinite(g) && (g >= FW_R(0.0)) && (g <= FW_R(100.0)); }

fw_status_t safety_sup_cfg_check(const safety_sup_cfg_t *cfg)
{
    FW_CHECK(cfg != NULL, FW_ERR_ARG);
    const bool radii = (cfg->r_stop_um > 0) && (cfg->r_stop_um < cfg->r_release_um) &&
                       (cfg->r_release_um < cfg->r_caution_um) && (cfg->h_caution_um > 0) &&
                       (cfg->r_caution_um <= (INT32_MAX - cfg->h_caution_um));
    const bool ticks = (cfg->t_release_ticks >= 1u) && (cfg->t_caution_ticks >= 1u) &&
                       (cfg->t_rec_ticks >= 1u) && (cfg->t_fault_clear_ticks >= 1u);
    const bool policy = ((cfg->hold_policy == SAFETY_HOLD_FREEZE) ||
                         (cfg->hold_policy == SAFETY_HOLD_RESHAPE)) &&
                        ((cfg->ssm == SAFETY_SSM_CONTINUOUS) || (cfg->ssm == SAFETY_SSM_STOP_ONLY));
    const bool outs = fw_isfinite(cfg->caution_speed_min) &&
                      (cfg->caution_speed_min > FW_R(0.0)) &&
                      (cfg->caution_speed_min <= FW_R(1.0)) && gain_ok(cfg->gain_track) &&
                      gain_ok(cfg->gain_caution) && gain_ok(cfg->gain_hold);
    return (radii && ticks && policy && outs) ? FW_OK : FW_ERR_ARG;
}

fw_status_t safety_sup_cfg_make(const safety_sup_params_t *p, safety_sup_cfg_t *cfg)
{
    FW_CHECK((p != NULL) && (cfg != NULL), FW_ERR_ARG);
    cfg->r_stop_um = 0; /* an all-zero config fails safety_sup_cfg_check: FAULT/CONFIG */
    cfg->r_release_um = 0;
    cfg->r_caution_um = 0;
    cfg->h_caution_um = 0;
    cfg->t_release_ticks = 0u;
    cfg->t_caution_ticks = 0u;
    cfg->t_rec_ticks = 0u;
    cfg->t_fault_clear_ticks = 0u;
    cfg->fault_ack_required = p->fault_ack_required;
    cfg->hold_policy = p->hold_policy;
    cfg->caution_speed_min = p->caution_speed_min;
    cfg->gain_track = p->gain_track;
    cfg->gain_caution = p->gain_caution;
    cfg->gain_hold = p->gain_hold;
    cfg->ssm = p->ssm;
    if (!fw_isfinite(p->dt) || !(p->dt > FW_R(0.0)) || !(p->dt <= FW_R(1.0))) {
        return FW_ERR_ARG;
    }
    safety_sup_cfg_t c = *cfg;
    const bool ok = radius_um(p->r_stop, &c.r_stop_um) && radius_um(p->r_release, &c.r_release_um) &&
                    radius_um(p->r_caution, &c.r_caution_um) &&
                    radius_um(p->h_caution, &c.h_caution_um) &&
                    ticks_of(p->t_release, p->dt, &c.t_release_ticks) &&
                    ticks_of(p->t_caution, p->dt, &c.t_caution_ticks) &&
                    ticks_of(p->t_rec, p->dt, &c.t_rec_ticks) &&
                    ticks_of(p->t_fault_clear, p->dt, &c.t_fault_clear_ticks);
    if (!ok || (safety_sup_cfg_check(&c) != FW_OK)) {
        return FW_ERR_ARG;
    }
    *cfg = c;
    return FW_OK;
}
