/*
 * ik_internal.h - helpers shared between the files of firmware/ik. Private to the module: not
 * part of the public interface (ik.h) and not to be included from outside firmware/ik.
 */
#ifndef IK_INTERNAL_H
#define IK_INTERNAL_H

#include "ik.h"

/* Swap columns i and j of the first `rows` rows of M. */
void ik_swap_columns(fw_mat_t *M, uint32_t rows, uint32_t i, uint32_t j);

/* Turn the p x p storage Q, whose columns 0..k-1 hold candidate vectors with norms norm[c],
 * into orthonormal columns 0..cols-1 (ik_svd_basis.c): cols = p completes the basis, cols = k
 * stops after the singular vectors (columns k..p-1 are left as they are: zero in ik_svd).
 * Columns 0..k-1 are the same bits either way. converged: the Jacobi iteration converged (one
 * Gram-Schmidt pass for the singular vectors instead of two). Sets Q->rows = Q->cols = p. */
void ik_complete_basis(fw_mat_t *Q, uint32_t p, uint32_t k, uint32_t cols, const fw_real *norm,
                       fw_real zero_norm, bool converged);

/* y = M x for the first rows x cols block (no size checks; callers have checked). */
void ik_mat_vec(const fw_mat_t *M, uint32_t rows, uint32_t cols, const fw_real *x, fw_real *y);

/* Euclidean norm of v[0..n-1], n <= FW_MAT_MAX, scaled so it neither overflows nor underflows. */
fw_real ik_norm(const fw_real *v, uint32_t n);

#endif /* IK_INTERNAL_H */
