/* scenario.c - the scenario file schema and its loader (see scenario.h). */
#define _XOPEN_SOURCE 700
#include "scenario.h"

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

_Static_assert(sizeof(fw_ctrl_task_t) == sizeof(int32_t), "enums are stored as int32");
_Static_assert(sizeof(ik_task_t) == sizeof(int32_t), "enums are stored as int32");
_Static_assert(sizeof(ik_damping_t) == sizeof(int32_t), "enums are stored as int32");
_Static_assert(sizeof(safety_hold_policy_t) == sizeof(int32_t), "enums are stored as int32");
_Static_assert(sizeof(safety_rep_law_t) == sizeof(int32_t), "enums are stored as int32");
_Static_assert(sizeof(safety_ssm_t) == sizeof(int32_t), "enums are stored as int32");
_Static_assert((SAFETY_SSM_CONTINUOUS == 0) && (SAFETY_SSM_STOP_ONLY == 1), "SSMS[] is in enum order");

static const char *const TASKS[] = {"vfield", "lspb", "fixed_tcp", NULL};
static const char *const IK_TASKS[] = {"full", "translation", "orientation", NULL};
static const char *const DAMPINGS[] = {"const", "kappa", "sigma_min", "s2", NULL};
static const char *const HOLDS[] = {"freeze", "reshape", NULL};
static const char *const LAWS[] = {"logistic", "reciprocal", NULL};
static const char *const HUMANS[] = {"none", "trace", "synthetic", NULL};
static const char *const SSMS[] = {"continuous", "stop_only", NULL};

#define OFF(field) offsetof(fw_scenario_t, field)
#define REAL(sec, key, field, lo, hi) {sec, key, CFG_REAL, OFF(field), 1u, lo, hi, NULL}
#define REALS(sec, key, field, n, lo, hi) {sec, key, CFG_REAL, OFF(field), n, lo, hi, NULL}
#define UINT(sec, key, field, lo, hi) {sec, key, CFG_UINT32, OFF(field), 1u, lo, hi, NULL}
#define BOOL(sec, key, field) {sec, key, CFG_BOOL, OFF(field), 1u, 0.0, 0.0, NULL}
#define ENUM(sec, key, field, names) {sec, key, CFG_ENUM, OFF(field), 1u, 0.0, 0.0, names}
#define STR(sec, key, field) {sec, key, CFG_STRING, OFF(field), sizeof(((fw_scenario_t *)0)->field), 0.0, 0.0, NULL}

/* Units are in the key names: _m, _s, _mps, _mps2, _mps3, _radps, _radps2, _radps3, _deg,
 * _rad, _per_s (1/s), _hz.
 * Every key may also come from an overlay (fw_scenario_load_overlays; fwsim, fw_host and
 * fwcampaign --overlay FILE, make run OVERLAY=FILE): an ini fragment of these keys read after
 * the scenario, whose keys replace the scenario's (make calibrate writes one: recommended.ini). */
static const cfg_key_t KEYS[] = {
    UINT("scenario", "id", ctrl.scenario, 1, 5),
    STR("scenario", "name", name),
    REAL("scenario", "duration_s", duration_s, 0.01, 3600.0),
    UINT("scenario", "seed", seed, 0, 4294967295.0),
    REAL("timing", "period_s", ctrl.dt, 1e-4, 0.01),
    REAL("timing", "budget_frac", ctrl.budget_frac, 0.05, 1.0),
    REAL("timing", "overrun_gain", ctrl.overrun_gain, 0.1, 1.0),
    REALS("scene", "base_W_m", ctrl.T_W_B.p.v, 3u, -5.0, 5.0),
    REALS("scene", "q0_rad", q0, 7u, -3.8, 3.8),
    ENUM("primary_task", "type", ctrl.task, TASKS),
    REALS("primary_task", "goal_W_m", ctrl.goal_p_W.v, 3u, -3.0, 3.0),
    REAL("primary_task", "lspb_v_max_mps", ctrl.lspb.v_max, 1e-3, 1.7),
    REAL("primary_task", "lspb_a_max_mps2", ctrl.lspb.a_max, 1e-2, 13.0),
    REAL("primary_task", "lspb_j_max_mps3", ctrl.lspb.j_max, 0.1, 6500.0),
    REAL("primary_task", "lspb_w_max_radps", ctrl.lspb.w_max, 1e-3, 2.5),
    REAL("primary_task", "lspb_alpha_max_radps2", ctrl.lspb.alpha_max, 1e-2, 25.0),
    REAL("primary_task", "lspb_jw_max_radps3", ctrl.lspb.jw_max, 0.1, 12500.0),
    REAL("primary_task", "k_pos_per_s", ctrl.k_pos, 0.0, 100.0),
    REAL("primary_task", "k_rot_per_s", ctrl.k_rot, 0.0, 100.0),
    REAL("primary_task", "accept_radius_m", ctrl.accept_radius, 1e-3, 0.5),
    REAL("primary_task", "dwell_s", ctrl.t_dwell, 0.0, 10.0),
    REAL("primary_task", "hold_s", ctrl.t_hold, 0.0, 60.0),
    REAL("primary_task", "vf_k_per_s", ctrl.vfield.k, 1e-3, 50.0),
    REAL("primary_task", "vf_v_max_mps", ctrl.vfield.v_max, 1e-3, 1.7),
    REAL("primary_task", "vf_a_max_mps2", ctrl.vfield.a_max, 1e-2, 13.0),
    REAL("primary_task", "vf_d_lin_m", ctrl.vfield.d_lin, 1e-3, 2.0),
    REAL("primary_task", "vf_r_accept_m", ctrl.vfield.r_accept, 1e-3, 0.5),
    REAL("primary_task", "vf_dwell_s", ctrl.vfield.t_dwell, 0.0, 10.0),
    REAL("primary_task", "vf_hold_s", ctrl.vfield.t_hold, 0.0, 60.0),
    REAL("primary_task", "lock_k_p_per_s", ctrl.lock.k_p, 0.0, 100.0),
    REAL("primary_task", "lock_k_w_per_s", ctrl.lock.k_w, 0.0, 100.0),
    REAL("primary_task", "lock_v_max_mps", ctrl.lock.v_max, 0.0, 1.0),
    REAL("primary_task", "lock_w_max_radps", ctrl.lock.w_max, 0.0, 1.0),
    REAL("primary_task", "twist_v_max_mps", ctrl.caps.v_max, 1e-3, 1.7),
    REAL("primary_task", "twist_w_max_radps", ctrl.caps.w_max, 1e-3, 2.5),
    REAL("primary_task", "twist_a_max_mps2", ctrl.rate.a_max[0], 1e-2, 13.0),
    REAL("primary_task", "twist_j_max_mps3", ctrl.rate.j_max[0], 0.1, 6500.0),
    ENUM("solver", "task", ctrl.ik.task, IK_TASKS),
    ENUM("solver", "damping", ctrl.ik.damp.mode, DAMPINGS),
    REAL("solver", "lambda_min", ctrl.ik.damp.lambda_min, 0.0, 1.0),
    REAL("solver", "lambda_max", ctrl.ik.damp.lambda_max, 0.0, 1.0),
    REAL("solver", "kappa_ok", ctrl.ik.damp.kappa_ok, 1.0, 1e6),
    REAL("solver", "kappa_hi", ctrl.ik.damp.kappa_hi, 1.0, 1e8),
    REAL("solver", "sigma_lo", ctrl.ik.damp.sigma_lo, 0.0, 1.0),
    REAL("solver", "sigma_hi", ctrl.ik.damp.sigma_hi, 0.0, 2.0),
    REAL("solver", "sigma_floor", ctrl.ik.sigma_floor, 0.0, 1.0),
    REAL("solver", "joint_cap_radps", joint_cap_radps, 0.01, 2.61),
    REAL("solver", "step_cap_deg", step_cap_deg, 0.01, 30.0),
    REAL("solver", "k_posture_per_s", k_posture, 0.0, 10.0),
    REAL("solver", "posture_cap_radps", ctrl.ik.post_cap, 0.0, 2.0),
    REALS("solver", "q_rest_rad", ctrl.ik.q_rest, 7u, -3.8, 3.8),
    REAL("solver", "leak_thr", ctrl.ik.leak_thr, 1e-12, 1e-2),
    REAL("solver", "leak_frac", ctrl.ik.leak_frac, 0.0, 0.99),
    REAL("solver", "jl_margin_rad", ctrl.ik.jl_margin, 0.0, 1.0),
    REAL("solver", "k_jl_radps", ctrl.ik.k_jl, 0.0, 2.0),
    REAL("safety", "r_stop_m", ctrl.safety.sup.r_stop, 0.01, 2.0),
    REAL("safety", "r_release_m", ctrl.safety.sup.r_release, 0.01, 2.5),
    REAL("safety", "t_release_s", ctrl.safety.sup.t_release, 0.0, 10.0),
    REAL("safety", "r_caution_m", ctrl.safety.sup.r_caution, 0.01, 3.0),
    REAL("safety", "h_caution_m", ctrl.safety.sup.h_caution, 0.0, 1.0),
    REAL("safety", "t_caution_s", ctrl.safety.sup.t_caution, 0.0, 10.0),
    REAL("safety", "t_recovery_s", ctrl.safety.sup.t_rec, 0.0, 10.0),
    REAL("safety", "t_fault_clear_s", ctrl.safety.sup.t_fault_clear, 0.0, 60.0),
    REAL("safety", "t_restart_s", ctrl.safety.sup.t_restart, 0.0, 60.0),
    BOOL("safety", "fault_ack_required", ctrl.safety.sup.fault_ack_required),
    ENUM("safety", "hold_policy", ctrl.safety.sup.hold_policy, HOLDS),
    BOOL("safety", "sp_enabled", ctrl.safety.sp_enabled),
    /* continuous (default): the speed follows the separation (docs/DESIGN.md §13); stop_only: stop-and-go */
    ENUM("safety", "ssm", ctrl.safety.sup.ssm, SSMS),
    REAL("safety", "v_human_mps", ctrl.safety.sp.v_h, 0.0, 5.0),
    REAL("safety", "t_reaction_s", ctrl.safety.sp.T_r, 0.0, 2.0),
    REAL("safety", "t_stop_latency_s", ctrl.safety.sp.T_s0, 0.0, 2.0),
    REAL("safety", "a_stop_mps2", ctrl.safety.sp.a_stop, 0.01, 13.0),
    REAL("safety", "intrusion_C_m", ctrl.safety.sp.C, 0.0, 1.0),
    REAL("safety", "z_d_m", ctrl.safety.sp.Z_d, 0.0, 1.0),
    REAL("safety", "z_r_m", ctrl.safety.sp.Z_r, 0.0, 1.0),
    BOOL("safety", "repulsion", ctrl.repulsion_enabled),
    ENUM("safety", "rep_law", ctrl.safety.rep.law, LAWS),
    REAL("safety", "rep_v_max_mps", ctrl.safety.rep.v_max, 0.0, 1.0),
    REAL("safety", "r_upper_arm_m", ctrl.safety.human.r_upper_arm, 0.0, 0.5),
    REAL("safety", "r_forearm_m", ctrl.safety.human.r_forearm, 0.0, 0.5),
    REAL("safety", "r_torso_m", ctrl.safety.human.r_torso, 0.0, 0.5),
    REAL("safety", "r_head_m", ctrl.safety.human.r_head, 0.0, 0.5),
    BOOL("safety", "hand_spheres", ctrl.safety.human.hand_spheres),
    BOOL("safety", "keepout", ctrl.safety.human.keepout),
    ENUM("human", "source", human, HUMANS),
    STR("human", "trace", trace),
    REAL("human", "phase_s", trace_phase_s, -600.0, 600.0),
    REAL("human", "sensor_yaw_deg", sensor_yaw_deg, -360.0, 360.0),
    REALS("human", "sensor_p_W_m", sensor_p_W, 3u, -10.0, 10.0),
    REALS("human", "synth_stand_W_m", synthetic.stand_W.v, 3u, -5.0, 5.0),
    REALS("human", "synth_reach_W_m", synthetic.reach_W.v, 3u, -5.0, 5.0),
    REAL("human", "synth_t_reach_s", synthetic.t_reach, 0.0, 600.0),
    REAL("human", "synth_d_reach_s", synthetic.d_reach, 0.01, 60.0),
    REAL("human", "synth_d_hold_s", synthetic.d_hold, 0.0, 600.0),
    REAL("human", "synth_d_withdraw_s", synthetic.d_withdraw, 0.01, 60.0),
    REAL("human", "rate_hz", synthetic.rate_hz, 1.0, 1000.0),
    REAL("sim", "servo_tau_s", servo_tau_s, 0.0, 1.0),
};
#define N_KEYS (sizeof KEYS / sizeof KEYS[0])

static void defaults(fw_scenario_t *s, uint32_t id, fw_real dt)
{
    memset(s, 0, sizeof *s);
    (void)fw_ctrl_cfg_default(&s->ctrl, id, dt);
    snprintf(s->name, sizeof s->name, "S%u", (unsigned)id);
    s->duration_s = FW_R(30.0);
    s->seed = 1u;
    memcpy(s->q0, PANDA_Q_READY, sizeof s->q0);
    s->human = s->ctrl.safety.human.tracking_enabled ? SCENARIO_HUMAN_SYNTHETIC : SCENARIO_HUMAN_NONE;
    snprintf(s->trace, sizeof s->trace, "none");
    sim_human_cfg_default(&s->synthetic);
    s->synthetic.T_W_S = fw_tf_identity(); /* the scenario's skeleton source speaks W */
    s->joint_cap_radps = FW_R(-1.0);       /* -1: not set, keep the per-joint defaults */
    s->step_cap_deg = FW_R(-1.0);
    s->k_posture = FW_R(-1.0);
}

/* Values that fan out to several fields, and the periods of every module. */
static void apply(fw_scenario_t *s)
{
    fw_ctrl_cfg_t *c = &s->ctrl;
    c->safety.sp.r_stop = c->safety.sup.r_stop;
    c->safety.human.tracking_enabled = (s->human != SCENARIO_HUMAN_NONE);
    const fw_real yaw = s->sensor_yaw_deg * FW_PI / FW_R(180.0);
    c->safety.human.T_W_S.R = fw_m3_rot_z(yaw);
    c->safety.human.T_W_S.p = fw_v3(s->sensor_p_W[0], s->sensor_p_W[1], s->sensor_p_W[2]);
    s->synthetic.T_W_S = c->safety.human.T_W_S;
    c->safety.T_W_B = c->T_W_B;
    for (uint32_t i = 0u; i < FW_CTRL_NJ; i++) {
        if (s->joint_cap_radps > FW_R(0.0)) {
            c->ik.dq_cap[i] = fw_min(s->joint_cap_radps, PANDA_JOINT_LIMITS[i].dq_max);
        }
        if ((s->k_posture >= FW_R(0.0)) && (c->ik.k_post[i] > FW_R(0.0))) {
            c->ik.k_post[i] = s->k_posture;
        }
    }
    if (s->step_cap_deg > FW_R(0.0)) {
        c->ik.step_max = s->step_cap_deg * FW_PI / FW_R(180.0);
    }
}

/* One key's value as scenario text into buf; 1 written, 0 omitted (a convenience scalar left
 * unset, outside its range), -1 not writable. */
static int write_value(const cfg_key_t *k, const unsigned char *field, char *buf, size_t n)
{
    int w = -1;
    switch (k->type) {
    case CFG_REAL: {
        size_t used = 0u;
        for (uint32_t i = 0u; i < k->count; i++) {
            fw_real v;
            memcpy(&v, field + i * sizeof v, sizeof v);
            if ((k->count == 1u) && ((double)v < k->min || (double)v > k->max)) {
                return 0;
            }
            /* the shortest of 15, 16, 17 significant digits that reads back as the same value */
            for (int digits = 15; digits <= 17; digits++) {
                w = snprintf(buf + used, n - used, "%s%.*g", (i > 0u) ? ", " : "", digits, (double)v);
                if (w < 0 || (size_t)w >= n - used) {
                    return -1;
                }
                if ((fw_real)strtod(buf + used + ((i > 0u) ? 2u : 0u), NULL) == v) {
                    break;
                }
            }
            used += (size_t)w;
        }
        return 1;
    }
    case CFG_UINT32: {
        uint32_t u;
        memcpy(&u, field, sizeof u);
        w = snprintf(buf, n, "%u", (unsigned)u);
        break;
    }
    case CFG_BOOL: {
        bool b;
        memcpy(&b, field, sizeof b);
        w = snprintf(buf, n, "%s", b ? "true" : "false");
        break;
    }
    case CFG_ENUM: {
        int32_t e;
        memcpy(&e, field, sizeof e);
        for (int32_t i = 0; k->names[i] != NULL; i++) {
            if (i == e) {
                w = snprintf(buf, n, "%s", k->names[i]);
            }
        }
        break;
    }
    case CFG_STRING: {
        const char *str = (const char *)field;
        if (memchr(str, '\0', k->count) == NULL || str[0] == '\0' || strpbrk(str, "#\n\r") != NULL) {
            return -1;
        }
        w = snprintf(buf, n, "%s", str);
        break;
    }
    default:
        return -1;
    }
    return (w >= 0 && (size_t)w < n) ? 1 : -1;
}

int fw_scenario_write(const fw_scenario_t *s, char *buf, size_t n)
{
    size_t used = 0u;
    const char *section = "";
    if (n == 0u) {
        return -1;
    }
    buf[0] = '\0';
    for (size_t i = 0u; i < N_KEYS; i++) { /* the table is grouped by section */
        const cfg_key_t *k = &KEYS[i];
        char value[512];
        const int got = write_value(k, (const unsigned char *)s + k->offset, value, sizeof value);
        if (got < 0) {
            return -1;
        }
        if (got == 0) {
            continue;
        }
        const int head = strcmp(section, k->section) != 0;
        const int w = snprintf(buf + used, n - used, "%s%s%s%s = %s\n", head ? "[" : "", head ? k->section : "",
                               head ? "]\n" : "", k->key, value);
        if (w < 0 || (size_t)w >= n - used) {
            return -1;
        }
        used += (size_t)w;
        section = k->section;
    }
    return 0;
}

/* Every layer in order over the struct: a key a later layer sets replaces the earlier value,
 * keys it leaves alone keep theirs (cfg_ini_parse writes only the keys a text names). */
static int parse_all(const char *const names[], const char *const texts[], uint32_t n, fw_scenario_t *s,
                     char err[CFG_ERR_LEN])
{
    for (uint32_t i = 0u; i < n; i++) {
        if (cfg_ini_parse(names[i], texts[i], KEYS, N_KEYS, s, sizeof *s, err) != 0) {
            return -1;
        }
    }
    return 0;
}

int fw_scenario_parse_layers(const char *const names[], const char *const texts[], uint32_t n_layers,
                             fw_real period_override_s, fw_scenario_t *out, char err[CFG_ERR_LEN])
{
    if (n_layers < 1u || n_layers > 1u + SCENARIO_OVERLAYS_MAX) {
        snprintf(err, CFG_ERR_LEN, "%s: 1 scenario and at most %u overlays, not %u layers",
                 (n_layers >= 1u) ? names[0] : "scenario", SCENARIO_OVERLAYS_MAX, (unsigned)n_layers);
        return -1;
    }
    const char *name = names[0];
    fw_scenario_t *s = malloc(sizeof *s);
    if (s == NULL) {
        snprintf(err, CFG_ERR_LEN, "%s: out of memory", name);
        return -1;
    }
    /* pass 1: the id and the period pick the defaults; pass 2: the layers over those defaults */
    defaults(s, 1u, FW_R(0.001));
    int rc = parse_all(names, texts, n_layers, s, err);
    if (rc == 0) {
        const uint32_t id = s->ctrl.scenario;
        const fw_real dt = (period_override_s > FW_R(0.0)) ? period_override_s : s->ctrl.dt;
        defaults(s, id, dt);
        rc = parse_all(names, texts, n_layers, s, err);
        s->ctrl.dt = dt; /* the override wins over the file */
    }
    if (rc == 0) {
        apply(s);
        fw_ctrl_t *probe = malloc(sizeof *probe);
        const char *why = NULL;
        if (probe == NULL) {
            snprintf(err, CFG_ERR_LEN, "%s: out of memory", name);
            rc = -1;
        } else if (fw_ctrl_init(probe, &s->ctrl, &why) != FW_OK) {
            snprintf(err, CFG_ERR_LEN, "%s: invalid scenario: %s", name, (why != NULL) ? why : "refused");
            rc = -1;
        } else if ((s->human == SCENARIO_HUMAN_TRACE) && (strcmp(s->trace, "none") == 0)) {
            snprintf(err, CFG_ERR_LEN, "%s: human.source = trace needs human.trace = FILE", name);
            rc = -1;
        } else if (panda_check_joint_limits(s->q0, FW_R(0.0)) != FW_OK) {
            snprintf(err, CFG_ERR_LEN, "%s: scene.q0_rad is outside the joint limits", name);
            rc = -1;
        }
        free(probe);
    }
    if (rc == 0) {
        *out = *s;
    }
    free(s);
    return rc;
}

int fw_scenario_parse(const char *name, const char *text, fw_real period_override_s, fw_scenario_t *out,
                      char err[CFG_ERR_LEN])
{
    const char *names[1] = {name};
    const char *texts[1] = {text};
    return fw_scenario_parse_layers(names, texts, 1u, period_override_s, out, err);
}

static int readable(const char *p)
{
    FILE *f = fopen(p, "rb");
    if (f != NULL) {
        fclose(f);
    }
    return f != NULL;
}

/* A relative trace path resolves against the scenario file's directory, then against each of
 * its parent directories in turn (the repository root for data/scenarios/x.ini naming
 * data/traces/y.csv), never against the caller's working directory. The first existing file
 * wins; none existing is an error naming what was tried. Absolute paths are kept. */
static int resolve_trace(const char *scenario_path, fw_scenario_t *s, char err[CFG_ERR_LEN])
{
    if (s->human != SCENARIO_HUMAN_TRACE || strcmp(s->trace, "none") == 0 || s->trace[0] == '/') {
        return 0;
    }
    char dir[SCENARIO_PATH_LEN * 2];
    char *real = realpath(scenario_path, NULL);
    snprintf(dir, sizeof dir, "%s", (real != NULL) ? real : scenario_path);
    free(real);
    char *slash = strrchr(dir, '/');
    if (slash == NULL) {
        snprintf(dir, sizeof dir, ".");
    } else {
        *slash = '\0';
    }
    for (int up = 0; up < 16; up++) { /* bounded: a path has fewer components than this */
        char cand[SCENARIO_PATH_LEN * 3];
        snprintf(cand, sizeof cand, "%s/%s", (dir[0] != '\0') ? dir : "", s->trace);
        if (readable(cand)) {
            if (strlen(cand) >= sizeof s->trace) {
                snprintf(err, CFG_ERR_LEN, "%.200s: human.trace resolves to a path longer than %u bytes", scenario_path,
                         SCENARIO_PATH_LEN - 1u);
                return -1;
            }
            snprintf(s->trace, sizeof s->trace, "%s", cand);
            return 0;
        }
        slash = strrchr(dir, '/');
        if (slash == NULL || dir[0] == '\0') {
            break;
        }
        *slash = '\0';
    }
    snprintf(err, CFG_ERR_LEN, "%.200s: human.trace %.100s: no such file next to the scenario or in a parent directory",
             scenario_path, s->trace);
    return -1;
}

/* The whole file as a string (malloc), or NULL with err. */
static char *slurp(const char *path, char err[CFG_ERR_LEN])
{
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        snprintf(err, CFG_ERR_LEN, "%.200s: cannot open", path);
        return NULL;
    }
    char *text = NULL;
    size_t len = 0;
    FILE *mem = open_memstream(&text, &len);
    char buf[4096];
    size_t got;
    while (mem != NULL && (got = fread(buf, 1, sizeof buf, f)) > 0) {
        fwrite(buf, 1, got, mem);
    }
    fclose(f);
    if (mem == NULL) {
        snprintf(err, CFG_ERR_LEN, "%.200s: out of memory", path);
        return NULL;
    }
    fclose(mem);
    if ((text != NULL) && (strlen(text) != len)) {
        /* the text would end at the NUL and the rest of the file be silently ignored */
        snprintf(err, CFG_ERR_LEN, "%.200s: contains a NUL byte", path);
        free(text);
        return NULL;
    }
    if (text == NULL) {
        snprintf(err, CFG_ERR_LEN, "%.200s: out of memory", path);
    }
    return text;
}

int fw_scenario_load_overlays(const char *path, const char *const overlays[], uint32_t n_overlays,
                              fw_real period_override_s, fw_scenario_t *out, char err[CFG_ERR_LEN])
{
    if (n_overlays > SCENARIO_OVERLAYS_MAX) {
        snprintf(err, CFG_ERR_LEN, "%.200s: at most %u overlays, not %u", path, SCENARIO_OVERLAYS_MAX,
                 (unsigned)n_overlays);
        return -1;
    }
    const char *names[1u + SCENARIO_OVERLAYS_MAX];
    char *texts[1u + SCENARIO_OVERLAYS_MAX] = {NULL};
    const uint32_t n = 1u + n_overlays;
    int rc = 0;
    for (uint32_t i = 0u; i < n && rc == 0; i++) {
        names[i] = (i == 0u) ? path : overlays[i - 1u];
        texts[i] = slurp(names[i], err);
        rc = (texts[i] != NULL) ? 0 : -1;
    }
    if (rc == 0) {
        rc = fw_scenario_parse_layers(names, (const char *const *)texts, n, period_override_s, out, err);
    }
    for (uint32_t i = 0u; i < n; i++) {
        free(texts[i]);
    }
    if (rc == 0) {
        rc = resolve_trace(path, out, err);
    }
    return rc;
}

int fw_scenario_load(const char *path, fw_real period_override_s, fw_scenario_t *out, char err[CFG_ERR_LEN])
{
    return fw_scenario_load_overlays(path, NULL, 0u, period_override_s, out, err);
}
