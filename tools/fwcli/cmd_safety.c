/* cmd_safety.c - fwcli distance and supervisor (docs/DESIGN.md §11): the safety core's closed-form
 * distances and its state machine alone.
 *
 * distance   {"p":[3], "a":[3], "b":[3], "r":x}                      point - capsule
 *            {"a1":[3], "b1":[3], "r1":x, "a2":[3], "b2":[3], "r2":x}  capsule - capsule
 *            -> {"d": signed surface distance [m], "w1":[3], "w2":[3]} (witnesses; for the point
 *            form w1 is the point itself). A sphere is a capsule with a == b.
 * supervisor {"cfg":{"dt","r_stop","r_release","t_release","r_caution","h_caution","t_caution"},
 *             "d_min":[per tick, m], "valid":[per tick]}
 *            -> {"mode":[names], "task_enabled":[bools], "speed_scale":[numbers]}, one per tick.
 *            d_min is the conditioned distance; times in s; missing cfg keys (and a missing cfg)
 *            take the firmware defaults; "t_rec" and "t_fault_clear" are accepted too. A null in
 *            d_min is a non-finite sample and "valid": false an invalid one: both are FAULT
 *            inputs (causes "nonfinite" and "frame_invalid"). "valid" may be omitted (all valid)
 *            and may hold booleans or 0/1. Sequences of any length are streamed through cJSON's
 *            lists (no fixed-size buffer). The stop radius is r_stop (no S_p here).
 */
#include <math.h>
#include <string.h>

#include "commands.h"
#include "safety.h"

fwcli_status_t fwcli_cmd_distance(const cJSON *in, cJSON *out, fwcli_err_t *err)
{
    static const char *const point_keys[] = {"p", "a", "b", "r", NULL};
    static const char *const capsule_keys[] = {"a1", "b1", "r1", "a2", "b2", "r2", NULL};
    const bool point = (cJSON_GetObjectItemCaseSensitive(in, "p") != NULL);
    fw_vec3_t a1, b1, a2, b2;
    fw_real r1 = FW_R(0.0), r2 = FW_R(0.0);
    if (point) {
        if ((json_check_keys(in, point_keys, err) != FWCLI_OK) ||
            (json_get_real_array(in, "p", 3u, a1.v, err) != FWCLI_OK) ||
            (json_get_real_array(in, "a", 3u, a2.v, err) != FWCLI_OK) ||
            (json_get_real_array(in, "b", 3u, b2.v, err) != FWCLI_OK) ||
            (json_get_real(in, "r", &r2, err) != FWCLI_OK)) {
            return FWCLI_ERR;
        }
        b1 = a1;
    } else if ((json_check_keys(in, capsule_keys, err) != FWCLI_OK) ||
               (json_get_real_array(in, "a1", 3u, a1.v, err) != FWCLI_OK) ||
               (json_get_real_array(in, "b1", 3u, b1.v, err) != FWCLI_OK) ||
               (json_get_real(in, "r1", &r1, err) != FWCLI_OK) ||
               (json_get_real_array(in, "a2", 3u, a2.v, err) != FWCLI_OK) ||
               (json_get_real_array(in, "b2", 3u, b2.v, err) != FWCLI_OK) ||
               (json_get_real(in, "r2", &r2, err) != FWCLI_OK)) {
        return FWCLI_ERR;
    }
    if ((r1 < FW_R(0.0)) || (r2 < FW_R(0.0))) {
        return fwcli_fail(err, "radii must be >= 0");
    }
    safety_dist_t d;
    const fw_status_t st = safety_dist_capsule_capsule(a1, b1, r1, a2, b2, r2, &d);
    if (st != FW_OK) {
        return fwcli_fail(err, "distance: %s", fw_status_name(st));
    }
    json_put_real(out, "d", d.d);
    json_put_real_array(out, "w1", d.w1.v, 3u);
    json_put_real_array(out, "w2", d.w2.v, 3u);
    return FWCLI_OK;
}

static fwcli_status_t read_sup_cfg(const cJSON *in, safety_sup_cfg_t *cfg, fwcli_err_t *err)
{
    static const char *const keys[] = {"dt", "r_stop", "r_release", "t_release", "r_caution",
                                       "h_caution", "t_caution", "t_rec", "t_fault_clear", NULL};
    safety_sup_params_t p;
    safety_sup_params_default(&p, FW_R(0.001));
    const cJSON *c = cJSON_GetObjectItemCaseSensitive(in, "cfg");
    if (c != NULL) {
        if (!cJSON_IsObject(c)) {
            return fwcli_fail(err, "\"cfg\" must be an object");
        }
        if ((json_check_keys(c, keys, err) != FWCLI_OK) ||
            (json_get_real_opt(c, "dt", &p.dt, err) != FWCLI_OK) ||
            (json_get_real_opt(c, "r_stop", &p.r_stop, err) != FWCLI_OK) ||
            (json_get_real_opt(c, "r_release", &p.r_release, err) != FWCLI_OK) ||
            (json_get_real_opt(c, "t_release", &p.t_release, err) != FWCLI_OK) ||
            (json_get_real_opt(c, "r_caution", &p.r_caution, err) != FWCLI_OK) ||
            (json_get_real_opt(c, "h_caution", &p.h_caution, err) != FWCLI_OK) ||
            (json_get_real_opt(c, "t_caution", &p.t_caution, err) != FWCLI_OK) ||
            (json_get_real_opt(c, "t_rec", &p.t_rec, err) != FWCLI_OK) ||
            (json_get_real_opt(c, "t_fault_clear", &p.t_fault_clear, err) != FWCLI_OK)) {
            return FWCLI_ERR;
        }
    }
    if (safety_sup_cfg_make(&p, cfg) != FW_OK) {
        return fwcli_fail(err, "cfg refused: need dt in (0, 1], 0 < r_stop < r_release < r_caution, "
                               "h_caution > 0 and positive times");
    }
    return FWCLI_OK;
}

/* One d_min entry: a finite number, or null (a non-finite sample). */
static fwcli_status_t d_of(const cJSON *item, size_t k, bool *finite, fw_real *d, fwcli_err_t *err)
{
    if (cJSON_IsNull(item)) {
        *finite = false;
        *d = FW_R(0.0);
        return FWCLI_OK;
    }
    if (!cJSON_IsNumber(item) || !isfinite(item->valuedouble)) {
        return fwcli_fail(err, "d_min[%zu] is not a number or null", k);
    }
    *finite = true;
    *d = (fw_real)item->valuedouble;
    return FWCLI_OK;
}

static fwcli_status_t valid_of(const cJSON *item, size_t k, bool *v, fwcli_err_t *err)
{
    if (cJSON_IsBool(item)) {
        *v = cJSON_IsTrue(item);
        return FWCLI_OK;
    }
    if (cJSON_IsNumber(item) && ((item->valuedouble == 0.0) || (item->valuedouble == 1.0))) {
        *v = (item->valuedouble == 1.0);
        return FWCLI_OK;
    }
    return fwcli_fail(err, "valid[%zu] must be true/false or 0/1", k);
}

fwcli_status_t fwcli_cmd_supervisor(const cJSON *in, cJSON *out, fwcli_err_t *err)
{
    static const char *const keys[] = {"cfg", "d_min", "valid", NULL};
    safety_sup_cfg_t cfg;
    if ((json_check_keys(in, keys, err) != FWCLI_OK) || (read_sup_cfg(in, &cfg, err) != FWCLI_OK)) {
        return FWCLI_ERR;
    }
    const cJSON *d_min = cJSON_GetObjectItemCaseSensitive(in, "d_min");
    const cJSON *valid = cJSON_GetObjectItemCaseSensitive(in, "valid");
    if (!cJSON_IsArray(d_min) || (d_min->child == NULL)) {
        return fwcli_fail(err, "\"d_min\" must be a non-empty array");
    }
    if ((valid != NULL) && (!cJSON_IsArray(valid) ||
                            (cJSON_GetArraySize(valid) != cJSON_GetArraySize(d_min)))) {
        return fwcli_fail(err, "\"valid\" must be an array as long as \"d_min\"");
    }
    cJSON *modes = cJSON_AddArrayToObject(out, "mode");
    cJSON *tasks = cJSON_AddArrayToObject(out, "task_enabled");
    cJSON *speeds = cJSON_AddArrayToObject(out, "speed_scale");
    safety_sup_state_t st;
    safety_sup_state_init(&st);
    const cJSON *vi = (valid != NULL) ? valid->child : NULL;
    size_t k = 0u;
    for (const cJSON *di = d_min->child; di != NULL; di = di->next, k++) {
        bool finite = true, ok = true;
        fw_real d = FW_R(0.0);
        if ((d_of(di, k, &finite, &d, err) != FWCLI_OK) ||
            ((vi != NULL) && (valid_of(vi, k, &ok, err) != FWCLI_OK))) {
            return FWCLI_ERR;
        }
        vi = (vi != NULL) ? vi->next : NULL;
        safety_sup_in_t sup_in;
        memset(&sup_in, 0, sizeof sup_in);
        if (!finite || (safety_dist_to_um(d, &sup_in.d_min_um) != FW_OK)) {
            sup_in.d_min_um = INT32_MIN + 1;
            sup_in.data_cause = SAFETY_CAUSE_NONFINITE;
        } else if (!ok) {
            sup_in.data_cause = SAFETY_CAUSE_FRAME_INVALID;
        } else {
            sup_in.data_cause = SAFETY_CAUSE_NONE;
        }
        sup_in.r_stop_eff_um = 0; /* the fixed r_stop */
        sup_in.target_valid = true;
        sup_in.ik_ok = true;
        safety_sup_out_t o;
        if (safety_sup_step(&cfg, &st, &sup_in, &st, &o) != FW_OK) {
            return fwcli_fail(err, "supervisor step failed at tick %zu", k);
        }
        cJSON_AddItemToArray(modes, cJSON_CreateString(safety_mode_name(o.mode)));
        cJSON_AddItemToArray(tasks, cJSON_CreateBool(o.task_enabled));
        cJSON_AddItemToArray(speeds, json_real(o.speed_scale));
    }
    return FWCLI_OK;
}
