/* Detune firmware — what the L1 adaptive speed and heading laws share: D(s), Proj, the Lyapunov solution. */
#include "detune/l1_adaptive.h"

#include <stddef.h>

#include "../math/param_check.h"
#include "detune/angle.h"
#include "detune/rate_limiter.h"

/* ---- shared helpers ------------------------------------------------------ */

dtn_real_t dtn_l1_proj(dtn_real_t th, dtn_real_t y, dtn_real_t lo, dtn_real_t hi, dtn_real_t eps)
{
    const dtn_real_t c = DTN_R(0.5) * (lo + hi);
    const dtn_real_t hw = DTN_R(0.5) * (hi - lo);
    if (!(hw > DTN_R(0.0))) {
        return DTN_R(0.0);
    }
    const dtn_real_t hin = (DTN_R(1.0) - eps) * hw;
    const dtn_real_t d = th - c;
    const dtn_real_t f = (d * d - hin * hin) / (hw * hw - hin * hin);
    /* Hovakimyan and Cao, Definition B.3, for one scalar: the gradient of f
     * is 2 d / (h^2 - h_in^2), so "y points outwards" is y d > 0. */
    if (f > DTN_R(0.0) && y * d > DTN_R(0.0)) {
        const dtn_real_t g = DTN_R(1.0) - f;
        return y * (g > DTN_R(0.0) ? g : DTN_R(0.0));
    }
    return y;
}

void dtn_l1_lyapunov2(dtn_real_t a1, dtn_real_t a2, dtn_real_t q, dtn_real_t p[2][2])
{
    /* A^T P + P A = -q I with A = [0 1; a1 a2], P = [p1 p2; p2 p3]:
     *   (1,1): 2 a1 p2 = -q;  (2,2): 2 (p2 + a2 p3) = -q;  (1,2): a1 p3 + p1 + a2 p2 = 0. */
    const dtn_real_t p2 = -q / (DTN_R(2.0) * a1);
    const dtn_real_t p3 = (-DTN_R(0.5) * q - p2) / a2;
    const dtn_real_t p1 = -a1 * p3 - a2 * p2;
    p[0][0] = p1;
    p[0][1] = p2;
    p[1][0] = p2;
    p[1][1] = p3;
}

void dtn_l1_filter_init(dtn_l1_filter_t *f, dtn_real_t w0, dtn_real_t wn, dtn_real_t dt)
{
    /* Exact ZOH of x' = [0 1; 0 -wn] x + [0 1]^T e. */
    const dtn_real_t e = DTN_EXP(-wn * dt);
    const dtn_real_t g = (DTN_R(1.0) - e) / wn;
    f->phi[0][0] = DTN_R(1.0);
    f->phi[0][1] = g;
    f->phi[1][0] = DTN_R(0.0);
    f->phi[1][1] = e;
    f->gam[0] = (dt - g) / wn;
    f->gam[1] = g;
    f->c[0] = w0;
    f->c[1] = DTN_R(1.0);
    f->x[0] = DTN_R(0.0);
    f->x[1] = DTN_R(0.0);
}

dtn_real_t dtn_l1_filter_out(const dtn_l1_filter_t *f)
{
    return f->c[0] * f->x[0] + f->c[1] * f->x[1];
}

/* The state after one step with input e (phi[1][0] = 0: D(s)'s pole at 0). */
void dtn_l1_filter_next(const dtn_l1_filter_t *f, dtn_real_t e, dtn_real_t x[2])
{
    x[0] = f->phi[0][0] * f->x[0] + f->phi[0][1] * f->x[1] + f->gam[0] * e;
    x[1] = f->phi[1][1] * f->x[1] + f->gam[1] * e;
}

void dtn_l1_filter_step(dtn_l1_filter_t *f, dtn_real_t e)
{
    dtn_real_t x[2];
    dtn_l1_filter_next(f, e, x);
    f->x[0] = dtn_clip_big(x[0]);
    f->x[1] = dtn_clip_big(x[1]);
}

/* Is the discrete loop x+ = (Phi - g k Gamma C) x stable (Jury, 2x2)? */
bool dtn_l1_loop_stable(const dtn_l1_filter_t *f, dtn_real_t gk)
{
    const dtn_real_t m00 = f->phi[0][0] - gk * f->gam[0] * f->c[0];
    const dtn_real_t m01 = f->phi[0][1] - gk * f->gam[0] * f->c[1];
    const dtn_real_t m10 = f->phi[1][0] - gk * f->gam[1] * f->c[0];
    const dtn_real_t m11 = f->phi[1][1] - gk * f->gam[1] * f->c[1];
    const dtn_real_t tr = m00 + m11, det = m00 * m11 - m01 * m10;
    return DTN_FABS(det) < DTN_R(1.0) && DTN_FABS(tr) < DTN_R(1.0) + det;
}

dtn_real_t dtn_l1_clamp_estimate(dtn_real_t x, dtn_real_t lo, dtn_real_t hi, bool *at)
{
    const dtn_real_t y = dtn_saturate(x, lo, hi);
    if (y <= lo || y >= hi) {
        *at = true;
    }
    return y;
}
