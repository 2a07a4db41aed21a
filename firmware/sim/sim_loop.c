/* sim_loop.c - the controller's input for one closed-loop tick on the plant (see sim.h). */
#include "sim.h"

#include <stddef.h>
#include <string.h>

void sim_loop_input(const sim_plant_t *plant, const sim_human_cfg_t *person, uint32_t *person_seq, uint32_t tick,
                    fw_real dt, safety_skeleton_t *frame, fw_ctrl_in_t *in)
{
    (void)memset(in, 0, sizeof *in); /* every field a later one adds starts false / zero */
    const fw_real period_us = dt * FW_R(1e6) + FW_R(0.5);
    in->now_us = (int64_t)tick * (int64_t)period_us;
    in->robot_fresh = true;
    for (uint32_t i = 0u; i < PANDA_NUM_JOINTS; i++) {
        in->q[i] = plant->q[i];
        in->dq[i] = plant->dq[i];
    }
    const bool due = (person != NULL) && sim_human_frame(person, (fw_real)tick * dt, dt, person_seq, frame);
    in->human = due ? frame : NULL;
    in->target_valid = true;
    in->ack = false;
    in->stop_task = false;
    in->new_goal = false;
    in->new_goal_p_W = fw_v3_zero();
    in->drop_stale = false;
}
