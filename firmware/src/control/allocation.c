/* Detune firmware — control allocation (7.32)-(7.40). */
#include "detune/allocation.h"

#include <stddef.h>

#include "../math/param_check.h"
#include "detune/angle.h"
#include "detune/rate_limiter.h"

/* Relative size below which an effectiveness is rounding noise of cos/sin
 * at a multiple of pi/2 (about 100 ulps of 1 in either precision). */
#ifdef DTN_REAL_IS_FLOAT
#define ALLOC_ROUNDING DTN_R(1.0e-5)
#else
#define ALLOC_ROUNDING DTN_R(1.0e-12)
#endif

void dtn_allocation_default_params(dtn_allocation_params_t *p)
{
    if (p == NULL) {
        return;
    }
    p->dt = DTN_R(0.1);
    p->w_u = DTN_R(1.0);
    p->w_psi = DTN_R(1.0);
    p->du_pref = DTN_R(0.0);
    p->dpsi_pref = DTN_R(0.0);
    p->u_min = DTN_R(3.0);
    p->u_max = DTN_R(12.0);
    p->psi_dev_max = DTN_R(0.43633231299858238); /* 25 deg */
    p->du_max = DTN_R(1.0);
    p->dpsi_max = DTN_R(0.17453292519943295); /* 10 deg */
    p->u_rate_max = DTN_R(0.02);
    p->psi_rate_max = DTN_R(3.4906585039886591e-3); /* 0.2 deg/s */
    p->max_iter = 10;
}

dtn_status_t dtn_allocation_init(dtn_allocation_state_t *state, const dtn_allocation_params_t *p)
{
    if (state == NULL || p == NULL) {
        return DTN_ERR_NULL;
    }
    dtn_status_t st = dtn_check_dt(p->dt);
    if (st != DTN_OK) {
        return st;
    }
    const dtn_real_t v[] = {p->w_u,         p->w_psi,  p->du_pref,  p->dpsi_pref,  p->u_min,       p->u_max,
                            p->psi_dev_max, p->du_max, p->dpsi_max, p->u_rate_max, p->psi_rate_max};
    st = dtn_check_finite(v, (int)(sizeof v / sizeof v[0]));
    if (st != DTN_OK) {
        return st;
    }
    if (!(p->w_u > DTN_R(0.0)) || !(p->w_psi > DTN_R(0.0)) || p->u_min < DTN_R(0.0) || p->u_max > DTN_R(100.0) ||
        p->psi_dev_max < DTN_R(0.0) || !(p->psi_dev_max < DTN_PI) || !(p->du_max > DTN_R(0.0)) ||
        !(p->dpsi_max > DTN_R(0.0)) || p->dpsi_max > DTN_R(0.5) * DTN_PI || !(p->u_rate_max > DTN_R(0.0)) ||
        !(p->psi_rate_max > DTN_R(0.0)) || p->max_iter < 1 || p->max_iter > 100 || DTN_FABS(p->du_pref) > p->du_max ||
        DTN_FABS(p->dpsi_pref) > p->dpsi_max) {
        return DTN_ERR_RANGE;
    }
    if (!(p->u_min < p->u_max)) {
        return DTN_ERR_ORDER;
    }
    state->u_d = DTN_R(0.0);
    state->psi_d = DTN_R(0.0);
    state->psi_ref = DTN_R(0.0);
    state->du_step = p->u_rate_max * p->dt;
    state->dpsi_step = p->psi_rate_max * p->dt;
    state->primed = false;
    return DTN_OK;
}

void dtn_allocation_reset(dtn_allocation_state_t *state, dtn_real_t u_d, dtn_real_t psi_d, dtn_real_t psi_ref)
{
    if (state == NULL || !DTN_ISFINITE(u_d) || !DTN_ISFINITE(psi_d) || !DTN_ISFINITE(psi_ref)) {
        return;
    }
    state->u_d = dtn_clip_big(u_d);
    state->psi_d = dtn_wrap_pi(psi_d);
    state->psi_ref = dtn_wrap_pi(psi_ref);
    state->primed = true;
}

/* The box of one variable: [a, b] = absolute limits clipped into the trust
 * region +-t, then intersected with the rate interval [r - s, r + s]; when
 * they do not meet, the point of the rate interval closest to [a, b]. */
static void box(dtn_real_t abs_lo, dtn_real_t abs_hi, dtn_real_t t, dtn_real_t r, dtn_real_t s, dtn_real_t *lo,
                dtn_real_t *hi)
{
    const dtn_real_t a = dtn_saturate(abs_lo, -t, t);
    const dtn_real_t b = dtn_saturate(abs_hi, -t, t);
    const dtn_real_t rl = r - s, rh = r + s;
    dtn_real_t l = a > rl ? a : rl;
    dtn_real_t h = b < rh ? b : rh;
    if (l > h) {
        l = (rh < a) ? rh : rl;
        h = l;
    }
    *lo = l;
    *hi = h;
}

dtn_status_t dtn_allocation_step(dtn_allocation_state_t *state, const dtn_allocation_params_t *p, const dtn_sea_t *sea,
                                 dtn_real_t omega_e_d, dtn_real_t u, dtn_real_t psi, dtn_allocation_output_t *out)
{
    if (state == NULL || p == NULL || sea == NULL || out == NULL) {
        return DTN_ERR_NULL;
    }
    if (!DTN_ISFINITE(omega_e_d) || !DTN_ISFINITE(u) || !DTN_ISFINITE(psi) || !DTN_ISFINITE(sea->omega_0) ||
        !DTN_ISFINITE(sea->gravity) || !DTN_ISFINITE(sea->wave_direction) || !(sea->omega_0 > DTN_R(0.0)) ||
        !(sea->gravity > DTN_R(0.0))) {
        out->speed_setpoint = state->u_d;
        out->heading_setpoint = state->psi_d;
        out->du = DTN_R(0.0);
        out->dpsi = DTN_R(0.0);
        return DTN_ERR_INPUT;
    }
    u = dtn_saturate(u, DTN_R(0.0), DTN_R(2.0) * p->u_max);
    psi = dtn_wrap_pi(psi);
    omega_e_d = dtn_saturate(omega_e_d, DTN_R(-100.0), DTN_R(100.0));
    if (!state->primed) {
        dtn_allocation_reset(state, u, psi, psi);
    }
    const dtn_real_t kw = dtn_wave_number(sea);
    const dtn_real_t rel = sea->wave_direction - psi;
    const dtn_real_t c = DTN_COS(rel), s = DTN_SIN(rel);
    /* (7.33): tau_v = -(g / omega_0^2) (omega_e,d - omega_e(u, psi)). */
    const dtn_real_t tau = -(omega_e_d - dtn_encounter_frequency(sea, u, psi)) / kw;

    dtn_sls_problem_t pr;
    pr.n = 2;
    pr.b[0] = c; /* (7.36) */
    pr.b[1] = s * u;
    /* cos and sin at an exact multiple of pi/2 (head, following, beam seas)
     * are 1e-16 (1e-7 in float) instead of 0; step 1 would act on that rounding noise (e.g.
     * turn at the full rate in exact head seas), so an effectiveness below
     * ALLOC_ROUNDING of the other is set to zero. */
    if (DTN_FABS(pr.b[1]) < ALLOC_ROUNDING * DTN_FABS(pr.b[0])) {
        pr.b[1] = DTN_R(0.0);
    } else if (DTN_FABS(pr.b[0]) < ALLOC_ROUNDING * DTN_FABS(pr.b[1])) {
        pr.b[0] = DTN_R(0.0);
    }
    pr.v = dtn_saturate(tau, DTN_R(-1.0e6), DTN_R(1.0e6));
    pr.w[0] = p->w_u;
    pr.w[1] = p->w_psi;
    pr.x_d[0] = p->du_pref;
    pr.x_d[1] = p->dpsi_pref;
    box(p->u_min - u, p->u_max - u, p->du_max, state->u_d - u, state->du_step, &pr.lo[0], &pr.hi[0]);
    const dtn_real_t dev = dtn_angle_diff(psi, state->psi_ref); /* psi - psi_ref */
    box(-p->psi_dev_max - dev, p->psi_dev_max - dev, p->dpsi_max, dtn_angle_diff(state->psi_d, psi), state->dpsi_step,
        &pr.lo[1], &pr.hi[1]);
    for (int i = 2; i < DTN_SLS_MAX_N; ++i) {
        pr.b[i] = pr.w[i] = pr.x_d[i] = pr.lo[i] = pr.hi[i] = DTN_R(0.0);
    }
    /* x_d outside the box is projected by the solver. */
    dtn_sls_result_t r;
    const dtn_status_t st = dtn_sls_solve(&pr, p->max_iter, &r);
    if (st != DTN_OK) { /* cannot happen for finite, ordered data; hold */
        out->speed_setpoint = state->u_d;
        out->heading_setpoint = state->psi_d;
        out->du = DTN_R(0.0);
        out->dpsi = DTN_R(0.0);
        return DTN_ERR_INPUT;
    }
    state->u_d = u + r.x[0];                  /* (7.37) */
    state->psi_d = dtn_wrap_pi(psi + r.x[1]); /* (7.38) */

    out->speed_setpoint = state->u_d;
    out->heading_setpoint = state->psi_d;
    out->du = r.x[0];
    out->dpsi = r.x[1];
    out->tau_v = pr.v;
    out->tau_achieved = r.v_achieved;
    out->omega_e_planned = dtn_encounter_frequency(sea, state->u_d, state->psi_d);
    out->iterations = r.iterations;
    out->max_iter_hit = r.max_iter_hit;
    out->speed_limited = (r.x[0] <= pr.lo[0] || r.x[0] >= pr.hi[0]);
    out->heading_limited = (r.x[1] <= pr.lo[1] || r.x[1] >= pr.hi[1]);
    out->infeasible = DTN_FABS(r.v_achieved - pr.v) > DTN_R(1.0e-6) * (DTN_FABS(pr.v) + DTN_R(1.0));
    return DTN_OK;
}

dtn_status_t dtn_allocation_reachable(const dtn_allocation_params_t *p, const dtn_sea_t *sea, dtn_real_t psi_ref,
                                      dtn_real_t *omega_e_min, dtn_real_t *omega_e_max)
{
    if (p == NULL || sea == NULL || omega_e_min == NULL || omega_e_max == NULL) {
        return DTN_ERR_NULL;
    }
    if (!DTN_ISFINITE(psi_ref) || !DTN_ISFINITE(sea->omega_0) || !DTN_ISFINITE(sea->gravity) ||
        !DTN_ISFINITE(sea->wave_direction) || !(sea->gravity > DTN_R(0.0))) {
        return DTN_ERR_INPUT;
    }
    /* Range of c = cos(beta_w - psi) for psi in [psi_ref - d, psi_ref + d]:
     * the angle x = beta_w - psi sweeps [x0 - d, x0 + d]; cos is extreme at
     * the ends or at x = 0 (max 1) or x = pi (min -1) inside. */
    const dtn_real_t x0 = dtn_wrap_pi(sea->wave_direction - psi_ref);
    const dtn_real_t d = p->psi_dev_max;
    dtn_real_t cmin = DTN_COS(x0 - d), cmax = cmin;
    const dtn_real_t c2 = DTN_COS(x0 + d);
    cmin = c2 < cmin ? c2 : cmin;
    cmax = c2 > cmax ? c2 : cmax;
    if (DTN_FABS(x0) <= d) {
        cmax = DTN_R(1.0);
    }
    if (DTN_PI - DTN_FABS(x0) <= d) {
        cmin = DTN_R(-1.0);
    }
    /* omega_e = omega_0 - k_w u c is linear in u c; u c ranges over the
     * products of the end points. */
    const dtn_real_t kw = dtn_wave_number(sea);
    const dtn_real_t uc[4] = {p->u_min * cmin, p->u_min * cmax, p->u_max * cmin, p->u_max * cmax};
    dtn_real_t lo = uc[0], hi = uc[0];
    for (int i = 1; i < 4; ++i) {
        lo = uc[i] < lo ? uc[i] : lo;
        hi = uc[i] > hi ? uc[i] : hi;
    }
    *omega_e_min = sea->omega_0 - kw * hi;
    *omega_e_max = sea->omega_0 - kw * lo;
    return DTN_OK;
}
