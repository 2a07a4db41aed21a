/*
 * fwh_core.h - the firmware host port without the transport: LCM message bytes in, LCM
 * message bytes out, one controller tick per PANDA_STATUS. fw_host (the LCM process) and
 * replay (the record re-runner) share it, so a replay executes exactly what the run executed.
 *
 * Protected safety inputs (HUMAN_SKELETON, TASK_COMMAND; IEC 61784-3 black channel, and an
 * attacker on the bus; docs/DESIGN.md §10). Checks in this order, the first that fails names
 * the verdict and is counted against that frame:
 *   1. CRC-32 on the raw bytes (the channel's corruption)                       -> CRC
 *   2. HMAC-SHA256 tag with the cell's key (forgery, masquerade; lcmtypes/hrc_auth.h)
 *      (skipped only when the port runs without a key: a development setting)  -> AUTH
 *   3. decodes as its type, with a sequence number >= 0                         -> MALFORMED
 *   4. addressed to this cell (cell_id)                                         -> ADDRESS
 *   5. from the expected source (source_id)                                     -> FOREIGN
 *   6. skeleton only: captured at most LAT_THR ago and not ahead of the controller clock by
 *      more than the human model's future tolerance                            -> LATE, FUTURE
 *   7. sequence: not the last accepted (REPEATED), not below it (REORDERED), at most
 *      seq_window ahead (a gap within the window is lost frames: accepted), else SEQ_JUMP.
 *      A rejected jump never becomes the new baseline, so one inserted frame cannot lock out
 *      the genuine stream; a source that really restarted or jumped (seq more than seq_window
 *      away, either way) re-synchronises after FWH_RESYNC_FRAMES consecutive such frames that
 *      pass 1-6 (with a key only the key holder can produce them; the time checks stop a
 *      replay of old genuine frames, and recent ones are within the window: not candidates).
 * The Drake PANDA_STATUS has no CRC, tag or source field: it is guarded by its joint count,
 * utime monotonicity, the robot clock offset and control mode of the first accepted status
 * (another sender with another clock is SOURCE_CHANGE) and the timeout (a missing status makes
 * the tick run with robot_fresh = false, and the controller faults after its timeout).
 */
#ifndef FWH_CORE_H
#define FWH_CORE_H

#include <stddef.h>
#include <stdint.h>

#include "ctrl.h"
#include "hrc_auth.h"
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
    X(UNSUPPORTED, 7, "unsupported") /* a command or time law this port does not implement */ \
    X(JOINT_COUNT, 8, "joint_count") /* PANDA_STATUS with num_joints != 7 */                  \
    X(UTIME, 9, "utime")             /* PANDA_STATUS utime not increasing */                   \
    X(AUTH, 10, "auth")              /* HMAC tag wrong or missing (forged or unsigned) */      \
    X(ADDRESS, 11, "address")        /* addressed to another cell (cell_id) */                 \
    X(SEQ_JUMP, 12, "seq_jump")      /* seq beyond the window ahead of the last accepted */   \
    X(FUTURE, 13, "future")          /* capture stamp ahead of the controller clock */         \
    X(SOURCE_CHANGE, 14, "source_change") /* PANDA_STATUS from another robot clock / mode */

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

#define FWH_SEQ_WINDOW_DEFAULT 30u  /* seq jump accepted as lost frames: 1 s at 30 Hz [frames] */
#define FWH_RESYNC_FRAMES 3u        /* consecutive out-of-window frames that re-baseline [frames] */
#define FWH_STATUS_CLOCK_TOL_US 100000 /* robot clock offset change that is another source [us] */

/* How the port checks its inputs. */
typedef struct {
    int32_t skeleton_source;      /* expected hrc skeleton source_id */
    int32_t task_source;          /* expected hrc task command source_id */
    int32_t cell_id;              /* this cell: protected inputs must be addressed to it */
    bool auth;                    /* check HMAC tags with key (false: development only) */
    uint8_t key[HRC_AUTH_KEY_SIZE]; /* the cell's key (secret: never logged) */
    uint32_t seq_window;          /* largest accepted seq step [frames], >= 1 */
} fwh_cfg_t;

/* Sequence state of one protected stream. */
typedef struct {
    int64_t last;      /* last accepted seq (-1: none) */
    int64_t cand;      /* last out-of-window seq that passed checks 1-6 (resync candidate) */
    uint32_t cand_run; /* consecutive candidates ending at cand */
} fwh_seq_t;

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
    fwh_cfg_t cfg;
    uint32_t counts[FWH_INPUT_KINDS][FWH_REASON_COUNT]; /* verdicts per input kind and reason */
    fwh_seq_t skel_seq;            /* skeleton stream */
    fwh_seq_t task_seq;            /* task command stream */
    bool have_frame;               /* a skeleton frame waits for the next tick */
    safety_skeleton_t frame;       /* it */
    bool have_goal;                /* a task START waits for the next tick */
    bool have_stop;                /* a task STOP waits for the next tick */
    fw_vec3_t goal_W;
    int64_t last_utime;            /* utime of the last accepted status [us] (-1: none) */
    bool status_latched;           /* the first status fixed the robot clock offset and mode */
    int64_t status_clock_offset;   /* its robot_utime - utime [us] */
    int8_t status_control_mode;    /* its control_mode */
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

/* Defaults: skeleton source 1 (hostsim), task source 2, cell 1, no key, window 30. */
void fwh_cfg_default(fwh_cfg_t *cfg);
/* Load nothing: take a validated scenario and the input checks. Returns 0, or -1 with a reason. */
int fwh_init(fwh_t *h, const fw_scenario_t *sc, const fwh_cfg_t *cfg, const char **why);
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
