/* Detune firmware — small dense matrices: products, LU solve, Cholesky, expm. */
#include "small_matrix.h"

#include <stddef.h>
#include <string.h>

#include "real_math.h"

void dtn_mat_identity(dtn_real_t *a, int n)
{
    for (int i = 0; i < n * n; ++i) {
        a[i] = DTN_R(0.0);
    }
    for (int i = 0; i < n; ++i) {
        a[i * n + i] = DTN_R(1.0);
    }
}

void dtn_mat_mul(const dtn_real_t *a, const dtn_real_t *b, dtn_real_t *out, int n)
{
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
            dtn_real_t s = DTN_R(0.0);
            for (int k = 0; k < n; ++k) {
                s += a[i * n + k] * b[k * n + j];
            }
            out[i * n + j] = s;
        }
    }
}

void dtn_mat_mul_bt(const dtn_real_t *a, const dtn_real_t *b, dtn_real_t *out, int n)
{
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
            dtn_real_t s = DTN_R(0.0);
            for (int k = 0; k < n; ++k) {
                s += a[i * n + k] * b[j * n + k];
            }
            out[i * n + j] = s;
        }
    }
}

dtn_real_t dtn_mat_norm1(const dtn_real_t *a, int n)
{
    dtn_real_t best = DTN_R(0.0);
    for (int j = 0; j < n; ++j) {
        dtn_real_t s = DTN_R(0.0);
        for (int i = 0; i < n; ++i) {
            s += DTN_FABS(a[i * n + j]);
        }
        if (!DTN_ISFINITE(s)) {
            return s; /* NaN or Inf: the norm is not finite, say so at once */
        }
        if (s > best) {
            best = s;
        }
    }
    return best;
}

void dtn_mat_symmetrize(dtn_real_t *a, int n)
{
    for (int i = 0; i < n; ++i) {
        for (int j = i + 1; j < n; ++j) {
            const dtn_real_t m = DTN_R(0.5) * (a[i * n + j] + a[j * n + i]);
            a[i * n + j] = m;
            a[j * n + i] = m;
        }
    }
}

dtn_status_t dtn_mat_solve(const dtn_real_t *a, const dtn_real_t *b, dtn_real_t *x, int n)
{
    if (n < 1 || n > DTN_MAT_MAX) {
        return DTN_ERR_RANGE;
    }
    dtn_real_t lu[DTN_MAT_MAX * DTN_MAT_MAX];
    dtn_real_t r[DTN_MAT_MAX * DTN_MAT_MAX];
    memcpy(lu, a, sizeof(dtn_real_t) * (size_t)(n * n));
    memcpy(r, b, sizeof(dtn_real_t) * (size_t)(n * n));
    for (int k = 0; k < n; ++k) {
        /* Partial pivoting: the largest |entry| of column k at or below row k. */
        int p = k;
        dtn_real_t big = DTN_FABS(lu[k * n + k]);
        for (int i = k + 1; i < n; ++i) {
            const dtn_real_t v = DTN_FABS(lu[i * n + k]);
            if (v > big) {
                big = v;
                p = i;
            }
        }
        if (!(big > DTN_R(0.0)) || !DTN_ISFINITE(big)) {
            return DTN_ERR_RANGE;
        }
        if (p != k) {
            for (int j = 0; j < n; ++j) {
                dtn_real_t t = lu[k * n + j];
                lu[k * n + j] = lu[p * n + j];
                lu[p * n + j] = t;
                t = r[k * n + j];
                r[k * n + j] = r[p * n + j];
                r[p * n + j] = t;
            }
        }
        const dtn_real_t inv = DTN_R(1.0) / lu[k * n + k];
        for (int i = k + 1; i < n; ++i) {
            const dtn_real_t f = lu[i * n + k] * inv;
            lu[i * n + k] = f;
            for (int j = k + 1; j < n; ++j) {
                lu[i * n + j] -= f * lu[k * n + j];
            }
            for (int j = 0; j < n; ++j) {
                r[i * n + j] -= f * r[k * n + j];
            }
        }
    }
    /* Back substitution, one right-hand side column at a time. */
    for (int c = 0; c < n; ++c) {
        for (int i = n - 1; i >= 0; --i) {
            dtn_real_t s = r[i * n + c];
            for (int j = i + 1; j < n; ++j) {
                s -= lu[i * n + j] * r[j * n + c];
            }
            r[i * n + c] = s / lu[i * n + i];
        }
    }
    memcpy(x, r, sizeof(dtn_real_t) * (size_t)(n * n));
    return DTN_OK;
}

bool dtn_mat_cholesky(const dtn_real_t *a, dtn_real_t *l, int n)
{
    for (int i = 0; i < n * n; ++i) {
        l[i] = DTN_R(0.0);
    }
    for (int j = 0; j < n; ++j) {
        dtn_real_t d = a[j * n + j];
        for (int k = 0; k < j; ++k) {
            d -= l[j * n + k] * l[j * n + k];
        }
        if (!(d > DTN_R(0.0)) || !DTN_ISFINITE(d)) {
            return false;
        }
        const dtn_real_t ljj = DTN_SQRT(d);
        l[j * n + j] = ljj;
        for (int i = j + 1; i < n; ++i) {
            dtn_real_t s = a[i * n + j];
            for (int k = 0; k < j; ++k) {
                s -= l[i * n + k] * l[j * n + k];
            }
            l[i * n + j] = s / ljj;
        }
    }
    return true;
}

dtn_status_t dtn_mat_expm(const dtn_real_t *a, dtn_real_t *out, int n, int *squarings)
{
    if (squarings != NULL) {
        *squarings = 0;
    }
    if (n < 1 || n > DTN_MAT_MAX) {
        return DTN_ERR_RANGE;
    }
    dtn_real_t norm = dtn_mat_norm1(a, n);
    if (!DTN_ISFINITE(norm)) {
        dtn_mat_identity(out, n);
        return DTN_ERR_INPUT;
    }
    /* Smallest s with ||a||_1 / 2^s <= 1/2 (bounded by DTN_EXPM_MAX_SQUARINGS). */
    int s = 0;
    dtn_real_t scale = DTN_R(1.0);
    while (norm * scale > DTN_R(0.5)) {
        if (s == DTN_EXPM_MAX_SQUARINGS) {
            dtn_mat_identity(out, n);
            return DTN_ERR_RANGE;
        }
        scale *= DTN_R(0.5);
        ++s;
    }
    const int nn = n * n;
    dtn_real_t x[DTN_MAT_MAX * DTN_MAT_MAX];
    dtn_real_t x2[DTN_MAT_MAX * DTN_MAT_MAX];
    dtn_real_t x4[DTN_MAT_MAX * DTN_MAT_MAX];
    dtn_real_t x6[DTN_MAT_MAX * DTN_MAT_MAX];
    dtn_real_t ev[DTN_MAT_MAX * DTN_MAT_MAX];
    dtn_real_t od[DTN_MAT_MAX * DTN_MAT_MAX];
    dtn_real_t num[DTN_MAT_MAX * DTN_MAT_MAX];
    dtn_real_t den[DTN_MAT_MAX * DTN_MAT_MAX];
    for (int i = 0; i < nn; ++i) {
        x[i] = a[i] * scale;
    }
    dtn_mat_mul(x, x, x2, n);
    dtn_mat_mul(x2, x2, x4, n);
    dtn_mat_mul(x4, x2, x6, n);
    /* [6/6] Pade: N(X) = sum c_j X^j, D(X) = N(-X), c_j = (12-j)! 6! / (12! j! (6-j)!):
     * 1, 1/2, 5/44, 1/66, 1/792, 1/15840, 1/665280. Even part E and odd part O:
     * N = E + O, D = E - O, O = X (c1 I + c3 X^2 + c5 X^4). */
    const dtn_real_t c1 = DTN_R(0.5);
    const dtn_real_t c2 = DTN_R(5.0) / DTN_R(44.0);
    const dtn_real_t c3 = DTN_R(1.0) / DTN_R(66.0);
    const dtn_real_t c4 = DTN_R(1.0) / DTN_R(792.0);
    const dtn_real_t c5 = DTN_R(1.0) / DTN_R(15840.0);
    const dtn_real_t c6 = DTN_R(1.0) / DTN_R(665280.0);
    for (int i = 0; i < nn; ++i) {
        ev[i] = c2 * x2[i] + c4 * x4[i] + c6 * x6[i];
        num[i] = c3 * x2[i] + c5 * x4[i]; /* odd-part bracket, c1 I added below */
    }
    for (int i = 0; i < n; ++i) {
        ev[i * n + i] += DTN_R(1.0);
        num[i * n + i] += c1;
    }
    dtn_mat_mul(x, num, od, n);
    for (int i = 0; i < nn; ++i) {
        num[i] = ev[i] + od[i];
        den[i] = ev[i] - od[i];
    }
    /* For ||X||_1 <= 1/2, D(X) is far from singular (||D^-1|| < 1.3), so the solve is
     * well conditioned; a failure here means non-finite entries slipped through. */
    if (dtn_mat_solve(den, num, out, n) != DTN_OK) {
        dtn_mat_identity(out, n);
        return DTN_ERR_RANGE;
    }
    for (int k = 0; k < s; ++k) {
        dtn_mat_mul(out, out, x, n);
        memcpy(out, x, sizeof(dtn_real_t) * (size_t)nn);
    }
    if (squarings != NULL) {
        *squarings = s;
    }
    return DTN_OK;
}
