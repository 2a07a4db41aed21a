/*
 * golden_s4.c - golden vectors of a recorded stretch of S4 ticks: the whole controller
 * (fw_ctrl_tick, S4 defaults at 1 ms: continuous SSM, issue 19) closed loop on the kinematic
 * plant with the synthetic person, 5600 ticks from the ready pose: start-up release, the LSPB
 * on its time-scaled clock slowing as the person approaches (CAUTION, k < 1), the person's
 * reach (HOLD) and the resume after the withdrawal. Every 8th tick: the mode and cause (x:
 * compared with the host float build only, since a float/double threshold crossing may move a
 * transition by a tick), the joint command, the conditioned distance and the SSM time scale k
 * (r). The inputs are the same bits on every build, so target == host float bit for bit holds
 * for the whole pipeline. (Until issue 19 the stretch was 3600 ticks of stop-and-go.)
 */
#include "golden.h"

#include "ctrl.h"
#include "sim.h"

#define S4_TICKS 5600u
#define S4_EVERY 8u

static fw_ctrl_cfg_t g_cfg;
static fw_ctrl_t g_ctrl;
static fw_ctrl_out_t g_out;


void golden_suite_s4(void)
{
    sim_human_cfg_t person;
    sim_plant_cfg_t pcfg;
    sim_plant_t plant;
    uint32_t seq = UINT32_MAX;
    golden_int("s4.cfg_status", 0, 0, fw_ctrl_cfg_default(&g_cfg, 4u, FW_R(0.001)));
    sim_human_cfg_default(&person);
    g_cfg.safety.human.T_W_S = person.T_W_S;
    golden_int("s4.init_status", 0, 0, fw_ctrl_init(&g_ctrl, &g_cfg, (const char **)0));
    pcfg.dt = g_cfg.dt;
    pcfg.tau = FW_R(0.0);
    sim_plant_init(&plant, PANDA_Q_READY);
    for (uint32_t k = 0u; k < S4_TICKS; k++) {
        fw_ctrl_in_t in;
        safety_skeleton_t frame;
        sim_loop_input(&plant, &person, &seq, k, g_cfg.dt, &frame, &in);
        const fw_status_t st = fw_ctrl_tick(&g_ctrl, &g_cfg, &in, &g_out);
        (void)sim_plant_step(&plant, &pcfg, g_out.q_cmd, g_out.dq_cmd);
        if ((k % S4_EVERY) == 0u) {
            const uint32_t c = k / S4_EVERY;
            golden_xint("s4.status", c, 0, st);
            golden_xint("s4.mode", c, 0, g_out.tel.mode);
            golden_xint("s4.cause", c, 0, g_out.tel.cause);
            golden_reals("s4.q_cmd", c, g_out.q_cmd, PANDA_NUM_JOINTS);
            golden_real("s4.d_cond", c, 0, g_out.tel.d_min);
            golden_real("s4.ssm_k", c, 0, g_out.tel.ssm_k);
        }
    }
}
