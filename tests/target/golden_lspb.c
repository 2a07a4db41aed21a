/*
 * golden_lspb.c - golden vectors of the LSPB time law with pause/resume (traj_lspb_init,
 * traj_lspb_init_line, traj_lspb_step(_scaled), traj_lspb_set_goal): straight and rotation-dominated
 * canonical moves, seeded pose-to-pose moves at T_c = 1 ms and 5 ms, pause windows during the
 * cruise and during the first blend, a new goal after the first one is reached, a
 * zero-length move, and two moves on the time-scaled clock (traj_lspb_step_scaled, issue 19). Per case: the plan's integers after init; per tick: status, phase, ticks
 * left, s, sdot, sddot; every GOLDEN_LSPB_POSE_EVERY ticks the reference pose and the
 * feed-forward twist (golden.h for the output format).
 */
#include "golden.h"

#include "fw_so3.h"
#include "traj.h"

#define GOLDEN_LSPB_SEED 0x6C7370622D676F6Cull
#define GOLDEN_LSPB_MAX_TICKS 6000u
#define GOLDEN_LSPB_POSE_EVERY 20u

typedef struct {
    float dt;             /* [s] */
    int line;             /* 1: canonical line of D, theta; 0: seeded poses */
    float D, theta;       /* [m], [rad] (line moves) */
    uint32_t pause0, pause1; /* pause requested on ticks [pause0, pause1) */
    int second_goal;      /* 1: a new seeded goal once the first is reached */
    uint32_t kt0, kt1;    /* time scale (issue 19): k = ka on ticks [kt0, kt1), kb from kt1 on */
    float ka, kb;         /* [-] (1, 1: the unscaled step) */
} lspb_case_t;

static const lspb_case_t CASES[] = {
    {0.001f, 1, 0.3f, 0.0f, 0u, 0u, 0, 0u, 0u, 1.0f, 1.0f},
    {0.001f, 1, 0.05f, 1.2f, 0u, 0u, 0, 0u, 0u, 1.0f, 1.0f},
    {0.001f, 0, 0.0f, 0.0f, 250u, 450u, 0, 0u, 0u, 1.0f, 1.0f},
    {0.005f, 0, 0.0f, 0.0f, 30u, 31u, 0, 0u, 0u, 1.0f, 1.0f},
    {0.001f, 0, 0.0f, 0.0f, 400u, 420u, 1, 0u, 0u, 1.0f, 1.0f},
    {0.001f, 1, 0.0f, 0.0f, 0u, 0u, 0, 0u, 0u, 1.0f, 1.0f},
    /* time-scaled (traj_scale.c): slowed in the first blend, then back to full speed; k = 0
     * (a freeze) and a creep to the end on the 5 ms grid */
    {0.001f, 0, 0.0f, 0.0f, 0u, 0u, 0, 60u, 700u, 0.4f, 1.0f},
    {0.005f, 1, 0.3f, 0.0f, 0u, 0u, 0, 20u, 60u, 0.0f, 0.15f},
};

/* Seeded pose: position in a 0.4 x 0.6 x 0.4 m box in front of the robot, rotation exp(w),
 * |w_i| <= 1. One draw per statement: the order of evaluation of function arguments is
 * unspecified in C (x86-64 gcc and arm gcc do differ), and every build must draw alike. */
static fw_tf_t seeded_pose(golden_rng_t *rng)
{
    float v[6];
    for (uint32_t i = 0; i < 6u; i++) {
        v[i] = (i < 3u) ? golden_uniform(rng, -1.0f, 1.0f) : golden_uniform(rng, 0.0f, 1.0f);
    }
    fw_tf_t T;
    T.p = fw_v3((fw_real)(0.3f + 0.4f * v[3]), (fw_real)(-0.3f + 0.6f * v[4]), (fw_real)(0.2f + 0.4f * v[5]));
    T.R = fw_so3_exp(fw_v3((fw_real)v[0], (fw_real)v[1], (fw_real)v[2]));
    return T;
}

static traj_lspb_cfg_t seeded_cfg(golden_rng_t *rng, float dt)
{
    traj_lspb_cfg_t cfg;
    cfg.dt = (fw_real)dt;
    cfg.v_max = (fw_real)golden_uniform(rng, 0.3f, 1.0f);
    cfg.a_max = (fw_real)golden_uniform(rng, 1.0f, 5.0f);
    cfg.j_max = (fw_real)golden_uniform(rng, 20.0f, 200.0f);
    cfg.w_max = (fw_real)golden_uniform(rng, 0.5f, 2.0f);
    cfg.alpha_max = (fw_real)golden_uniform(rng, 2.0f, 8.0f);
    cfg.jw_max = (fw_real)golden_uniform(rng, 20.0f, 200.0f);
    return cfg;
}

static void print_plan(uint32_t c, uint32_t at, const traj_lspb_t *l)
{
    golden_int("lspb.plan", c, at * 5u + 0u, l->plan.n_r);
    golden_int("lspb.plan", c, at * 5u + 1u, l->plan.n_h);
    golden_int("lspb.plan", c, at * 5u + 2u, l->plan.n_c);
    golden_int("lspb.plan", c, at * 5u + 3u, l->sched.ticks);
    golden_int("lspb.plan", c, at * 5u + 4u, l->plan.W);
}

static void print_pose(uint32_t c, uint32_t sample, const traj_lspb_out_t *o)
{
    for (uint32_t r = 0; r < 3u; r++) {
        golden_real("lspb.pose_p", c, sample * 3u + r, o->T_B_des.p.v[r]);
        golden_real("lspb.v", c, sample * 3u + r, o->v_B.v[r]);
        golden_real("lspb.w", c, sample * 3u + r, o->w_B.v[r]);
        for (uint32_t k = 0; k < 3u; k++) {
            golden_real("lspb.pose_R", c, sample * 9u + r * 3u + k, o->T_B_des.R.m[r][k]);
        }
    }
}

static void golden_lspb_case(uint32_t c, const lspb_case_t *lc, golden_rng_t *rng)
{
    const traj_lspb_cfg_t cfg = seeded_cfg(rng, lc->dt);
    traj_lspb_t l;
    fw_status_t st;
    if (lc->line != 0) {
        st = traj_lspb_init_line(&l, &cfg, (fw_real)lc->D, (fw_real)lc->theta);
    } else {
        traj_goal_t goal;
        goal.T_B_start = seeded_pose(rng);
        goal.T_B_goal = seeded_pose(rng);
        st = traj_lspb_init(&l, &cfg, &goal);
    }
    golden_int("lspb.init_status", c, 0, st);
    print_plan(c, 0u, &l);

    const fw_tf_t second = seeded_pose(rng);
    int goals_left = lc->second_goal;
    uint32_t sample = 0u;
    for (uint32_t k = 0; k < GOLDEN_LSPB_MAX_TICKS; k++) {
        traj_lspb_out_t o;
        const bool pause = (k >= lc->pause0) && (k < lc->pause1);
        const float ks = (k < lc->kt0) ? 1.0f : ((k < lc->kt1) ? lc->ka : lc->kb);
        golden_int("lspb.status", c, k, traj_lspb_step_scaled(&l, pause, (fw_real)ks, &o));
        golden_int("lspb.phase", c, k, o.phase);
        golden_int("lspb.ticks_left", c, k, o.ticks_left);
        golden_real("lspb.s", c, k, o.s);
        golden_real("lspb.sdot", c, k, o.sdot);
        golden_real("lspb.sddot", c, k, o.sddot);
        if ((k % GOLDEN_LSPB_POSE_EVERY) == 0u) {
            print_pose(c, sample++, &o);
        }
        if (o.phase == TRAJ_LSPB_DONE) {
            if (goals_left == 0) {
                golden_int("lspb.done_tick", c, 0, k);
                print_pose(c, sample, &o);
                return;
            }
            goals_left--;
            golden_int("lspb.set_goal_status", c, k, traj_lspb_set_goal(&l, &second));
            print_plan(c, 1u, &l);
        }
    }
    golden_int("lspb.done_tick", c, 0, -1);
}

void golden_suite_lspb(void);

void golden_suite_lspb(void)
{
    golden_rng_t rng;
    golden_rng_seed(&rng, GOLDEN_LSPB_SEED);
    for (uint32_t c = 0; c < sizeof CASES / sizeof CASES[0]; c++) {
        golden_lspb_case(c, &CASES[c], &rng);
    }
}
