/* Detune firmware — L1 adaptive heading controller (7.65)-(7.74). */
#include "detune/l1_heading.h"

#include <stddef.h>

#include "../math/param_check.h"
#include "detune/angle.h"
#include "detune/rate_limiter.h"

/* ---- heading ------------------------------------------------------------- */

void dtn_l1_heading_default_params(dtn_l1_heading_params_t *p)
{
    if (p == NULL) {
        return;
    }
    p->dt = DTN_R(0.1);
    p->substeps = 10;
    p->a_m1 = DTN_R(-0.01);
    p->a_m2 = DTN_R(-0.14);
    p->gamma = DTN_R(100.0);
    p->q = DTN_R(1.0e-3);
    p->k = DTN_R(2500.0);
    p->omega_0 = DTN_R(0.0667);
    p->omega_n = DTN_R(0.2);
    p->theta_min[0] = DTN_R(-0.1);
    p->theta_max[0] = DTN_R(0.1);
    p->theta_min[1] = DTN_R(-0.5);
    p->theta_max[1] = DTN_R(0.5);
    p->sigma_min = DTN_R(-0.01);
    p->sigma_max = DTN_R(0.01);
    p->omega_min = DTN_R(0.0);
    p->omega_max = DTN_R(5.0e-3);
    p->theta0[0] = DTN_R(0.0);
    p->theta0[1] = DTN_R(0.0);
    p->sigma0 = DTN_R(0.0);
    p->omega0 = DTN_R(0.0);
    p->proj_eps = DTN_R(0.1);
    p->delta_max = DTN_R(0.61086523819801535); /* 35 deg */
    p->delta_rate_max = DTN_R(1.0);            /* rad/s: no gear limit, the loop of Section 7.5.3 (see the header) */
    p->yaw_rate_max = DTN_R(1.0);
    p->use_rudder_feedback = false;
}

static dtn_status_t heading_check(const dtn_l1_heading_params_t *p)
{
    dtn_status_t st = dtn_check_dt(p->dt);
    if (st != DTN_OK) {
        return st;
    }
    const dtn_real_t v[] = {p->a_m1,
                            p->a_m2,
                            p->gamma,
                            p->q,
                            p->k,
                            p->omega_0,
                            p->omega_n,
                            p->theta_min[0],
                            p->theta_max[0],
                            p->theta_min[1],
                            p->theta_max[1],
                            p->sigma_min,
                            p->sigma_max,
                            p->omega_min,
                            p->omega_max,
                            p->theta0[0],
                            p->theta0[1],
                            p->sigma0,
                            p->omega0,
                            p->proj_eps,
                            p->delta_max,
                            p->delta_rate_max,
                            p->yaw_rate_max};
    st = dtn_check_finite(v, (int)(sizeof v / sizeof v[0]));
    if (st != DTN_OK) {
        return st;
    }
    if (p->substeps < 1 || p->substeps > 1000 || !(p->a_m1 < DTN_R(0.0)) || !(p->a_m2 < DTN_R(0.0)) ||
        !(p->gamma > DTN_R(0.0)) || !(p->q > DTN_R(0.0)) || !(p->k > DTN_R(0.0)) || !(p->omega_0 > DTN_R(0.0)) ||
        !(p->omega_n > DTN_R(0.0)) || !(p->proj_eps > DTN_R(0.0)) || !(p->proj_eps < DTN_R(1.0)) ||
        p->omega_min < DTN_R(0.0) || !(p->delta_max > DTN_R(0.0)) || p->delta_max > DTN_R(1.5707963267948966) ||
        !(p->delta_rate_max > DTN_R(0.0)) || !(p->yaw_rate_max > DTN_R(0.0))) {
        return DTN_ERR_RANGE;
    }
    if (!(p->theta_min[0] < p->theta_max[0]) || !(p->theta_min[1] < p->theta_max[1]) ||
        !(p->sigma_min < p->sigma_max) || !(p->omega_min < p->omega_max)) {
        return DTN_ERR_ORDER;
    }
    for (int i = 0; i < 2; ++i) {
        if (p->theta0[i] < p->theta_min[i] || p->theta0[i] > p->theta_max[i]) {
            return DTN_ERR_RANGE;
        }
    }
    if (p->sigma0 < p->sigma_min || p->sigma0 > p->sigma_max || p->omega0 < p->omega_min || p->omega0 > p->omega_max) {
        return DTN_ERR_RANGE;
    }
    return DTN_OK;
}

dtn_status_t dtn_l1_heading_init(dtn_l1_heading_state_t *s, const dtn_l1_heading_params_t *p)
{
    if (s == NULL || p == NULL) {
        return DTN_ERR_NULL;
    }
    dtn_status_t st = heading_check(p);
    if (st != DTN_OK) {
        return st;
    }
    dtn_l1_lyapunov2(p->a_m1, p->a_m2, p->q, s->p);
    s->pb[0] = s->p[0][1]; /* P B, B = [0 1]^T */
    s->pb[1] = s->p[1][1];
    s->k_g = -p->a_m1; /* -1/(C^T A_m^-1 B), A_m^-1 B = [1/a_m1, 0]^T */
    s->h = p->dt / (dtn_real_t)p->substeps;
    dtn_l1_filter_init(&s->d, p->omega_0, p->omega_n, p->dt);
    s->filter_b = -p->k * (s->d.c[0] * s->d.gam[0] + s->d.c[1] * s->d.gam[1]); /* < 0: gam, c > 0 */
    /* The loop delta -> eta has gain omegah in [omega_min, omega_max]; the
     * Jury conditions are affine in it, so the end points decide. */
    if (!dtn_l1_loop_stable(&s->d, p->omega_max * p->k) ||
        (p->omega_min > DTN_R(0.0) && !dtn_l1_loop_stable(&s->d, p->omega_min * p->k))) {
        return DTN_ERR_TIME_SCALE;
    }
    /* Adaptation frequency ~ sqrt(Gamma |PB| |reg|^2), reg = [1, psi, r, delta]
     * with |psi| <= pi. */
    const dtn_real_t reg2 =
        DTN_R(1.0) + DTN_PI * DTN_PI + p->yaw_rate_max * p->yaw_rate_max + p->delta_max * p->delta_max;
    const dtn_real_t pbn = DTN_FABS(s->pb[0]) + DTN_FABS(s->pb[1]);
    if (p->gamma * pbn * reg2 * s->h * s->h > DTN_R(1.0)) {
        return DTN_ERR_TIME_SCALE;
    }
    s->x_hat[0] = s->x_hat[1] = DTN_R(0.0);
    s->theta_hat[0] = p->theta0[0];
    s->theta_hat[1] = p->theta0[1];
    s->sigma_hat = p->sigma0;
    s->omega_hat = p->omega0;
    s->delta = DTN_R(0.0);
    s->psi_origin = DTN_R(0.0);
    s->primed = false;
    return DTN_OK;
}

void dtn_l1_heading_reset(dtn_l1_heading_state_t *s, const dtn_l1_heading_params_t *p, dtn_real_t psi_origin,
                          dtn_real_t psi)
{
    if (s == NULL || p == NULL || !DTN_ISFINITE(psi_origin) || !DTN_ISFINITE(psi)) {
        return;
    }
    s->psi_origin = dtn_wrap_pi(psi_origin);
    s->x_hat[0] = dtn_angle_diff(psi, s->psi_origin);
    s->x_hat[1] = DTN_R(0.0);
    s->theta_hat[0] = p->theta0[0];
    s->theta_hat[1] = p->theta0[1];
    s->sigma_hat = p->sigma0;
    s->omega_hat = p->omega0;
    s->d.x[0] = s->d.x[1] = DTN_R(0.0);
    s->delta = DTN_R(0.0);
    s->primed = true;
}

dtn_status_t dtn_l1_heading_step(dtn_l1_heading_state_t *s, const dtn_l1_heading_params_t *p, dtn_real_t psi_d,
                                 dtn_real_t psi, dtn_real_t r, dtn_real_t delta_meas, dtn_l1_heading_output_t *out)
{
    if (s == NULL || p == NULL || out == NULL) {
        return DTN_ERR_NULL;
    }
    if (!DTN_ISFINITE(psi_d) || !DTN_ISFINITE(psi) || !DTN_ISFINITE(r) ||
        (p->use_rudder_feedback && !DTN_ISFINITE(delta_meas))) {
        out->rudder_setpoint = s->delta;
        return DTN_ERR_INPUT;
    }
    if (!s->primed) {
        dtn_l1_heading_reset(s, p, psi, psi);
    }
    const dtn_real_t x[2] = {dtn_angle_diff(psi, s->psi_origin), dtn_saturate(r, -p->yaw_rate_max, p->yaw_rate_max)};
    const dtn_real_t xd = dtn_angle_diff(psi_d, s->psi_origin);

    /* Control law (7.72) with the steering gear inside D(s): the filter
     * output delta_k = -k c^T x_k was planned last step to lie within the
     * rudder limit and within delta_rate_max dt of delta_(k-1) (the clamp
     * below only removes rounding), so the rudder the law asks for is one
     * the gear can follow, and eta carries the rudder actually commanded. */
    const dtn_real_t step_max = p->delta_rate_max * p->dt;
    const dtn_real_t cmd = -p->k * dtn_l1_filter_out(&s->d);
    const dtn_real_t delta_cmd =
        dtn_saturate(dtn_saturate(cmd, s->delta - step_max, s->delta + step_max), -p->delta_max, p->delta_max);
    /* The rudder that drives the predictor and the regressor of omegah: the
     * commanded one, or with rudder feedback the rudder indicator (servo lag
     * (7.54) and the gear's own rate limit then enter the predictor as they
     * are, not as an error the estimates must absorb). */
    const dtn_real_t delta = p->use_rudder_feedback
                                 ? dtn_saturate(delta_meas, -DTN_R(2.0) * p->delta_max, DTN_R(2.0) * p->delta_max)
                                 : delta_cmd;
    s->delta = delta_cmd;
    const dtn_real_t e =
        s->omega_hat * delta_cmd + s->theta_hat[0] * x[0] + s->theta_hat[1] * x[1] + s->sigma_hat - s->k_g * xd;
    /* delta_(k+1) = a + b e is affine in the filter input (b = -k c^T Gamma
     * < 0): e is clamped to the interval that keeps delta_(k+1) inside the
     * rudder limit and the rate window around delta_k. This is the
     * anti-windup: the filter never integrates a rudder the gear cannot give. */
    dtn_real_t free_next[2];
    dtn_l1_filter_next(&s->d, DTN_R(0.0), free_next);
    const dtn_real_t a = -p->k * (s->d.c[0] * free_next[0] + s->d.c[1] * free_next[1]);
    const dtn_real_t lo = dtn_saturate(delta_cmd - step_max, -p->delta_max, p->delta_max);
    const dtn_real_t hi = dtn_saturate(delta_cmd + step_max, -p->delta_max, p->delta_max);
    const dtn_real_t e_c = dtn_saturate(e, (hi - a) / s->filter_b, (lo - a) / s->filter_b);
    dtn_l1_filter_step(&s->d, e_c);
    const bool limited = (e_c != e);

    /* Predictor (7.67) and adaptation (7.69)-(7.71) over [t_k, t_k + dt]. */
    bool at = false;
    const dtn_real_t g = p->gamma;
    for (int32_t j = 0; j < p->substeps; ++j) {
        const dtn_real_t sx = s->pb[0] * (s->x_hat[0] - x[0]) + s->pb[1] * (s->x_hat[1] - x[1]);
        for (int i = 0; i < 2; ++i) {
            s->theta_hat[i] = dtn_l1_clamp_estimate(
                s->theta_hat[i] +
                    s->h * g * dtn_l1_proj(s->theta_hat[i], -sx * x[i], p->theta_min[i], p->theta_max[i], p->proj_eps),
                p->theta_min[i], p->theta_max[i], &at);
        }
        s->sigma_hat = dtn_l1_clamp_estimate(
            s->sigma_hat + s->h * g * dtn_l1_proj(s->sigma_hat, -sx, p->sigma_min, p->sigma_max, p->proj_eps),
            p->sigma_min, p->sigma_max, &at);
        s->omega_hat = dtn_l1_clamp_estimate(
            s->omega_hat + s->h * g * dtn_l1_proj(s->omega_hat, -sx * delta, p->omega_min, p->omega_max, p->proj_eps),
            p->omega_min, p->omega_max, &at);
        const dtn_real_t acc = p->a_m1 * s->x_hat[0] + p->a_m2 * s->x_hat[1] + s->omega_hat * delta +
                               s->theta_hat[0] * x[0] + s->theta_hat[1] * x[1] + s->sigma_hat;
        s->x_hat[1] = dtn_clip_big(s->x_hat[1] + s->h * acc);
        s->x_hat[0] = dtn_clip_big(s->x_hat[0] + s->h * s->x_hat[1]);
    }

    out->rudder_setpoint = delta_cmd;
    out->psi_hat = dtn_wrap_pi(s->x_hat[0] + s->psi_origin);
    out->r_hat = s->x_hat[1];
    out->theta_hat[0] = s->theta_hat[0];
    out->theta_hat[1] = s->theta_hat[1];
    out->sigma_hat = s->sigma_hat;
    out->omega_hat = s->omega_hat;
    out->saturated = limited || DTN_FABS(delta_cmd) >= p->delta_max;
    out->estimate_at_bound = at;
    return DTN_OK;
}
