/* campaign_settings.c - layered scenario keys (see campaign_settings.h). */
#define _POSIX_C_SOURCE 200809L
#include "campaign_settings.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "scenario.h"

static const char *const SECTIONS[] = {"scenario", "timing", "scene", "primary_task", "solver", "safety", "human", "sim"};
#define N_SECTIONS (sizeof SECTIONS / sizeof SECTIONS[0])

void settings_init(settings_t *s) { s->n = 0u; }

/* Is `key` a key of `section`? The loader's own table answers: a fragment with just that key
 * fails with "unknown key" if not. */
static int is_key_of(const char *section, const char *key)
{
    char text[256];
    snprintf(text, sizeof text, "[%s]\n%s = 0\n", section, key);
    static fw_scenario_t sc;
    char err[CFG_ERR_LEN];
    if (fw_scenario_parse("probe", text, 0.0, &sc, err) == 0) {
        return 1;
    }
    return strstr(err, "unknown key") == NULL && strstr(err, "unknown section") == NULL;
}

static int put(settings_t *s, const char *section, const char *key, const char *value, char err[SETTINGS_ERR_LEN])
{
    if (strlen(section) >= sizeof s->s[0].section || strlen(key) >= sizeof s->s[0].key ||
        strlen(value) >= sizeof s->s[0].value) {
        snprintf(err, SETTINGS_ERR_LEN, "setting %.40s.%.40s: too long", section, key);
        return -1;
    }
    if (strchr(value, '\n') != NULL || strchr(value, '#') != NULL) {
        snprintf(err, SETTINGS_ERR_LEN, "setting %s.%s: a value holds no newline or '#'", section, key);
        return -1;
    }
    for (unsigned i = 0u; i < s->n; i++) {
        if (strcmp(s->s[i].section, section) == 0 && strcmp(s->s[i].key, key) == 0) {
            snprintf(s->s[i].value, sizeof s->s[i].value, "%s", value);
            return 0;
        }
    }
    if (s->n >= SETTINGS_MAX) {
        snprintf(err, SETTINGS_ERR_LEN, "more than %u settings", SETTINGS_MAX);
        return -1;
    }
    setting_t *t = &s->s[s->n++];
    snprintf(t->section, sizeof t->section, "%s", section);
    snprintf(t->key, sizeof t->key, "%s", key);
    snprintf(t->value, sizeof t->value, "%s", value);
    return 0;
}

int settings_put(settings_t *s, const char *name, const char *value, char err[SETTINGS_ERR_LEN])
{
    const char *dot = strchr(name, '.');
    if (dot != NULL) {
        char section[32];
        const size_t n = (size_t)(dot - name);
        if (n == 0u || n >= sizeof section) {
            snprintf(err, SETTINGS_ERR_LEN, "setting \"%.100s\": bad section", name);
            return -1;
        }
        memcpy(section, name, n);
        section[n] = '\0';
        if (!is_key_of(section, dot + 1)) {
            snprintf(err, SETTINGS_ERR_LEN, "setting \"%.100s\": not a scenario key", name);
            return -1;
        }
        return put(s, section, dot + 1, value, err);
    }
    const char *found = NULL;
    for (size_t i = 0; i < N_SECTIONS; i++) {
        if (is_key_of(SECTIONS[i], name)) {
            if (found != NULL) {
                snprintf(err, SETTINGS_ERR_LEN, "setting \"%.100s\": in [%s] and [%s]: write section.key", name, found,
                         SECTIONS[i]);
                return -1;
            }
            found = SECTIONS[i];
        }
    }
    if (found == NULL) {
        snprintf(err, SETTINGS_ERR_LEN, "setting \"%.100s\": not a scenario key (section.key or a key of [%s] ... [%s])",
                 name, SECTIONS[0], SECTIONS[N_SECTIONS - 1]);
        return -1;
    }
    return put(s, found, name, value, err);
}

static char *trim(char *p)
{
    while (*p == ' ' || *p == '\t' || *p == '\r') {
        p++;
    }
    char *e = p + strlen(p);
    while (e > p && (e[-1] == ' ' || e[-1] == '\t' || e[-1] == '\r')) {
        *--e = '\0';
    }
    return p;
}

int settings_put_assignment(settings_t *s, const char *assignment, char err[SETTINGS_ERR_LEN])
{
    char buf[256];
    if (strlen(assignment) >= sizeof buf) {
        snprintf(err, SETTINGS_ERR_LEN, "--set \"%.60s...\": too long", assignment);
        return -1;
    }
    snprintf(buf, sizeof buf, "%s", assignment);
    char *eq = strchr(buf, '=');
    if (eq == NULL) {
        snprintf(err, SETTINGS_ERR_LEN, "--set \"%.200s\": expected key=value", assignment);
        return -1;
    }
    *eq = '\0';
    char *k = trim(buf), *v = trim(eq + 1);
    if (*k == '\0' || *v == '\0') {
        snprintf(err, SETTINGS_ERR_LEN, "--set \"%.200s\": expected key=value", assignment);
        return -1;
    }
    return settings_put(s, k, v, err);
}

int settings_put_ini(settings_t *s, const char *name, const char *text, char err[SETTINGS_ERR_LEN])
{
    char section[32] = "";
    unsigned line = 0u;
    const char *p = text;
    while (*p != '\0') {
        const char *nl = strchr(p, '\n');
        const size_t len = (nl != NULL) ? (size_t)(nl - p) : strlen(p);
        char buf[320];
        line++;
        if (len >= sizeof buf) {
            snprintf(err, SETTINGS_ERR_LEN, "%.200s:%u: line too long", name, line);
            return -1;
        }
        memcpy(buf, p, len);
        buf[len] = '\0';
        p = (nl != NULL) ? nl + 1 : p + len;
        char *hash = strchr(buf, '#');
        if (hash != NULL) {
            *hash = '\0';
        }
        char *l = trim(buf);
        if (*l == '\0') {
            continue;
        }
        if (*l == '[') {
            char *close = strchr(l, ']');
            if (close == NULL || (size_t)(close - l - 1) >= sizeof section || close == l + 1) {
                snprintf(err, SETTINGS_ERR_LEN, "%.200s:%u: malformed section header", name, line);
                return -1;
            }
            *close = '\0';
            snprintf(section, sizeof section, "%s", trim(l + 1));
            continue;
        }
        char *eq = strchr(l, '=');
        if (eq == NULL || section[0] == '\0') {
            snprintf(err, SETTINGS_ERR_LEN, "%.200s:%u: expected key = value after a [section]", name, line);
            return -1;
        }
        *eq = '\0';
        char full[96];
        snprintf(full, sizeof full, "%s.%s", section, trim(l));
        char e2[SETTINGS_ERR_LEN];
        if (settings_put(s, full, trim(eq + 1), e2) != 0) {
            snprintf(err, SETTINGS_ERR_LEN, "%.200s:%u: %.280s", name, line, e2);
            return -1;
        }
    }
    return 0;
}

int settings_merge(settings_t *a, const settings_t *b, char err[SETTINGS_ERR_LEN])
{
    for (unsigned i = 0u; i < b->n; i++) {
        if (put(a, b->s[i].section, b->s[i].key, b->s[i].value, err) != 0) {
            return -1;
        }
    }
    return 0;
}

int settings_to_ini(const settings_t *s, char *buf, size_t n)
{
    size_t used = 0u;
    buf[0] = '\0';
    for (size_t sec = 0; sec < N_SECTIONS; sec++) {
        int header = 0;
        for (unsigned i = 0u; i < s->n; i++) {
            if (strcmp(s->s[i].section, SECTIONS[sec]) != 0) {
                continue;
            }
            int w = header ? 0 : snprintf(buf + used, n - used, "[%s]\n", SECTIONS[sec]);
            if (w < 0 || (size_t)w >= n - used) {
                return -1;
            }
            used += (size_t)w;
            header = 1;
            w = snprintf(buf + used, n - used, "%s = %s\n", s->s[i].key, s->s[i].value);
            if (w < 0 || (size_t)w >= n - used) {
                return -1;
            }
            used += (size_t)w;
        }
    }
    return 0;
}

int settings_to_json(const settings_t *s, char *buf, size_t n)
{
    size_t used = 0u;
    int w = snprintf(buf, n, "{");
    used += (size_t)w;
    for (unsigned i = 0u; i < s->n; i++) {
        w = snprintf(buf + used, n - used, "%s\"%s.%s\":\"", (i > 0u) ? "," : "", s->s[i].section, s->s[i].key);
        if (w < 0 || (size_t)w >= n - used) {
            return -1;
        }
        used += (size_t)w;
        for (const char *c = s->s[i].value; *c != '\0'; c++) { /* values hold no control characters */
            if (used + 3u >= n) {
                return -1;
            }
            if (*c == '"' || *c == '\\') {
                buf[used++] = '\\';
            }
            buf[used++] = *c;
        }
        if (used + 2u >= n) {
            return -1;
        }
        buf[used++] = '"';
        buf[used] = '\0';
    }
    if (used + 2u >= n) {
        return -1;
    }
    buf[used++] = '}';
    buf[used] = '\0';
    return 0;
}
