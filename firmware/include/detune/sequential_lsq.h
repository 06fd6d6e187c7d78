/* Detune firmware — two-step sequential least squares with box constraints (math/).
 *
 * The control-allocation problem (7.39)-(7.40) of the thesis for one
 * (scalar) virtual control v and n <= DTN_SLS_MAX_N controls x:
 *
 *   step 1:  S = argmin_{lo <= x <= hi} | b^T x - v |                 (7.39)
 *   step 2:  x* = argmin_{x in S} || W (x - x_d) ||,  W = diag(w)     (7.40)
 *
 * solved by the primal active-set method of Haerkegaard (2002, "Efficient
 * active set algorithms for solving constrained least squares problems in
 * aircraft control allocation", as in QCAT's sls_alloc): each iteration
 * solves the equality-constrained subproblem on the free variables (bounds
 * in the working set held), then either takes the full step and checks the
 * Lagrange multipliers of the working set (dropping the most negative one,
 * or stopping when none is negative), or stops at the first blocking bound
 * and adds it. Because v is scalar and W diagonal, both subproblems have
 * closed forms (min-norm solution of one equation; a diagonal quadratic on
 * one hyperplane), so an iteration costs O(n).
 *
 * A scalar weight W_tau on (7.39) does not change its minimisers and is not
 * a parameter. Every iteration either adds a bound or removes one with a
 * strict decrease of the objective, so the method terminates; max_iter
 * bounds each step's iterations all the same (2 (n + 1) is plenty for
 * n <= 4), and the result is feasible (inside the box) whenever it stops.
 */
#ifndef DETUNE_SEQUENTIAL_LSQ_H
#define DETUNE_SEQUENTIAL_LSQ_H

#include "detune/types.h"

#ifdef __cplusplus
extern "C" {
#endif

#define DTN_SLS_MAX_N 4

typedef struct {
    int32_t n;                     /* number of controls, 1..DTN_SLS_MAX_N */
    dtn_real_t b[DTN_SLS_MAX_N];   /* control effectiveness b^T */
    dtn_real_t v;                  /* desired virtual control */
    dtn_real_t w[DTN_SLS_MAX_N];   /* diagonal of W, > 0 */
    dtn_real_t x_d[DTN_SLS_MAX_N]; /* preferred controls x_d */
    dtn_real_t lo[DTN_SLS_MAX_N];  /* box, lo <= hi */
    dtn_real_t hi[DTN_SLS_MAX_N];
} dtn_sls_problem_t;

typedef struct {
    dtn_real_t x[DTN_SLS_MAX_N];  /* solution */
    dtn_real_t v_achieved;        /* b^T x */
    int8_t active[DTN_SLS_MAX_N]; /* -1 at lo, +1 at hi, 0 free (final working set) */
    int32_t iterations;           /* step 1 + step 2 */
    bool max_iter_hit;            /* a step stopped at max_iter: x feasible, maybe not optimal */
} dtn_sls_result_t;

/* Solves the problem with at most max_iter (>= 1) iterations per step.
 * DTN_ERR_NULL, DTN_ERR_RANGE (n, max_iter or a weight out of range),
 * DTN_ERR_ORDER (lo > hi), DTN_ERR_INPUT (non-finite data; then x = the
 * projection of x_d on the box if that is finite, else lo) or DTN_OK. */
dtn_status_t dtn_sls_solve(const dtn_sls_problem_t *problem, int32_t max_iter, dtn_sls_result_t *result);

#ifdef __cplusplus
}
#endif

#endif
