/*
 * campaign_run.h - one episode closed loop in-process: the firmware core (fw_ctrl_tick) on
 * firmware/sim's kinematic plant, fed by the episode's person through its sensor effects and
 * with its fault injected. No I/O; every tick hands back what the oracles need (the plant's
 * joint state, the person's true joints, the frames delivered, the fault's state, the command).
 *
 * The scenario comes from the episode's keys (episode_settings) layered under the caller's
 * (--overlay, --set) and read by the port's strict loader. The control HAL is link-time: the
 * program provides fw_hal_cycles and campaign_hal_overrun (tools/fwcampaign/campaign_hal.c,
 * tools/fwsim/hal_virtual.c), which makes the reads of the armed tick exceed any budget.
 */
#ifndef CAMPAIGN_RUN_H
#define CAMPAIGN_RUN_H

#include <stdbool.h>
#include <stdint.h>

#include "campaign_episode.h"
#include "campaign_person.h"
#include "campaign_settings.h"
#include "ctrl.h"
#include "scenario.h"
#include "sim.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Arm (true) or disarm the HAL overrun: while armed, every cycle-counter read advances the
 * counter by 50 ms of cycles (more than any tick's budget). */
void campaign_hal_overrun(bool on);

/* The episode's own scenario keys: [scenario] id / duration_s, [timing] period_s, the goal
 * (S1-S4), [human] source = synthetic (the firmware tracks a person in every episode). */
int episode_settings(const episode_t *ep, settings_t *s, char err[SETTINGS_ERR_LEN]);

#define CAMPAIGN_PENDING 16u

typedef struct {
    double t_capture;  /* [s] controller clock */
    double t_deliver;  /* [s] */
    safety_skeleton_t frame;
} pending_frame_t;

typedef struct {
    episode_t ep;
    fw_scenario_t sc;
    fw_ctrl_t ctrl;
    sim_plant_t plant;
    sim_plant_cfg_t pcfg;
    uint32_t k;                 /* next tick */
    uint32_t n_ticks;
    uint32_t fault_tick;        /* tick of the fault's onset */
    campaign_rng_t sensor_rng;  /* sensor effects, a stream of its own */
    uint32_t next_capture;      /* index of the next frame the tracker captures */
    double last_t_deliver;      /* [s] in-order transport */
    pending_frame_t pend[CAMPAIGN_PENDING];
    uint32_t n_pend;
    safety_skeleton_t delivered; /* the frame handed to the firmware this tick */
    double q_stale[FW_CTRL_NJ]; /* last robot state delivered before a loss [rad] */
    double dq_stale[FW_CTRL_NJ];
} campaign_run_t;

typedef struct {
    uint32_t k;                            /* tick */
    double t;                              /* k dt [s] */
    double q[FW_CTRL_NJ];                  /* plant joint positions at t (before this tick's step) [rad] */
    double p_true[PERSON_NUM_JOINTS][3];   /* the person's true joints at t [m, W] */
    bool frame;                            /* a skeleton frame was delivered this tick */
    double frame_t_capture;                /* its capture time [s] */
    bool frame_clean;                      /* valid flag set, every joint finite */
    bool fault_active;                     /* the injected fault's condition holds this tick */
    bool robot_input_bad;                  /* robot state missing or non-finite this tick */
    bool stream_stopped;                   /* the skeleton stream is in its injected stop */
    fw_ctrl_out_t out;                     /* the firmware's command and telemetry */
} campaign_tick_t;

/* 0, or -1 with err (the scenario text refused, or the controller refused it). */
int campaign_run_begin(campaign_run_t *r, const episode_t *ep, const settings_t *user, char err[SETTINGS_ERR_LEN]);
/* One tick; false when the episode is over. */
bool campaign_run_tick(campaign_run_t *r, campaign_tick_t *tk);

#ifdef __cplusplus
}
#endif

#endif /* CAMPAIGN_RUN_H */
