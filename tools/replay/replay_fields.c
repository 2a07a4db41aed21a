/* replay_fields.c - field tables and the first-difference search (see replay_fields.h). */
#include "replay_fields.h"

#include <inttypes.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#define CF(name, kind, n) {#name, kind, offsetof(drake_lcmt_panda_command, name), n, 0, 0}
#define CP(name, cnt) {#name, RF_F64_PTR, offsetof(drake_lcmt_panda_command, name), 0, offsetof(drake_lcmt_panda_command, cnt), 0}

static const rf_field_t command_fields[] = {
    CF(utime, RF_I64, 1),
    CF(num_joint_position, RF_I32, 1),
    CP(joint_position, num_joint_position),
    CF(num_joint_velocity, RF_I32, 1),
    CP(joint_velocity, num_joint_velocity),
    CF(num_joint_torque, RF_I32, 1),
    CP(joint_torque, num_joint_torque),
    CF(control_mode_expected, RF_I8, 1),
};

#define TF(name, kind, n) {#name, kind, offsetof(hrc_lcmt_fw_telemetry, name), n, 0, 0}
#define TT(name) {#name, RF_I64, offsetof(hrc_lcmt_fw_telemetry, name), 1, 0, 1}

/* Wire order of lcmtypes/hrc_lcmt_fw_telemetry.lcm. */
static const rf_field_t telemetry_fields[] = {
    TF(utime, RF_I64, 1), TF(tick, RF_I64, 1), TF(t, RF_F64, 1), TF(period, RF_F64, 1),
    TF(scenario, RF_I8, 1), TF(mode, RF_I8, 1), TF(mode_prev, RF_I8, 1), TF(cause, RF_I32, 1),
    TF(task_enabled, RF_I8, 1), TF(completed, RF_I8, 1), TF(speed_scale, RF_F64, 1), TF(posture_gain, RF_F64, 1),
    TF(human_ok, RF_I8, 1), TF(skeleton_seq, RF_I64, 1), TF(skeleton_age, RF_F64, 1),
    TF(d_raw, RF_F64, 1), TF(d_min, RF_F64, 1), TF(d_min_um, RF_I32, 1), TF(s_p, RF_F64, 1),
    TF(r_stop_eff, RF_F64, 1), TF(p_W_witness_robot, RF_F64, 3), TF(p_W_witness_human, RF_F64, 3),
    TF(witness_robot_link, RF_I8, 1), TF(witness_human_capsule, RF_I8, 1), TF(v_r, RF_F64, 1),
    TF(ssm_k, RF_F64, 1), TF(v_allow, RF_F64, 1), TF(v_ssm_nom, RF_F64, 1), TF(r_caution_eff, RF_F64, 1),
    TF(ssm_bind, RF_I8, 1),
    TF(s, RF_F64, 1), TF(sdot, RF_F64, 1), TF(p_W_tcp, RF_F64, 3), TF(quat_W_tcp, RF_F64, 4),
    TF(p_W_ref, RF_F64, 3), TF(e_pos, RF_F64, 1), TF(e_rot, RF_F64, 1), TF(twist_B_cmd, RF_F64, 6),
    TF(q, RF_F64, 7), TF(dq, RF_F64, 7), TF(dq_cmd, RF_F64, 7), TF(q_cmd, RF_F64, 7),
    TF(sigma, RF_F64, 6), TF(sigma_min, RF_F64, 1), TF(kappa, RF_F64, 1),
    TF(manipulability, RF_F64, 1), TF(joint_margin, RF_F64, 1), TF(damping_lambda, RF_F64, 1),
    TF(gamma, RF_F64, 1), TF(leak_pre, RF_F64, 1), TF(leak_post, RF_F64, 1), TF(rank, RF_I8, 1),
    TF(saturation_flags, RF_I32, 1), TF(monitor_flags, RF_I32, 1), TT(compute_cycles),
    TT(budget_cycles), TF(overrun_count, RF_I32, 1), TF(overrun_consecutive, RF_I8, 1),
    TF(status, RF_I32, 1),
};

const rf_table_t RF_COMMAND = {command_fields, sizeof command_fields / sizeof command_fields[0]};
const rf_table_t RF_TELEMETRY = {telemetry_fields, sizeof telemetry_fields / sizeof telemetry_fields[0]};

static size_t elem_size(rf_kind_t k)
{
    switch (k) {
    case RF_I8:
        return 1u;
    case RF_I32:
        return 4u;
    default:
        return 8u;
    }
}

long rf_fixed_wire_size(const rf_table_t *t)
{
    long n = 0;
    for (size_t i = 0; i < t->n; i++) {
        if (t->fields[i].kind == RF_F64_PTR) {
            return -1;
        }
        n += (long)(elem_size(t->fields[i].kind) * (size_t)t->fields[i].count);
    }
    return n;
}

static void fmt_value(rf_kind_t k, const void *p, char *out, size_t len)
{
    if (k == RF_I8) {
        snprintf(out, len, "%d", (int)*(const int8_t *)p);
    } else if (k == RF_I32) {
        snprintf(out, len, "%" PRId32, *(const int32_t *)p);
    } else if (k == RF_I64) {
        snprintf(out, len, "%" PRId64, *(const int64_t *)p);
    } else {
        double v;
        uint64_t bits;
        memcpy(&v, p, sizeof v);
        memcpy(&bits, p, sizeof bits);
        snprintf(out, len, "%.17g (0x%016" PRIx64 ")", v, bits);
    }
}

int rf_first_diff(const rf_table_t *t, const void *a, const void *b, int ignore_timing, char *what, size_t what_len)
{
    const unsigned char *pa = a, *pb = b;
    for (size_t i = 0; i < t->n; i++) {
        const rf_field_t *f = &t->fields[i];
        if (ignore_timing && f->timing) {
            continue;
        }
        const unsigned char *ea = pa + f->off, *eb = pb + f->off;
        int n = f->count;
        rf_kind_t k = f->kind;
        if (k == RF_F64_PTR) {
            int32_t na, nb;
            memcpy(&na, pa + f->count_off, sizeof na);
            memcpy(&nb, pb + f->count_off, sizeof nb);
            if (na != nb) {
                continue; /* the count field before it already differed */
            }
            memcpy(&ea, ea, sizeof ea);
            memcpy(&eb, eb, sizeof eb);
            n = na;
            k = RF_F64;
        }
        const size_t es = elem_size(k);
        for (int j = 0; j < n; j++) {
            if (memcmp(ea + (size_t)j * es, eb + (size_t)j * es, es) != 0) {
                char va[64], vb[64];
                fmt_value(k, ea + (size_t)j * es, va, sizeof va);
                fmt_value(k, eb + (size_t)j * es, vb, sizeof vb);
                if (n > 1 || f->kind == RF_F64_PTR) {
                    snprintf(what, what_len, "%s[%d]: recorded %s, replayed %s", f->name, j, va, vb);
                } else {
                    snprintf(what, what_len, "%s: recorded %s, replayed %s", f->name, va, vb);
                }
                return 1;
            }
        }
    }
    return 0;
}
