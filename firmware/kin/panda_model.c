/* panda_model.c - Franka Panda constants (see panda_model.h for the sources). */
#include "panda_model.h"

/* Modified DH, FCI documentation / thesis Table 3.2. */
const panda_mdh_t PANDA_MDH[PANDA_NUM_JOINTS] = {
    /*  a_{i-1} [m]      alpha_{i-1} [rad]        d_i [m] */
    {FW_R(0.0), FW_R(0.0), FW_R(0.333)},
    {FW_R(0.0), -FW_PI / FW_R(2.0), FW_R(0.0)},
    {FW_R(0.0), FW_PI / FW_R(2.0), FW_R(0.316)},
    {FW_R(0.0825), FW_PI / FW_R(2.0), FW_R(0.0)},
    {FW_R(-0.0825), -FW_PI / FW_R(2.0), FW_R(0.384)},
    {FW_R(0.0), FW_PI / FW_R(2.0), FW_R(0.0)},
    {FW_R(0.088), FW_PI / FW_R(2.0), FW_R(0.0)},
};

const fw_real PANDA_D_FLANGE = FW_R(0.107);

/* Franka's published joint limits (thesis Table 3.1). The firmware's own working limits
 * (scenario caps, margins) are tighter and live in the scenario configuration. */
const panda_joint_limit_t PANDA_JOINT_LIMITS[PANDA_NUM_JOINTS] = {
    /* q_min      q_max      dq_max    ddq_max    dddq_max */
    {FW_R(-2.8973), FW_R(2.8973), FW_R(2.175), FW_R(15.0), FW_R(7500.0)},
    {FW_R(-1.7628), FW_R(1.7628), FW_R(2.175), FW_R(7.5), FW_R(3750.0)},
    {FW_R(-2.8973), FW_R(2.8973), FW_R(2.175), FW_R(10.0), FW_R(5000.0)},
    {FW_R(-3.0718), FW_R(-0.0698), FW_R(2.175), FW_R(12.5), FW_R(6250.0)},
    {FW_R(-2.8973), FW_R(2.8973), FW_R(2.61), FW_R(15.0), FW_R(7500.0)},
    {FW_R(-0.0175), FW_R(3.7525), FW_R(2.61), FW_R(20.0), FW_R(10000.0)},
    {FW_R(-2.8973), FW_R(2.8973), FW_R(2.61), FW_R(20.0), FW_R(10000.0)},
};

/* The ready pose (panda_model.h). */
const fw_real PANDA_Q_READY[PANDA_NUM_JOINTS] = {
    FW_R(0.0), FW_R(-0.785398163), FW_R(0.0), FW_R(-2.35619449), FW_R(0.0), FW_R(1.57079633), FW_R(0.785398163),
};

/* Franka's published Cartesian limits. */
const panda_cartesian_limit_t PANDA_CARTESIAN_LIMITS = {
    FW_R(1.7),   /* v_max [m/s] */
    FW_R(13.0),  /* a_max [m/s^2] */
    FW_R(6500.0), /* j_max [m/s^3] */
    FW_R(2.5),   /* w_max [rad/s] */
    FW_R(25.0),  /* alpha_max [rad/s^2] */
    FW_R(12500.0), /* jw_max [rad/s^3] */
};

fw_status_t panda_check_joint_limits(const fw_real q[PANDA_NUM_JOINTS], fw_real tol_rad)
{
    if (!fw_all_finite(q, PANDA_NUM_JOINTS) || !fw_isfinite(tol_rad)) {
        return FW_ERR_NANINF;
    }
    for (uint32_t i = 0u; i < PANDA_NUM_JOINTS; i++) {
        if ((q[i] < PANDA_JOINT_LIMITS[i].q_min - tol_rad) ||
            (q[i] > PANDA_JOINT_LIMITS[i].q_max + tol_rad)) {
            return FW_ERR_RANGE;
        }
    }
    return FW_OK;
}
