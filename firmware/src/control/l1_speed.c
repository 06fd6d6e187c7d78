/* Detune firmware — L1 adaptive speed controller (7.56)-(7.64). */
#include "detune/l1_speed.h"

#include <stddef.h>

#include "../math/param_check.h"
#include "detune/angle.h"
#include "detune/rate_limiter.h"

/* ---- speed --------------------------------------------------------------- */

void dtn_l1_speed_default_params(dtn_l1_speed_params_t *p)
{
    if (p == NULL) {
        return;
    }
    p->dt = DTN_R(0.1);
    p->substeps = 10;
    dtn_ship_model_default(&p->ship);
    p->n_min = DTN_R(0.0);
    p->n_max = DTN_R(2.5);
    p->a_m = DTN_R(-0.05);
    p->gamma = DTN_R(1.0e8);
    p->q = DTN_R(1.0e6);
    p->k = DTN_R(3.0);
    p->omega_0 = DTN_R(0.0167);
    p->omega_n = DTN_R(0.05);
    p->theta_min = DTN_R(-3.0e5);
    p->theta_max = DTN_R(3.0e5);
    p->sigma_min = DTN_R(-3.0e6);
    p->sigma_max = DTN_R(3.0e6);
    p->theta0 = DTN_R(0.0);
    p->sigma0 = DTN_R(0.0);
    p->proj_eps = DTN_R(0.1);
    p->u_abs_max = DTN_R(20.0);
    p->use_shaft_feedback = true;
}

static dtn_status_t speed_check(const dtn_l1_speed_params_t *p)
{
    dtn_status_t st = dtn_check_dt(p->dt);
    if (st != DTN_OK) {
        return st;
    }
    st = dtn_ship_model_check(&p->ship);
    if (st != DTN_OK) {
        return st;
    }
    const dtn_real_t v[] = {p->n_min,   p->n_max,   p->a_m,       p->gamma,     p->q,         p->k,
                            p->omega_0, p->omega_n, p->theta_min, p->theta_max, p->sigma_min, p->sigma_max,
                            p->theta0,  p->sigma0,  p->proj_eps,  p->u_abs_max};
    st = dtn_check_finite(v, (int)(sizeof v / sizeof v[0]));
    if (st != DTN_OK) {
        return st;
    }
    if (p->substeps < 1 || p->substeps > 1000 || p->n_min < DTN_R(0.0) || !(p->a_m < DTN_R(0.0)) ||
        !(p->gamma > DTN_R(0.0)) || !(p->q > DTN_R(0.0)) || !(p->k > DTN_R(0.0)) || !(p->omega_0 > DTN_R(0.0)) ||
        !(p->omega_n > DTN_R(0.0)) || !(p->proj_eps > DTN_R(0.0)) || !(p->proj_eps < DTN_R(1.0)) ||
        !(p->u_abs_max > DTN_R(0.0))) {
        return DTN_ERR_RANGE;
    }
    if (!(p->n_min < p->n_max) || !(p->theta_min < p->theta_max) || !(p->sigma_min < p->sigma_max)) {
        return DTN_ERR_ORDER;
    }
    if (p->theta0 < p->theta_min || p->theta0 > p->theta_max || p->sigma0 < p->sigma_min || p->sigma0 > p->sigma_max) {
        return DTN_ERR_RANGE;
    }
    return DTN_OK;
}

dtn_status_t dtn_l1_speed_init(dtn_l1_speed_state_t *s, const dtn_l1_speed_params_t *p)
{
    if (s == NULL || p == NULL) {
        return DTN_ERR_NULL;
    }
    dtn_status_t st = speed_check(p);
    if (st != DTN_OK) {
        return st;
    }
    const dtn_real_t mt = dtn_ship_model_surge_mass(&p->ship);
    s->a_sp = p->ship.x_u / mt;
    s->b_sp = DTN_R(1.0) / mt;
    s->k_g = -p->a_m / s->b_sp;                          /* -1/(a_m^-1 b_sp), (7.62) */
    s->tau_m_gain = -(s->a_sp - p->a_m) / s->b_sp;       /* tau_m = -(a_sp - a_m)/b_sp u */
    const dtn_real_t pl = p->q / (DTN_R(-2.0) * p->a_m); /* a_m P + P a_m = -q */
    s->gpb = p->gamma * pl * s->b_sp;
    s->h = p->dt / (dtn_real_t)p->substeps;
    dtn_l1_filter_init(&s->d, p->omega_0, p->omega_n, p->dt);
    /* The loop tau_a -> eta has unit gain (eta contains tau_a itself). */
    if (!dtn_l1_loop_stable(&s->d, p->k)) {
        return DTN_ERR_TIME_SCALE;
    }
    /* Adaptation frequency: u~' = a_m u~ + b (theta~ |u| + sigma~),
     * estimates' = -Gamma P b u~ reg: omega_a^2 ~ Gamma P b^2 (1 + u_max^2). */
    const dtn_real_t wa2 = s->gpb * s->b_sp * (DTN_R(1.0) + p->u_abs_max * p->u_abs_max);
    if (wa2 * s->h * s->h > DTN_R(1.0) || -p->a_m * s->h > DTN_R(1.0)) {
        return DTN_ERR_TIME_SCALE;
    }
    s->u_hat = DTN_R(0.0);
    s->theta_hat = p->theta0;
    s->sigma_hat = p->sigma0;
    s->tau_a = DTN_R(0.0);
    s->n_d = p->n_min;
    s->primed = false;
    return DTN_OK;
}

void dtn_l1_speed_reset(dtn_l1_speed_state_t *s, const dtn_l1_speed_params_t *p, dtn_real_t u, dtn_real_t thrust)
{
    if (s == NULL || p == NULL || !DTN_ISFINITE(u) || !DTN_ISFINITE(thrust)) {
        return;
    }
    u = dtn_saturate(u, -p->u_abs_max, p->u_abs_max);
    s->u_hat = u;
    s->theta_hat = p->theta0;
    s->sigma_hat = p->sigma0;
    /* At rest (e = 0) the filter output is omega_0 x_1; tau_a = -k omega_0 x_1. */
    s->tau_a = dtn_clip_big(thrust) - s->tau_m_gain * u;
    s->d.x[0] = -s->tau_a / (p->k * p->omega_0);
    s->d.x[1] = DTN_R(0.0);
    s->primed = true;
}

dtn_status_t dtn_l1_speed_step(dtn_l1_speed_state_t *s, const dtn_l1_speed_params_t *p, dtn_real_t u_d, dtn_real_t u,
                               dtn_real_t n_meas, dtn_l1_speed_output_t *out)
{
    if (s == NULL || p == NULL || out == NULL) {
        return DTN_ERR_NULL;
    }
    if (!DTN_ISFINITE(u_d) || !DTN_ISFINITE(u) || (p->use_shaft_feedback && !DTN_ISFINITE(n_meas))) {
        out->shaft_speed_setpoint = s->n_d;
        return DTN_ERR_INPUT;
    }
    u = dtn_saturate(u, -p->u_abs_max, p->u_abs_max);
    u_d = dtn_saturate(u_d, -p->u_abs_max, p->u_abs_max);
    if (!s->primed) {
        s->u_hat = u;
        s->primed = true;
    }
    const dtn_real_t au = DTN_FABS(u);

    /* Control law (7.62): tau_a from the filter state, tau_1c,d = tau_a + tau_m. */
    const dtn_real_t tau_a_cmd = -p->k * dtn_l1_filter_out(&s->d);
    const dtn_real_t tau_m = s->tau_m_gain * u;
    const dtn_real_t demand = tau_a_cmd + tau_m;
    dtn_real_t n_raw = p->n_min;
    const bool below = dtn_ship_model_shaft_speed_for_thrust(&p->ship, demand, u, &n_raw);
    const dtn_real_t n_d = dtn_saturate(n_raw, p->n_min, p->n_max);
    s->n_d = n_d;
    const bool limited = below || (n_d != n_raw);
    const dtn_real_t applied = limited ? dtn_ship_model_effective_thrust(&p->ship, n_d, u) : demand;
    /* The thrust that enters eta and the predictor: the one the actuator is
     * asked for, or with shaft feedback the one the measured shaft speed
     * gives through (7.51) (the shaft lag (7.53) is then seen, not guessed). */
    const dtn_real_t used = p->use_shaft_feedback
                                ? dtn_ship_model_effective_thrust(
                                      &p->ship, dtn_saturate(n_meas, DTN_R(-2.0) * p->n_max, DTN_R(2.0) * p->n_max), u)
                                : applied;
    const dtn_real_t tau_a = used - tau_m;
    s->tau_a = tau_a;

    /* eta = tau_a + thetah |u| + sigmah; the filter integrates eta - k_g u_d,
     * except in the direction that pushes further into the shaft limit. */
    const dtn_real_t e = tau_a + s->theta_hat * au + s->sigma_hat - s->k_g * u_d;
    const bool hold = limited && ((applied < demand && e < DTN_R(0.0)) || (applied > demand && e > DTN_R(0.0)));
    if (!hold) {
        dtn_l1_filter_step(&s->d, e);
    }

    /* Predictor (7.58) and adaptation (7.60)-(7.61) over [t_k, t_k + dt]. */
    bool at = false;
    for (int32_t j = 0; j < p->substeps; ++j) {
        const dtn_real_t ut = s->u_hat - u;
        const dtn_real_t yt = -ut * s->gpb * au;
        const dtn_real_t ys = -ut * s->gpb;
        s->theta_hat = dtn_l1_clamp_estimate(
            s->theta_hat + s->h * dtn_l1_proj(s->theta_hat, yt, p->theta_min, p->theta_max, p->proj_eps), p->theta_min,
            p->theta_max, &at);
        s->sigma_hat = dtn_l1_clamp_estimate(
            s->sigma_hat + s->h * dtn_l1_proj(s->sigma_hat, ys, p->sigma_min, p->sigma_max, p->proj_eps), p->sigma_min,
            p->sigma_max, &at);
        s->u_hat += s->h * (p->a_m * s->u_hat + s->b_sp * (tau_a + s->theta_hat * au + s->sigma_hat));
        s->u_hat = dtn_saturate(s->u_hat, DTN_R(-2.0) * p->u_abs_max, DTN_R(2.0) * p->u_abs_max);
    }

    out->shaft_speed_setpoint = n_d;
    out->thrust_demand = demand;
    out->thrust_applied = applied;
    out->u_hat = s->u_hat;
    out->theta_hat = s->theta_hat;
    out->sigma_hat = s->sigma_hat;
    out->shaft_limited = limited;
    out->estimate_at_bound = at;
    return DTN_OK;
}
