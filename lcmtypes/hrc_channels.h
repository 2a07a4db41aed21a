/*
 * hrc_channels.h - the LCM channel names of the cell (docs/DESIGN.md §10): the one place a
 * channel name is written in C and C++. Each channel carries exactly one type.
 */
#ifndef HRC_CHANNELS_H
#define HRC_CHANNELS_H

#define HRC_CHANNEL_PANDA_STATUS "PANDA_STATUS"         /* drake.lcmt_panda_status, robot -> fw */
#define HRC_CHANNEL_PANDA_COMMAND "PANDA_COMMAND"       /* drake.lcmt_panda_command, fw -> robot */
#define HRC_CHANNEL_HUMAN_SKELETON "HUMAN_SKELETON"     /* hrc.lcmt_human_skeleton, tracker -> fw */
#define HRC_CHANNEL_TASK_COMMAND "TASK_COMMAND"         /* hrc.lcmt_task_command, operator -> fw */
#define HRC_CHANNEL_FW_TELEMETRY "FW_TELEMETRY"         /* hrc.lcmt_fw_telemetry, fw -> tools */
#define HRC_CHANNEL_SIM_TRUTH "SIM_TRUTH"               /* hrc.lcmt_sim_truth, sim -> tools */
#define HRC_CHANNEL_RUN_MANIFEST "RUN_MANIFEST"         /* hrc.lcmt_run_manifest, fw -> tools, record */
#define HRC_CHANNEL_FW_INPUT_VERDICT "FW_INPUT_VERDICT" /* hrc.lcmt_input_verdict, record only */
#define HRC_CHANNEL_RECORD_STATUS "RECORD_STATUS"       /* hrc.lcmt_record_status, record only */

#endif /* HRC_CHANNELS_H */
