/* tests/sim/test_hostsim_lockstep.c - hostsim driven over LCM by a test commander, as the
 * firmware would drive it. Lockstep: the commander answers every PANDA_STATUS with a
 * PANDA_COMMAND of the same utime (joints 1 and 7 moving slowly, the others held, one
 * non-finite command that must be rejected); the robot follows each command by the next
 * step, HUMAN_SKELETON frames arrive at 30 Hz with valid CRCs and the trace's invalid frames
 * marked invalid, SIM_TRUTH arrives every step, and two runs give byte-identical streams.
 * Free-run: when the commands stop the robot holds position after 0.1 s. */
#define _POSIX_C_SOURCE 200809L /* first: before any system header */
#include <lcm/lcm.h>

#include "drake_lcmt_panda_command.h"
#include "drake_lcmt_panda_status.h"
#include "hostsim_proc.h"
#include "hrc_channels.h"
#include "hrc_crc.h"
#include "hrc_lcmt_human_skeleton.h"
#include "hrc_lcmt_sim_truth.h"

#define MAX_STEPS 1200
static const double Q0[7] = {0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.78539816339744831};

typedef struct {
    uint8_t *data;
    size_t len, cap;
} bytes_t;

static void bytes_add(bytes_t *b, const void *p, size_t n)
{
    if (b->len + n > b->cap) {
        b->cap = 2u * (b->len + n);
        b->data = realloc(b->data, b->cap);
    }
    memcpy(b->data + b->len, p, n);
    b->len += n;
}

typedef struct {
    int64_t utime;
    double q[7], q_des[7], dq[7];
} status_rec_t;

typedef struct {
    lcm_t *lcm;
    int free_run;
    int64_t answer_until; /* [us] answer statuses with utime < this */
    int n_status, duplicates;
    status_rec_t st[MAX_STEPS];
    double cmd[MAX_STEPS][7]; /* the command sent for status k */
    int n_truth, truth_expired[MAX_STEPS], truth_rejected;
    int8_t expired_by_step[MAX_STEPS]; /* command_expired of every SIM_TRUTH received, by step; -1: not received */
    double truth_min[MAX_STEPS];
    int8_t truth_present;
    int n_skel, skel_crc_bad, skel_valid[64], skel_re_valid[64];
    int64_t skel_seq[64];
    int64_t last_cmd_utime;
    bytes_t status_bytes, truth_bytes, skel_bytes;
} commander_t;

/* Progress of the lockstep motion [s]: the speed ramps up over the first 0.1 s, as a
 * controller's acceleration limit would make it (a step to full speed exceeds what the
 * joint torques can do in one tick). */
static double ramp(double t) { return (t < 0.1) ? t * t / 0.2 : t - 0.05; }

/* Lockstep policy: joint 1 toward -0.3 rad/s, joint 7 toward +0.5 rad/s from q0, the rest
 * held; free-run: a far target for joint 1 (q0 + 1 rad). Step 100 of the lockstep run
 * sends a NaN. */
static void policy(const commander_t *c, int k, int64_t utime, double q[7])
{
    const double t = (double)utime * 1e-6;
    memcpy(q, Q0, sizeof Q0);
    if (c->free_run) {
        q[0] = Q0[0] + 1.0;
        return;
    }
    q[0] = Q0[0] - 0.3 * ramp(t);
    q[6] = Q0[6] + 0.5 * ramp(t);
    if (k == 100) {
        q[3] = NAN;
    }
}

static void on_status(const lcm_recv_buf_t *rb, const char *ch, void *user)
{
    (void)ch;
    commander_t *c = user;
    drake_lcmt_panda_status m;
    if (drake_lcmt_panda_status_decode(rb->data, 0, rb->data_size, &m) < 0) {
        return;
    }
    if (c->n_status > 0 && m.utime <= c->st[c->n_status - 1].utime) {
        c->duplicates++; /* status 0 re-sent before our first answer arrived */
        drake_lcmt_panda_status_decode_cleanup(&m);
        return;
    }
    if (c->n_status < MAX_STEPS && m.num_joints == 7) {
        const int k = c->n_status++;
        status_rec_t *r = &c->st[k];
        r->utime = m.utime;
        memcpy(r->q, m.joint_position, sizeof r->q);
        memcpy(r->q_des, m.joint_position_desired, sizeof r->q_des);
        memcpy(r->dq, m.joint_velocity, sizeof r->dq);
        bytes_add(&c->status_bytes, rb->data, rb->data_size);
        if (m.utime < c->answer_until) {
            policy(c, k, m.utime, c->cmd[k]);
            drake_lcmt_panda_command cmd;
            memset(&cmd, 0, sizeof cmd);
            cmd.utime = m.utime;
            cmd.num_joint_position = 7;
            cmd.joint_position = c->cmd[k];
            cmd.control_mode_expected = DRAKE_LCMT_PANDA_STATUS_CONTROL_MODE_POSITION;
            drake_lcmt_panda_command_publish(c->lcm, HRC_CHANNEL_PANDA_COMMAND, &cmd);
            c->last_cmd_utime = m.utime;
        }
    }
    drake_lcmt_panda_status_decode_cleanup(&m);
}

static void on_truth(const lcm_recv_buf_t *rb, const char *ch, void *user)
{
    (void)ch;
    commander_t *c = user;
    hrc_lcmt_sim_truth m;
    if (hrc_lcmt_sim_truth_decode(rb->data, 0, rb->data_size, &m) < 0) {
        return;
    }
    if (m.step >= 0 && m.step < MAX_STEPS) {
        c->expired_by_step[m.step] = m.command_expired;
    }
    if (c->n_truth < MAX_STEPS && m.step == c->n_truth) {
        c->truth_expired[c->n_truth] = m.command_expired;
        c->truth_min[c->n_truth] = m.min_distance;
        c->truth_rejected = m.commands_rejected;
        c->truth_present = m.human_present;
        c->n_truth++;
        bytes_add(&c->truth_bytes, rb->data, rb->data_size);
    }
    hrc_lcmt_sim_truth_decode_cleanup(&m);
}

static void on_skeleton(const lcm_recv_buf_t *rb, const char *ch, void *user)
{
    (void)ch;
    commander_t *c = user;
    if (hrc_crc_check(rb->data, rb->data_size) != HRC_CRC_OK) {
        c->skel_crc_bad++;
        return;
    }
    hrc_lcmt_human_skeleton m;
    if (hrc_lcmt_human_skeleton_decode(rb->data, 0, rb->data_size, &m) < 0 || c->n_skel >= 64) {
        return;
    }
    c->skel_seq[c->n_skel] = m.seq;
    c->skel_valid[c->n_skel] = m.valid;
    c->skel_re_valid[c->n_skel] = m.joint_valid[HRC_LCMT_HUMAN_SKELETON_JOINT_RE];
    c->n_skel++;
    bytes_add(&c->skel_bytes, rb->data, rb->data_size);
    hrc_lcmt_human_skeleton_decode_cleanup(&m);
}

/* Start hostsim with `args` on `url`, serve it until it exits; returns its exit status. */
static int serve(commander_t *c, const char *url, const char *const *args, const char **out)
{
    c->lcm = lcm_create(url);
    assert_non_null(c->lcm);
    lcm_subscribe(c->lcm, HRC_CHANNEL_PANDA_STATUS, on_status, c);
    lcm_subscribe(c->lcm, HRC_CHANNEL_SIM_TRUTH, on_truth, c);
    lcm_subscribe(c->lcm, HRC_CHANNEL_HUMAN_SKELETON, on_skeleton, c);
    hostsim_proc_t p;
    hostsim_spawn(&p, args);
    const double t0 = hostsim_now();
    int rc = -1;
    double quiet_since = -1.0;
    for (;;) {
        const int h = lcm_handle_timeout(c->lcm, 20);
        if (rc < 0) {
            rc = hostsim_poll(&p);
        }
        if (rc >= 0) { /* drain what is still queued, then stop */
            if (h > 0) {
                quiet_since = -1.0;
            } else if (quiet_since < 0.0) {
                quiet_since = hostsim_now();
            } else if (hostsim_now() - quiet_since > 0.2) {
                break;
            }
        }
        if (hostsim_now() - t0 > 30.0) {
            kill(p.pid, SIGKILL);
            waitpid(p.pid, NULL, 0);
            fail_msg("hostsim run did not finish within 30 s");
        }
    }
    *out = hostsim_output(&p);
    lcm_destroy(c->lcm);
    c->lcm = NULL;
    return rc;
}

static commander_t *commander_new(int free_run, int64_t answer_until)
{
    commander_t *c = calloc(1, sizeof *c);
    c->free_run = free_run;
    memset(c->expired_by_step, -1, sizeof c->expired_by_step);
    c->answer_until = answer_until;
    return c;
}

static void commander_free(commander_t *c)
{
    free(c->status_bytes.data);
    free(c->truth_bytes.data);
    free(c->skel_bytes.data);
    free(c);
}

static void lockstep_run(commander_t *c, int port_slot)
{
    const char *url = hostsim_lcm_url(port_slot);
    const char *args[] = {"--lockstep", "--duration", "0.5", "--trace", hostsim_data("traces/sim/reach_with_dropouts.csv"),
                          "--lcm-url", url, "--timeout", "5", NULL};
    const char *out = NULL;
    const int rc = serve(c, url, args, &out);
    if (rc != 0 || strstr(out, "duration reached") == NULL) {
        fail_msg("hostsim exit %d:\n%s", rc, out);
    }
    const char *rtf = strstr(out, "real-time factor");
    print_message("lockstep run: %d statuses (%d re-sent), %d truths, %d skeletons; hostsim says: %.40s\n", c->n_status, c->duplicates,
                  c->n_truth, c->n_skel, rtf != NULL ? rtf : "?");
}

static void test_lockstep_follows_the_commands_and_streams_skeleton_and_truth(void **state)
{
    (void)state;
    commander_t *c = commander_new(0, INT64_MAX);
    lockstep_run(c, 0);
    assert_int_equal(c->n_status, 501); /* states 0..500 */
    assert_int_equal(c->n_truth, 501);
    double worst = 0.0;
    for (int k = 0; k < c->n_status; k++) {
        assert_int_equal(c->st[k].utime, (int64_t)k * 1000);
        if (k == 0) {
            continue;
        }
        /* The command for k-1 is the desired of k and is reached by k (deadbeat servo);
         * step 100's NaN was rejected, so step 101 still shows the command of step 99. */
        const int from = (k - 1 == 100) ? 99 : k - 1;
        for (int j = 0; j < 7; j++) {
            assert_true(c->st[k].q_des[j] == c->cmd[from][j]);
            const double e = fabs(c->st[k].q[j] - c->cmd[from][j]);
            if (k >= 101 && k <= 106) {
                /* The rejected command makes the robot stop for one step and the next one
                 * is two steps ahead: speed jumps that the torque-limited joints (and
                 * their dynamic coupling) settle within a few steps. */
                assert_le(e, 1e-3);
            } else if (e > worst) {
                worst = e;
                if (e > 1e-6) {
                    print_error("step %d joint %d: |q - q_cmd| = %.3g\n", k, j + 1, e);
                }
            }
        }
    }
    print_message("lockstep tracking: worst |q(k+1) - q_cmd(k)| = %.3g rad\n", worst);
    assert_le(worst, 1e-6);
    assert_close(c->st[500].q[0], Q0[0] - 0.3 * ramp(0.499), 1e-6);
    assert_close(c->st[500].q[6], Q0[6] + 0.5 * ramp(0.499), 1e-6);
    assert_int_equal(c->truth_rejected, 1);
    assert_int_equal(c->truth_present, 1);
    for (int k = 0; k < c->n_truth; k++) {
        assert_int_equal(c->truth_expired[k], k == 0 ? 1 : 0); /* state 0: no command yet (holding) */
        assert_true(c->truth_min[k] > 0.05 && c->truth_min[k] < 2.0);
    }
    /* Skeleton: 30 Hz over [0, 0.5] s -> seq 0..15, CRC good; the trace's invalid rows at
     * t = 10/30 (valid = 0) and 15/30 (RE_x empty) give invalid frames. */
    assert_int_equal(c->skel_crc_bad, 0);
    assert_int_equal(c->n_skel, 16);
    for (int i = 0; i < c->n_skel; i++) {
        assert_int_equal(c->skel_seq[i], i);
        assert_int_equal(c->skel_valid[i], (i == 10 || i == 15) ? 0 : 1);
        assert_int_equal(c->skel_re_valid[i], (i == 15) ? 0 : 1);
    }
    commander_free(c);
}

static void test_two_lockstep_runs_give_identical_streams(void **state)
{
    (void)state;
    commander_t *a = commander_new(0, INT64_MAX), *b = commander_new(0, INT64_MAX);
    lockstep_run(a, 1);
    lockstep_run(b, 2);
    assert_int_equal(a->n_status, 501);
    assert_int_equal(a->status_bytes.len, b->status_bytes.len);
    assert_memory_equal(a->status_bytes.data, b->status_bytes.data, a->status_bytes.len);
    assert_int_equal(a->truth_bytes.len, b->truth_bytes.len);
    assert_memory_equal(a->truth_bytes.data, b->truth_bytes.data, a->truth_bytes.len);
    assert_int_equal(a->skel_bytes.len, b->skel_bytes.len);
    assert_memory_equal(a->skel_bytes.data, b->skel_bytes.data, a->skel_bytes.len);
    commander_free(a);
    commander_free(b);
}

static void test_free_run_holds_position_once_commands_stop(void **state)
{
    (void)state;
    commander_t *c = commander_new(1, 200000); /* answer the first 0.2 s only */
    const char *url = hostsim_lcm_url(3);
    const char *args[] = {"--free-run", "--duration", "0.8", "--lcm-url", url, NULL};
    const char *out = NULL;
    const int rc = serve(c, url, args, &out);
    if (rc != 0) {
        fail_msg("hostsim exit %d:\n%s", rc, out);
    }
    print_message("free-run: %d statuses, last command for utime %lld\n", c->n_status, (long long)c->last_cmd_utime);
    /* UDP on loopback: a loaded machine can drop some datagrams to this receiver; the checks
     * below need the end of the run and a good share of it, not every message */
    assert_true(c->n_status >= 400);
    const status_rec_t *last = &c->st[c->n_status - 1];
    assert_int_equal(last->utime, 800000);
    /* It moved toward the far target, then stopped well short of it and stays put. */
    assert_true(last->q[0] > Q0[0] + 0.1 && last->q[0] < Q0[0] + 0.9);
    for (int k = 0; k < c->n_status; k++) {
        const status_rec_t *r = &c->st[k];
        if (r->utime >= 600000) {
            assert_close(r->q[0], last->q[0], 1e-5);
            assert_close(r->dq[0], 0.0, 1e-3);
            assert_close(r->q_des[0], last->q[0], 1e-5); /* holding: desired = held position */
        }
    }
    /* SIM_TRUTH flags the expiry 0.1 s after the last command (+ a step of latency), judged on
     * every SIM_TRUTH that arrived, by its own step; most of each window must have arrived */
    int seen_live = 0, seen_expired = 0;
    for (int k = 0; k <= 800; k++) {
        const int64_t u = (int64_t)k * 1000;
        if (c->expired_by_step[k] < 0) {
            continue;
        }
        if (u >= 20000 && u <= c->last_cmd_utime + 100000) { /* (the first answer takes a step or two) */
            assert_int_equal(c->expired_by_step[k], 0);
            seen_live++;
        } else if (u > c->last_cmd_utime + 110000) {
            assert_int_equal(c->expired_by_step[k], 1);
            seen_expired++;
        }
    }
    assert_true(seen_live > 100 && seen_expired > 200);
    commander_free(c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_lockstep_follows_the_commands_and_streams_skeleton_and_truth),
        cmocka_unit_test(test_two_lockstep_runs_give_identical_streams),
        cmocka_unit_test(test_free_run_holds_position_once_commands_stop),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
