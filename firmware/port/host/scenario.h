/*
 * scenario.h - declarative scenario files (data/scenarios/s1.ini .. s5.ini), schema after
 * thesis §5.4.3: [scenario] [timing] [scene] [primary_task] [solver] [safety] [human] [sim].
 * Every key, its unit and its range is in the one table of scenario.c (`fwsim --scenario FILE
 * --print-scenario` prints a scenario as it would run, overlays applied). Loading is strict: an unknown key, a typo, an out-of-range value
 * or a target outside the workspace is refused with file:line (or file: reason) and no run
 * starts. Keys the file does not set keep fw_ctrl_cfg_default(id, period).
 */
#ifndef SCENARIO_H
#define SCENARIO_H

#include <stdint.h>

#include "cfg_ini.h"
#include "ctrl.h"
#include "sim.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SCENARIO_PATH_LEN 256u

typedef enum { SCENARIO_HUMAN_NONE = 0, SCENARIO_HUMAN_TRACE = 1, SCENARIO_HUMAN_SYNTHETIC = 2 } scenario_human_t;

typedef struct {
    fw_ctrl_cfg_t ctrl;                  /* the controller configuration (all modules) */
    char name[64];                       /* free label */
    fw_real duration_s;                  /* run length cap [s] */
    uint32_t seed;                       /* RNG seed of randomised elements (jitter, dropouts) */
    fw_real q0[FW_CTRL_NJ];              /* initial joint configuration [rad] */
    int32_t human;                       /* scenario_human_t */
    char trace[SCENARIO_PATH_LEN];       /* trace file (human = trace); fw_scenario_load resolves a relative
                                            path against the scenario's directory and its parents */
    fw_real trace_phase_s;               /* phase offset of the trace [s] (§2.7.1) */
    fw_real sensor_yaw_deg;              /* skeleton source frame S: yaw about z_W [deg] */
    fw_real sensor_p_W[3];               /* and origin [m, W]; 0/0 = traces already in W */
    sim_human_cfg_t synthetic;           /* synthetic person (human = synthetic) */
    fw_real servo_tau_s;                 /* kinematic plant servo lag [s] (0: ideal) */
    /* convenience scalars applied to the per-joint arrays after parsing */
    fw_real joint_cap_radps;             /* all ik.dq_cap [rad/s] */
    fw_real step_cap_deg;                /* ik.step_max [deg/tick] */
    fw_real k_posture;                   /* ik.k_post of the pulled joints [1/s] */
} fw_scenario_t;

/* Load `path`; period_override_s > 0 replaces [timing] period_s. 0 or -1 with err. */
int fw_scenario_load(const char *path, fw_real period_override_s, fw_scenario_t *out, char err[CFG_ERR_LEN]);
/* The same from text (tests). */
int fw_scenario_parse(const char *name, const char *text, fw_real period_override_s, fw_scenario_t *out,
                      char err[CFG_ERR_LEN]);

/* Overlays (issue 14): ini fragments of scenario keys (make calibrate's recommended.ini, a cell's
 * own radii) read after the scenario, in order, by the same strict loader: a key an overlay sets
 * replaces the scenario's (or an earlier overlay's) value, keys it leaves alone keep theirs; an
 * unknown key, a bad value or a duplicate within one file is refused with overlay:line. The
 * consistency checks run once, on the result. A relative human.trace resolves against the
 * scenario file (`path`), wherever the overlay that names it lives. */
#define SCENARIO_OVERLAYS_MAX 8u
int fw_scenario_load_overlays(const char *path, const char *const overlays[], uint32_t n_overlays,
                              fw_real period_override_s, fw_scenario_t *out, char err[CFG_ERR_LEN]);
/* The same from texts: names[0]/texts[0] the scenario, then the overlays (1 + at most
 * SCENARIO_OVERLAYS_MAX layers). */
int fw_scenario_parse_layers(const char *const names[], const char *const texts[], uint32_t n_layers,
                             fw_real period_override_s, fw_scenario_t *out, char err[CFG_ERR_LEN]);
/* The scenario as one flat scenario text: every key of the table with the struct's value
 * (numbers to the fewest of 15-17 significant digits that read back exactly; a convenience key
 * left unset is omitted), so that
 * fw_scenario_parse of the text gives the same configuration (fw_host records it in the run
 * manifest when overlays were applied, so replay needs no overlay). 0, or -1 if it does not fit
 * in n bytes or a string value cannot be written. */
int fw_scenario_write(const fw_scenario_t *s, char *buf, size_t n);

#ifdef __cplusplus
}
#endif

#endif /* SCENARIO_H */
