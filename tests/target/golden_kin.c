/*
 * golden_kin.c - golden vectors of the kinematics: FK (all link frames, flange, TCP with the
 * Franka hand), the 6x7 TCP Jacobian in the base and the tool frame, and the manipulability,
 * at GOLDEN_KIN_CASES joint vectors: q = 0, the ready pose PANDA_Q_READY (rounded to float, as
 * every input here), then seeded uniform draws inside the joint limits (golden.h for the output
 * format).
 */
#include "golden.h"

#include "kin.h"

#define GOLDEN_KIN_CASES 48u
#define GOLDEN_KIN_SEED 0x6B696E2D676F6C64ull

/* Joint ranges of the draws [rad]: the Panda's limits (panda_model.c) rounded inwards, written
 * as float literals so that every build draws the same inputs. */
static const float Q_LO[PANDA_NUM_JOINTS] = {-2.8f, -1.7f, -2.8f, -3.0f, -2.8f, 0.0f, -2.8f};
static const float Q_HI[PANDA_NUM_JOINTS] = {2.8f, 1.7f, 2.8f, -0.1f, 2.8f, 3.7f, 2.8f};

static void print_tf(const char *key_R, const char *key_p, uint32_t c, uint32_t frame,
                     const fw_tf_t *T)
{
    for (uint32_t r = 0; r < 3u; r++) {
        for (uint32_t k = 0; k < 3u; k++) {
            golden_real(key_R, c, frame * 9u + r * 3u + k, T->R.m[r][k]);
        }
        golden_real(key_p, c, frame * 3u + r, T->p.v[r]);
    }
}

static void print_mat(const char *key, uint32_t c, const fw_mat_t *M)
{
    for (uint32_t r = 0; r < M->rows; r++) {
        for (uint32_t k = 0; k < M->cols; k++) {
            golden_real(key, c, r * M->cols + k, M->a[r][k]);
        }
    }
}

static void golden_kin_case(uint32_t c, const fw_real q[PANDA_NUM_JOINTS])
{
    kin_cfg_t cfg = kin_cfg_default();
    cfg.T_F_T = kin_tool_franka_hand();
    kin_frames_t f;
    golden_int("kin.fk_status", c, 0, kin_fk(&cfg, q, &f));
    for (uint32_t i = 0; i < PANDA_NUM_JOINTS; i++) {
        print_tf("kin.fk_R", "kin.fk_p", c, i, &f.T_B_L[i]);
    }
    print_tf("kin.fk_R", "kin.fk_p", c, 7u, &f.T_B_F);
    print_tf("kin.fk_R", "kin.fk_p", c, 8u, &f.T_B_T);

    fw_mat_t J;
    golden_int("kin.jac_status", c, 0, kin_jacobian(&f, KIN_FRAME_BASE, &J));
    print_mat("kin.jac_base", c, &J);
    fw_real w = FW_R(0.0);
    golden_int("kin.manip_status", c, 0, kin_manipulability(&J, &w));
    golden_real("kin.manip", c, 0, w);
    golden_int("kin.jac_status", c, 1, kin_jacobian(&f, KIN_FRAME_TOOL, &J));
    print_mat("kin.jac_tool", c, &J);
}

void golden_suite_kin(void);

void golden_suite_kin(void)
{
    golden_rng_t rng;
    golden_rng_seed(&rng, GOLDEN_KIN_SEED);
    for (uint32_t c = 0; c < GOLDEN_KIN_CASES; c++) {
        fw_real q[PANDA_NUM_JOINTS];
        for (uint32_t i = 0; i < PANDA_NUM_JOINTS; i++) {
            const float qi = (c == 0u) ? 0.0f
                             : (c == 1u) ? (float)PANDA_Q_READY[i]
                                         : golden_uniform(&rng, Q_LO[i], Q_HI[i]);
            q[i] = (fw_real)qi;
        }
        golden_kin_case(c, q);
    }
}
