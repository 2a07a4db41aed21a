/* ctrl_loop.h - closed-loop harness for the controller tests: the controller on the kinematic
 * plant with an optional synthetic person, tick by tick, with per-run metrics. */
#ifndef CTRL_LOOP_H
#define CTRL_LOOP_H

#include "ctrl.h"
#include "mock_hal.h"
#include "sim.h"
#include "test_support.h"

#include <string.h>

/* Franka's ready pose, the start posture of the tests. */
#define LOOP_Q0 PANDA_Q_READY

typedef struct {
    fw_ctrl_cfg_t cfg;
    fw_ctrl_t ctrl;
    sim_plant_cfg_t plant_cfg;
    sim_plant_t plant;
    bool human;
    sim_human_cfg_t human_cfg;
    uint32_t human_seq;
    fw_ctrl_out_t out;
    fw_status_t last_status;
} loop_t;

/* Set up scenario `scenario` at period dt (defaults), plant at LOOP_Q0, person if the
 * scenario has one. Asserts that init succeeds. */
static inline void loop_setup(loop_t *L, uint32_t scenario, fw_real dt)
{
    mock_hal_reset(0u, 1000u); /* 1 us per tick: far inside any budget */
    assert_int_equal(fw_ctrl_cfg_default(&L->cfg, scenario, dt), FW_OK);
    L->plant_cfg.dt = dt;
    L->plant_cfg.tau = FW_R(0.0);
    sim_plant_init(&L->plant, LOOP_Q0);
    L->human = L->cfg.safety.human.tracking_enabled;
    sim_human_cfg_default(&L->human_cfg);
    if (scenario == 5u) {
        /* S5: the person reaches toward the elbow, which the null space can move (the TCP
         * cannot: it is locked) */
        L->human_cfg.stand_W = fw_v3(FW_R(-0.10), FW_R(-0.90), FW_R(0.0));
        L->human_cfg.reach_W = fw_v3(FW_R(-0.12), FW_R(-0.40), FW_R(1.36));
    }
    L->cfg.safety.human.T_W_S = L->human_cfg.T_W_S;
    L->human_seq = UINT32_MAX;
}

static inline void loop_init(loop_t *L)
{
    const char *why = NULL;
    const fw_status_t st = fw_ctrl_init(&L->ctrl, &L->cfg, &why);
    if (st != FW_OK) {
        fail_msg("fw_ctrl_init: %s (%s)", fw_status_name(st), why ? why : "?");
    }
}

/* One closed-loop tick: measure, (maybe) a person frame, control, plant. */
static inline const fw_ctrl_telemetry_t *loop_tick(loop_t *L)
{
    fw_ctrl_in_t in;
    safety_skeleton_t frame;
    sim_loop_input(&L->plant, L->human ? &L->human_cfg : NULL, &L->human_seq, L->ctrl.tick, L->cfg.dt, &frame, &in);
    L->last_status = fw_ctrl_tick(&L->ctrl, &L->cfg, &in, &L->out);
    (void)sim_plant_step(&L->plant, &L->plant_cfg, L->out.q_cmd, L->out.dq_cmd);
    return &L->out.tel;
}

#endif
