/* cmd_kin.c - fwcli fk and jacobian (docs/DESIGN.md §11): Panda FK and the TCP Jacobian. */
#include <string.h>

#include "commands.h"
#include "kin.h"

/* Kinematics is defined for any angle, and the reference pose q = 0 lies outside joint 4's
 * limits, so fk and jacobian answer for every finite |q_i| <= 2 pi and report the joint-limit
 * check in the output ("limits_ok", "outside_limits": 1-based joint numbers). With
 * "strict": true a joint outside its limits is an error instead. */
#define Q_ABS_MAX_RAD (2.0 * 3.14159265358979323846)

static fwcli_status_t read_q_and_tool(const cJSON *in, fw_real q[PANDA_NUM_JOINTS], kin_cfg_t *cfg,
                                      cJSON *out, fwcli_err_t *err)
{
    if (json_get_real_array(in, "q", PANDA_NUM_JOINTS, q, err) != FWCLI_OK) {
        return FWCLI_ERR;
    }
    const cJSON *strict_item = cJSON_GetObjectItemCaseSensitive(in, "strict");
    if ((strict_item != NULL) && !cJSON_IsBool(strict_item)) {
        return fwcli_fail(err, "\"strict\" must be true or false");
    }
    const bool strict = cJSON_IsTrue(strict_item);
    cJSON *outside = cJSON_CreateArray();
    for (uint32_t i = 0u; i < PANDA_NUM_JOINTS; i++) {
        const panda_joint_limit_t *L = &PANDA_JOINT_LIMITS[i];
        if ((double)q[i] < -Q_ABS_MAX_RAD || (double)q[i] > Q_ABS_MAX_RAD) {
            cJSON_Delete(outside);
            return fwcli_fail(err, "q[%u] = %.6g rad is out of range [-2 pi, 2 pi]", i, (double)q[i]);
        }
        if ((q[i] < L->q_min) || (q[i] > L->q_max)) {
            if (strict) {
                cJSON_Delete(outside);
                return fwcli_fail(err, "q[%u] = %.6g rad is outside joint %u's limits [%.4f, %.4f]",
                                  i, (double)q[i], i + 1u, (double)L->q_min, (double)L->q_max);
            }
            cJSON_AddItemToArray(outside, cJSON_CreateNumber((double)(i + 1u)));
        }
    }
    *cfg = kin_cfg_default();
    if ((cJSON_GetObjectItemCaseSensitive(in, "T_F_T") != NULL) &&
        (json_get_transform(in, "T_F_T", &cfg->T_F_T, err) != FWCLI_OK)) {
        cJSON_Delete(outside);
        return FWCLI_ERR;
    }
    cJSON_AddBoolToObject(out, "limits_ok", cJSON_GetArraySize(outside) == 0);
    cJSON_AddItemToObject(out, "outside_limits", outside);
    return FWCLI_OK;
}

fwcli_status_t fwcli_cmd_fk(const cJSON *in, cJSON *out, fwcli_err_t *err)
{
    static const char *const keys[] = {"q", "T_F_T", "strict", NULL};
    fw_real q[PANDA_NUM_JOINTS];
    kin_cfg_t cfg;
    kin_frames_t f;
    if ((json_check_keys(in, keys, err) != FWCLI_OK) ||
        (read_q_and_tool(in, q, &cfg, out, err) != FWCLI_OK)) {
        return FWCLI_ERR;
    }
    const fw_status_t st = kin_fk(&cfg, q, &f);
    if (st != FW_OK) {
        return fwcli_fail(err, "kin_fk: %s", fw_status_name(st));
    }
    json_put_transform(out, "T_flange", &f.T_B_F);
    json_put_transform(out, "T_tcp", &f.T_B_T);
    cJSON *frames = cJSON_AddArrayToObject(out, "frames");
    for (uint32_t i = 0u; i < PANDA_NUM_JOINTS; i++) {
        cJSON_AddItemToArray(frames, json_transform(&f.T_B_L[i]));
    }
    cJSON_AddItemToArray(frames, json_transform(&f.T_B_F));
    return FWCLI_OK;
}

fwcli_status_t fwcli_cmd_jacobian(const cJSON *in, cJSON *out, fwcli_err_t *err)
{
    static const char *const keys[] = {"q", "frame", "T_F_T", "strict", NULL};
    fw_real q[PANDA_NUM_JOINTS];
    kin_cfg_t cfg;
    kin_frames_t f;
    fw_mat_t J;
    if ((json_check_keys(in, keys, err) != FWCLI_OK) ||
        (read_q_and_tool(in, q, &cfg, out, err) != FWCLI_OK)) {
        return FWCLI_ERR;
    }
    kin_frame_t frame = KIN_FRAME_BASE;
    if (cJSON_GetObjectItemCaseSensitive(in, "frame") != NULL) {
        const char *name = NULL;
        if (json_get_string(in, "frame", &name, err) != FWCLI_OK) {
            return FWCLI_ERR;
        }
        if (strcmp(name, "tool") == 0) {
            frame = KIN_FRAME_TOOL;
        } else if (strcmp(name, "base") != 0) {
            return fwcli_fail(err, "\"frame\" must be \"base\" or \"tool\", not \"%s\"", name);
        }
    }
    fw_status_t st = kin_fk(&cfg, q, &f);
    if (st == FW_OK) {
        st = kin_jacobian(&f, frame, &J);
    }
    if (st != FW_OK) {
        return fwcli_fail(err, "kinematics: %s", fw_status_name(st));
    }
    json_put_matrix(out, "J", &J);
    return FWCLI_OK;
}
