/* cmd_capsules.c - fwcli capsules (docs/DESIGN.md §11): the safety geometry the firmware measures,
 * for tools that draw it (tools/viz, tools/export), so no tool re-types a table.
 *
 * capsules {"q":[7], "T_W_B":4x4, "skeleton":11x3, "T_W_S":4x4, "human":{...}}, every key optional
 *   -> {"proxies_L":[{"link","group","a","b","r"}]   SAFETY_DEFAULT_PROXIES in their link frames
 *                                                     (link 0 = base B, 1..7 = L_i) [m]
 *       "human_cfg":{"r_upper_arm","r_forearm","r_torso","r_head","r_hand","hand_offset",
 *                    "r_keepout" [m], "hand_spheres","keepout"}   the effective human model
 *       with "q":  "links_W":[9 x 4x4: B, L1..L7, F] (T_W_B T_B_L) and
 *                  "robot":[{"link","group","a","b","r"}] the proxies posed in W
 *                  (safety_proxies_pose, the firmware's own posing)
 *       with "skeleton": "human":[{"name","a","b","r","active"}] the 9 human volumes in W
 *                  (safety_human_capsules), skeleton rows in the lcmt_human_skeleton JOINT_*
 *                  order (HC SC HEAD LS LE LW RS RE RW ABD SPINE), in the source frame S;
 *                  p_W = T_W_S p_S as the firmware aligns them (§4.1.1).
 *   T_W_B and T_W_S default to the identity. "human" overrides the firmware defaults
 *   (safety_human_cfg_default) with the scenario's [safety] values: r_upper_arm, r_forearm,
 *   r_torso, r_head [m] and the booleans hand_spheres, keepout.
 */
#include <math.h>
#include <string.h>

#include "commands.h"
#include "kin.h"
#include "safety.h"

static const char *const GROUP_NAMES[SAFETY_NUM_GROUPS] = {
    [SAFETY_GROUP_PROXIMAL] = "proximal", [SAFETY_GROUP_MID] = "mid", [SAFETY_GROUP_DISTAL] = "distal"};

static const char *const HUMAN_NAMES[SAFETY_NUM_HUMAN_CAPSULES] = {
    [SAFETY_HCAP_R_UPPER] = "r_upper_arm", [SAFETY_HCAP_R_FORE] = "r_forearm",
    [SAFETY_HCAP_L_UPPER] = "l_upper_arm", [SAFETY_HCAP_L_FORE] = "l_forearm",
    [SAFETY_HCAP_TORSO] = "torso",         [SAFETY_HCAP_HEAD] = "head",
    [SAFETY_HCAP_R_HAND] = "r_hand",       [SAFETY_HCAP_L_HAND] = "l_hand",
    [SAFETY_HCAP_KEEPOUT] = "keepout"};

static const char *group_name(uint8_t g)
{
    return (g < SAFETY_NUM_GROUPS) ? GROUP_NAMES[g] : "?";
}

static cJSON *capsule_json(fw_vec3_t a, fw_vec3_t b, fw_real r)
{
    cJSON *c = cJSON_CreateObject();
    json_put_real_array(c, "a", a.v, 3u);
    json_put_real_array(c, "b", b.v, 3u);
    json_put_real(c, "r", r);
    return c;
}

static fwcli_status_t get_bool_opt(const cJSON *in, const char *key, bool *out, fwcli_err_t *err)
{
    const cJSON *item = cJSON_GetObjectItemCaseSensitive(in, key);
    if (item == NULL) {
        return FWCLI_OK;
    }
    if (!cJSON_IsBool(item)) {
        return fwcli_fail(err, "\"%s\" must be true or false", key);
    }
    *out = cJSON_IsTrue(item);
    return FWCLI_OK;
}

static fwcli_status_t read_human_cfg(const cJSON *in, safety_human_cfg_t *cfg, fwcli_err_t *err)
{
    static const char *const keys[] = {"r_upper_arm", "r_forearm", "r_torso", "r_head",
                                       "hand_spheres", "keepout", NULL};
    safety_human_cfg_default(cfg);
    cfg->T_W_S.R = fw_m3_identity();
    cfg->T_W_S.p = fw_v3_zero();
    const cJSON *h = cJSON_GetObjectItemCaseSensitive(in, "human");
    if (h != NULL) {
        if (!cJSON_IsObject(h)) {
            return fwcli_fail(err, "\"human\" must be an object");
        }
        if ((json_check_keys(h, keys, err) != FWCLI_OK) ||
            (json_get_real_opt(h, "r_upper_arm", &cfg->r_upper_arm, err) != FWCLI_OK) ||
            (json_get_real_opt(h, "r_forearm", &cfg->r_forearm, err) != FWCLI_OK) ||
            (json_get_real_opt(h, "r_torso", &cfg->r_torso, err) != FWCLI_OK) ||
            (json_get_real_opt(h, "r_head", &cfg->r_head, err) != FWCLI_OK) ||
            (get_bool_opt(h, "hand_spheres", &cfg->hand_spheres, err) != FWCLI_OK) ||
            (get_bool_opt(h, "keepout", &cfg->keepout, err) != FWCLI_OK)) {
            return FWCLI_ERR;
        }
    }
    if ((cJSON_GetObjectItemCaseSensitive(in, "T_W_S") != NULL) &&
        (json_get_transform(in, "T_W_S", &cfg->T_W_S, err) != FWCLI_OK)) {
        return FWCLI_ERR;
    }
    if (safety_human_cfg_check(cfg) != FW_OK) {
        return fwcli_fail(err, "\"human\" refused: radii must be finite and > 0");
    }
    return FWCLI_OK;
}

static void put_tables(const safety_human_cfg_t *hcfg, cJSON *out)
{
    cJSON *table = cJSON_AddArrayToObject(out, "proxies_L");
    for (uint32_t i = 0u; i < SAFETY_NUM_DEFAULT_PROXIES; i++) {
        const safety_proxy_t *p = &SAFETY_DEFAULT_PROXIES[i];
        cJSON *c = capsule_json(p->a_L, p->b_L, p->radius);
        cJSON_AddNumberToObject(c, "link", (double)p->link);
        cJSON_AddStringToObject(c, "group", group_name(p->group));
        cJSON_AddItemToArray(table, c);
    }
    cJSON *h = cJSON_AddObjectToObject(out, "human_cfg");
    json_put_real(h, "r_upper_arm", hcfg->r_upper_arm);
    json_put_real(h, "r_forearm", hcfg->r_forearm);
    json_put_real(h, "r_torso", hcfg->r_torso);
    json_put_real(h, "r_head", hcfg->r_head);
    json_put_real(h, "r_hand", hcfg->r_hand);
    json_put_real(h, "hand_offset", hcfg->hand_offset);
    json_put_real(h, "r_keepout", hcfg->r_keepout);
    cJSON_AddBoolToObject(h, "hand_spheres", hcfg->hand_spheres);
    cJSON_AddBoolToObject(h, "keepout", hcfg->keepout);
}

static fwcli_status_t put_robot(const cJSON *in, cJSON *out, fwcli_err_t *err)
{
    fw_real q[PANDA_NUM_JOINTS];
    fw_tf_t T_W_B = fw_tf_identity();
    if ((json_get_real_array(in, "q", PANDA_NUM_JOINTS, q, err) != FWCLI_OK) ||
        ((cJSON_GetObjectItemCaseSensitive(in, "T_W_B") != NULL) &&
         (json_get_transform(in, "T_W_B", &T_W_B, err) != FWCLI_OK))) {
        return FWCLI_ERR;
    }
    const kin_cfg_t kcfg = kin_cfg_default(); /* proxies hang on the links, not on the tool */
    kin_frames_t f;
    fw_status_t st = kin_fk(&kcfg, q, &f);
    safety_proxy_cfg_t pcfg;
    safety_robot_caps_t robot;
    safety_proxy_cfg_default(&pcfg);
    if (st == FW_OK) {
        st = safety_proxies_pose(&pcfg, &T_W_B, &f, &robot);
    }
    if (st != FW_OK) {
        return fwcli_fail(err, "posing the proxies: %s", fw_status_name(st));
    }
    cJSON *links = cJSON_AddArrayToObject(out, "links_W");
    cJSON_AddItemToArray(links, json_transform(&T_W_B));
    for (uint32_t i = 0u; i < PANDA_NUM_JOINTS; i++) {
        const fw_tf_t T_W_L = fw_tf_mul(&T_W_B, &f.T_B_L[i]);
        cJSON_AddItemToArray(links, json_transform(&T_W_L));
    }
    const fw_tf_t T_W_F = fw_tf_mul(&T_W_B, &f.T_B_F);
    cJSON_AddItemToArray(links, json_transform(&T_W_F));
    cJSON *caps = cJSON_AddArrayToObject(out, "robot");
    for (uint32_t i = 0u; i < robot.n; i++) {
        cJSON *c = capsule_json(robot.cap[i].a, robot.cap[i].b, robot.cap[i].radius);
        cJSON_AddNumberToObject(c, "link", (double)robot.link[i]);
        cJSON_AddStringToObject(c, "group", group_name(robot.group[i]));
        cJSON_AddItemToArray(caps, c);
    }
    return FWCLI_OK;
}

/* "skeleton": exactly SAFETY_NUM_SKEL_JOINTS rows of 3 finite numbers [m, S]. */
static fwcli_status_t read_skeleton(const cJSON *in, fw_vec3_t p_S[SAFETY_NUM_SKEL_JOINTS], fwcli_err_t *err)
{
    const cJSON *rows = cJSON_GetObjectItemCaseSensitive(in, "skeleton");
    if (!cJSON_IsArray(rows) || (cJSON_GetArraySize(rows) != (int)SAFETY_NUM_SKEL_JOINTS)) {
        return fwcli_fail(err, "\"skeleton\" must be %u rows of [x, y, z]", SAFETY_NUM_SKEL_JOINTS);
    }
    uint32_t j = 0u;
    for (const cJSON *row = rows->child; row != NULL; row = row->next, j++) {
        if (!cJSON_IsArray(row) || (cJSON_GetArraySize(row) != 3)) {
            return fwcli_fail(err, "skeleton[%u] must be [x, y, z]", j);
        }
        uint32_t k = 0u;
        for (const cJSON *x = row->child; x != NULL; x = x->next, k++) {
            if (!cJSON_IsNumber(x) || !isfinite(x->valuedouble)) {
                return fwcli_fail(err, "skeleton[%u][%u] is not a finite number", j, k);
            }
            p_S[j].v[k] = (fw_real)x->valuedouble;
        }
    }
    return FWCLI_OK;
}

static fwcli_status_t put_human(const cJSON *in, const safety_human_cfg_t *hcfg, cJSON *out,
                                fwcli_err_t *err)
{
    fw_vec3_t p_S[SAFETY_NUM_SKEL_JOINTS];
    fw_vec3_t p_W[SAFETY_NUM_SKEL_JOINTS];
    safety_capsule_t cap[SAFETY_NUM_HUMAN_CAPSULES];
    if (read_skeleton(in, p_S, err) != FWCLI_OK) {
        return FWCLI_ERR;
    }
    for (uint32_t j = 0u; j < SAFETY_NUM_SKEL_JOINTS; j++) {
        p_W[j] = fw_tf_apply(&hcfg->T_W_S, p_S[j]); /* §4.1.1 world alignment */
    }
    safety_human_capsules(hcfg, p_W, cap);
    cJSON *caps = cJSON_AddArrayToObject(out, "human");
    for (uint32_t c = 0u; c < SAFETY_NUM_HUMAN_CAPSULES; c++) {
        cJSON *o = capsule_json(cap[c].a, cap[c].b, cap[c].radius);
        cJSON_AddStringToObject(o, "name", HUMAN_NAMES[c]);
        cJSON_AddBoolToObject(o, "active", cap[c].active);
        cJSON_AddItemToArray(caps, o);
    }
    return FWCLI_OK;
}

fwcli_status_t fwcli_cmd_capsules(const cJSON *in, cJSON *out, fwcli_err_t *err)
{
    static const char *const keys[] = {"q", "T_W_B", "skeleton", "T_W_S", "human", NULL};
    safety_human_cfg_t hcfg;
    if ((json_check_keys(in, keys, err) != FWCLI_OK) || (read_human_cfg(in, &hcfg, err) != FWCLI_OK)) {
        return FWCLI_ERR;
    }
    put_tables(&hcfg, out);
    if ((cJSON_GetObjectItemCaseSensitive(in, "q") != NULL) && (put_robot(in, out, err) != FWCLI_OK)) {
        return FWCLI_ERR;
    }
    if ((cJSON_GetObjectItemCaseSensitive(in, "skeleton") != NULL) &&
        (put_human(in, &hcfg, out, err) != FWCLI_OK)) {
        return FWCLI_ERR;
    }
    return FWCLI_OK;
}
