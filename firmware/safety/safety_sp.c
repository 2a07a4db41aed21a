/*
 * safety_sp.c - ISO/TS 15066 protective separation distance for speed and separation
 * monitoring (docs/DESIGN.md §8, beyond the thesis' fixed radii):
 *
 *   S_p = v_h (T_r + T_s) + v_r T_r + S_s + C + Z_d + Z_r
 *   T_s = T_s0 + v_r / a_stop,   S_s = v_r^2 / (2 a_stop)     (constant deceleration a_stop)
 *   r_eff = max(r_stop, S_p)                                  (the stop radius actually used)
 *
 * v_h: the person's speed toward the robot (1.6 m/s, the ISO 13855 walking speed);
 * v_r: the robot's speed toward the person, from the witness point's velocity
 *      v_W = R_W_B J_p(w) dq along the separation direction: v_r = max(0, -n . v_W), n pointing
 *      from the person to the robot (a robot moving away has v_r = 0);
 * T_r: reaction time. Our stop side adds no debounce (safety_condition.c), so T_r is the age
 *      of the data we still accept (LAT_THR = 0.1 s of hold-last-good) plus the tracker and
 *      processing latency (0.02 s): 0.12 s;
 * a_stop: the deceleration the robot is guaranteed to achieve along the separation direction
 *      once stopped: 1.2 m/s^2, the braking cap a_max of Table 4.1 that the LSPB pause uses;
 * C, Z_d, Z_r: intrusion distance and position uncertainties. The capsule radii already cover
 *      the body and part of the tracking error, the proxies the robot with 0.02 m margin, so
 *      the defaults are 0; a cell with a coarser tracker sets Z_d.
 * With these defaults S_p = 1.6 * 0.12 = 0.192 m < r_stop for a robot at rest, and S_p takes
 * over from r_stop = 0.25 m once v_r exceeds about 0.04 m/s.
 */
#include "safety.h"

#include "fw_fault.h"

void safety_sp_cfg_default(safety_sp_cfg_t *cfg)
{
    if (cfg == NULL) {
        return;
    }
    cfg->v_h = FW_R(1.6);
    cfg->T_r = FW_R(0.12);
    cfg->T_s0 = FW_R(0.0);
    cfg->a_stop = FW_R(1.2);
    cfg->C = FW_R(0.0);
    cfg->Z_d = FW_R(0.0);
    cfg->Z_r = FW_R(0.0);
    cfg->r_stop = SAFETY_R_STOP_DEFAULT_M;
}

static bool nonneg(fw_real x) { return fw_isfinite(x) && (x >= FW_R(0.0)); }

fw_status_t safety_sp_cfg_check(const safety_sp_cfg_t *cfg)
{
    FW_CHECK(cfg != NULL, FW_ERR_ARG);
    const bool ok = nonneg(cfg->v_h) && nonneg(cfg->T_r) && nonneg(cfg->T_s0) &&
                    nonneg(cfg->a_stop) && (cfg->a_stop > FW_R(0.0)) && nonneg(cfg->C) &&
                    nonneg(cfg->Z_d) && nonneg(cfg->Z_r) && nonneg(cfg->r_stop) &&
                    (cfg->r_stop > FW_R(0.0));
    return ok ? FW_OK : FW_ERR_ARG;
}

static void sp_fail(safety_sp_out_t *out)
{
    out->v_r = FW_R(0.0);
    out->T_s = FW_R(0.0);
    out->S_s = FW_R(0.0);
    out->S_p = SAFETY_D_FAR;
    out->r_eff = SAFETY_D_FAR; /* safety: an unusable S_p means "stop now" */
}

fw_status_t safety_sp_eval(const safety_sp_cfg_t *cfg, fw_real v_r, safety_sp_out_t *out)
{
    FW_CHECK(out != NULL, FW_ERR_ARG);
    sp_fail(out);
    if ((cfg == NULL) || (safety_sp_cfg_check(cfg) != FW_OK)) {
        return FW_ERR_ARG;
    }
    if (!fw_isfinite(v_r)) {
        return FW_ERR_NANINF;
    }
    if (v_r < FW_R(0.0)) {
        return FW_ERR_ARG; /* a speed toward the person is >= 0 by definition */
    }
    const fw_real T_s = cfg->T_s0 + v_r / cfg->a_stop;
    const fw_real S_s = (v_r * v_r) / (FW_R(2.0) * cfg->a_stop);
    const fw_real S_p = cfg->v_h * (cfg->T_r + T_s) + v_r * cfg->T_r + S_s + cfg->C + cfg->Z_d +
                        cfg->Z_r;
    if (!fw_isfinite(S_p)) {
        return FW_ERR_NANINF;
    }
    out->v_r = v_r;
    out->T_s = T_s;
    out->S_s = S_s;
    out->S_p = S_p;
    out->r_eff = fw_max(cfg->r_stop, S_p);
    return FW_OK;
}

fw_status_t safety_sp_pair_speed(const kin_frames_t *f, const fw_tf_t *T_W_B,
                                 const fw_real dq[PANDA_NUM_JOINTS], const safety_pair_t *pair,
                                 fw_real *v_r)
{
    FW_CHECK((f != NULL) && (T_W_B != NULL) && (dq != NULL) && (pair != NULL) && (v_r != NULL),
             FW_ERR_ARG);
    *v_r = FW_R(0.0);
    if (!fw_all_finite(dq, PANDA_NUM_JOINTS)) {
        return FW_ERR_NANINF;
    }
    if (!pair->valid || (pair->link == 0u)) {
        return FW_OK; /* no witness, or a witness on the fixed base: it does not move */
    }
    if (pair->link > PANDA_NUM_JOINTS) {
        return FW_ERR_ARG;
    }
    /* witness in B, its velocity v_B = J_p dq, back to W */
    const fw_tf_t T_B_W = fw_tf_inverse(T_W_B);
    const fw_vec3_t p_B = fw_tf_apply(&T_B_W, pair->w_rob_W);
    fw_mat_t Jp;
    const fw_status_t st = kin_point_jacobian(f, pair->link, p_B, &Jp);
    if (st != FW_OK) {
        return st;
    }
    fw_vec3_t v_B = fw_v3_zero();
    for (uint32_t r = 0u; r < 3u; r++) {
        for (uint32_t j = 0u; j < PANDA_NUM_JOINTS; j++) {
            v_B.v[r] += Jp.a[r][j] * dq[j];
        }
    }
    const fw_vec3_t v_W = fw_m3_apply(&T_W_B->R, v_B);
    /* n points from the person to the robot: motion toward the person is along -n */
    const fw_real toward = -fw_v3_dot(pair->n_W, v_W);
    if (!fw_isfinite(toward)) {
        return FW_ERR_NANINF;
    }
    *v_r = fw_max(FW_R(0.0), toward);
    return FW_OK;
}

fw_status_t safety_sp_compute(const safety_sp_cfg_t *cfg, const kin_frames_t *f,
                              const fw_tf_t *T_W_B, const fw_real dq[PANDA_NUM_JOINTS],
                              const safety_dist_out_t *dist, safety_sp_out_t *out)
{
    FW_CHECK((out != NULL) && (dist != NULL), FW_ERR_ARG);
    sp_fail(out);
    /* the largest speed toward the person over all witnesses (conservative: the S_p of the
     * fastest witness is compared with the smallest distance) */
    fw_real v_r = FW_R(0.0);
    fw_status_t st = safety_sp_pair_speed(f, T_W_B, dq, &dist->min, &v_r);
    for (uint32_t g = 0u; (g < SAFETY_NUM_GROUPS) && (st == FW_OK); g++) {
        fw_real v_g = FW_R(0.0);
        st = safety_sp_pair_speed(f, T_W_B, dq, &dist->group[g], &v_g);
        v_r = fw_max(v_r, v_g);
    }
    if (st != FW_OK) {
        return st;
    }
    return safety_sp_eval(cfg, v_r, out);
}
