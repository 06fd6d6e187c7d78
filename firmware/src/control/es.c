/* Detune firmware — extremum seeking on omega_e,d (thesis Section 7.4, Figure 7.7). */
#include "detune/es.h"

#include <stddef.h>

#include "../math/param_check.h"
#include "detune/rate_limiter.h"

void dtn_detuning_cost_default_params(dtn_detuning_cost_params_t *p)
{
    if (p == NULL) {
        return;
    }
    p->w1 = DTN_R(1.0);
    p->w2 = DTN_R(1.0);
    p->c1 = DTN_R(1.0);
    p->c2 = DTN_R(312.5);
    p->c3 = DTN_R(46.0);
    p->omega_phi = DTN_R(0.3012); /* Table 7.1 */
}

dtn_status_t dtn_detuning_cost_check(const dtn_detuning_cost_params_t *p)
{
    if (p == NULL) {
        return DTN_ERR_NULL;
    }
    const dtn_real_t v[] = {p->w1, p->w2, p->c1, p->c2, p->c3, p->omega_phi};
    dtn_status_t st = dtn_check_finite(v, (int)(sizeof v / sizeof v[0]));
    if (st != DTN_OK) {
        return st;
    }
    /* Thesis: c_i > 0; weights >= 0 and not both zero; c2, c3 bounded so
     * that J stays finite for |omega_e - .| <= 10 rad/s. */
    if (p->w1 < DTN_R(0.0) || p->w2 < DTN_R(0.0) || !(p->w1 + p->w2 > DTN_R(0.0)) || !(p->c1 > DTN_R(0.0)) ||
        !(p->c2 > DTN_R(0.0)) || !(p->c3 > DTN_R(0.0)) || !(p->omega_phi > DTN_R(0.0)) ||
        p->w1 * p->c1 > DTN_R(1.0e6) || p->w2 * p->c3 > DTN_R(1.0e6) || p->c2 > DTN_R(1.0e6)) {
        return DTN_ERR_RANGE;
    }
    return DTN_OK;
}

static dtn_real_t clip10(dtn_real_t x)
{
    return dtn_saturate(x, DTN_R(-10.0), DTN_R(10.0));
}

dtn_real_t dtn_detuning_cost(const dtn_detuning_cost_params_t *p, dtn_real_t omega_e, dtn_real_t omega_e0)
{
    const dtn_real_t d = clip10(omega_e - DTN_R(2.0) * p->omega_phi);
    const dtn_real_t e = clip10(omega_e - omega_e0);
    /* (7.29)-(7.31) */
    return p->w1 * p->c1 * DTN_EXP(-p->c2 * d * d) + p->w2 * p->c3 * e * e;
}

dtn_real_t dtn_detuning_cost_gradient(const dtn_detuning_cost_params_t *p, dtn_real_t omega_e, dtn_real_t omega_e0)
{
    const dtn_real_t d = clip10(omega_e - DTN_R(2.0) * p->omega_phi);
    const dtn_real_t e = clip10(omega_e - omega_e0);
    return -DTN_R(2.0) * p->c2 * d * p->w1 * p->c1 * DTN_EXP(-p->c2 * d * d) + DTN_R(2.0) * p->w2 * p->c3 * e;
}

void dtn_es_default_params(dtn_es_params_t *p)
{
    if (p == NULL) {
        return;
    }
    p->dt = DTN_R(0.1);
    p->amplitude = DTN_R(0.008);
    p->omega = DTN_R(0.04);
    p->omega_h = DTN_R(0.016);
    p->omega_l = DTN_R(0.016);
    p->gain = DTN_R(0.03);
    p->demod_phase = DTN_R(0.0);
    p->inner_bandwidth = DTN_R(0.05);
    p->time_scale_ratio = DTN_R(1.25);
    p->theta_min = DTN_R(0.3);
    p->theta_max = DTN_R(0.9);
    p->theta_rate_max = DTN_R(2.0e-4);
    p->cost_max = DTN_R(100.0);
    dtn_detuning_cost_default_params(&p->cost);
}

static dtn_status_t check_params(const dtn_es_params_t *p)
{
    dtn_status_t st = dtn_check_dt(p->dt);
    if (st != DTN_OK) {
        return st;
    }
    const dtn_real_t v[] = {p->amplitude, p->omega,       p->omega_h,         p->omega_l,
                            p->gain,      p->demod_phase, p->inner_bandwidth, p->time_scale_ratio,
                            p->theta_min, p->theta_max,   p->cost_max,        p->theta_rate_max};
    st = dtn_check_finite(v, (int)(sizeof v / sizeof v[0]));
    if (st != DTN_OK) {
        return st;
    }
    st = dtn_check_corner(p->omega, p->dt);
    if (st == DTN_OK) {
        st = dtn_check_corner(p->omega_h, p->dt);
    }
    if (st == DTN_OK) {
        st = dtn_check_corner(p->omega_l, p->dt);
    }
    if (st != DTN_OK) {
        return st;
    }
    if (!(p->amplitude > DTN_R(0.0)) || !(p->gain > DTN_R(0.0)) || !(p->inner_bandwidth > DTN_R(0.0)) ||
        !(p->time_scale_ratio >= DTN_R(1.0)) || !(p->cost_max > DTN_R(0.0)) || !(p->theta_rate_max > DTN_R(0.0)) ||
        DTN_FABS(p->demod_phase) > DTN_R(0.5) * DTN_PI || p->theta_min < DTN_R(0.0) || p->theta_max > DTN_R(100.0)) {
        return DTN_ERR_RANGE;
    }
    if (!(p->theta_min < p->theta_max)) {
        return DTN_ERR_ORDER;
    }
    /* The perturbation must fit inside the parameter range. */
    if (!(DTN_R(2.0) * p->amplitude < p->theta_max - p->theta_min)) {
        return DTN_ERR_RANGE;
    }
    st = dtn_detuning_cost_check(&p->cost);
    if (st != DTN_OK) {
        return st;
    }
    /* Section 7.4.1: three time scales. */
    const dtn_real_t r = p->time_scale_ratio;
    if (p->omega * r > p->inner_bandwidth || p->omega_h * r > p->omega || p->omega_l * r > p->omega) {
        return DTN_ERR_TIME_SCALE;
    }
    return DTN_OK;
}

dtn_status_t dtn_es_init(dtn_es_state_t *state, const dtn_es_params_t *params)
{
    if (state == NULL || params == NULL) {
        return DTN_ERR_NULL;
    }
    dtn_status_t st = check_params(params);
    if (st != DTN_OK) {
        return st;
    }
    const dtn_filter1_params_t hp = {params->dt, params->omega_h};
    const dtn_filter1_params_t lp = {params->dt, params->omega_l};
    st = dtn_highpass1_init(&state->hp, &hp);
    if (st == DTN_OK) {
        st = dtn_lowpass1_init(&state->lp, &lp);
    }
    if (st != DTN_OK) {
        return st;
    }
    state->dphase = params->omega * params->dt;
    /* An exact integer period (within 1e-9 relative) is stepped by index,
     * so the perturbation repeats bit for bit every period. */
    const dtn_real_t n = DTN_TWO_PI / state->dphase;
    const dtn_real_t nr = DTN_FLOOR(n + DTN_R(0.5));
    state->period_steps = 0;
    if (nr >= DTN_R(4.0) && nr < DTN_R(2.0e9) && DTN_FABS(n - nr) <= DTN_R(1.0e-9) * nr) {
        state->period_steps = (int32_t)nr;
    }
    state->theta = DTN_R(0.0);
    state->omega_e0 = DTN_R(0.0);
    state->phase = DTN_R(0.0);
    state->k = 0;
    state->setpoint = DTN_R(0.0);
    state->primed = false;
    return DTN_OK;
}

void dtn_es_reset(dtn_es_state_t *state, const dtn_es_params_t *params, dtn_real_t theta0, dtn_real_t omega_e0)
{
    if (state == NULL || params == NULL || !DTN_ISFINITE(theta0) || !DTN_ISFINITE(omega_e0)) {
        return;
    }
    state->theta = dtn_saturate(theta0, params->theta_min, params->theta_max);
    state->omega_e0 = omega_e0;
    state->phase = DTN_R(0.0);
    state->k = 0;
    state->setpoint = state->theta;
    state->primed = false;
}

dtn_status_t dtn_es_step(dtn_es_state_t *state, const dtn_es_params_t *params, dtn_real_t omega_e, dtn_es_output_t *out)
{
    if (state == NULL || params == NULL || out == NULL) {
        return DTN_ERR_NULL;
    }
    if (!DTN_ISFINITE(omega_e)) {
        return dtn_es_step_cost(state, params, omega_e, false, out); /* rejects it */
    }
    return dtn_es_step_cost(state, params, dtn_detuning_cost(&params->cost, omega_e, state->omega_e0), false, out);
}

dtn_status_t dtn_es_step_cost(dtn_es_state_t *state, const dtn_es_params_t *params, dtn_real_t cost, bool hold,
                              dtn_es_output_t *out)
{
    if (state == NULL || params == NULL || out == NULL) {
        return DTN_ERR_NULL;
    }
    if (!DTN_ISFINITE(cost)) {
        out->omega_e_desired = state->setpoint;
        out->theta = state->theta;
        return DTN_ERR_INPUT;
    }
    const dtn_real_t j = dtn_saturate(cost, -params->cost_max, params->cost_max);
    if (!state->primed) {
        /* Start the HP in the steady state of the first cost (no step at activation). */
        dtn_filter1_reset(&state->hp, j);
        dtn_filter1_reset(&state->lp, DTN_R(0.0));
        state->primed = true;
    }
    /* Phase of this step's perturbation, t = k dt since the reset. */
    const dtn_real_t ph =
        (state->period_steps > 0) ? DTN_TWO_PI * (dtn_real_t)state->k / (dtn_real_t)state->period_steps : state->phase;
    const dtn_real_t hp = dtn_filter1_step(&state->hp, j);
    const dtn_real_t xi = dtn_filter1_step(&state->lp, hp * DTN_SIN(ph - params->demod_phase));
    /* Gradient step (minimisation; none while held), projected on [theta_min, theta_max]. */
    const dtn_real_t dmax = params->theta_rate_max * params->dt;
    const dtn_real_t th =
        hold ? state->theta : state->theta + dtn_saturate(-params->gain * params->dt * xi, -dmax, dmax);
    state->theta = dtn_saturate(th, params->theta_min, params->theta_max);

    /* Advance the phase and output the set-point of the next interval. */
    if (state->period_steps > 0) {
        state->k = (state->k + 1 >= state->period_steps) ? 0 : state->k + 1;
    } else {
        state->phase += state->dphase;
        if (state->phase >= DTN_TWO_PI) {
            state->phase -= DTN_TWO_PI;
        }
    }
    const dtn_real_t ph1 =
        (state->period_steps > 0) ? DTN_TWO_PI * (dtn_real_t)state->k / (dtn_real_t)state->period_steps : state->phase;
    state->setpoint = state->theta + params->amplitude * DTN_SIN(ph1);

    out->omega_e_desired = state->setpoint;
    out->theta = state->theta;
    out->cost = j;
    out->cost_hp = hp;
    out->gradient = xi;
    out->limited = (state->theta != th);
    return DTN_OK;
}
