/* Detune firmware — small dense matrices (math/), private to the firmware and
 * its tests (the observers use them; no public header under include/).
 *
 * Square n x n matrices with 1 <= n <= DTN_MAT_MAX, stored row-major in
 * caller-owned arrays of at least n * n reals (element (i, j) at a[i * n + j]).
 * Every routine works on the stack (fixed-size DTN_MAT_MAX^2 scratch arrays),
 * loops a number of times fixed by n, and never allocates. Outputs must not
 * alias inputs unless a routine says so.
 */
#ifndef DETUNE_SMALL_MATRIX_H
#define DETUNE_SMALL_MATRIX_H

#include "detune/types.h"

#ifdef __cplusplus
extern "C" {
#endif

#define DTN_MAT_MAX 6 /* the EKF with its phase state; keeps expm at 2.3 KiB of stack in double */

/* The most squarings dtn_mat_expm does. 2^64 times the scaled norm bound 1/2 is
 * 9e18: a larger ||A||_1 is refused (no physical Jacobian x dt comes near). */
#define DTN_EXPM_MAX_SQUARINGS 64

void dtn_mat_identity(dtn_real_t *a, int n);
/* out = a b. */
void dtn_mat_mul(const dtn_real_t *a, const dtn_real_t *b, dtn_real_t *out, int n);
/* out = a b^T. */
void dtn_mat_mul_bt(const dtn_real_t *a, const dtn_real_t *b, dtn_real_t *out, int n);
/* Largest absolute column sum. */
dtn_real_t dtn_mat_norm1(const dtn_real_t *a, int n);
/* a = (a + a^T) / 2 in place. */
void dtn_mat_symmetrize(dtn_real_t *a, int n);

/* Solves a x = b for the n x n matrix x (m = n right-hand sides) by LU with
 * partial pivoting. DTN_ERR_RANGE (x untouched) if n is outside [1, DTN_MAT_MAX]
 * or a pivot is zero or not
 * finite, i.e. a is singular to working precision. */
dtn_status_t dtn_mat_solve(const dtn_real_t *a, const dtn_real_t *b, dtn_real_t *x, int n);

/* Cholesky factor: a = l l^T with l lower triangular. Returns false (l
 * unspecified) unless a is symmetric positive definite to working precision
 * (every pivot finite and > 0). Only the lower triangle of a is read. */
bool dtn_mat_cholesky(const dtn_real_t *a, dtn_real_t *l, int n);

/* Matrix exponential e^a by scaling and squaring with the diagonal [6/6] Pade
 * approximant (Golub and Van Loan, Matrix Computations, Alg. 11.3.1): a is
 * scaled by 2^-s so that ||a 2^-s||_1 <= 1/2, where the relative truncation
 * error of [6/6] is below 2^(3-12) 6!^2 / (12! 13!) = 3.4e-16, and the result
 * is squared s times. *squarings (may be NULL) receives s.
 * DTN_ERR_RANGE (out untouched) if n is outside [1, DTN_MAT_MAX]. DTN_ERR_INPUT if a
 * has a non-finite entry, DTN_ERR_RANGE if s would exceed DTN_EXPM_MAX_SQUARINGS or
 * the Pade denominator is singular: then out is the identity (a defined, finite
 * answer). Stack: 8 + 2 scratch matrices of DTN_MAT_MAX^2 reals (2.9 KiB in double). */
dtn_status_t dtn_mat_expm(const dtn_real_t *a, dtn_real_t *out, int n, int *squarings);

#ifdef __cplusplus
}
#endif

#endif
