/* cm_tick.c - the tick body of the target build (see cm_tick.h): the whole controller,
 * fw_ctrl_tick for scenario S4 (LSPB + person + null space, the heaviest), closed loop on the
 * kinematic plant with the synthetic person of firmware/sim, so every tick does the full work
 * (FK, proximity, supervisor, time law, IK) that it does on a robot. */
#include "cm_tick.h"

#include "ctrl.h"
#include "sim.h"

/* The tick's state, owned by the port (the pure cores own none). */
static fw_ctrl_cfg_t cm_cfg;       /* S4 defaults at the FCI rate, 1 ms */
static fw_ctrl_t cm_ctrl;          /* the controller */
static fw_ctrl_out_t cm_out;       /* the last tick's command and telemetry */
static sim_plant_cfg_t cm_plant_cfg;
static sim_plant_t cm_plant;       /* stands in for the robot: q_{k+1} = q_k + dt dq_cmd */
static sim_human_cfg_t cm_person;  /* stands in for the tracker */
static uint32_t cm_person_seq;

fw_status_t cm_tick_init(void)
{
    fw_status_t st = fw_ctrl_cfg_default(&cm_cfg, 4u, FW_R(0.001));
    sim_human_cfg_default(&cm_person);
    cm_cfg.safety.human.T_W_S = cm_person.T_W_S;
    cm_person_seq = UINT32_MAX;
    cm_plant_cfg.dt = cm_cfg.dt;
    cm_plant_cfg.tau = FW_R(0.0);
    sim_plant_init(&cm_plant, PANDA_Q_READY); /* Franka's ready pose */
    if (st == FW_OK) {
        st = fw_ctrl_init(&cm_ctrl, &cm_cfg, (const char **)0);
    }
    return st;
}

fw_status_t cm_tick_body(uint32_t tick)
{
    fw_ctrl_in_t in;
    safety_skeleton_t frame;
    /* the run repeats every 12 s of ticks, so a long emulation keeps meeting the person */
    const uint32_t k = tick % 12000u;
    if (k == 0u) {
        (void)cm_tick_init();
    }
    sim_loop_input(&cm_plant, &cm_person, &cm_person_seq, k, cm_cfg.dt, &frame, &in);
    /* ---- the tick ---- */
    const fw_status_t st = fw_ctrl_tick(&cm_ctrl, &cm_cfg, &in, &cm_out);
    (void)sim_plant_step(&cm_plant, &cm_plant_cfg, cm_out.q_cmd, cm_out.dq_cmd);
    return st;
}
