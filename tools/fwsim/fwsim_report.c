/* fwsim_report.c - telemetry CSV and summary JSON of a fwsim run (see fwsim_report.h). */
#include "fwsim_report.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <string.h>

#define PI 3.14159265358979323846

void fwsim_csv_header(FILE *f, sha256_t *hash)
{
    char line[1024];
    int n = snprintf(line, sizeof line,
                     "tick,t,mode,cause,task_enabled,speed_scale,d_min_m,d_cond_m,r_stop_eff_m,S_p_m,"
                     "s,sdot,d_goal_m,tcp_x,tcp_y,tcp_z,ssm_k,v_allow_mps,ssm_bind,v_ssm_nom_mps,"
                     "r_caution_eff_m,d_true_m");
    for (int i = 1; i <= 7; i++) {
        n += snprintf(line + n, sizeof line - (size_t)n, ",q%d", i);
    }
    for (int i = 1; i <= 7; i++) {
        n += snprintf(line + n, sizeof line - (size_t)n, ",dq_cmd%d", i);
    }
    n += snprintf(line + n, sizeof line - (size_t)n,
                  ",sigma_min,kappa,lambda,gamma,leak_pre,leak_post,ik_flags,monitors,compute_cycles\n");
    sha256_update(hash, line, (size_t)n);
    if (f != NULL) {
        fputs(line, f);
    }
}

static const char *const BIND_NAMES[FW_CTRL_SSM_BIND_COUNT] = {"none",     "human",   "reaction", "stopping",
                                                                "margins", "r_stop", "no_motion"};

const char *fwsim_bind_name(uint8_t bind)
{
    return (bind < FW_CTRL_SSM_BIND_COUNT) ? BIND_NAMES[bind] : "?";
}

void fwsim_csv_row(FILE *f, sha256_t *hash, const fw_ctrl_telemetry_t *t, double d_true)
{
    char line[2048];
    int n = snprintf(line, sizeof line, "%u,%.17g,%s,%s,%d,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g",
                     t->tick, (double)t->t, safety_mode_name((safety_mode_t)t->mode),
                     safety_cause_name((safety_cause_t)t->cause), t->task_enabled ? 1 : 0, (double)t->speed_scale,
                     (double)t->d_raw, (double)t->d_min, (double)t->r_stop_eff, (double)t->S_p, (double)t->s,
                     (double)t->sdot, (double)t->d_goal, (double)t->p_W_tcp.v[0], (double)t->p_W_tcp.v[1],
                     (double)t->p_W_tcp.v[2]);
    n += snprintf(line + n, sizeof line - (size_t)n, ",%.17g,%.17g,%s,%.17g,%.17g,%.17g", (double)t->ssm_k,
                  (double)t->v_allow, fwsim_bind_name(t->ssm_bind), (double)t->v_ssm_nom, (double)t->r_caution_eff,
                  d_true);
    for (int i = 0; i < 7; i++) {
        n += snprintf(line + n, sizeof line - (size_t)n, ",%.17g", (double)t->q_ref[i]);
    }
    for (int i = 0; i < 7; i++) {
        n += snprintf(line + n, sizeof line - (size_t)n, ",%.17g", (double)t->dq_cmd[i]);
    }
    const double sigma_min = (t->n_sigma > 0) ? (double)t->sigma[t->n_sigma - 1] : 0.0;
    n += snprintf(line + n, sizeof line - (size_t)n, ",%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%u,%u,%u\n", sigma_min,
                  (double)t->kappa, (double)t->lambda, (double)t->gamma, (double)t->leak_pre, (double)t->leak_post,
                  t->ik_flags, t->monitors, t->compute_cycles);
    sha256_update(hash, line, (size_t)n);
    if (f != NULL) {
        fputs(line, f);
    }
}

int fwsim_write_summary(const char *path, const char *scenario_path, const fw_ctrl_cfg_t *cfg,
                        const sim_metrics_t *m, const char *telemetry_sha256)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "scenario_file", scenario_path);
    cJSON_AddNumberToObject(o, "scenario", cfg->scenario);
    cJSON_AddNumberToObject(o, "period_s", (double)cfg->dt);
    cJSON_AddNumberToObject(o, "ticks", m->ticks);
    cJSON_AddBoolToObject(o, "completed", m->completed);
    cJSON_AddItemToObject(o, "t_complete_s", m->completed ? cJSON_CreateNumber((double)m->t_complete) : cJSON_CreateNull());
    cJSON_AddItemToObject(o, "d_min_m", (m->d_min < SAFETY_D_FAR) ? cJSON_CreateNumber((double)m->d_min) : cJSON_CreateNull());
    cJSON_AddNumberToObject(o, "n_holds", m->n_holds);
    cJSON_AddNumberToObject(o, "n_faults", m->n_faults);
    cJSON_AddItemToObject(o, "t_first_stop_s", (m->t_first_stop >= 0) ? cJSON_CreateNumber((double)m->t_first_stop) : cJSON_CreateNull());
    cJSON_AddItemToObject(o, "t_first_release_s", (m->t_first_release >= 0) ? cJSON_CreateNumber((double)m->t_first_release) : cJSON_CreateNull());
    cJSON_AddNumberToObject(o, "time_in_hold_s", m->ticks_hold * (double)m->dt);
    cJSON_AddNumberToObject(o, "time_in_stop_band_s", m->ticks_stop_band * (double)m->dt);
    /* issue 19: continuous SSM */
    cJSON_AddStringToObject(o, "ssm", (cfg->safety.sup.ssm == SAFETY_SSM_CONTINUOUS) ? "continuous" : "stop_only");
    cJSON_AddNumberToObject(o, "n_stops", m->n_stops);
    cJSON_AddNumberToObject(o, "time_reduced_speed_s", m->ticks_reduced * (double)m->dt);
    cJSON_AddItemToObject(o, "d_true_min_m",
                          (m->d_true_min < SAFETY_D_FAR) ? cJSON_CreateNumber((double)m->d_true_min) : cJSON_CreateNull());
    cJSON_AddStringToObject(o, "d_true_model",
                            "person: trace joints interpolated at the tick time (synthetic: exact pose), hostsim "
                            "mannequin radii (data/cell.json); robot: kin/panda_geometry envelope at the plant q");
    cJSON_AddNumberToObject(o, "n_approaches", m->n_approaches);
    cJSON *aps = cJSON_AddArrayToObject(o, "approaches");
    cJSON *spa = cJSON_AddArrayToObject(o, "stops_per_approach");
    const uint32_t n_ap = (m->n_approaches < SIM_MAX_APPROACHES) ? m->n_approaches : SIM_MAX_APPROACHES;
    for (uint32_t i = 0; i < n_ap; i++) {
        const sim_approach_t *a = &m->approaches[i];
        cJSON *ap = cJSON_CreateObject();
        cJSON_AddNumberToObject(ap, "t_start_s", (double)a->t_start);
        cJSON_AddItemToObject(ap, "t_end_s", (a->t_end >= 0) ? cJSON_CreateNumber((double)a->t_end) : cJSON_CreateNull());
        cJSON_AddNumberToObject(ap, "stops", a->n_stops);
        cJSON_AddBoolToObject(ap, "entered_stop_band", a->ticks_stop_band > 0u);
        cJSON_AddNumberToObject(ap, "time_in_hold_s", a->ticks_hold * (double)m->dt);
        cJSON_AddNumberToObject(ap, "time_in_stop_band_s", a->ticks_stop_band * (double)m->dt);
        cJSON_AddNumberToObject(ap, "time_in_hold_below_release_s", a->ticks_hold_below_release * (double)m->dt);
        cJSON_AddNumberToObject(ap, "time_reduced_speed_s", a->ticks_reduced * (double)m->dt);
        cJSON_AddNumberToObject(ap, "d_cond_min_m", (double)a->d_cond_min);
        cJSON_AddItemToObject(ap, "d_true_min_m",
                              (a->d_true_min < SAFETY_D_FAR) ? cJSON_CreateNumber((double)a->d_true_min) : cJSON_CreateNull());
        cJSON_AddItemToArray(aps, ap);
        cJSON_AddItemToArray(spa, cJSON_CreateNumber(a->n_stops));
    }
    cJSON *tr = cJSON_AddArrayToObject(o, "transitions");
    const uint32_t n_tr = (m->n_transitions < SIM_MAX_TRANSITIONS) ? m->n_transitions : SIM_MAX_TRANSITIONS;
    for (uint32_t i = 0; i < n_tr; i++) {
        cJSON *row = cJSON_CreateArray();
        cJSON_AddItemToArray(row, cJSON_CreateNumber(m->transitions[i].tick));
        cJSON_AddItemToArray(row, cJSON_CreateString(safety_mode_name((safety_mode_t)m->transitions[i].from)));
        cJSON_AddItemToArray(row, cJSON_CreateString(safety_mode_name((safety_mode_t)m->transitions[i].to)));
        cJSON_AddItemToArray(row, cJSON_CreateString(safety_cause_name((safety_cause_t)m->transitions[i].cause)));
        cJSON_AddItemToArray(tr, row);
    }
    cJSON_AddNumberToObject(o, "n_transitions", m->n_transitions);
    const double n = (m->ticks > 0) ? (double)m->ticks : 1.0;
    cJSON_AddNumberToObject(o, "tcp_drift_rms_mm", 1e3 * sqrt((double)m->drift_sq / n));
    cJSON_AddNumberToObject(o, "tcp_drift_max_mm", 1e3 * (double)m->drift_max);
    cJSON_AddNumberToObject(o, "orient_drift_max_deg", (double)m->orient_drift_max * 180.0 / PI);
    cJSON_AddNumberToObject(o, "track_dev_max_mm", 1e3 * (double)m->track_dev_max);
    cJSON_AddNumberToObject(o, "leak_pre_median", (double)sim_hist_percentile(&m->leak_pre_hist, 50));
    cJSON_AddNumberToObject(o, "leak_pre_p95", (double)sim_hist_percentile(&m->leak_pre_hist, 95));
    cJSON_AddNumberToObject(o, "leak_post_median", (double)sim_hist_percentile(&m->leak_post_hist, 50));
    cJSON_AddNumberToObject(o, "leak_post_p95", (double)sim_hist_percentile(&m->leak_post_hist, 95));
    cJSON_AddNumberToObject(o, "leak_post_max", (double)m->leak_post_max);
    cJSON_AddNumberToObject(o, "kappa_max", (double)m->kappa_max);
    cJSON_AddNumberToObject(o, "sigma_min_min", (m->sigma_min_min < FW_REAL_MAX) ? (double)m->sigma_min_min : 0.0);
    cJSON_AddNumberToObject(o, "dq_peak_radps", (double)m->dq_peak);
    cJSON_AddNumberToObject(o, "speed_cap_hits", m->speed_cap_hits);
    cJSON_AddNumberToObject(o, "speed_cap_fraction", m->speed_cap_hits / n);
    cJSON_AddNumberToObject(o, "clip_hits", m->clip_hits);
    cJSON_AddNumberToObject(o, "step_cap_hits", m->step_cap_hits);
    cJSON_AddNumberToObject(o, "step_cap_fraction", m->step_cap_hits / n);
    cJSON_AddNumberToObject(o, "joint_limit_hits", m->joint_limit_hits);
    cJSON_AddNumberToObject(o, "qddot_guard_hits", m->qddot_hits);
    cJSON *rms = cJSON_AddArrayToObject(o, "joint_rms_deg");
    cJSON *peak = cJSON_AddArrayToObject(o, "joint_peak_deg");
    cJSON *binds = cJSON_AddArrayToObject(o, "joint_speed_binds");
    for (int i = 0; i < 7; i++) {
        cJSON_AddItemToArray(rms, cJSON_CreateNumber(sqrt((double)m->q_dev_sq[i] / n) * 180.0 / PI));
        cJSON_AddItemToArray(peak, cJSON_CreateNumber((double)m->q_dev_max[i] * 180.0 / PI));
        cJSON_AddItemToArray(binds, cJSON_CreateNumber(m->joint_speed_binds[i]));
    }
    cJSON *mons = cJSON_AddArrayToObject(o, "monitors_seen");
    for (unsigned b = 0; b < 32u; b++) {
        if (m->monitors_seen & (1u << b)) {
            cJSON_AddItemToArray(mons, cJSON_CreateString(fw_ctrl_monitor_name(1u << b)));
        }
    }
    cJSON_AddStringToObject(o, "telemetry_sha256", telemetry_sha256);
    char *text = cJSON_Print(o);
    cJSON_Delete(o);
    FILE *f = (strcmp(path, "-") == 0) ? stdout : fopen(path, "w");
    if (f == NULL) {
        cJSON_free(text);
        return -1;
    }
    fprintf(f, "%s\n", text);
    cJSON_free(text);
    return (f == stdout) ? 0 : fclose(f);
}
