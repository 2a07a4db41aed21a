/* campaign_episode.c - the seeded episode generator (see campaign_episode.h). */
#include "campaign_episode.h"

#include <math.h>

#include "campaign_person.h"
#include "kin.h"
#include "panda_model.h"

uint64_t campaign_rng_next(campaign_rng_t *r)
{
    uint64_t z = (r->s += UINT64_C(0x9E3779B97F4A7C15));
    z = (z ^ (z >> 30)) * UINT64_C(0xBF58476D1CE4E5B9);
    z = (z ^ (z >> 27)) * UINT64_C(0x94D049BB133111EB);
    return z ^ (z >> 31);
}

double campaign_rng_uniform(campaign_rng_t *r, double lo, double hi)
{
    const double u = (double)(campaign_rng_next(r) >> 11) * (1.0 / 9007199254740992.0); /* 53 bits */
    return lo + (hi - lo) * u;
}

uint32_t campaign_rng_below(campaign_rng_t *r, uint32_t n)
{
    return (uint32_t)(campaign_rng_next(r) % (uint64_t)n);
}

const char *approach_kind_name(approach_kind_t k)
{
    static const char *const names[APPROACH_KIND_COUNT] = {"reach_tcp", "reach_elbow", "reach_base",
                                                           "walk_by", "lean_hold", "withdraw"};
    return ((unsigned)k < (unsigned)APPROACH_KIND_COUNT) ? names[k] : "?";
}

const char *fault_kind_name(fault_kind_t f)
{
    static const char *const names[FAULT_KIND_COUNT] = {"none", "overrun_single", "overrun_double", "stale_stream",
                                                        "nan_robot", "loss_1", "loss_20", "loss_100"};
    return ((unsigned)f < (unsigned)FAULT_KIND_COUNT) ? names[f] : "?";
}

/* Robot points the person reaches toward, at the ready pose [m, W] (base at z = 0.75 m). */
static void ready_points(double tcp_W[3], double elbow_W[3], double base_W[3])
{
    kin_frames_t f;
    const kin_cfg_t kc = kin_cfg_default();
    (void)kin_fk(&kc, PANDA_Q_READY, &f);
    for (int k = 0; k < 3; k++) {
        tcp_W[k] = (double)f.T_B_T.p.v[k];
        elbow_W[k] = (double)f.T_B_L[3].p.v[k];
        base_W[k] = (double)f.T_B_L[0].p.v[k];
    }
    tcp_W[2] += 0.75;
    elbow_W[2] += 0.75;
    base_W[2] += 0.75;
}

static double dist3(const double a[3], const double b[3])
{
    const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
    return sqrt(dx * dx + dy * dy + dz * dz);
}

/* Peak speed [m/s] of any true joint during approach a alone, sampled every 2 ms. (The
 * elbow of a two-link arm near full reach moves faster than the wrist it follows.) */
static double approach_peak_speed(const episode_t *ep, const approach_t *a)
{
    episode_t one = *ep;
    one.n_approaches = 1u;
    one.ap[0] = *a;
    const double dt = 2e-3;
    const double t_end = a->t0_s + 2.0 * a->d_move_s + a->d_hold_s + dt;
    double prev[PERSON_NUM_JOINTS][3], cur[PERSON_NUM_JOINTS][3];
    person_pose_W(&one, a->t0_s - dt, prev);
    double peak = 0.0;
    for (double t = a->t0_s; t <= t_end; t += dt) {
        person_pose_W(&one, t, cur);
        for (uint32_t j = 0u; j < PERSON_NUM_JOINTS; j++) {
            const double v = dist3(cur[j], prev[j]) / dt;
            peak = (v > peak) ? v : peak;
            for (int k = 0; k < 3; k++) {
                prev[j][k] = cur[j][k];
            }
        }
    }
    return peak;
}

void episode_generate(uint64_t seed, episode_t *ep)
{
    campaign_rng_t r = {seed ^ UINT64_C(0x5EED0C0FFEE12345)};
    (void)campaign_rng_next(&r);
    ep->seed = seed;
    ep->scenario = 1u + campaign_rng_below(&r, 5u);
    static const double periods[3] = {0.001, 0.002, 0.005};
    ep->period_s = periods[campaign_rng_below(&r, 3u)];
    ep->duration_s = 8.0;
    /* goal: in front of the robot, within reach, above the table */
    ep->goal_W[0] = campaign_rng_uniform(&r, 0.30, 0.60);
    ep->goal_W[1] = campaign_rng_uniform(&r, -0.45, 0.45);
    ep->goal_W[2] = campaign_rng_uniform(&r, 1.00, 1.40);
    /* person: 10 % of episodes faster than the ISO/TS 15066 assumption v_h = 1.6 m/s */
    ep->fast = campaign_rng_below(&r, 10u) == 0u;
    ep->stand_W[0] = campaign_rng_uniform(&r, 0.15, 0.65);
    ep->stand_W[1] = campaign_rng_uniform(&r, -0.85, -0.60);
    ep->n_approaches = 1u + campaign_rng_below(&r, CAMPAIGN_MAX_APPROACHES);
    double tcp[3], elbow[3], base[3];
    ready_points(tcp, elbow, base);
    double t = campaign_rng_uniform(&r, 0.3, 2.0);
    for (uint32_t i = 0u; i < ep->n_approaches; i++) {
        approach_t *a = &ep->ap[i];
        a->kind = (approach_kind_t)campaign_rng_below(&r, (i == 0u) ? 6u : 5u); /* withdraw: first only */
        a->speed_mps = ep->fast ? campaign_rng_uniform(&r, 1.6, 2.5) : campaign_rng_uniform(&r, 0.2, 1.6);
        a->d_hold_s = campaign_rng_uniform(&r, 0.2, 1.5);
        double dist = 0.3;
        double rest[3];
        person_rest_wrist_W(ep->stand_W[0], ep->stand_W[1], rest);
        switch (a->kind) {
        case APPROACH_REACH_TCP:
        case APPROACH_WITHDRAW: {
            const double f = campaign_rng_uniform(&r, 0.0, 1.0); /* along the path start -> goal */
            for (int k = 0; k < 3; k++) {
                a->target_W[k] = tcp[k] + f * (ep->goal_W[k] - tcp[k]) + campaign_rng_uniform(&r, -0.05, 0.05);
            }
            dist = dist3(rest, a->target_W);
            break;
        }
        case APPROACH_REACH_ELBOW:
            for (int k = 0; k < 3; k++) {
                a->target_W[k] = elbow[k] + campaign_rng_uniform(&r, -0.05, 0.05);
            }
            dist = dist3(rest, a->target_W);
            break;
        case APPROACH_REACH_BASE:
            for (int k = 0; k < 3; k++) {
                a->target_W[k] = base[k] + campaign_rng_uniform(&r, -0.05, 0.05);
            }
            a->target_W[2] += 0.1;
            dist = dist3(rest, a->target_W);
            break;
        case APPROACH_WALK_BY: {
            const double dx = campaign_rng_uniform(&r, 0.5, 1.0) * ((campaign_rng_below(&r, 2u) == 0u) ? 1.0 : -1.0);
            const double dy = campaign_rng_uniform(&r, 0.0, 0.15);
            a->target_W[0] = 0.0;
            a->target_W[1] = dx;
            a->target_W[2] = dy;
            dist = sqrt(dx * dx + dy * dy);
            break;
        }
        case APPROACH_LEAN_HOLD:
        case APPROACH_KIND_COUNT:
        default:
            a->target_W[0] = campaign_rng_uniform(&r, 0.10, 0.30);
            a->target_W[1] = 0.0;
            a->target_W[2] = 0.0;
            a->d_hold_s = campaign_rng_uniform(&r, 0.5, 3.0);
            dist = a->target_W[0];
            break;
        }
        /* smoothstep: peak speed 1.5 dist / d_move */
        a->d_move_s = fmax(1.5 * dist / a->speed_mps, 0.02);
        a->t0_s = t;
        /* stretch the move until no joint is faster than the drawn speed (2 % margin) */
        for (int it = 0; it < 4; it++) {
            const double peak = approach_peak_speed(ep, a);
            if (peak <= 0.98 * a->speed_mps) {
                break;
            }
            a->d_move_s *= peak / (0.97 * a->speed_mps);
        }
        t += (a->kind == APPROACH_WITHDRAW) ? a->d_move_s : (2.0 * a->d_move_s + a->d_hold_s);
        t += campaign_rng_uniform(&r, 0.3, 1.5);
    }
    /* sensor effects */
    ep->rate_hz = 30.0;
    ep->jitter_s = campaign_rng_uniform(&r, 0.0, 0.004);
    if (campaign_rng_below(&r, 100u) < 85u) {
        ep->latency_s = campaign_rng_uniform(&r, 0.005, 0.05);
        ep->latency_jit_s = campaign_rng_uniform(&r, 0.0, 0.02);
    } else { /* up to and beyond LAT_THR = 0.1 s */
        ep->latency_s = campaign_rng_uniform(&r, 0.08, 0.12);
        ep->latency_jit_s = campaign_rng_uniform(&r, 0.0, 0.04);
    }
    static const double drops[3] = {0.0, 0.02, 0.10};
    ep->p_drop = drops[campaign_rng_below(&r, 3u)];
    ep->p_invalid = (campaign_rng_below(&r, 4u) == 0u) ? 0.01 : 0.0;
    ep->p_nan = (campaign_rng_below(&r, 4u) == 0u) ? 0.01 : 0.0;
    /* one fault in half of the episodes */
    ep->fault = (campaign_rng_below(&r, 2u) == 0u) ? FAULT_NONE
                                                    : (fault_kind_t)(1u + campaign_rng_below(&r, FAULT_KIND_COUNT - 1u));
    ep->fault_t_s = campaign_rng_uniform(&r, 1.0, 6.0);
    ep->fault_d_s = (campaign_rng_below(&r, 3u) == 0u) ? -1.0 : campaign_rng_uniform(&r, 0.2, 1.5);
    ep->fault_n = (campaign_rng_below(&r, 2u) == 0u) ? 1u : 3u;
}
