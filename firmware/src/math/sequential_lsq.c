/* Detune firmware — two-step sequential least squares, active-set method. */
#include "detune/sequential_lsq.h"

#include <stddef.h>

#include "param_check.h"
#include "detune/rate_limiter.h"

/* Relative tolerance on multipliers and steps: a multiplier counts as
 * negative, a step as nonzero, only beyond this fraction of the problem's
 * scale (about 100 ulps of double; float builds get a looser one). */
#ifdef DTN_REAL_IS_FLOAT
#define SLS_EPS DTN_R(1.0e-5)
#else
#define SLS_EPS DTN_R(1.0e-12)
#endif

typedef struct {
    int32_t n;
    const dtn_real_t *lo, *hi;
    dtn_real_t *x;
    int8_t *ws; /* working set: -1 lo, +1 hi, 0 free */
} sls_ctx_t;

/* Largest alpha in [0, 1] with lo <= x + alpha p <= hi over the free
 * variables; *blocking is the index of the bound that stops it (-1 if none). */
static dtn_real_t max_step(const sls_ctx_t *c, const dtn_real_t *p, int32_t *blocking)
{
    dtn_real_t alpha = DTN_R(1.0);
    *blocking = -1;
    for (int32_t i = 0; i < c->n; ++i) {
        if (c->ws[i] != 0) {
            continue;
        }
        dtn_real_t a = DTN_R(2.0);
        if (p[i] < DTN_R(0.0)) {
            a = (c->lo[i] - c->x[i]) / p[i];
        } else if (p[i] > DTN_R(0.0)) {
            a = (c->hi[i] - c->x[i]) / p[i];
        }
        if (a < alpha) {
            alpha = a < DTN_R(0.0) ? DTN_R(0.0) : a;
            *blocking = i;
        }
    }
    return alpha;
}

/* Take the step alpha p; the blocking variable is put exactly on its bound. */
static void apply_step(sls_ctx_t *c, const dtn_real_t *p, dtn_real_t alpha, int32_t blocking)
{
    for (int32_t i = 0; i < c->n; ++i) {
        if (c->ws[i] == 0) {
            c->x[i] = dtn_saturate(c->x[i] + alpha * p[i], c->lo[i], c->hi[i]);
        }
    }
    if (blocking >= 0) {
        c->ws[blocking] = (p[blocking] < DTN_R(0.0)) ? (int8_t)-1 : (int8_t)1;
        c->x[blocking] = (p[blocking] < DTN_R(0.0)) ? c->lo[blocking] : c->hi[blocking];
    }
}

/* Drop the working-set bound with the most negative multiplier lambda_i =
 * sign_i g_i (g the gradient of the Lagrangian; sign +1 at lo, -1 at hi);
 * returns false when all are >= -tol (optimal). */
static bool drop_worst(sls_ctx_t *c, const dtn_real_t *g, dtn_real_t tol)
{
    int32_t worst = -1;
    dtn_real_t lmin = -tol;
    for (int32_t i = 0; i < c->n; ++i) {
        if (c->ws[i] == 0 || c->lo[i] == c->hi[i]) {
            continue; /* a fixed variable is never released */
        }
        const dtn_real_t lam = (c->ws[i] < 0) ? g[i] : -g[i];
        if (lam < lmin) {
            lmin = lam;
            worst = i;
        }
    }
    if (worst < 0) {
        return false;
    }
    c->ws[worst] = 0;
    return true;
}

/* Step 1: min 1/2 (b^T x - v)^2 on the box. Returns the iterations used. */
static int32_t step1(sls_ctx_t *c, const dtn_sls_problem_t *pr, int32_t max_iter, bool *hit)
{
    dtn_real_t scale = DTN_FABS(pr->v);
    for (int32_t i = 0; i < c->n; ++i) {
        scale += DTN_FABS(pr->b[i]) * (DTN_FABS(c->lo[i]) + DTN_FABS(c->hi[i]));
    }
    dtn_real_t bmax = DTN_R(0.0);
    for (int32_t i = 0; i < c->n; ++i) {
        bmax = DTN_FABS(pr->b[i]) > bmax ? DTN_FABS(pr->b[i]) : bmax;
    }
    const dtn_real_t tol = SLS_EPS * (scale + DTN_R(1e-30));
    for (int32_t it = 1; it <= max_iter; ++it) {
        dtn_real_t r = pr->v;
        dtn_real_t bb = DTN_R(0.0);
        for (int32_t i = 0; i < c->n; ++i) {
            r -= pr->b[i] * c->x[i];
            if (c->ws[i] == 0) {
                bb += pr->b[i] * pr->b[i];
            }
        }
        /* Subproblem: min |b_F^T p_F - r|, min-norm solution p_F = b_F r / |b_F|^2. */
        dtn_real_t p[DTN_SLS_MAX_N] = {0};
        bool moves = false;
        if (bb > DTN_R(0.0) && DTN_FABS(r) > tol) {
            for (int32_t i = 0; i < c->n; ++i) {
                if (c->ws[i] == 0) {
                    p[i] = pr->b[i] * r / bb;
                    moves = moves || (p[i] != DTN_R(0.0));
                }
            }
        }
        if (moves) {
            int32_t blocking = -1;
            const dtn_real_t alpha = max_step(c, p, &blocking);
            apply_step(c, p, alpha, blocking);
            if (blocking >= 0) {
                continue;
            }
        }
        /* Full step taken (or none needed): the multipliers of the working set
         * are the gradient components g_i = b_i (b^T x - v). */
        dtn_real_t g[DTN_SLS_MAX_N];
        dtn_real_t res = -pr->v;
        for (int32_t i = 0; i < c->n; ++i) {
            res += pr->b[i] * c->x[i];
        }
        for (int32_t i = 0; i < c->n; ++i) {
            g[i] = pr->b[i] * res;
        }
        if (!drop_worst(c, g, tol * bmax)) {
            return it;
        }
    }
    *hit = true;
    return max_iter;
}

/* Step 2: min 1/2 sum w_i^2 (x_i - x_d,i)^2 s.t. b^T x = b^T x0 and the box. */
static int32_t step2(sls_ctx_t *c, const dtn_sls_problem_t *pr, int32_t max_iter, bool *hit)
{
    dtn_real_t scale = DTN_R(0.0);
    for (int32_t i = 0; i < c->n; ++i) {
        const dtn_real_t s = pr->w[i] * pr->w[i] * (DTN_FABS(c->lo[i]) + DTN_FABS(c->hi[i]) + DTN_FABS(pr->x_d[i]));
        scale = s > scale ? s : scale;
    }
    const dtn_real_t tol = SLS_EPS * (scale + DTN_R(1e-30));
    for (int32_t it = 1; it <= max_iter; ++it) {
        /* Subproblem on the free set F: p_i = -e_i - mu b_i / w_i^2 with
         * mu = -sum_F b_i e_i / sum_F b_i^2 / w_i^2 (keeps b_F^T p_F = 0). */
        dtn_real_t num = DTN_R(0.0), den = DTN_R(0.0);
        for (int32_t i = 0; i < c->n; ++i) {
            if (c->ws[i] == 0) {
                const dtn_real_t w2 = pr->w[i] * pr->w[i];
                num += pr->b[i] * (c->x[i] - pr->x_d[i]);
                den += pr->b[i] * pr->b[i] / w2;
            }
        }
        const dtn_real_t mu = (den > DTN_R(0.0)) ? -num / den : DTN_R(0.0);
        dtn_real_t p[DTN_SLS_MAX_N] = {0};
        bool moves = false;
        for (int32_t i = 0; i < c->n; ++i) {
            if (c->ws[i] == 0) {
                const dtn_real_t w2 = pr->w[i] * pr->w[i];
                p[i] = -(c->x[i] - pr->x_d[i]) - mu * pr->b[i] / w2;
                moves = moves || (DTN_FABS(p[i]) * w2 > tol);
            }
        }
        if (moves) {
            int32_t blocking = -1;
            const dtn_real_t alpha = max_step(c, p, &blocking);
            apply_step(c, p, alpha, blocking);
            if (blocking >= 0) {
                continue;
            }
        }
        /* Multipliers of the working set: g_i = w_i^2 e_i + mu b_i. */
        dtn_real_t g[DTN_SLS_MAX_N];
        for (int32_t i = 0; i < c->n; ++i) {
            g[i] = pr->w[i] * pr->w[i] * (c->x[i] - pr->x_d[i]) + mu * pr->b[i];
        }
        if (!drop_worst(c, g, tol)) {
            return it;
        }
    }
    *hit = true;
    return max_iter;
}

dtn_status_t dtn_sls_solve(const dtn_sls_problem_t *pr, int32_t max_iter, dtn_sls_result_t *res)
{
    if (pr == NULL || res == NULL) {
        return DTN_ERR_NULL;
    }
    if (pr->n < 1 || pr->n > DTN_SLS_MAX_N || max_iter < 1) {
        return DTN_ERR_RANGE;
    }
    const int32_t n = pr->n;
    bool finite = DTN_ISFINITE(pr->v);
    for (int32_t i = 0; i < n; ++i) {
        finite = finite && DTN_ISFINITE(pr->b[i]) && DTN_ISFINITE(pr->w[i]) && DTN_ISFINITE(pr->x_d[i]) &&
                 DTN_ISFINITE(pr->lo[i]) && DTN_ISFINITE(pr->hi[i]);
    }
    for (int32_t i = 0; i < n; ++i) {
        if (DTN_ISFINITE(pr->lo[i]) && DTN_ISFINITE(pr->hi[i]) && pr->lo[i] > pr->hi[i]) {
            return DTN_ERR_ORDER;
        }
        if (DTN_ISFINITE(pr->w[i]) && !(pr->w[i] > DTN_R(0.0))) {
            return DTN_ERR_RANGE;
        }
    }
    for (int32_t i = 0; i < DTN_SLS_MAX_N; ++i) {
        res->x[i] = DTN_R(0.0);
        res->active[i] = 0;
    }
    res->iterations = 0;
    res->max_iter_hit = false;
    res->v_achieved = DTN_R(0.0);
    if (!finite) {
        for (int32_t i = 0; i < n; ++i) {
            const dtn_real_t lo = DTN_ISFINITE(pr->lo[i]) ? pr->lo[i] : DTN_R(0.0);
            const dtn_real_t hi = DTN_ISFINITE(pr->hi[i]) ? pr->hi[i] : lo;
            res->x[i] = dtn_saturate(pr->x_d[i], lo, hi < lo ? lo : hi);
        }
        return DTN_ERR_INPUT;
    }
    /* Start at the projection of x_d on the box; bounds it was clamped to
     * form the initial working set (Haerkegaard's W0). */
    sls_ctx_t c = {n, pr->lo, pr->hi, res->x, res->active};
    for (int32_t i = 0; i < n; ++i) {
        res->x[i] = dtn_saturate(pr->x_d[i], pr->lo[i], pr->hi[i]);
        res->active[i] = (pr->x_d[i] <= pr->lo[i]) ? (int8_t)-1 : (pr->x_d[i] >= pr->hi[i]) ? (int8_t)1 : (int8_t)0;
        if (pr->lo[i] == pr->hi[i]) {
            res->active[i] = -1; /* a fixed variable stays fixed */
        }
    }
    bool hit = false;
    int32_t it = step1(&c, pr, max_iter, &hit);
    /* Step 2 keeps b^T x at its step-1 value: its working set starts from
     * step 1's (a feasible start), with fixed variables kept fixed. */
    it += step2(&c, pr, max_iter, &hit);
    dtn_real_t va = DTN_R(0.0);
    for (int32_t i = 0; i < n; ++i) {
        va += pr->b[i] * res->x[i];
    }
    res->v_achieved = va;
    res->iterations = it;
    res->max_iter_hit = hit;
    return DTN_OK;
}
