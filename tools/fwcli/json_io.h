/*
 * json_io.h - strict JSON <-> firmware value conversion for fwcli (cJSON underneath).
 *
 * Readers fail with a message naming the key and index ("q[3] is not a finite number") and
 * never return partial data: numbers must be JSON numbers and finite (null, strings, bools
 * and 1e999 are refused), arrays must have the exact length asked for.
 * Writers turn non-finite numbers into null (docs/DESIGN.md §11).
 */
#ifndef FWCLI_JSON_IO_H
#define FWCLI_JSON_IO_H

#include <cjson/cJSON.h>
#include <stdbool.h>
#include <stddef.h>

#include "fw_mat.h"
#include "fw_real.h"
#include "fw_vec3.h"

typedef enum { FWCLI_OK = 0, FWCLI_ERR = 1 } fwcli_status_t;

typedef struct {
    char msg[256];
} fwcli_err_t;

/* Set the error message (printf-style) and return FWCLI_ERR. */
fwcli_status_t fwcli_fail(fwcli_err_t *err, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));

/* Refuse keys of `in` that are not in the NULL-terminated list `allowed`. */
fwcli_status_t json_check_keys(const cJSON *in, const char *const *allowed, fwcli_err_t *err);

/* in[key] must be a finite number. */
fwcli_status_t json_get_real(const cJSON *in, const char *key, fw_real *out, fwcli_err_t *err);
/* Like json_get_real, but a missing key leaves *out unchanged (its default). */
fwcli_status_t json_get_real_opt(const cJSON *in, const char *key, fw_real *out, fwcli_err_t *err);
/* in[key] must be a whole number in [lo, hi]. */
fwcli_status_t json_get_int(const cJSON *in, const char *key, long lo, long hi, long *out,
                            fwcli_err_t *err);
/* in[key] must be an array of exactly n finite numbers. */
fwcli_status_t json_get_real_array(const cJSON *in, const char *key, size_t n, fw_real *out,
                                   fwcli_err_t *err);
/* in[key] must be an array of 1..max_len finite numbers; *len receives the length. */
fwcli_status_t json_get_real_list(const cJSON *in, const char *key, size_t max_len, fw_real *out,
                                  size_t *len, fwcli_err_t *err);
/* in[key] must be a non-empty list of equal-length rows of finite numbers, at most
 * FW_MAT_MAX x FW_MAT_MAX. */
fwcli_status_t json_get_matrix(const cJSON *in, const char *key, fw_mat_t *out, fwcli_err_t *err);
/* in[key] must be a 4x4 rigid transform: [R p; 0 0 0 1] with R orthonormal, det +1 (1e-9). */
fwcli_status_t json_get_transform(const cJSON *in, const char *key, fw_tf_t *out, fwcli_err_t *err);
/* in[key] must be a string; *out points into the cJSON tree. */
fwcli_status_t json_get_string(const cJSON *in, const char *key, const char **out, fwcli_err_t *err);

/* Writers: add to object `out` under `key`. Non-finite numbers become null. */
void json_put_real(cJSON *out, const char *key, fw_real x);
void json_put_real_array(cJSON *out, const char *key, const fw_real *v, size_t n);
void json_put_matrix(cJSON *out, const char *key, const fw_mat_t *m);
void json_put_transform(cJSON *out, const char *key, const fw_tf_t *t);
cJSON *json_real(fw_real x);               /* number or null */
cJSON *json_transform(const fw_tf_t *t);   /* 4x4 list of rows */

#endif /* FWCLI_JSON_IO_H */
