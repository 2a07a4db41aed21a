/* fwh_manifest.c - build and encode fw_host's hrc.lcmt_run_manifest (see fwh_manifest.h). */
#define _POSIX_C_SOURCE 200809L
#include "fwh_manifest.h"

#include <lcm/lcm.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "hrc_lcmt_run_manifest.h"
#include "sha256.h"

/* The whole file as a NUL-terminated string (allocated), or NULL. */
static char *slurp(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        return NULL;
    }
    char *text = NULL;
    size_t n = 0;
    FILE *mem = open_memstream(&text, &n);
    char buf[4096];
    size_t got;
    while (mem != NULL && (got = fread(buf, 1, sizeof buf, f)) > 0) {
        fwrite(buf, 1, got, mem);
    }
    fclose(f);
    if (mem == NULL) {
        return NULL;
    }
    fclose(mem);
    *len = n;
    return text;
}

static void hash_hex(const void *data, size_t len, char hex[65])
{
    sha256_t s;
    sha256_init(&s);
    sha256_update(&s, data, len);
    sha256_hex(&s, hex);
}

static const char *base_name(const char *path)
{
    const char *slash = strrchr(path, '/');
    return (slash != NULL) ? slash + 1 : path;
}

int fwh_manifest_encode(const fwh_manifest_in_t *in, uint8_t **buf, const char **why)
{
    *buf = NULL;
    size_t sc_len = 0, tr_len = 0;
    char *sc_text = (in->scenario_text != NULL) ? strdup(in->scenario_text) : slurp(in->scenario_path, &sc_len);
    if (sc_text != NULL && in->scenario_text != NULL) {
        sc_len = strlen(sc_text);
    }
    if (sc_text == NULL) {
        *why = "cannot read the scenario file for the manifest";
        return -1;
    }
    char sc_hash[65], tr_hash[65] = "";
    hash_hex(sc_text, sc_len, sc_hash);
    const bool has_trace = (in->sc->human == SCENARIO_HUMAN_TRACE);
    char *tr_text = has_trace ? slurp(in->sc->trace, &tr_len) : NULL;
    if (tr_text != NULL) {
        hash_hex(tr_text, tr_len, tr_hash);
    }
    free(tr_text);

    char lcm_version[32];
    snprintf(lcm_version, sizeof lcm_version, "%d.%d.%d", LCM_MAJOR_VERSION, LCM_MINOR_VERSION, LCM_MICRO_VERSION);
    char *tool_name[2] = {"fw_host", "lcm"};
    char *tool_version[2] = {(char *)(uintptr_t)in->git_commit, lcm_version};
    /* one command line: fw_host's own argv, joined by spaces */
    size_t cl_len = 1;
    for (int i = 0; i < in->argc; i++) {
        cl_len += strlen(in->argv[i]) + 1u;
    }
    char *cl = calloc(cl_len, 1);
    for (int i = 0; cl != NULL && i < in->argc; i++) {
        strcat(cl, in->argv[i]);
        if (i + 1 < in->argc) {
            strcat(cl, " ");
        }
    }
    char *lines[1] = {cl != NULL ? cl : ""};

    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    hrc_lcmt_run_manifest m;
    memset(&m, 0, sizeof m);
    m.utime = (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
    m.run_id = (char *)(uintptr_t)in->run_id;
    m.git_commit = (char *)(uintptr_t)in->git_commit;
    m.git_dirty = (int8_t)(in->git_dirty != 0);
    m.scenario_path = (char *)(uintptr_t)in->scenario_path;
    m.scenario_name = (char *)(uintptr_t)base_name(in->scenario_path);
    m.scenario_hash = sc_hash;
    m.scenario_text = sc_text;
    m.trace_path = has_trace ? (char *)(uintptr_t)in->sc->trace : "";
    m.trace_hash = tr_hash;
    m.phase_offset = has_trace ? (double)in->sc->trace_phase_s : 0.0;
    m.seed = (int64_t)in->sc->seed;
    m.control_period = (double)in->sc->ctrl.dt;
    m.sim_period = 0.0;
    m.skeleton_source_id = in->checks->skeleton_source;
    m.task_source_id = in->checks->task_source;
    m.cell_id = in->checks->cell_id;
    m.seq_window = (int32_t)in->checks->seq_window;
    m.auth = in->checks->auth ? "hmac-sha256" : "none (--insecure-no-auth)";
    m.hal = (char *)(uintptr_t)in->hal;
#ifdef FW_REAL_FLOAT
    m.fw_real = "float";
#else
    m.fw_real = "double";
#endif
    m.num_tools = 2;
    m.tool_name = tool_name;
    m.tool_version = tool_version;
    m.num_command_lines = 1;
    m.command_line = lines;

    const int n = hrc_lcmt_run_manifest_encoded_size(&m);
    int rc = -1;
    *buf = (n > 0) ? malloc((size_t)n) : NULL;
    if (*buf != NULL) {
        rc = hrc_lcmt_run_manifest_encode(*buf, 0, n, &m);
    }
    if (rc < 0) {
        free(*buf);
        *buf = NULL;
        *why = "cannot encode the run manifest";
    }
    free(cl);
    free(sc_text);
    return rc;
}
