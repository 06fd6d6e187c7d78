/* Detune firmware — feedback-linearising speed controller (7.41)-(7.42)
 * with the propeller inversion (7.51)-(7.52). */
#include "detune/speed_controller.h"

#include <stddef.h>

#include "../math/param_check.h"

void dtn_speed_controller_default_params(dtn_speed_controller_params_t *p)
{
    if (p == NULL) {
        return;
    }
    p->dt = DTN_R(0.1);
    /* Table 7.1 */
    p->mass = DTN_R(7.6654e7);
    p->added_mass = DTN_R(-7.746e6);
    p->x_u = DTN_R(0.0);
    p->rho = DTN_R(1025.0);
    p->wetted_surface = DTN_R(11800.0);
    p->form_factor = DTN_R(0.1);
    p->lpp = DTN_R(281.0);
    p->nu = DTN_R(1.519e-6);
    p->reynolds_min = DTN_R(1.0e6);
    /* Section 7.5.2 */
    p->thrust_deduction = DTN_R(0.1);
    p->wake_fraction = DTN_R(0.1);
    p->prop_diameter = DTN_R(8.0);
    p->alpha1 = DTN_R(0.4243);
    p->alpha2 = DTN_R(-0.9435);
    p->shaft_time_constant = DTN_R(20.0);
    /* Control: see the header for the damping argument behind k_up. */
    p->k_up = DTN_R(0.02);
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
    const dtn_real_t v[] = {p->mass, p->added_mass, p->x_u, p->rho, p->wetted_surface,
                            p->form_factor, p->lpp, p->nu, p->reynolds_min,
                            p->thrust_deduction, p->wake_fraction, p->prop_diameter,
                            p->alpha1, p->alpha2, p->shaft_time_constant, p->k_up,
                            p->u_dot_max, p->u_d_min, p->u_d_max, p->n_min, p->n_max,
                            p->n_dot_max, p->u_abs_max};
    st = dtn_check_finite(v, (int)(sizeof v / sizeof v[0]));
    if (st != DTN_OK) {
        return st;
    }
    if (!(p->mass > DTN_R(0.0)) || !(p->mass - p->added_mass > DTN_R(0.0)) ||
        p->x_u > DTN_R(0.0) || !(p->rho > DTN_R(0.0)) || p->wetted_surface < DTN_R(0.0) ||
        !(p->form_factor > DTN_R(-1.0)) || !(p->lpp > DTN_R(0.0)) || !(p->nu > DTN_R(0.0)) ||
        p->reynolds_min < DTN_R(1.0e3)) {
        return DTN_ERR_RANGE;
    }
    if (p->thrust_deduction < DTN_R(0.0) || !(p->thrust_deduction < DTN_R(1.0)) ||
        p->wake_fraction < DTN_R(0.0) || !(p->wake_fraction < DTN_R(1.0)) ||
        !(p->prop_diameter > DTN_R(0.0)) || !(p->alpha1 > DTN_R(0.0)) ||
        p->alpha2 > DTN_R(0.0) || !(p->shaft_time_constant > DTN_R(0.0))) {
        return DTN_ERR_RANGE;
    }
    if (!(p->k_up > DTN_R(0.0)) || !(p->u_dot_max > DTN_R(0.0)) ||
        !(p->n_dot_max > DTN_R(0.0)) || !(p->u_abs_max > DTN_R(0.0)) || p->n_min < DTN_R(0.0)) {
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
    if (p->k_up * p->shaft_time_constant > DTN_R(1.0)) {
        return DTN_ERR_TIME_SCALE;
    }
    return DTN_OK;
}

dtn_status_t dtn_speed_controller_init(dtn_speed_controller_state_t *state,
                                       const dtn_speed_controller_params_t *params)
{
    if (state == NULL || params == NULL) {
        return DTN_ERR_NULL;
    }
    dtn_status_t st = check_params(params);
    if (st != DTN_OK) {
        return st;
    }
    const dtn_real_t d = params->prop_diameter;
    state->mass_total = params->mass - params->added_mass;
    state->t_nn = params->rho * d * d * d * d * params->alpha1; /* (7.52) */
    state->t_nv = params->rho * d * d * d * params->alpha2;     /* (7.52) */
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
    dtn_rate_limiter_reset(&state->u_d_limiter, u_d);
    dtn_rate_limiter_reset(&state->n_limiter, n_d);
}

dtn_real_t dtn_surge_quadratic_damping(const dtn_speed_controller_params_t *p, dtn_real_t u)
{
    dtn_real_t rn = DTN_FABS(u) * p->lpp / p->nu;
    if (!(rn > p->reynolds_min)) { /* also catches a NaN u */
        rn = p->reynolds_min;
    }
    const dtn_real_t l = DTN_LOG10(rn) - DTN_R(2.0);
    /* ITTC 1957 friction line, thesis Section 7.1 (below (7.1)). */
    return -DTN_R(0.5) * p->rho * p->wetted_surface * (DTN_R(1.0) + p->form_factor) *
           DTN_R(0.075) / (l * l);
}

dtn_real_t dtn_propeller_effective_thrust(const dtn_speed_controller_state_t *s,
                                          const dtn_speed_controller_params_t *p,
                                          dtn_real_t n, dtn_real_t u)
{
    const dtn_real_t va = (DTN_R(1.0) - p->wake_fraction) * u;
    const dtn_real_t an = DTN_FABS(n);
    /* (7.51) */
    return (DTN_R(1.0) - p->thrust_deduction) * (s->t_nn * an * n + s->t_nv * an * va);
}

bool dtn_propeller_shaft_speed_for_thrust(const dtn_speed_controller_state_t *s,
                                          const dtn_speed_controller_params_t *p,
                                          dtn_real_t tau, dtn_real_t u, dtn_real_t *n)
{
    const dtn_real_t va = (DTN_R(1.0) - p->wake_fraction) * u;
    /* For n >= 0, (7.51) is tau/(1-t_p) = T_nn n^2 + T_nv v_a n, a parabola
     * with its vertex at n* = -T_nv v_a / (2 T_nn) (> 0 for v_a > 0, T_nv < 0). */
    const dtn_real_t n_star = -s->t_nv * va / (DTN_R(2.0) * s->t_nn);
    const dtn_real_t tau_p = tau / (DTN_R(1.0) - p->thrust_deduction);
    /* Roots: n = n* +- sqrt(n*^2 + tau_p / T_nn); the + root is the increasing branch. */
    const dtn_real_t disc = n_star * n_star + tau_p / s->t_nn;
    if (!(disc > DTN_R(0.0))) {
        *n = n_star;
        return disc < DTN_R(0.0);
    }
    *n = n_star + DTN_SQRT(disc);
    return false;
}

dtn_real_t dtn_speed_controller_steady_thrust(const dtn_speed_controller_params_t *p, dtn_real_t u)
{
    return -(p->x_u + dtn_surge_quadratic_damping(p, u) * DTN_FABS(u)) * u;
}

dtn_real_t dtn_speed_controller_steady_shaft_speed(const dtn_speed_controller_state_t *s,
                                                   const dtn_speed_controller_params_t *p,
                                                   dtn_real_t u)
{
    u = dtn_saturate(u, -p->u_abs_max, p->u_abs_max);
    const dtn_real_t tau = dtn_speed_controller_steady_thrust(p, u);
    dtn_real_t n = p->n_min;
    (void)dtn_propeller_shaft_speed_for_thrust(s, p, tau, u, &n);
    return dtn_saturate(n, p->n_min, p->n_max);
}

dtn_status_t dtn_speed_controller_step(dtn_speed_controller_state_t *state,
                                       const dtn_speed_controller_params_t *params,
                                       dtn_real_t u_d, dtn_real_t u,
                                       dtn_speed_controller_output_t *out)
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
    const dtn_real_t x_uu = dtn_surge_quadratic_damping(params, u);
    const dtn_real_t tau = state->mass_total * (ud_dot - params->k_up * (u - ud)) -
                           (params->x_u + x_uu * DTN_FABS(u)) * u;

    dtn_real_t n_raw = params->n_min;
    bool limited = dtn_propeller_shaft_speed_for_thrust(state, params, tau, u, &n_raw);
    const dtn_real_t n_cl = dtn_saturate(n_raw, params->n_min, params->n_max);
    limited = limited || (n_cl != n_raw);
    const dtn_real_t n_d = dtn_rate_limiter_step(&state->n_limiter, n_cl);

    out->speed_setpoint = ud;
    out->speed_setpoint_rate = ud_dot;
    out->thrust_demand = tau;
    out->shaft_speed_setpoint = n_d;
    out->shaft_limited = limited;
    return DTN_OK;
}
