/* cmd_ik.c - fwcli svd and dls (docs/DESIGN.md §11): the damped-IK core's SVD and DLS inverse. */
#include "commands.h"
#include "ik.h"

/* svd {"A": m x n} (m, n <= 7) -> {"s": [min(m, n)], "U": m x m, "V": n x n}, A = U diag(s) V^T.
 * Should the Jacobi iteration hit its sweep bound (never seen in testing), the result is still
 * printed, with "warning": "noconv". */
fwcli_status_t fwcli_cmd_svd(const cJSON *in, cJSON *out, fwcli_err_t *err)
{
    static const char *const keys[] = {"A", NULL};
    fw_mat_t A;
    if ((json_check_keys(in, keys, err) != FWCLI_OK) ||
        (json_get_matrix(in, "A", &A, err) != FWCLI_OK)) {
        return FWCLI_ERR;
    }
    ik_svd_t s;
    const fw_status_t st = ik_svd(&A, &s);
    if ((st != FW_OK) && (st != FW_ERR_NOCONV)) {
        return fwcli_fail(err, "ik_svd: %s", fw_status_name(st));
    }
    json_put_real_array(out, "s", s.s, s.k);
    json_put_matrix(out, "U", &s.U);
    json_put_matrix(out, "V", &s.V);
    if (st == FW_ERR_NOCONV) {
        cJSON_AddStringToObject(out, "warning", "noconv");
    }
    return FWCLI_OK;
}

/* dls {"J": m x n, "xdot": [m], "lambda": x >= 0} -> {"qdot": [n], "N": n x n}:
 * qdot = J#_lambda xdot = V diag(s / (s^2 + lambda^2)) U^T xdot and N = I - V_r V_r^T, the exact
 * projector onto the numerical null space (rank tolerance max(m, n) eps s_0; no singular-value
 * floor). lambda = 0 gives the rank-truncated pseudo-inverse. */
fwcli_status_t fwcli_cmd_dls(const cJSON *in, cJSON *out, fwcli_err_t *err)
{
    static const char *const keys[] = {"J", "xdot", "lambda", NULL};
    fw_mat_t J;
    fw_vec_t xdot;
    fw_real lambda = FW_R(0.0);
    size_t len = 0u;
    (void)fw_vec_zero(&xdot, 1u);
    if ((json_check_keys(in, keys, err) != FWCLI_OK) ||
        (json_get_matrix(in, "J", &J, err) != FWCLI_OK) ||
        (json_get_real_list(in, "xdot", FW_MAT_MAX, xdot.v, &len, err) != FWCLI_OK) ||
        (json_get_real(in, "lambda", &lambda, err) != FWCLI_OK)) {
        return FWCLI_ERR;
    }
    if (len != J.rows) {
        return fwcli_fail(err, "\"xdot\" must have %u entries (the rows of J), has %zu",
                          (unsigned)J.rows, len);
    }
    xdot.n = (uint8_t)len;
    if (lambda < FW_R(0.0)) {
        return fwcli_fail(err, "\"lambda\" must be >= 0, is %.6g", (double)lambda);
    }
    ik_svd_t s;
    fw_status_t st = ik_svd(&J, &s);
    if (st == FW_ERR_NOCONV) {
        st = FW_OK; /* the factorization is still orthonormal; report it below */
        cJSON_AddStringToObject(out, "warning", "noconv");
    }
    const uint32_t rank = ik_svd_rank(&s, FW_R(0.0));
    fw_vec_t qdot;
    fw_mat_t N;
    if (st == FW_OK) {
        st = ik_dls_apply(&s, rank, lambda, FW_R(0.0), &xdot, &qdot);
    }
    if (st == FW_OK) {
        st = ik_nullspace_projector(&s, rank, &N);
    }
    if (st != FW_OK) {
        return fwcli_fail(err, "dls: %s", fw_status_name(st));
    }
    json_put_real_array(out, "qdot", qdot.v, qdot.n);
    json_put_matrix(out, "N", &N);
    return FWCLI_OK;
}
