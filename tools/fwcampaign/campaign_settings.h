/*
 * campaign_settings.h - scenario keys as "section.key = value" strings, layered: the
 * episode's own keys (campaign_run.c), then an --overlay ini fragment, then each --set, a
 * later layer replacing a key of an earlier one. settings_to_ini gives the scenario text that
 * the port's strict loader (fw_scenario_parse) reads, so every scenario key and its range check
 * is the loader's (firmware/port/host/scenario.c).
 */
#ifndef CAMPAIGN_SETTINGS_H
#define CAMPAIGN_SETTINGS_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define SETTINGS_MAX 96u
#define SETTINGS_ERR_LEN 512u

typedef struct {
    char section[32];
    char key[48];
    char value[160];
} setting_t;

typedef struct {
    unsigned n;
    setting_t s[SETTINGS_MAX];
} settings_t;

void settings_init(settings_t *s);
/* "section.key" or a bare "key" (looked up in the scenario sections: it must name exactly
 * one key), value as in a scenario file. 0, or -1 with err. */
int settings_put(settings_t *s, const char *name, const char *value, char err[SETTINGS_ERR_LEN]);
/* "name=value" (--set). */
int settings_put_assignment(settings_t *s, const char *assignment, char err[SETTINGS_ERR_LEN]);
/* Every key of an ini fragment ([section] / key = value lines, # comments). */
int settings_put_ini(settings_t *s, const char *name, const char *text, char err[SETTINGS_ERR_LEN]);
/* Append b's keys over a's (a later layer wins). */
int settings_merge(settings_t *a, const settings_t *b, char err[SETTINGS_ERR_LEN]);
/* The scenario text; -1 if it does not fit in n bytes. */
int settings_to_ini(const settings_t *s, char *buf, size_t n);
/* A JSON object {"section.key": "value", ...} of the keys, in order; -1 if it does not fit. */
int settings_to_json(const settings_t *s, char *buf, size_t n);

#ifdef __cplusplus
}
#endif

#endif /* CAMPAIGN_SETTINGS_H */
