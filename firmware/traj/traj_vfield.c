/*
 * traj_vfield.c - distance-shaped attractive vector field (§6.1.1, §3.4.1) with the terminal
 * logic of §2.4.5 / Fig. 6.2: acceptance radius (deadband), dwell, final hold, terminal speed
 * floor and orientation lock near the target. Timers count whole ticks.
 *
 *   e = p_tgt - p, d = |e|, e_hat = e / max(d, eps)
 *   v_cap = min(v_max min(1, d/d_lin), sqrt(2 a_max d)),  v_des = min(k d, v_cap)
 *   v = v_des e_hat                                         (§6.1.1)
 *   w = sat_axis(k_w log(R_set R^T), w_cap)                 (§3.4.1), R_set = R_tgt or R_lock
 *
 * Terminal sequence: the first tick with d <= r_accept is dwell tick 1; after n_dwell dwell
 * ticks come n_hold final-hold ticks; the tick after them reads DONE. So completion is
 * reported exactly n_dwell + n_hold ticks after acceptance entry. Leaving r_accept before
 * completion restarts the approach. Inside r_accept the linear command is zero (deadband).
 */
#include "traj.h"

#include "fw_fault.h"
#include "fw_so3.h"

/* e_hat guard: below this distance the direction is undefined and the command is zero [m]. */
#define VF_DIR_EPS_M FW_R(1e-9)

traj_vfield_cfg_t traj_vfield_cfg_default(fw_real dt)
{
    traj_vfield_cfg_t c;
    c.dt = dt;
    c.k = FW_R(1.2);        /* Table 6.2 */
    c.v_max = FW_R(1.2);    /* Table 4.1 / 6.2 */
    c.a_max = FW_R(1.2);
    c.d_lin = FW_R(0.20);
    c.r_accept = FW_R(0.05);
    c.t_dwell = FW_R(0.25);
    c.t_hold = FW_R(2.0);
    /* Not given by the thesis: 2 cm/s keeps the arrival decisive when k d is small and is far
     * below v_cap(r_accept) = 0.30 m/s, so the braking bound is never raised. */
    c.v_floor = FW_R(0.02);
    c.r_lock = FW_R(0.05);  /* "when within an acceptance radius" (§2.6.5) */
    c.h_lock = FW_R(0.02);
    c.k_w = FW_R(0.45);     /* Table 6.2 orientation K and cap */
    c.w_cap = FW_R(0.12);
    return c;
}

/* Whole ticks of a duration, rounded to nearest; false if out of range. */
static bool duration_ticks(fw_real t, fw_real dt, uint32_t *n)
{
    const fw_real x = fw_floor(t / dt + FW_R(0.5));
    if (!(x >= FW_R(0.0)) || !(x <= FW_R(1e9))) {
        return false;
    }
    *n = (uint32_t)x;
    return true;
}

static fw_status_t vfield_cfg_check(const traj_vfield_cfg_t *c)
{
    FW_CHECK(c != NULL, FW_ERR_ARG);
    const fw_real v[13] = {c->dt,      c->k,      c->v_max,   c->a_max,  c->d_lin,
                           c->r_accept, c->t_dwell, c->t_hold, c->v_floor, c->r_lock,
                           c->h_lock,  c->k_w,    c->w_cap};
    FW_CHECK(fw_all_finite(v, 13u), FW_ERR_NANINF);
    FW_CHECK((c->dt >= TRAJ_DT_MIN_S) && (c->dt <= TRAJ_DT_MAX_S), FW_ERR_ARG);
    FW_CHECK((c->k > FW_R(0.0)) && (c->v_max > FW_R(0.0)) && (c->a_max > FW_R(0.0)) &&
                 (c->d_lin > FW_R(0.0)) && (c->r_accept > FW_R(0.0)),
             FW_ERR_ARG);
    FW_CHECK((c->t_dwell >= FW_R(0.0)) && (c->t_hold >= FW_R(0.0)) && (c->v_floor >= FW_R(0.0)) &&
                 (c->r_lock >= FW_R(0.0)) && (c->h_lock >= FW_R(0.0)) && (c->k_w >= FW_R(0.0)) &&
                 (c->w_cap >= FW_R(0.0)),
             FW_ERR_ARG);
    return FW_OK;
}

void traj_vfield_reset(traj_vfield_t *vf)
{
    if (vf != NULL) {
        vf->phase = TRAJ_VF_APPROACH;
        vf->count = 0u;
        vf->locked = false;
        vf->R_lock_B = fw_m3_identity();
        vf->approach_dir_B = fw_v3_zero();
    }
}

fw_status_t traj_vfield_init(traj_vfield_t *vf, const traj_vfield_cfg_t *cfg)
{
    FW_CHECK(vf != NULL, FW_ERR_ARG);
    traj_vfield_reset(vf);
    vf->n_dwell = 0u;
    vf->n_hold = 0u;
    vf->phase = TRAJ_VF_DONE; /* safe until the configuration is accepted */
    const fw_status_t st = vfield_cfg_check(cfg);
    if (st != FW_OK) {
        return st;
    }
    FW_CHECK(duration_ticks(cfg->t_dwell, cfg->dt, &vf->n_dwell) &&
                 duration_ticks(cfg->t_hold, cfg->dt, &vf->n_hold),
             FW_ERR_ARG);
    vf->cfg = *cfg;
    vf->phase = TRAJ_VF_APPROACH;
    return FW_OK;
}

static void out_zero(traj_vfield_out_t *out, traj_vfield_phase_t phase)
{
    out->v_B = fw_v3_zero();
    out->w_B = fw_v3_zero();
    out->d = FW_R(0.0);
    out->v_cap = FW_R(0.0);
    out->v_des = FW_R(0.0);
    out->phase = phase;
    out->floor_active = false;
    out->locked = false;
    out->complete = (phase == TRAJ_VF_DONE);
}

static bool inputs_finite(const traj_vfield_in_t *in)
{
    return fw_v3_isfinite(in->p_B) && fw_v3_isfinite(in->p_tgt_B) && fw_m3_isfinite(&in->R_B) &&
           fw_m3_isfinite(&in->R_tgt_B);
}

/* Terminal timers (§2.4.5, Fig. 6.2): acceptance -> dwell -> final hold -> done. */
static void terminal_update(traj_vfield_t *vf, bool inside, fw_vec3_t e_hat)
{
    if (!inside) {
        vf->phase = TRAJ_VF_APPROACH;
        vf->count = 0u;
        return;
    }
    if (vf->phase == TRAJ_VF_APPROACH) {
        vf->phase = TRAJ_VF_DWELL;
        vf->count = 0u;
        vf->approach_dir_B = e_hat; /* recorded approach direction (§2.4.5) */
    }
    if ((vf->phase == TRAJ_VF_DWELL) && (vf->count >= vf->n_dwell)) {
        vf->phase = TRAJ_VF_HOLD;
        vf->count = 0u;
    }
    if ((vf->phase == TRAJ_VF_HOLD) && (vf->count >= vf->n_hold)) {
        vf->phase = TRAJ_VF_DONE;
    }
    if (vf->phase != TRAJ_VF_DONE) {
        vf->count++;
    }
}

/* Speed law of §6.1.1 with the terminal speed floor, and the one-tick no-overshoot bound. */
static fw_real speed_law(const traj_vfield_cfg_t *c, fw_real d, fw_real *v_cap, bool *floored)
{
    const fw_real taper = c->v_max * fw_min(FW_R(1.0), d / c->d_lin);
    *v_cap = fw_min(taper, fw_sqrt(FW_R(2.0) * c->a_max * d));
    fw_real v = fw_min(c->k * d, *v_cap);
    *floored = false;
    if (v < c->v_floor) { /* §2.4.5 terminal speed floor, never above the braking cap */
        const fw_real vf = fw_min(c->v_floor, *v_cap);
        *floored = vf > v;
        v = fw_max(v, vf);
    }
    return fw_min(v, d / c->dt); /* never past the target within one tick */
}

/* Orientation command, with the lock latched near the target (no wrist flips). */
static fw_vec3_t orientation_cmd(traj_vfield_t *vf, const traj_vfield_in_t *in, fw_real d)
{
    const traj_vfield_cfg_t *c = &vf->cfg;
    if (!vf->locked && (d <= c->r_lock)) {
        vf->locked = true;
        vf->R_lock_B = in->R_B; /* hold the orientation the tool has on arrival */
    } else if (vf->locked && (d > c->r_lock + c->h_lock)) {
        vf->locked = false;
    } else {
        /* unchanged */
    }
    const fw_mat3_t *R_set = vf->locked ? &vf->R_lock_B : &in->R_tgt_B;
    const fw_mat3_t R_err = fw_m3_mul_t(&in->R_B, R_set); /* R^T R_set */
    /* e_w = log(R_set R^T) in B = R log(R^T R_set) */
    const fw_vec3_t e_w = fw_m3_apply(&in->R_B, fw_so3_log(&R_err));
    fw_vec3_t w;
    for (uint32_t i = 0u; i < 3u; i++) {
        w.v[i] = fw_clamp(c->k_w * e_w.v[i], -c->w_cap, c->w_cap);
    }
    return w;
}

fw_status_t traj_vfield_step(traj_vfield_t *vf, const traj_vfield_in_t *in, traj_vfield_out_t *out)
{
    FW_CHECK((vf != NULL) && (in != NULL) && (out != NULL), FW_ERR_ARG);
    out_zero(out, vf->phase);
    FW_CHECK(inputs_finite(in), FW_ERR_NANINF);
    const fw_vec3_t e = fw_v3_sub(in->p_tgt_B, in->p_B);
    const fw_real d = fw_v3_norm(e);
    FW_CHECK(fw_isfinite(d), FW_ERR_NANINF);
    out->d = d;
    if ((vf->phase == TRAJ_VF_DONE) || in->hold) {
        out->locked = vf->locked;
        return FW_OK; /* completed, or gated by the supervisor: zero twist, timers frozen */
    }
    const fw_vec3_t e_hat = fw_v3_normalize(e, VF_DIR_EPS_M);
    const bool inside = d <= vf->cfg.r_accept;
    terminal_update(vf, inside, e_hat);
    fw_real v_cap = FW_R(0.0);
    bool floored = false;
    const fw_real v_law = speed_law(&vf->cfg, d, &v_cap, &floored);
    out->v_cap = v_cap;
    out->phase = vf->phase;
    out->complete = (vf->phase == TRAJ_VF_DONE);
    if (vf->phase == TRAJ_VF_APPROACH) {
        out->v_des = v_law;
        out->floor_active = floored;
        out->v_B = fw_v3_scale(e_hat, v_law);
    }
    if (vf->phase != TRAJ_VF_DONE) {
        out->w_B = orientation_cmd(vf, in, d);
    }
    out->locked = vf->locked;
    return FW_OK;
}
