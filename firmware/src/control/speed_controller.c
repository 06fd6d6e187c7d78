/* Detune firmware — feedback-linearising speed controller (7.41)-(7.42)
 * on the ship model's surge (7.1) and propeller inversion (7.51)-(7.52). */
#include "detune/speed_controller.h"

#include <stddef.h>

#include "../math/param_check.h"

void dtn_speed_controller_default_params(dtn_speed_controller_params_t *p)
{
    if (p == NULL) {
        return;
    }
    p->dt = DTN_R(0.1);
    dtn_ship_model_default(&p->ship);
    /* Control: see the header for the damping argument behind k_up. */
    p->k_up = DTN_R(0.02);
    p->k_ui = DTN_R(0.0);
    p->integral_thrust_max = DTN_R(3.0e6);
    p->u_dot_max = DTN_R(0.02);
    p->u_d_min = DTN_R(0.0);
    p->u_d_max = DTN_R(12.0);
    p->n_min = DTN_R(0.0);
    p->n_max = DTN_R(2.5);
    p->n_dot_max = DTN_R(0.05);
    p->u_abs_max = DTN_R(20.0);
}

static dtn_status_t check_params(const dtn_speed_controller_params_t *p)
{
    dtn_status_t st = dtn_check_dt(p->dt);
    if (st != DTN_OK) {
        return st;
    }
    st = dtn_ship_model_check(&p->ship);
    if (st != DTN_OK) {
        return st;
    }
    const dtn_real_t v[] = {p->k_up,  p->k_ui,  p->integral_thrust_max, p->u_dot_max, p->u_d_min, p->u_d_max,
                            p->n_min, p->n_max, p->n_dot_max,           p->u_abs_max};
    st = dtn_check_finite(v, (int)(sizeof v / sizeof v[0]));
    if (st != DTN_OK) {
        return st;
    }
    if (!(p->k_up > DTN_R(0.0)) || p->k_ui < DTN_R(0.0) || !(p->integral_thrust_max > DTN_R(0.0)) ||
        !(p->u_dot_max > DTN_R(0.0)) || !(p->n_dot_max > DTN_R(0.0)) || !(p->u_abs_max > DTN_R(0.0)) ||
        p->n_min < DTN_R(0.0)) {
        return DTN_ERR_RANGE;
    }
    if (p->u_d_min > p->u_d_max || !(p->n_min < p->n_max)) {
        return DTN_ERR_ORDER;
    }
    if (p->u_d_min < -p->u_abs_max || p->u_d_max > p->u_abs_max) {
        return DTN_ERR_RANGE;
    }
    /* Why: the thrust follows n_d through the shaft lag T (7.53), so the
     * linearised speed loop is T s^2 + s + k_up = 0 with damping
     * 1/(2 sqrt(k_up T)); k_up T <= 1 keeps it at 0.5 or better. */
    if (p->k_up * p->ship.shaft_time_constant > DTN_R(1.0)) {
        return DTN_ERR_TIME_SCALE;
    }
    /* With the integral the loop is T s^3 + s^2 + k_up s + k_ui = 0; Routh: stable
     * iff k_up > T k_ui. */
    if (p->k_ui * p->ship.shaft_time_constant >= p->k_up) {
        return DTN_ERR_TIME_SCALE;
    }
    return DTN_OK;
}

dtn_status_t dtn_speed_controller_init(dtn_speed_controller_state_t *state, const dtn_speed_controller_params_t *params)
{
    if (state == NULL || params == NULL) {
        return DTN_ERR_NULL;
    }
    dtn_status_t st = check_params(params);
    if (st != DTN_OK) {
        return st;
    }
    const dtn_rate_limiter_params_t ul = {params->dt, params->u_dot_max};
    st = dtn_rate_limiter_init(&state->u_d_limiter, &ul);
    if (st != DTN_OK) {
        return st;
    }
    const dtn_rate_limiter_params_t nl = {params->dt, params->n_dot_max};
    return dtn_rate_limiter_init(&state->n_limiter, &nl);
}

void dtn_speed_controller_reset(dtn_speed_controller_state_t *state, dtn_real_t u_d, dtn_real_t n_d)
{
    if (state == NULL) {
        return;
    }
    state->integral = DTN_R(0.0);
    dtn_rate_limiter_reset(&state->u_d_limiter, u_d);
    dtn_rate_limiter_reset(&state->n_limiter, n_d);
}

dtn_real_t dtn_speed_controller_steady_shaft_speed(const dtn_speed_controller_params_t *p, dtn_real_t u)
{
    u = dtn_saturate(u, -p->u_abs_max, p->u_abs_max);
    return dtn_saturate(dtn_ship_model_steady_shaft_speed(&p->ship, u), p->n_min, p->n_max);
}

dtn_real_t dtn_speed_controller_integral_bound(const dtn_speed_controller_params_t *p)
{
    if (p == NULL || !(p->k_ui > DTN_R(0.0))) {
        return DTN_R(0.0); /* off: z stays 0 */
    }
    return p->integral_thrust_max / (dtn_ship_model_surge_mass(&p->ship) * p->k_ui);
}

dtn_real_t dtn_speed_controller_integral_thrust(const dtn_speed_controller_params_t *params,
                                                const dtn_speed_controller_state_t *state)
{
    if (params == NULL || state == NULL) {
        return DTN_R(0.0);
    }
    return -dtn_ship_model_surge_mass(&params->ship) * params->k_ui * state->integral;
}

/* Conditional integration of e = u - u_d: held while the shaft set-point is
 * stopped (limit, minimum thrust, rate limit) in the direction the integral
 * would push it; a negative e (too slow) asks for more thrust. */
static void integrate(dtn_speed_controller_state_t *state, const dtn_speed_controller_params_t *p, dtn_real_t e,
                      bool stopped_up, bool stopped_down)
{
    if (!(p->k_ui > DTN_R(0.0)) || (stopped_up && e < DTN_R(0.0)) || (stopped_down && e > DTN_R(0.0))) {
        return;
    }
    const dtn_real_t z_max = dtn_speed_controller_integral_bound(p);
    state->integral = dtn_saturate(state->integral + e * p->dt, -z_max, z_max);
}

dtn_status_t dtn_speed_controller_step(dtn_speed_controller_state_t *state, const dtn_speed_controller_params_t *params,
                                       dtn_real_t u_d, dtn_real_t u, dtn_speed_controller_output_t *out)
{
    if (state == NULL || params == NULL || out == NULL) {
        return DTN_ERR_NULL;
    }
    if (!DTN_ISFINITE(u_d) || !DTN_ISFINITE(u)) {
        out->speed_setpoint = state->u_d_limiter.y;
        out->speed_setpoint_rate = DTN_R(0.0);
        out->shaft_speed_setpoint = state->n_limiter.y;
        /* thrust_demand and shaft_limited keep what the caller had. */
        return DTN_ERR_INPUT;
    }
    u = dtn_saturate(u, -params->u_abs_max, params->u_abs_max);
    u_d = dtn_saturate(u_d, params->u_d_min, params->u_d_max);

    /* Rate-limited set-point; its exact discrete rate is the feed-forward. */
    const dtn_real_t ud = dtn_rate_limiter_step(&state->u_d_limiter, u_d);
    const dtn_real_t ud_dot = state->u_d_limiter.rate;

    /* (7.41)-(7.42) with feed-forward; the thesis writes (m + a11) with a11
     * the added mass taken positive, Table 7.1 lists a11 < 0: m - a11 > m. */
    const dtn_real_t mass = dtn_ship_model_surge_mass(&params->ship);
    const dtn_real_t tau_i = dtn_speed_controller_integral_thrust(params, state);
    const dtn_real_t tau =
        mass * (ud_dot - params->k_up * (u - ud)) + dtn_ship_model_steady_thrust(&params->ship, u) + tau_i;

    dtn_real_t n_raw = params->n_min;
    const bool below_minimum = dtn_ship_model_shaft_speed_for_thrust(&params->ship, tau, u, &n_raw);
    bool limited = below_minimum;
    const dtn_real_t n_cl = dtn_saturate(n_raw, params->n_min, params->n_max);
    limited = limited || (n_cl != n_raw);
    const dtn_real_t n_d = dtn_rate_limiter_step(&state->n_limiter, n_cl);
    /* Stopped upwards: the demand above what the shaft set-point gives (limit or rate). */
    const bool stopped_up = n_raw > params->n_max || n_cl > n_d;
    const bool stopped_down = below_minimum || n_raw < params->n_min || n_cl < n_d;
    integrate(state, params, u - ud, stopped_up, stopped_down);

    out->speed_setpoint = ud;
    out->speed_setpoint_rate = ud_dot;
    out->thrust_demand = tau;
    out->integral_thrust = tau_i;
    out->shaft_speed_setpoint = n_d;
    out->shaft_limited = limited;
    return DTN_OK;
}
