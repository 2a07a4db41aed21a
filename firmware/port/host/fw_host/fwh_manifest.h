/*
 * fwh_manifest.h - the run's hrc.lcmt_run_manifest as fw_host knows it: the scenario file's
 * text and SHA-256, the trace's SHA-256, the period actually run, the expected source ids, the
 * cycle counter, the command line; the run id and git commit come from the caller (make run).
 * Replay configures itself from this message alone (docs/DESIGN.md §13, the record).
 */
#ifndef FWH_MANIFEST_H
#define FWH_MANIFEST_H

#include <stdint.h>

#include "fwh_core.h"
#include "scenario.h"

typedef struct {
    const char *run_id;        /* "" if unknown */
    const char *git_commit;    /* "unknown" if unknown */
    int git_dirty;             /* 1 if the tree had local changes */
    const char *scenario_path; /* as given on the command line */
    const fw_scenario_t *sc;   /* the loaded scenario (period after override, trace resolved) */
    const fwh_cfg_t *checks;   /* the input checks (sources, cell, window, whether a key is used) */
    const char *hal;           /* "virtual" or "real" */
    int argc;
    char **argv;
    const char *scenario_text; /* NULL: the scenario file's bytes; else the scenario as run (with
                                  --overlay: fw_scenario_write's flat text, which replay parses) */
} fwh_manifest_in_t;

/* Encode the manifest into *buf (allocated, free() it). Returns its length, or -1 with *why. */
int fwh_manifest_encode(const fwh_manifest_in_t *in, uint8_t **buf, const char **why);

#endif /* FWH_MANIFEST_H */
