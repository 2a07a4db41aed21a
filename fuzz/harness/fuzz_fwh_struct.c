/*
 * fuzz_fwh_struct.c - fw_host's handlers on valid encodings with mutated fields: the input is a
 * script of messages (PANDA_STATUS, HUMAN_SKELETON, TASK_COMMAND, a missed status), each built
 * from fields the input chooses (near-nominal values, NaN, Inf, huge, raw bits; sequence and
 * time steps around the stream's), encoded with the LCM types, most signed with the test key
 * (some with another key, unsigned, or with a bit flipped after signing), so the guard's later
 * checks (decode, address, source, late / future, sequence window and resync) and the tick
 * behind them are reached.
 *
 * Invariants (the guard's contract, fwh_core.h), checked by a model of the harness's own:
 *   - a protected message not correctly signed with the cell's key is never accepted;
 *   - an accepted one is addressed to the cell (cell_id) and from the expected source;
 *   - an accepted skeleton was captured at most LAT_THR before and at most the future
 *     tolerance after the last accepted status;
 *   - an accepted sequence number is either within the window ahead of the last accepted one,
 *     or the end of FWH_RESYNC_FRAMES consecutive numbers that all passed checks 1-6;
 *   - an accepted status has 7 joints and a utime above the last accepted; it runs one tick
 *     whose command is finite; every message gets one verdict, counted once.
 */
#include <stdlib.h>

#include "drake_lcmt_panda_status.h"
#include "fuzz_bytes.h"
#include "fuzz_fwh_common.h"
#include "fw_fault.h"
#include "hrc_crc.h"
#include "hrc_lcmt_human_skeleton.h"
#include "hrc_lcmt_task_command.h"
#include "panda_model.h"

#define MAX_MSG 2048
#define CAND_KEEP 8u

/* The harness's view of one protected stream. */
typedef struct {
    int64_t seq;               /* the next sequence number the sender would use */
    int have_last;             /* a message of the stream was accepted */
    int64_t last;              /* the last accepted seq */
    int64_t cand[CAND_KEEP];   /* seqs that passed checks 1-6 but were refused by check 7 */
    unsigned n_cand;
} stream_t;

static void stream_reset(stream_t *s)
{
    memset(s, 0, sizeof *s);
    s->seq = 1;
}

static int was_cand(const stream_t *s, int64_t seq)
{
    for (unsigned i = 0; i < s->n_cand && i < CAND_KEEP; i++) {
        if (s->cand[i] == seq) {
            return 1;
        }
    }
    return 0;
}

/* Check 7's contract on a message that passed checks 1-6 with verdict r. */
static void check_seq(stream_t *s, uint32_t window, int64_t seq, fwh_reason_t r)
{
    if (r == FWH_REASON_ACCEPTED) {
        const int in_window = !s->have_last || (seq > s->last && (uint64_t)seq - (uint64_t)s->last <= window);
        FUZZ_REQUIRE(in_window || (seq > INT64_MIN + 2 && was_cand(s, seq - 1) && was_cand(s, seq - 2)),
                     "seq %lld accepted after %lld (window %u) without a resync run", (long long)seq,
                     (long long)s->last, (unsigned)window);
        s->have_last = 1;
        s->last = seq;
        s->n_cand = 0u;
    } else if (r == FWH_REASON_REPEATED || r == FWH_REASON_REORDERED || r == FWH_REASON_SEQ_JUMP) {
        s->cand[s->n_cand % CAND_KEEP] = seq;
        s->n_cand++;
    }
}

/* Sign (most), or not, with the test key or another; maybe flip one bit after. Returns 1 when
 * the bytes carry a correct tag and CRC under the test key. */
static int protect(fuzz_bytes_t *b, uint8_t *buf, int n, const uint8_t key[HRC_AUTH_KEY_SIZE])
{
    const uint8_t how = fb_u8(b);
    uint8_t other[HRC_AUTH_KEY_SIZE];
    memcpy(other, key, sizeof other);
    other[how % HRC_AUTH_KEY_SIZE] ^= 0x5au;
    switch (how % 8u) {
    case 0: (void)hrc_crc_stamp(buf, (size_t)n); break;     /* unsigned, CRC fine */
    case 1: (void)hrc_auth_sign(buf, (size_t)n, other); break; /* another cell's key */
    default: (void)hrc_auth_sign(buf, (size_t)n, key); break;
    }
    if ((how & 0x80u) && n > 0) {
        const uint16_t bit = fb_u16(b);
        buf[(bit / 8u) % (unsigned)n] ^= (uint8_t)(1u << (bit % 8u));
    }
    return hrc_crc_check(buf, (size_t)n) == HRC_CRC_OK && hrc_auth_check(buf, (size_t)n, key) == HRC_AUTH_OK;
}

static int64_t pick_i64(fuzz_bytes_t *b, int64_t nominal, int64_t step)
{
    const uint8_t sel = fb_u8(b);
    switch (sel % 8u) {
    case 0: return fb_i64(b);                                      /* anything */
    case 1: return nominal + (int64_t)(int16_t)fb_u16(b) * step * 100; /* far */
    default: return nominal + (int64_t)(int8_t)fb_u8(b) * step / 16;   /* near */
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static fwh_t h;
    static fwh_out_t out;
    static uint8_t key[HRC_AUTH_KEY_SIZE];
    static uint8_t buf[MAX_MSG];
    memcpy(&h, fuzz_fwh_template(), sizeof h);
    fw_fault_clear(); /* the fault log is global: each input starts with an empty one */
    fuzz_test_key(key);
    fuzz_bytes_t b = {data, size};
    fuzz_hal_set(fb_u32(&b), 1000u);
    stream_t skel, task;
    stream_reset(&skel);
    stream_reset(&task);
    int64_t utime = 1000000;      /* the robot's next status time [us] */
    int64_t status_last = -1;     /* last accepted status utime [us] */
    const int64_t robot_offset = 5000000;
    const int64_t lat_thr = h.sc.ctrl.safety.human.lat_thr_us;
    const int64_t fut_tol = h.sc.ctrl.safety.human.future_tol_us;
    for (unsigned n = 0; n < 48u && b.n > 0u; n++) {
        const uint8_t op = fb_u8(&b);
        if (op % 4u == 0u) { /* PANDA_STATUS */
            double q[7], zero[7] = {0}, dq[7];
            for (unsigned i = 0; i < 7; i++) {
                q[i] = fb_real(&b, (double)PANDA_Q_READY[i], 0.05);
                dq[i] = fb_real(&b, 0.0, 0.5);
            }
            drake_lcmt_panda_status s;
            memset(&s, 0, sizeof s);
            s.utime = pick_i64(&b, utime, 1000);
            s.num_joints = (op & 0x40u) ? (int32_t)(int8_t)fb_u8(&b) : 7;
            if (s.num_joints < 0 || s.num_joints > 7) {
                s.num_joints = 0;
            }
            s.joint_position = q;
            s.joint_position_desired = q;
            s.joint_velocity = dq;
            s.joint_velocity_desired = zero;
            s.joint_acceleration_desired = zero;
            s.joint_torque = zero;
            s.joint_torque_desired = zero;
            s.joint_torque_external = zero;
            s.robot_utime = (op & 0x20u) ? fb_i64(&b) : s.utime + robot_offset;
            s.control_mode = (op & 0x10u) ? (int8_t)fb_u8(&b) : 1;
            const int len = drake_lcmt_panda_status_encode(buf, 0, MAX_MSG, &s);
            FUZZ_REQUIRE(len > 0, "status encode %d", len);
            const uint32_t before = fuzz_total(&h, FWH_INPUT_STATUS);
            const fwh_reason_t r = fwh_on_status(&h, buf, (size_t)len, &out);
            fuzz_check_verdict(&h, FWH_INPUT_STATUS, r, before);
            if (r == FWH_REASON_ACCEPTED) {
                FUZZ_REQUIRE(s.num_joints == 7 && s.utime > status_last, "status %lld accepted after %lld",
                             (long long)s.utime, (long long)status_last);
                fuzz_check_tick_out(&out);
                status_last = s.utime;
            }
            utime += 1000;
        } else if (op % 4u == 1u) { /* HUMAN_SKELETON */
            hrc_lcmt_human_skeleton m;
            memset(&m, 0, sizeof m);
            m.seq = pick_i64(&b, skel.seq, 16);
            m.utime = utime;
            m.source_id = (op & 0x40u) ? (int32_t)fb_u8(&b) : h.cfg.skeleton_source;
            m.cell_id = (op & 0x20u) ? (int32_t)fb_u8(&b) : h.cfg.cell_id;
            m.sensor_utime = pick_i64(&b, (status_last >= 0 ? status_last : utime) - 20000, 16000);
            for (unsigned j = 0; j < 11u; j++) {
                for (unsigned a = 0; a < 3u; a++) {
                    m.p_W[j][a] = fb_real(&b, (a == 2u) ? 1.2 : -0.8, 0.5);
                }
                m.joint_valid[j] = (int8_t)((fb_u8(&b) % 8u) != 0u);
            }
            m.valid = (int8_t)((fb_u8(&b) % 8u) != 0u);
            const int len = hrc_lcmt_human_skeleton_encode(buf, 0, MAX_MSG, &m);
            FUZZ_REQUIRE(len > 0, "skeleton encode %d", len);
            const int genuine = protect(&b, buf, len, key);
            const uint32_t before = fuzz_total(&h, FWH_INPUT_SKELETON);
            const fwh_reason_t r = fwh_on_skeleton(&h, buf, (size_t)len);
            fuzz_check_verdict(&h, FWH_INPUT_SKELETON, r, before);
            if (r == FWH_REASON_ACCEPTED) {
                FUZZ_REQUIRE(genuine, "a skeleton without a correct tag was accepted");
                FUZZ_REQUIRE(m.cell_id == h.cfg.cell_id && m.source_id == h.cfg.skeleton_source, "cell %d source %d",
                             (int)m.cell_id, (int)m.source_id);
                if (status_last >= 0) {
                    FUZZ_REQUIRE(m.sensor_utime >= status_last - lat_thr, "late frame accepted (%lld vs %lld)",
                                 (long long)m.sensor_utime, (long long)status_last);
                    FUZZ_REQUIRE(m.sensor_utime <= status_last + fut_tol, "future frame accepted (%lld vs %lld)",
                                 (long long)m.sensor_utime, (long long)status_last);
                }
            }
            if (genuine) {
                check_seq(&skel, h.cfg.seq_window, m.seq, r);
            }
            skel.seq = (m.seq < INT64_MAX) ? m.seq + 1 : m.seq;
        } else if (op % 4u == 2u) { /* TASK_COMMAND */
            hrc_lcmt_task_command m;
            memset(&m, 0, sizeof m);
            m.seq = pick_i64(&b, task.seq, 16);
            m.utime = utime;
            m.source_id = (op & 0x40u) ? (int32_t)fb_u8(&b) : h.cfg.task_source;
            m.cell_id = (op & 0x20u) ? (int32_t)fb_u8(&b) : h.cfg.cell_id;
            const uint8_t c = fb_u8(&b);
            m.command = (c & 0x80u) ? (int8_t)c : (int8_t)(c % 3u);
            m.time_law = 2;
            m.p_W_goal[0] = fb_real(&b, 0.45, 0.2);
            m.p_W_goal[1] = fb_real(&b, -0.3, 0.2);
            m.p_W_goal[2] = fb_real(&b, 1.2, 0.2);
            m.quat_W_goal[0] = 1.0;
            m.v_max = fb_real(&b, 0.3, 0.2);
            m.a_max = fb_real(&b, 1.0, 0.5);
            const int len = hrc_lcmt_task_command_encode(buf, 0, MAX_MSG, &m);
            FUZZ_REQUIRE(len > 0, "task encode %d", len);
            const int genuine = protect(&b, buf, len, key);
            const uint32_t before = fuzz_total(&h, FWH_INPUT_TASK);
            const fwh_reason_t r = fwh_on_task(&h, buf, (size_t)len);
            fuzz_check_verdict(&h, FWH_INPUT_TASK, r, before);
            if (r == FWH_REASON_ACCEPTED) {
                FUZZ_REQUIRE(genuine, "a task command without a correct tag was accepted");
                FUZZ_REQUIRE(m.cell_id == h.cfg.cell_id && m.source_id == h.cfg.task_source, "cell %d source %d",
                             (int)m.cell_id, (int)m.source_id);
                FUZZ_REQUIRE(m.command >= 0 && m.command <= 2, "command %d accepted", (int)m.command);
            }
            if (genuine && (m.command >= 0 && m.command <= 2)) { /* NONE, START, STOP */
                check_seq(&task, h.cfg.seq_window, m.seq, r);
            }
            task.seq = (m.seq < INT64_MAX) ? m.seq + 1 : m.seq;
        } else { /* a missed status: the port ticks on its own clock */
            fwh_tick_without_status(&h, utime, &out);
            fuzz_check_tick_out(&out);
            utime += 1000;
        }
    }
    return 0;
}
