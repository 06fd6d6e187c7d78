/* Detune firmware — the bridge's one ship model: surge and ITTC resistance
 * (7.1), propeller (7.51)-(7.53), Nomoto (7.6). */
#include "detune/ship_model.h"

#include <stddef.h>

#include "../math/param_check.h"

void dtn_ship_model_default(dtn_ship_model_t *s)
{
    if (s == NULL) {
        return;
    }
    /* Table 7.1 */
    s->mass = DTN_R(7.6654e7);
    s->added_mass = DTN_R(-7.746e6);
    s->x_u = DTN_R(0.0);
    s->rho = DTN_R(1025.0);
    s->wetted_surface = DTN_R(11800.0);
    s->form_factor = DTN_R(0.1);
    s->lpp = DTN_R(281.0);
    s->nu = DTN_R(1.519e-6);
    s->reynolds_min = DTN_R(1.0e6);
    /* Section 7.5.2 */
    s->thrust_deduction = DTN_R(0.1);
    s->wake_fraction = DTN_R(0.1);
    s->prop_diameter = DTN_R(8.0);
    s->alpha1 = DTN_R(0.4243);
    s->alpha2 = DTN_R(-0.9435);
    s->shaft_time_constant = DTN_R(20.0);
    /* Table 7.1 */
    s->nomoto_t = DTN_R(-160.15);
    s->nomoto_k = DTN_R(-0.1986);
}

static bool surge_in_range(const dtn_ship_model_t *s)
{
    return s->mass > DTN_R(0.0) && s->mass - s->added_mass > DTN_R(0.0) && s->x_u <= DTN_R(0.0) &&
           s->rho > DTN_R(0.0) && s->wetted_surface >= DTN_R(0.0) && s->form_factor > DTN_R(-1.0) &&
           s->lpp > DTN_R(0.0) && s->nu > DTN_R(0.0) && s->reynolds_min >= DTN_R(1.0e3);
}

static bool propeller_in_range(const dtn_ship_model_t *s)
{
    return s->thrust_deduction >= DTN_R(0.0) && s->thrust_deduction < DTN_R(1.0) && s->wake_fraction >= DTN_R(0.0) &&
           s->wake_fraction < DTN_R(1.0) && s->prop_diameter > DTN_R(0.0) && s->alpha1 > DTN_R(0.0) &&
           s->alpha2 <= DTN_R(0.0) && s->shaft_time_constant > DTN_R(0.0);
}

dtn_status_t dtn_ship_model_check(const dtn_ship_model_t *s)
{
    if (s == NULL) {
        return DTN_ERR_NULL;
    }
    const dtn_real_t v[] = {s->mass,          s->added_mass,    s->x_u,    s->rho,          s->wetted_surface,
                            s->form_factor,   s->lpp,           s->nu,     s->reynolds_min, s->thrust_deduction,
                            s->wake_fraction, s->prop_diameter, s->alpha1, s->alpha2,       s->shaft_time_constant,
                            s->nomoto_t,      s->nomoto_k};
    const dtn_status_t st = dtn_check_finite(v, (int)(sizeof v / sizeof v[0]));
    if (st != DTN_OK) {
        return st;
    }
    if (!surge_in_range(s) || !propeller_in_range(s) || s->nomoto_t == DTN_R(0.0) || s->nomoto_k == DTN_R(0.0)) {
        return DTN_ERR_RANGE;
    }
    return DTN_OK;
}

bool dtn_ship_model_equal(const dtn_ship_model_t *a, const dtn_ship_model_t *b)
{
    return a->mass == b->mass && a->added_mass == b->added_mass && a->x_u == b->x_u && a->rho == b->rho &&
           a->wetted_surface == b->wetted_surface && a->form_factor == b->form_factor && a->lpp == b->lpp &&
           a->nu == b->nu && a->reynolds_min == b->reynolds_min && a->thrust_deduction == b->thrust_deduction &&
           a->wake_fraction == b->wake_fraction && a->prop_diameter == b->prop_diameter && a->alpha1 == b->alpha1 &&
           a->alpha2 == b->alpha2 && a->shaft_time_constant == b->shaft_time_constant && a->nomoto_t == b->nomoto_t &&
           a->nomoto_k == b->nomoto_k;
}

dtn_real_t dtn_ship_model_surge_mass(const dtn_ship_model_t *s)
{
    return s->mass - s->added_mass;
}

dtn_real_t dtn_ship_model_quadratic_damping(const dtn_ship_model_t *s, dtn_real_t u)
{
    dtn_real_t rn = DTN_FABS(u) * s->lpp / s->nu;
    if (!(rn > s->reynolds_min)) { /* also catches a NaN u */
        rn = s->reynolds_min;
    }
    const dtn_real_t l = DTN_LOG10(rn) - DTN_R(2.0);
    /* ITTC 1957 friction line, thesis Section 7.1 (below (7.1)). */
    return -DTN_R(0.5) * s->rho * s->wetted_surface * (DTN_R(1.0) + s->form_factor) * DTN_R(0.075) / (l * l);
}

dtn_real_t dtn_ship_model_surge_damping_secant(const dtn_ship_model_t *s, dtn_real_t u)
{
    return -(s->x_u + dtn_ship_model_quadratic_damping(s, u) * DTN_FABS(u));
}

dtn_real_t dtn_ship_model_steady_thrust(const dtn_ship_model_t *s, dtn_real_t u)
{
    return dtn_ship_model_surge_damping_secant(s, u) * u;
}

dtn_real_t dtn_ship_model_thrust_coefficient_nn(const dtn_ship_model_t *s)
{
    const dtn_real_t d = s->prop_diameter;
    return s->rho * d * d * d * d * s->alpha1; /* (7.52) */
}

dtn_real_t dtn_ship_model_thrust_coefficient_nv(const dtn_ship_model_t *s)
{
    const dtn_real_t d = s->prop_diameter;
    return s->rho * d * d * d * s->alpha2; /* (7.52) */
}

dtn_real_t dtn_ship_model_effective_thrust(const dtn_ship_model_t *s, dtn_real_t n, dtn_real_t u)
{
    const dtn_real_t va = (DTN_R(1.0) - s->wake_fraction) * u;
    const dtn_real_t an = DTN_FABS(n);
    /* (7.51) */
    return (DTN_R(1.0) - s->thrust_deduction) *
           (dtn_ship_model_thrust_coefficient_nn(s) * an * n + dtn_ship_model_thrust_coefficient_nv(s) * an * va);
}

bool dtn_ship_model_shaft_speed_for_thrust(const dtn_ship_model_t *s, dtn_real_t tau, dtn_real_t u, dtn_real_t *n)
{
    const dtn_real_t t_nn = dtn_ship_model_thrust_coefficient_nn(s);
    const dtn_real_t va = (DTN_R(1.0) - s->wake_fraction) * u;
    /* The vertex n* = -T_nv v_a / (2 T_nn) (> 0 for v_a > 0, T_nv < 0). */
    const dtn_real_t n_star = -dtn_ship_model_thrust_coefficient_nv(s) * va / (DTN_R(2.0) * t_nn);
    const dtn_real_t tau_p = tau / (DTN_R(1.0) - s->thrust_deduction);
    /* Roots: n = n* +- sqrt(n*^2 + tau_p / T_nn); the + root is the increasing branch. */
    const dtn_real_t disc = n_star * n_star + tau_p / t_nn;
    if (!(disc > DTN_R(0.0))) {
        *n = n_star;
        return disc < DTN_R(0.0);
    }
    *n = n_star + DTN_SQRT(disc);
    return false;
}

dtn_real_t dtn_ship_model_steady_shaft_speed(const dtn_ship_model_t *s, dtn_real_t u)
{
    dtn_real_t n = DTN_R(0.0);
    (void)dtn_ship_model_shaft_speed_for_thrust(s, dtn_ship_model_steady_thrust(s, u), u, &n);
    return n;
}

dtn_real_t dtn_ship_model_rudder_effect(const dtn_ship_model_t *s)
{
    return s->nomoto_k / s->nomoto_t;
}
