/*
 * hrc_channels.h - the LCM channel names of the cell: the one place they are written. C and C++
 * use the macros; the Python tools import tools/hrc_channels.py, generated from this header by
 * tools/urdfgen --channels (make urdf; make test fails when it is stale).
 *
 * One channel, one message type (lcmtypes/<package>_<type>.lcm); who publishes it, when.
 */
#ifndef HRC_CHANNELS_H
#define HRC_CHANNELS_H

#define HRC_CHANNEL_PANDA_STATUS "PANDA_STATUS"     /* drake.lcmt_panda_status: robot (hostsim) -> controller, every step */
#define HRC_CHANNEL_PANDA_COMMAND "PANDA_COMMAND"   /* drake.lcmt_panda_command: controller (fw_host) -> robot, per status */
#define HRC_CHANNEL_HUMAN_SKELETON "HUMAN_SKELETON" /* hrc.lcmt_human_skeleton: tracker (hostsim) -> controller, frame rate */
#define HRC_CHANNEL_TASK_COMMAND "TASK_COMMAND"     /* hrc.lcmt_task_command: operator -> controller, on demand */
#define HRC_CHANNEL_FW_TELEMETRY "FW_TELEMETRY"     /* hrc.lcmt_fw_telemetry: controller -> logs and tools, every tick */
#define HRC_CHANNEL_SIM_TRUTH "SIM_TRUTH"           /* hrc.lcmt_sim_truth: simulator -> logs and report, every step */
#define HRC_CHANNEL_RUN_MANIFEST "RUN_MANIFEST"     /* hrc.lcmt_run_manifest: the run's provenance, once at its start
                                                       (bus) and first in fw_host's flight record */
#define HRC_CHANNEL_FW_INPUT_VERDICT "FW_INPUT_VERDICT" /* hrc.lcmt_input_verdict: flight record only, after each input */
#define HRC_CHANNEL_RECORD_STATUS "RECORD_STATUS"   /* hrc.lcmt_record_status: flight record only, the recorder's account */

/* Every channel with its message type (for generators and tables): X(macro, "package.type"). */
#define HRC_CHANNEL_LIST(X)                                      \
    X(HRC_CHANNEL_PANDA_STATUS, "drake.lcmt_panda_status")       \
    X(HRC_CHANNEL_PANDA_COMMAND, "drake.lcmt_panda_command")     \
    X(HRC_CHANNEL_HUMAN_SKELETON, "hrc.lcmt_human_skeleton")     \
    X(HRC_CHANNEL_TASK_COMMAND, "hrc.lcmt_task_command")         \
    X(HRC_CHANNEL_FW_TELEMETRY, "hrc.lcmt_fw_telemetry")         \
    X(HRC_CHANNEL_SIM_TRUTH, "hrc.lcmt_sim_truth")               \
    X(HRC_CHANNEL_RUN_MANIFEST, "hrc.lcmt_run_manifest")         \
    X(HRC_CHANNEL_FW_INPUT_VERDICT, "hrc.lcmt_input_verdict")    \
    X(HRC_CHANNEL_RECORD_STATUS, "hrc.lcmt_record_status")

#endif /* HRC_CHANNELS_H */
