/* trace_csv.c - strict reader of the human trace CSV format (see trace_csv.h). */
#define _POSIX_C_SOURCE 200809L
#include "trace_csv.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

const char *const trace_joint_names[SAFETY_NUM_SKEL_JOINTS] = {"HC", "SC", "HEAD", "LS", "LE", "LW",
                                                              "RS", "RE", "RW", "ABD", "SPINE"};
#define N_COLS (1u + 3u * SAFETY_NUM_SKEL_JOINTS + 1u)

static int fail(char *err, size_t len, const char *name, int line, const char *fmt, ...)
    __attribute__((format(printf, 5, 6)));

static int fail(char *err, size_t len, const char *name, int line, const char *fmt, ...)
{
    char msg[256];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    snprintf(err, len, "%.200s:%d: %s", name, line, msg);
    return -1;
}

static void expected_header(char *buf, size_t len)
{
    snprintf(buf, len, "t");
    for (unsigned j = 0; j < SAFETY_NUM_SKEL_JOINTS; j++) {
        for (unsigned a = 0; a < 3; a++) {
            const size_t used = strlen(buf);
            snprintf(buf + used, len - used, ",%s_%c", trace_joint_names[j], "xyz"[a]);
        }
    }
    const size_t used = strlen(buf);
    snprintf(buf + used, len - used, ",valid");
}

/* Split a line at commas into at most max cells (in place). Returns the cell count. */
static unsigned split(char *line, char **cells, unsigned max)
{
    unsigned n = 0;
    char *p = line;
    while (n < max) {
        cells[n++] = p;
        char *c = strchr(p, ',');
        if (c == NULL) {
            break;
        }
        *c = '\0';
        p = c + 1;
    }
    return (strchr(p, ',') != NULL) ? max + 1u : n;
}

/* A cell: empty or nan -> NaN (invalid frame); a finite number; anything else is junk. */
static int cell_value(const char *s, double *v)
{
    while (isspace((unsigned char)*s)) {
        s++;
    }
    if (*s == '\0' || strcasecmp(s, "nan") == 0) {
        *v = NAN;
        return 0;
    }
    char *end = NULL;
    errno = 0;
    *v = strtod(s, &end);
    while (end != NULL && isspace((unsigned char)*end)) {
        end++;
    }
    return (end != s && *end == '\0' && errno == 0 && isfinite(*v)) ? 0 : -1;
}

int trace_parse(const char *name, const char *text, trace_t *out, char *err, size_t err_len)
{
    out->n = 0;
    out->frames = NULL;
    size_t cap = 0;
    int line_no = 0;
    const char *p = text;
    char header[1024];
    expected_header(header, sizeof header);
    while (*p != '\0') {
        const char *nl = strchr(p, '\n');
        size_t len = nl ? (size_t)(nl - p) : strlen(p);
        char line[4096];
        line_no++;
        if (len >= sizeof line) {
            trace_free(out);
            return fail(err, err_len, name, line_no, "line too long");
        }
        memcpy(line, p, len);
        line[len] = '\0';
        p = nl ? nl + 1 : p + len;
        if (len > 0 && line[len - 1] == '\r') {
            line[--len] = '\0';
        }
        if (line_no == 1) {
            if (strcmp(line, header) != 0) {
                trace_free(out);
                return fail(err, err_len, name, 1, "bad header: expected \"t,HC_x,HC_y,HC_z,...,SPINE_z,valid\"");
            }
            continue;
        }
        if (len == 0) {
            if (*p != '\0') {
                trace_free(out);
                return fail(err, err_len, name, line_no, "empty line inside the trace");
            }
            continue; /* the empty line after the last newline */
        }
        char *cells[N_COLS + 1];
        const unsigned n = split(line, cells, N_COLS);
        if (n != N_COLS) {
            trace_free(out);
            return fail(err, err_len, name, line_no, "expected %u columns", N_COLS);
        }
        trace_frame_t fr;
        double v = 0.0;
        if (cell_value(cells[0], &fr.t) != 0 || !isfinite(fr.t)) {
            trace_free(out);
            return fail(err, err_len, name, line_no, "t is not a finite number");
        }
        if (out->n > 0 && !(fr.t > out->frames[out->n - 1].t)) {
            trace_free(out);
            return fail(err, err_len, name, line_no, "t = %g does not increase", fr.t);
        }
        bool finite = true;
        for (unsigned j = 0; j < SAFETY_NUM_SKEL_JOINTS; j++) {
            for (unsigned a = 0; a < 3; a++) {
                if (cell_value(cells[1 + 3 * j + a], &v) != 0) {
                    trace_free(out);
                    return fail(err, err_len, name, line_no, "%s_%c is not a number", trace_joint_names[j], "xyz"[a]);
                }
                fr.p_W[j][a] = v;
                finite = finite && isfinite(v);
            }
        }
        const char *vs = cells[N_COLS - 1];
        if (strcmp(vs, "1") != 0 && strcmp(vs, "0") != 0) {
            trace_free(out);
            return fail(err, err_len, name, line_no, "valid must be 1 or 0");
        }
        fr.valid = (vs[0] == '1') && finite;
        if (out->n == cap) {
            cap = cap ? 2 * cap : 256;
            trace_frame_t *f = realloc(out->frames, cap * sizeof *f);
            if (f == NULL) {
                trace_free(out);
                return fail(err, err_len, name, line_no, "out of memory");
            }
            out->frames = f;
        }
        out->frames[out->n++] = fr;
    }
    if (line_no == 0) {
        return fail(err, err_len, name, 1, "empty file");
    }
    if (out->n == 0) {
        return fail(err, err_len, name, line_no, "no frames");
    }
    return 0;
}

int trace_load(const char *path, trace_t *out, char *err, size_t err_len)
{
    out->n = 0;
    out->frames = NULL;
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        snprintf(err, err_len, "%.200s: cannot open: %s", path, strerror(errno));
        return -1;
    }
    fseek(f, 0, SEEK_END);
    const long size = ftell(f);
    fseek(f, 0, SEEK_SET);
    if (size < 0 || size > (64L << 20)) {
        fclose(f);
        snprintf(err, err_len, "%.200s: not a readable trace (size)", path);
        return -1;
    }
    char *text = malloc((size_t)size + 1);
    if (text == NULL) {
        fclose(f);
        snprintf(err, err_len, "%.200s: out of memory", path);
        return -1;
    }
    const size_t got = fread(text, 1, (size_t)size, f);
    fclose(f);
    text[got] = '\0';
    const int rc = (strlen(text) != got) ? fail(err, err_len, path, 0, "contains a NUL byte")
                                         : trace_parse(path, text, out, err, err_len);
    free(text);
    return rc;
}

void trace_free(trace_t *tr)
{
    free(tr->frames);
    tr->frames = NULL;
    tr->n = 0;
}

void trace_to_skeleton(const trace_t *tr, size_t k, double phase_s, safety_skeleton_t *sk)
{
    const trace_frame_t *fr = &tr->frames[k];
    sk->t_us = (int64_t)llround((fr->t + phase_s) * 1e6);
    sk->seq = (uint32_t)(k + 1u);
    sk->valid = fr->valid;
    sk->joint_mask = 0u;
    for (unsigned j = 0; j < SAFETY_NUM_SKEL_JOINTS; j++) {
        const bool ok = isfinite(fr->p_W[j][0]) && isfinite(fr->p_W[j][1]) && isfinite(fr->p_W[j][2]);
        sk->joint_mask |= ok ? (1u << j) : 0u;
        sk->p_S[j] = fw_v3((fw_real)(ok ? fr->p_W[j][0] : 0.0), (fw_real)(ok ? fr->p_W[j][1] : 0.0),
                           (fw_real)(ok ? fr->p_W[j][2] : 0.0));
    }
}
