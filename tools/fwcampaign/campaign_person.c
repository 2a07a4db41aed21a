/* campaign_person.c - the scripted person's true joint positions (see campaign_person.h). */
#include "campaign_person.h"

#include <math.h>

enum { J_HC = 0, J_SC, J_HEAD, J_LS, J_LE, J_LW, J_RS, J_RE, J_RW, J_ABD, J_SPINE };

static double smooth(double x) /* smoothstep 3x^2 - 2x^3 on [0, 1]; peak slope 1.5 */
{
    if (x <= 0.0) {
        return 0.0;
    }
    if (x >= 1.0) {
        return 1.0;
    }
    return x * x * (3.0 - 2.0 * x);
}

/* Fraction of approach a at time t: 0 before, smoothstep in over d_move, 1 for d_hold,
 * smoothstep out over d_move, 0 after. WITHDRAW: 1 before t0, out over d_move, 0 after. */
static double fraction(const approach_t *a, double t)
{
    const double tl = t - a->t0_s;
    if (a->kind == APPROACH_WITHDRAW) {
        return 1.0 - smooth(tl / a->d_move_s);
    }
    if (tl <= 0.0) {
        return 0.0;
    }
    if (tl < a->d_move_s) {
        return smooth(tl / a->d_move_s);
    }
    const double tw = tl - a->d_move_s - a->d_hold_s;
    return (tw <= 0.0) ? 1.0 : 1.0 - smooth(tw / a->d_move_s);
}

static void set3(double o[3], double x, double y, double z)
{
    o[0] = x;
    o[1] = y;
    o[2] = z;
}

/* Two-link arm from shoulder S toward the wrist goal G: |W - S| clamped to the reach, the
 * elbow below the S-W line (bone lengths exact). */
static void arm(const double S[3], const double G[3], double E[3], double W[3])
{
    double d[3] = {G[0] - S[0], G[1] - S[1], G[2] - S[2]};
    double L = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    double u[3] = {0.0, 0.0, -1.0};
    if (L > 1e-9) {
        set3(u, d[0] / L, d[1] / L, d[2] / L);
    }
    const double L_max = PERSON_UPPER_ARM + PERSON_FOREARM - 1e-3;
    L = (L < 0.10) ? 0.10 : ((L > L_max) ? L_max : L);
    set3(W, S[0] + L * u[0], S[1] + L * u[1], S[2] + L * u[2]);
    const double a = (PERSON_UPPER_ARM * PERSON_UPPER_ARM - PERSON_FOREARM * PERSON_FOREARM + L * L) / (2.0 * L);
    const double h2 = PERSON_UPPER_ARM * PERSON_UPPER_ARM - a * a;
    const double h = (h2 > 0.0) ? sqrt(h2) : 0.0;
    /* bend direction: "down" minus its part along u; +x when u is vertical */
    double n[3] = {-u[2] * u[0], -u[2] * u[1], -1.0 - u[2] * u[2]};
    const double nn = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (nn < 1e-6) {
        set3(n, 1.0, 0.0, 0.0);
    } else {
        set3(n, n[0] / nn, n[1] / nn, n[2] / nn);
    }
    for (int k = 0; k < 3; k++) {
        E[k] = S[k] + a * u[k] + h * n[k];
    }
}

void person_rest_wrist_W(double x, double y, double out[3])
{
    set3(out, x + PERSON_HALF_SHOULDER, y + 0.10, PERSON_SHOULDER_HEIGHT - 0.55);
}

void person_pose_W(const episode_t *ep, double t, double p[PERSON_NUM_JOINTS][3])
{
    double bx = ep->stand_W[0], by = ep->stand_W[1];
    double reach = 0.0;                 /* right-hand reach fraction */
    const double *target = 0;
    for (uint32_t i = 0u; i < ep->n_approaches && i < CAMPAIGN_MAX_APPROACHES; i++) {
        const approach_t *a = &ep->ap[i];
        const double f = fraction(a, t);
        if (f <= 0.0) {
            continue;
        }
        switch (a->kind) {
        case APPROACH_WALK_BY:
            bx += f * (a->target_W[1] - a->target_W[0]);
            by += f * a->target_W[2];
            break;
        case APPROACH_LEAN_HOLD:
            by += f * a->target_W[0];
            break;
        case APPROACH_REACH_TCP:
        case APPROACH_REACH_ELBOW:
        case APPROACH_REACH_BASE:
        case APPROACH_WITHDRAW:
        case APPROACH_KIND_COUNT:
        default:
            reach = f;
            target = a->target_W;
            break;
        }
    }
    set3(p[J_HC], bx, by, PERSON_HIP_HEIGHT);
    set3(p[J_ABD], bx, by, PERSON_ABD_HEIGHT);
    set3(p[J_SPINE], bx, by, PERSON_SPINE_HEIGHT);
    set3(p[J_SC], bx, by, PERSON_SHOULDER_HEIGHT);
    set3(p[J_HEAD], bx, by, PERSON_HEAD_HEIGHT);
    set3(p[J_RS], bx + PERSON_HALF_SHOULDER, by, PERSON_SHOULDER_HEIGHT);
    set3(p[J_LS], bx - PERSON_HALF_SHOULDER, by, PERSON_SHOULDER_HEIGHT);
    const double l_goal[3] = {p[J_LS][0], p[J_LS][1] + 0.10, p[J_LS][2] - 0.55};
    arm(p[J_LS], l_goal, p[J_LE], p[J_LW]);
    double rest[3];
    person_rest_wrist_W(bx, by, rest);
    double goal[3] = {rest[0], rest[1], rest[2]};
    if (target != 0) {
        for (int k = 0; k < 3; k++) {
            goal[k] = rest[k] + reach * (target[k] - rest[k]);
        }
    }
    arm(p[J_RS], goal, p[J_RE], p[J_RW]);
}
