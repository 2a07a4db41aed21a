/* fwsim_report.h - fwsim's outputs: the telemetry CSV (one row per tick) and the summary JSON. */
#ifndef FWSIM_REPORT_H
#define FWSIM_REPORT_H

#include <stdio.h>

#include "ctrl.h"
#include "sha256.h"
#include "sim_metrics.h"

/* Header line of the telemetry CSV. */
void fwsim_csv_header(FILE *f, sha256_t *hash);
/* One row; written to f if f != NULL, always hashed. d_true: the true clearance [m] (sim_truth.c;
 * SAFETY_D_FAR without a person). */
void fwsim_csv_row(FILE *f, sha256_t *hash, const fw_ctrl_telemetry_t *t, double d_true);
/* Name of an fw_ctrl_ssm_bind_t ("none", "human", ...; "?" if out of range). */
const char *fwsim_bind_name(uint8_t bind);
/* The summary JSON (Tables 6.3, 6.5, 6.7, 6.8, 6.10-6.13). Returns 0 on success. */
int fwsim_write_summary(const char *path, const char *scenario_path, const fw_ctrl_cfg_t *cfg,
                        const sim_metrics_t *m, const char *telemetry_sha256);

#endif
