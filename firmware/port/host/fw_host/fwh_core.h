/*
 * fwh_core.h - the firmware host port without the transport: LCM message bytes in, LCM
 * message bytes out, one controller tick per PANDA_STATUS. fw_host (the LCM process) and
 * replay (the log re-runner) share it, so a replay executes exactly what the run executed.
 *
 * Protected safety inputs (issue 7, IEC 61784-3 black-channel measures): a HUMAN_SKELETON or
 * TASK_COMMAND message is accepted only if its CRC-32 checks on the raw bytes, it decodes, its
 * source_id is the expected one, its seq is larger than the last accepted one and it is not
 * older than LAT_THR; otherwise it is dropped and counted by reason. The Drake PANDA_STATUS
 * cannot carry a CRC: it is guarded by utime monotonicity and the timeout (a missing status
 * makes the tick run with robot_fresh = false, and the controller faults after its timeout).
 */
#ifndef FWH_CORE_H
#define FWH_CORE_H

#include <stddef.h>
#include <stdint.h>

#include "ctrl.h"
#include "scenario.h"

#define FWH_MAX_MSG 4096u /* encoded size bound of every message fw_host sends [bytes] */

/* What the port did with an input: accepted, or the check that refused it. The values are the
 * wire's (hrc.lcmt_input_verdict REASON_*, asserted equal in fwh_core.c); names for logs. */
#define FWH_REASONS(X)                                                                         \
    X(ACCEPTED, 0, "accepted")       /* reached the controller */                              \
    X(CRC, 1, "crc")                 /* CRC mismatch, or too short to carry one */             \
    X(MALFORMED, 2, "malformed")     /* CRC fine but the message does not decode */            \
    X(FOREIGN, 3, "foreign")         /* unexpected source_id */                                \
    X(REPEATED, 4, "repeated")       /* seq equal to the last accepted */                      \
    X(REORDERED, 5, "reordered")     /* seq below the last accepted */                         \
    X(LATE, 6, "late")               /* captured longer than LAT_THR before arrival */         \
    X(UNSUPPORTED, 7, "unsupported") /* a command value this port does not implement */       \
    X(JOINT_COUNT, 8, "joint_count") /* PANDA_STATUS with num_joints != 7 */                  \
    X(UTIME, 9, "utime")             /* PANDA_STATUS utime not increasing */

typedef enum {
#define FWH_REASON_ENUM(name, value, text) FWH_REASON_##name = (value),
    FWH_REASONS(FWH_REASON_ENUM)
#undef FWH_REASON_ENUM
    FWH_REASON_COUNT
} fwh_reason_t;

/* The inputs the port judges (hrc.lcmt_input_verdict KIND_*; OWN_TICK: a tick on the port's
 * own clock because PANDA_STATUS stopped). */
typedef enum {
    FWH_INPUT_STATUS = 1,
    FWH_INPUT_SKELETON = 2,
    FWH_INPUT_TASK = 3,
    FWH_INPUT_OWN_TICK = 4
} fwh_input_t;
#define FWH_INPUT_KINDS 5u /* array bound for per-kind tables (index 0 unused) */

const char *fwh_reason_name(fwh_reason_t r); /* "crc", ...; "?" out of range */

/* The verdict on the last input handled (what the flight record writes after the input). */
typedef struct {
    fwh_input_t kind;
    fwh_reason_t reason;
    int64_t utime;    /* controller time it was handled at [us] */
    int64_t input_id; /* seq of a skeleton / task command, utime of a status [us]; -1: none */
} fwh_verdict_t;

typedef struct {
    fw_scenario_t sc;
    fw_ctrl_t ctrl;
    int32_t skeleton_source;       /* expected hrc skeleton source_id */
    int32_t task_source;           /* expected hrc task command source_id */
    uint32_t counts[FWH_INPUT_KINDS][FWH_REASON_COUNT]; /* verdicts per input kind and reason */
    int64_t skel_last_seq;         /* last accepted skeleton seq (-1: none) */
    int64_t task_last_seq;
    bool have_frame;               /* a skeleton frame waits for the next tick */
    safety_skeleton_t frame;       /* it */
    bool have_goal;                /* a task START waits for the next tick */
    fw_vec3_t goal_W;
    int64_t last_utime;            /* utime of the last accepted status [us] (-1: none) */
    int64_t now_us;                /* controller time of the last tick [us] */
    uint32_t overrun_count;
    uint8_t overrun_consecutive;
    fwh_verdict_t verdict;         /* on the last input handled */
} fwh_t;

typedef struct {
    uint8_t command[FWH_MAX_MSG];   /* encoded drake.lcmt_panda_command */
    int command_len;
    uint8_t telemetry[FWH_MAX_MSG]; /* encoded hrc.lcmt_fw_telemetry */
    int telemetry_len;
    fw_ctrl_out_t out;              /* the tick's raw output */
} fwh_out_t;

/* Load nothing: take a validated scenario. Returns 0, or -1 with a reason. */
int fwh_init(fwh_t *h, const fw_scenario_t *sc, int32_t skeleton_source, int32_t task_source,
             const char **why);
/* A HUMAN_SKELETON message arrived (raw LCM bytes): the verdict (also in h->verdict). */
fwh_reason_t fwh_on_skeleton(fwh_t *h, const uint8_t *data, size_t len);
/* A TASK_COMMAND message arrived. */
fwh_reason_t fwh_on_task(fwh_t *h, const uint8_t *data, size_t len);
/* A PANDA_STATUS arrived: ACCEPTED means one tick ran and out is filled; otherwise no tick. */
fwh_reason_t fwh_on_status(fwh_t *h, const uint8_t *data, size_t len, fwh_out_t *out);
/* No status for one period: tick with robot_fresh = false at controller time now_us (the
 * controller decelerates, then faults after its robot timeout). Verdict kind OWN_TICK. */
void fwh_tick_without_status(fwh_t *h, int64_t now_us, fwh_out_t *out);
/* Encode h->verdict as an hrc.lcmt_input_verdict with the given record sequence numbers.
 * Returns the encoded length, or -1. */
int fwh_encode_verdict(const fwh_t *h, int64_t record_seq, int64_t input_seq, uint8_t *buf, int cap);
/* Count of verdicts of one kind: accepted (reason ACCEPTED) or all rejected ones. */
uint32_t fwh_count(const fwh_t *h, fwh_input_t kind, fwh_reason_t reason);
uint32_t fwh_rejected(const fwh_t *h, fwh_input_t kind);

#endif
