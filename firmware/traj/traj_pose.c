/*
 * traj_pose.c - the pose path of the LSPB (§3.4.2): straight-line translation and axis-angle
 * slerp driven by the same progress s, and the feed-forward twist.
 *
 *   p(s) = p0 + s (p1 - p0),   R(s) = R0 Exp(s w0),   w0 = Log(R0^T R1), theta = |w0| in [0, pi]
 *   v = sdot (p1 - p0),        w_B = sdot R0 w0   (Exp(s w0) w0 = w0, so R(s) w0 = R0 w0)
 */
#include "traj.h"

#include "fw_fault.h"
#include "fw_so3.h"

static void path_zero(traj_path_t *path)
{
    path->p0_B = fw_v3_zero();
    path->dp_B = fw_v3_zero();
    path->R0_B = fw_m3_identity();
    path->w0 = fw_v3_zero();
    path->w_B = fw_v3_zero();
    path->T_B_goal = fw_tf_identity();
    path->D = FW_R(0.0);
    path->theta = FW_R(0.0);
}

/* Orthonormal with det > 0 to TRAJ_ROT_TOL. */
static bool is_rotation(const fw_mat3_t *R)
{
    const fw_mat3_t RtR = fw_m3_mul_t(R, R);
    fw_real worst = FW_R(0.0);
    for (uint32_t i = 0u; i < 3u; i++) {
        for (uint32_t j = 0u; j < 3u; j++) {
            const fw_real ref = (i == j) ? FW_R(1.0) : FW_R(0.0);
            worst = fw_max(worst, fw_fabs(RtR.m[i][j] - ref));
        }
    }
    const fw_vec3_t c0 = fw_v3(R->m[0][0], R->m[1][0], R->m[2][0]);
    const fw_vec3_t c1 = fw_v3(R->m[0][1], R->m[1][1], R->m[2][1]);
    const fw_vec3_t c2 = fw_v3(R->m[0][2], R->m[1][2], R->m[2][2]);
    const fw_real det = fw_v3_dot(fw_v3_cross(c0, c1), c2);
    return (worst <= TRAJ_ROT_TOL) && (det > FW_R(0.0));
}

static bool pose_tf_isfinite(const fw_tf_t *T)
{
    return fw_m3_isfinite(&T->R) && fw_v3_isfinite(T->p);
}

fw_status_t traj_path_init(traj_path_t *path, const fw_tf_t *T_B_start, const fw_tf_t *T_B_goal)
{
    FW_CHECK(path != NULL, FW_ERR_ARG);
    path_zero(path);
    FW_CHECK((T_B_start != NULL) && (T_B_goal != NULL), FW_ERR_ARG);
    FW_CHECK(pose_tf_isfinite(T_B_start) && pose_tf_isfinite(T_B_goal), FW_ERR_NANINF);
    FW_CHECK(is_rotation(&T_B_start->R) && is_rotation(&T_B_goal->R), FW_ERR_ARG);
    path->p0_B = T_B_start->p;
    path->dp_B = fw_v3_sub(T_B_goal->p, T_B_start->p);
    path->R0_B = T_B_start->R;
    const fw_mat3_t R_rel = fw_m3_mul_t(&T_B_start->R, &T_B_goal->R); /* R0^T R1 */
    path->w0 = fw_so3_log(&R_rel);
    path->w_B = fw_m3_apply(&T_B_start->R, path->w0);
    path->T_B_goal = *T_B_goal;
    path->D = fw_v3_norm(path->dp_B);
    path->theta = fw_v3_norm(path->w0);
    return FW_OK;
}

fw_status_t traj_path_init_line(traj_path_t *path, fw_real D_m, fw_real theta_rad)
{
    FW_CHECK(path != NULL, FW_ERR_ARG);
    path_zero(path);
    FW_CHECK(fw_isfinite(D_m) && fw_isfinite(theta_rad), FW_ERR_NANINF);
    FW_CHECK((D_m >= FW_R(0.0)) && (theta_rad >= FW_R(0.0)), FW_ERR_ARG);
    path->dp_B = fw_v3(D_m, FW_R(0.0), FW_R(0.0));
    path->w0 = fw_v3(FW_R(0.0), FW_R(0.0), theta_rad);
    path->w_B = path->w0;
    path->T_B_goal.R = fw_so3_exp(path->w0);
    path->T_B_goal.p = path->dp_B;
    path->D = D_m;
    path->theta = theta_rad;
    return FW_OK;
}

fw_status_t traj_path_pose(const traj_path_t *path, fw_real s, fw_tf_t *T_B)
{
    FW_CHECK((path != NULL) && (T_B != NULL), FW_ERR_ARG);
    if (!((s >= FW_R(0.0)) && (s <= FW_R(1.0)))) { /* also NaN */
        T_B->R = path->R0_B;
        T_B->p = path->p0_B;
        FW_FAULT(FW_ERR_ARG);
    }
    if (s == FW_R(1.0)) { /* the end pose is the goal, bit for bit */
        *T_B = path->T_B_goal;
        return FW_OK;
    }
    /* §3.4.2: p(s) = p0 + s dp, R(s) = R0 Exp(s w0) */
    const fw_mat3_t E = fw_so3_exp(fw_v3_scale(path->w0, s));
    T_B->R = fw_m3_mul(&path->R0_B, &E);
    T_B->p = fw_v3_axpy(path->p0_B, s, path->dp_B);
    return FW_OK;
}

fw_status_t traj_path_twist(const traj_path_t *path, fw_real sdot, fw_vec3_t *v_B, fw_vec3_t *w_B)
{
    FW_CHECK((path != NULL) && (v_B != NULL) && (w_B != NULL), FW_ERR_ARG);
    *v_B = fw_v3_zero();
    *w_B = fw_v3_zero();
    FW_CHECK(fw_isfinite(sdot), FW_ERR_NANINF);
    *v_B = fw_v3_scale(path->dp_B, sdot);
    *w_B = fw_v3_scale(path->w_B, sdot);
    return FW_OK;
}
