/* cm_tick_adv.c - the adversarial tick body of the target's instruction count (issue 15): the
 * same S4 controller as firmware/port/cortex-m/cm_tick.c, from the same ready pose, but with a
 * person wrapped around the arm (bench_adv.h: every proxy within 5 cm) whose frame arrives on
 * every tick (1 kHz, the worst case: every tick validates a frame and rebuilds the capsules).
 * The joints are computed once, on tick 0 (excluded from the regular-tick figures), so the
 * counted body is the frame copy, fw_ctrl_tick and the plant step, as in cm_tick.c. Linked
 * into build/target/fw-qemu-adv.elf by mk/bench.mk in place of cm_tick.o. */
#include "cm_tick.h"

#include "bench_adv.h"
#include "ctrl.h"
#include "sim.h"

static fw_ctrl_cfg_t adv_cfg;
static fw_ctrl_t adv_ctrl;
static fw_ctrl_out_t adv_out;
static sim_plant_cfg_t adv_plant_cfg;
static sim_plant_t adv_plant;
static safety_skeleton_t adv_frame;
static fw_vec3_t adv_p_W[SAFETY_NUM_SKEL_JOINTS];

static const fw_real ADV_Q_READY[PANDA_NUM_JOINTS] = {
    FW_R(0.0), FW_R(-0.785398163), FW_R(0.0), FW_R(-2.35619449),
    FW_R(0.0), FW_R(1.57079633),   FW_R(0.785398163),
};

fw_status_t cm_tick_init(void)
{
    fw_status_t st = fw_ctrl_cfg_default(&adv_cfg, 4u, FW_R(0.001));
    sim_human_cfg_t person;
    sim_human_cfg_default(&person);
    adv_cfg.safety.human.T_W_S = person.T_W_S;
    adv_plant_cfg.dt = adv_cfg.dt;
    adv_plant_cfg.tau = FW_R(0.0);
    sim_plant_init(&adv_plant, ADV_Q_READY);
    if (st == FW_OK) {
        st = bench_adv_joints(&adv_cfg, ADV_Q_READY, FW_R(0.02), adv_p_W);
    }
    bench_adv_frame(&adv_cfg, adv_p_W, &adv_frame);
    adv_frame.seq = 0u;
    if (st == FW_OK) {
        st = fw_ctrl_init(&adv_ctrl, &adv_cfg, (const char **)0);
    }
    return st;
}

fw_status_t cm_tick_body(uint32_t tick)
{
    fw_ctrl_in_t in;
    const uint32_t k = tick % 12000u;
    if (k == 0u) {
        (void)cm_tick_init();
    }
    sim_loop_input(&adv_plant, (const sim_human_cfg_t *)0, (uint32_t *)0, k, adv_cfg.dt, &adv_frame, &in);
    adv_frame.t_us = in.now_us; /* a fresh frame every tick */
    adv_frame.seq = k + 1u;
    in.human = &adv_frame;
    const fw_status_t st = fw_ctrl_tick(&adv_ctrl, &adv_cfg, &in, &adv_out);
    (void)sim_plant_step(&adv_plant, &adv_plant_cfg, adv_out.q_cmd, adv_out.dq_cmd);
    return st;
}
