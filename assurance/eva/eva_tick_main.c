/* assurance/eva/eva_tick_main.c - the Frama-C EVA entry point for the safety chain of one tick,
 * safety_step (firmware/safety/safety_tick.c: robot-state check, FK, human frame, proxies,
 * distances, conditioning, S_p, supervisor, repulsion; issue 17 item 5; docs/eva.md).
 *
 * The default configuration (safety_cfg_default at 1 ms, accepted by safety_init), then two
 * ticks from the initialised state, under the input ranges the firmware's port delivers
 * (docs/DESIGN.md §4, SI units):
 *   - q anywhere in [-3.2, 3.2] rad per joint (the Panda's limits are inside; beyond them plus
 *     q_tol the tick faults ROBOT_STATE), dq in [-5, 5] rad/s;
 *   - the flags 0 or 1; now_us in [0, 10^12] us, increasing;
 *   - a skeleton frame or none: joint positions in [-5, 5] m of the sensor frame, any validity,
 *     joint mask and sequence number, capture time within [0, 10^12] us;
 *   - the per-volume caution radii in [0, 5] m.
 * Non-finite inputs are a case the tick handles by its checks (FAULT): they are not part of
 * these ranges, since EVA would report the NaN arriving, not a run-time error of the code.
 * verifies: REQ-VER-003 */
#include "__fc_builtin.h"
#include "safety.h"

static bool any_bool(void) { return Frama_C_interval(0, 1) != 0; }
static fw_real any_real(double lo, double hi) { return (fw_real)Frama_C_double_interval(lo, hi); }

static safety_t g_s;
static safety_cfg_t g_cfg;
static safety_skeleton_t g_frame;

static void any_frame(safety_skeleton_t *f, int64_t now_us)
{
    f->t_us = (int64_t)Frama_C_interval(0, 1000) + now_us - 1000;
    f->seq = Frama_C_unsigned_int_interval(0u, UINT32_MAX);
    f->valid = any_bool();
    f->joint_mask = Frama_C_unsigned_int_interval(0u, UINT32_MAX);
    for (int j = 0; j < SAFETY_NUM_SKEL_JOINTS; j++) {
        for (int c = 0; c < 3; c++) {
            f->p_S[j].v[c] = any_real(-5.0, 5.0);
        }
    }
}

static void any_tick_input(safety_in_t *in, int64_t now_us)
{
    in->now_us = now_us;
    for (int i = 0; i < PANDA_NUM_JOINTS; i++) {
        in->q[i] = any_real(-3.2, 3.2);
        in->dq[i] = any_real(-5.0, 5.0);
    }
    in->target_valid = any_bool();
    in->ik_ok = any_bool();
    in->overrun = any_bool();
    in->ack = any_bool();
    in->internal_fault = any_bool();
    for (int v = 0; v < SAFETY_NUM_HUMAN_CAPSULES; v++) {
        in->r_caution_vol[v] = any_real(0.0, 5.0);
    }
    if (any_bool()) {
        any_frame(&g_frame, now_us);
        in->frame = &g_frame;
    } else {
        in->frame = NULL;
    }
}

int eva_tick(void)
{
    safety_cfg_default(&g_cfg, FW_R(0.001));
    if (safety_init(&g_s, &g_cfg) != FW_OK) {
        return 1;
    }
    safety_in_t in;
    safety_out_t out;
    int rc = 0;
    int64_t now_us = 1000000;
    for (int k = 0; k < 2; k++) {
        any_tick_input(&in, now_us);
        rc |= (int)safety_step(&g_s, &g_cfg, &in, &out);
        now_us += 1000;
    }
    return rc;
}
