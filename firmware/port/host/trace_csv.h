/*
 * trace_csv.h - reader of the project's human trace format (docs/DESIGN.md §8), host side: the
 * one reader of fwsim and hostsim.
 *
 * CSV with a header `t,HC_x,HC_y,HC_z,SC_x,...,SPINE_z,valid` (joints in the order HC SC HEAD LS
 * LE LW RS RE RW ABD SPINE), one row per skeleton frame: t [s], joint positions [m, world W],
 * valid (1/0). Rows must be in strictly increasing t. A row with valid = 0 or an empty / NaN
 * cell is an invalid frame (kept, flagged), not an error; a bad header, a wrong column count,
 * junk in a cell or a non-increasing t is an error with file:line.
 */
#ifndef TRACE_CSV_H
#define TRACE_CSV_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "safety.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The joints' names in the header, in column order (HC SC HEAD LS LE LW RS RE RW ABD SPINE). */
extern const char *const trace_joint_names[SAFETY_NUM_SKEL_JOINTS];

typedef struct {
    double t;                                     /* [s] */
    bool valid;                                   /* valid flag and every cell finite */
    double p_W[SAFETY_NUM_SKEL_JOINTS][3];        /* [m, W] (NaN where the cell was empty) */
} trace_frame_t;

typedef struct {
    size_t n;              /* frames */
    trace_frame_t *frames; /* heap, owned; trace_free releases it */
} trace_t;

/* Load `path`. Returns 0, or -1 with "path:line: reason" in err (err_len bytes). */
int trace_load(const char *path, trace_t *out, char *err, size_t err_len);
/* Parse CSV text (tests); `name` stands for the file name in messages. */
int trace_parse(const char *name, const char *text, trace_t *out, char *err, size_t err_len);
void trace_free(trace_t *tr);

/* The frame of index k as a skeleton message: sensor frame = W (T_W_S must be identity in the
 * consumer), stamp t_us = (t + phase) * 1e6, sequence number k + 1, all joints flagged tracked
 * unless the cell was empty. */
void trace_to_skeleton(const trace_t *tr, size_t k, double phase_s, safety_skeleton_t *sk);

#ifdef __cplusplus
}
#endif

#endif /* TRACE_CSV_H */
