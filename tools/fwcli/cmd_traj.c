/* cmd_traj.c - fwcli lspb (docs/DESIGN.md §11): the LSPB time law with scripted pauses.
 *
 * {"D": m, "theta": rad, "v_max", "a_max", "w_max", "alpha_max", "j_max", "dt", "ticks": n,
 *  "pause": [[k0, k1], ...]}  ->  {"s": [n], "sdot": [n]}
 *
 * One sample per tick: sample k is the progress after tick k (k = 0 is the first tick of
 * motion). Pause window [k0, k1]: pause requested at tick k0, resume requested at tick k1
 * (the pause request is active on ticks k0 <= k < k1). Windows must be non-empty, in order
 * and not overlapping. "pause" may be omitted. "j_max" [m/s^3] bounds the translational jerk;
 * the optional "jw_max" [rad/s^3] bounds the rotational jerk and defaults to the value of
 * "j_max". D = theta = 0 is a defined no-motion result: s = 1, sdot = 0 on every tick. */
#include "commands.h"
#include "traj.h"

#define LSPB_CLI_MAX_TICKS 2000000L

static fwcli_status_t read_windows(const cJSON *in, traj_window_t *w, uint32_t *n, fwcli_err_t *err)
{
    *n = 0u;
    const cJSON *arr = cJSON_GetObjectItemCaseSensitive(in, "pause");
    if (arr == NULL) {
        return FWCLI_OK;
    }
    if (!cJSON_IsArray(arr) || (cJSON_GetArraySize(arr) > (int)TRAJ_MAX_WINDOWS)) {
        return fwcli_fail(err, "\"pause\" must be a list of at most %u [k0, k1] pairs",
                          TRAJ_MAX_WINDOWS);
    }
    const cJSON *pair = NULL;
    cJSON_ArrayForEach(pair, arr)
    {
        double k[2] = {-1.0, -1.0};
        const bool is_pair = cJSON_IsArray(pair) && (cJSON_GetArraySize(pair) == 2);
        for (int i = 0; is_pair && (i < 2); i++) {
            const cJSON *item = cJSON_GetArrayItem(pair, i);
            k[i] = cJSON_IsNumber(item) ? item->valuedouble : -1.0;
        }
        if (!is_pair || !(k[0] >= 0.0) || !(k[1] >= 0.0) || (k[0] != floor(k[0])) ||
            (k[1] != floor(k[1])) || (k[0] > 4e9) || (k[1] > 4e9)) {
            return fwcli_fail(err, "\"pause\"[%u] must be a pair [k0, k1] of whole tick numbers >= 0",
                              *n);
        }
        w[*n].k0 = (uint32_t)k[0];
        w[*n].k1 = (uint32_t)k[1];
        (*n)++;
    }
    if (traj_windows_check(w, *n) != FW_OK) {
        return fwcli_fail(err, "\"pause\" windows must have k0 < k1, be in order and not overlap "
                               "(k0 >= the previous k1)");
    }
    return FWCLI_OK;
}

static fwcli_status_t read_cfg(const cJSON *in, traj_lspb_cfg_t *cfg, fw_real *D, fw_real *theta,
                               fwcli_err_t *err)
{
    static const char *const bound_keys[6] = {"v_max", "a_max", "j_max", "w_max", "alpha_max", "dt"};
    fw_real *bound[6] = {&cfg->v_max, &cfg->a_max, &cfg->j_max, &cfg->w_max, &cfg->alpha_max, &cfg->dt};
    if ((json_get_real(in, "D", D, err) != FWCLI_OK) ||
        (json_get_real(in, "theta", theta, err) != FWCLI_OK)) {
        return FWCLI_ERR;
    }
    if ((*D < FW_R(0.0)) || (*theta < FW_R(0.0))) {
        return fwcli_fail(err, "\"D\" and \"theta\" must be >= 0 (they are a length and an angle)");
    }
    for (int i = 0; i < 6; i++) {
        if (json_get_real(in, bound_keys[i], bound[i], err) != FWCLI_OK) {
            return FWCLI_ERR;
        }
        if (!(*bound[i] > FW_R(0.0))) {
            return fwcli_fail(err, "\"%s\" must be > 0, is %.6g", bound_keys[i], (double)*bound[i]);
        }
    }
    cfg->jw_max = cfg->j_max;
    if (json_get_real_opt(in, "jw_max", &cfg->jw_max, err) != FWCLI_OK) {
        return FWCLI_ERR;
    }
    if (!(cfg->jw_max > FW_R(0.0))) {
        return fwcli_fail(err, "\"jw_max\" must be > 0, is %.6g", (double)cfg->jw_max);
    }
    if ((cfg->dt < TRAJ_DT_MIN_S) || (cfg->dt > TRAJ_DT_MAX_S)) {
        return fwcli_fail(err, "\"dt\" must be in [%g, %g] s, is %.6g", (double)TRAJ_DT_MIN_S,
                          (double)TRAJ_DT_MAX_S, (double)cfg->dt);
    }
    return FWCLI_OK;
}

fwcli_status_t fwcli_cmd_lspb(const cJSON *in, cJSON *out, fwcli_err_t *err)
{
    static const char *const keys[] = {"D",      "theta", "v_max", "a_max", "w_max", "alpha_max",
                                       "j_max",  "jw_max", "dt",   "ticks", "pause", NULL};
    traj_lspb_cfg_t cfg;
    fw_real D = FW_R(0.0);
    fw_real theta = FW_R(0.0);
    long ticks = 0;
    traj_window_t win[TRAJ_MAX_WINDOWS];
    uint32_t nwin = 0u;
    if ((json_check_keys(in, keys, err) != FWCLI_OK) ||
        (read_cfg(in, &cfg, &D, &theta, err) != FWCLI_OK) ||
        (json_get_int(in, "ticks", 0, LSPB_CLI_MAX_TICKS, &ticks, err) != FWCLI_OK) ||
        (read_windows(in, win, &nwin, err) != FWCLI_OK)) {
        return FWCLI_ERR;
    }
    traj_lspb_t lspb;
    const fw_status_t st = traj_lspb_init_line(&lspb, &cfg, D, theta);
    if (st != FW_OK) {
        return fwcli_fail(err, "lspb: %s%s", fw_status_name(st),
                          (st == FW_ERR_RANGE) ? " (the move would last more than the plan limit of "
                                                 "500000 ticks)"
                                               : "");
    }
    cJSON *s = cJSON_AddArrayToObject(out, "s");
    cJSON *sdot = cJSON_AddArrayToObject(out, "sdot");
    for (long k = 0; k < ticks; k++) {
        traj_lspb_sample_t smp;
        const bool pause = traj_windows_active(win, nwin, (uint32_t)k);
        const fw_status_t sst = traj_lspb_advance(&lspb, pause, &smp);
        if (sst != FW_OK) {
            return fwcli_fail(err, "lspb: tick %ld: %s", k, fw_status_name(sst));
        }
        cJSON_AddItemToArray(s, json_real(smp.s));
        cJSON_AddItemToArray(sdot, json_real(smp.sdot));
    }
    return FWCLI_OK;
}
