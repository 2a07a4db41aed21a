/* replay_bus_scan.c - utime gaps of a bus log's periodic channels (see replay_bus_scan.h). */
#define _POSIX_C_SOURCE 200809L
#include "replay_bus_scan.h"

#include <lcm/eventlog.h>
#include <stdlib.h>
#include <string.h>

#include "drake_lcmt_panda_command.h"
#include "drake_lcmt_panda_status.h"
#include "hrc_channels.h"
#include "hrc_lcmt_fw_telemetry.h"
#include "hrc_lcmt_sim_truth.h"

enum { N_CH = 4 };

typedef struct {
    const char *channel;
    int64_t hash; /* the type's fingerprint: the first 8 bytes of every encoded message */
    int64_t *u;   /* utimes in log order */
    size_t n, cap;
} series_t;

static int64_t be64(const uint8_t *p)
{
    uint64_t v = 0;
    for (int i = 0; i < 8; i++) {
        v = (v << 8) | p[i];
    }
    return (int64_t)v;
}

static int push(series_t *s, int64_t u)
{
    if (s->n == s->cap) {
        const size_t cap = s->cap ? s->cap * 2 : 4096;
        int64_t *nu = realloc(s->u, cap * sizeof *nu);
        if (nu == NULL) {
            return -1;
        }
        s->u = nu;
        s->cap = cap;
    }
    s->u[s->n++] = u;
    return 0;
}

static int cmp_i64(const void *a, const void *b)
{
    const int64_t x = *(const int64_t *)a, y = *(const int64_t *)b;
    return (x > y) - (x < y);
}

/* The channel's period: the median of its positive utime steps; 0 if it has none. */
static int64_t median_step(const series_t *s)
{
    if (s->n < 3) {
        return 0;
    }
    int64_t *st = malloc((s->n - 1) * sizeof *st);
    if (st == NULL) {
        return 0;
    }
    size_t k = 0;
    for (size_t i = 1; i < s->n; i++) {
        if (s->u[i] > s->u[i - 1]) {
            st[k++] = s->u[i] - s->u[i - 1];
        }
    }
    int64_t m = 0;
    if (k > 0) {
        qsort(st, k, sizeof *st, cmp_i64);
        m = st[k / 2];
    }
    free(st);
    return m;
}

static void gaps_of(const series_t *s, replay_bus_scan_t *out)
{
    const int64_t step = median_step(s);
    if (step <= 0) {
        return;
    }
    for (size_t i = 1; i < s->n; i++) {
        const int64_t d = s->u[i] - s->u[i - 1];
        if (d > step * 3 / 2) {
            out->missing += (d + step / 2) / step - 1; /* round(d / step) - 1 */
            out->gaps++;
            if (s->u[i - 1] < out->first_a) {
                out->first_a = s->u[i - 1];
                out->first_b = s->u[i];
            }
        }
    }
}

int replay_bus_scan(const char *path, replay_bus_scan_t *out)
{
    memset(out, 0, sizeof *out);
    out->first_a = INT64_MAX;
    out->first_b = INT64_MAX;
    series_t ch[N_CH] = {
        {HRC_CHANNEL_PANDA_STATUS, __drake_lcmt_panda_status_get_hash(), NULL, 0, 0},
        {HRC_CHANNEL_PANDA_COMMAND, __drake_lcmt_panda_command_get_hash(), NULL, 0, 0},
        {HRC_CHANNEL_FW_TELEMETRY, __hrc_lcmt_fw_telemetry_get_hash(), NULL, 0, 0},
        {HRC_CHANNEL_SIM_TRUTH, __hrc_lcmt_sim_truth_get_hash(), NULL, 0, 0},
    };
    lcm_eventlog_t *log = lcm_eventlog_create(path, "r");
    if (log == NULL) {
        return -1;
    }
    int rc = 0;
    lcm_eventlog_event_t *ev;
    while (rc == 0 && (ev = lcm_eventlog_read_next_event(log)) != NULL) {
        for (int c = 0; c < N_CH; c++) {
            /* utime is the first field of each of these types, right after the fingerprint */
            if (ev->datalen >= 16 && strcmp(ev->channel, ch[c].channel) == 0 &&
                be64((const uint8_t *)ev->data) == ch[c].hash) {
                rc = push(&ch[c], be64((const uint8_t *)ev->data + 8));
            }
        }
        lcm_eventlog_free_event(ev);
    }
    lcm_eventlog_destroy(log);
    for (int c = 0; c < N_CH; c++) {
        if (rc == 0) {
            gaps_of(&ch[c], out);
        }
        free(ch[c].u);
    }
    return rc;
}
