/* Detune firmware — the bridge's one model of its ship (control/): surge and
 * resistance (7.1), the propeller (7.51)-(7.53) and the Nomoto yaw model (7.6),
 * with the Table 7.1 ship as defaults. Every module that needs the ship (the
 * speed controller, the L1 speed law, the MPC, the heading controller, the
 * EKF) embeds a dtn_ship_model_t in its params, assigned whole from the
 * bridge's own (dtn_bridge_derive_params), and calls the functions below: the
 * constants and the formulas live here only.
 *
 * Surge (7.1):  (m - a11) u' - (x_u + x_|u|u |u|) u = tau_1e + tau_1c,
 * with the ITTC 1957 friction line (thesis Section 7.1, below (7.1))
 *     x_|u|u = -1/2 rho S (1 + k_f) 0.075 / (log10 Rn - 2)^2,  Rn = max(|u| Lpp / nu, Rn_min).
 * Propeller (7.51)-(7.52), effective thrust at shaft speed n (rev/s):
 *     tau = (1 - t_p) (T_nn |n| n + T_nv |n| v_a),  v_a = (1 - w_f) u,
 *     T_nn = rho D^4 alpha1 > 0,  T_nv = rho D^3 alpha2 <= 0,
 * and the shaft's first-order lag T_p,n of (7.53).
 * Nomoto (7.6):  t_n r' + r = k_n delta.
 */
#ifndef DETUNE_SHIP_MODEL_H
#define DETUNE_SHIP_MODEL_H

#include "detune/types.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    /* Surge (7.1), Table 7.1. */
    dtn_real_t mass;       /* m, kg, > 0 (Table 7.1: 7.6654e7) */
    dtn_real_t added_mass; /* a11(0), kg, m - a11 > 0 (Table 7.1: -7.746e6, the thesis' sign) */
    dtn_real_t x_u;        /* linear surge damping, kg/s, <= 0 (Table 7.1: 0) */
    /* ITTC 1957 resistance, Section 7.1. */
    dtn_real_t rho;            /* water density, kg/m^3, > 0 (1025) */
    dtn_real_t wetted_surface; /* S, m^2, >= 0 (Table 7.1: 11800) */
    dtn_real_t form_factor;    /* k_f, > -1 (Table 7.1: 0.1) */
    dtn_real_t lpp;            /* length between perpendiculars, m, > 0 (Table 7.1: 281) */
    dtn_real_t nu;             /* kinematic viscosity, m^2/s, > 0 (Table 7.1: 1.519e-6) */
    dtn_real_t reynolds_min;   /* floor of Rn, >= 1e3 (1e6, not the thesis': see the defaults) */
    /* Propeller (7.51)-(7.53), Section 7.5.2. */
    dtn_real_t thrust_deduction;    /* t_p, [0, 1) (0.1) */
    dtn_real_t wake_fraction;       /* w_f, [0, 1) (0.1) */
    dtn_real_t prop_diameter;       /* D_p, m, > 0 (8) */
    dtn_real_t alpha1;              /* > 0 (0.4243) */
    dtn_real_t alpha2;              /* <= 0 (-0.9435) */
    dtn_real_t shaft_time_constant; /* T_p,n of (7.53), s, > 0 (20) */
    /* Nomoto yaw model (7.6), Table 7.1. */
    dtn_real_t nomoto_t; /* t_n, s, nonzero (-160.15) */
    dtn_real_t nomoto_k; /* k_n, 1/s, nonzero (-0.1986) */
} dtn_ship_model_t;

/* The Table 7.1 ship and the Section 7.5.2 propeller (values above). The Rn
 * floor 1e6 is the speed u = 5e-3 m/s: below it the ITTC line is meaningless
 * and the drag negligible anyway; the floor only keeps log10 Rn - 2 away from 0. */
void dtn_ship_model_default(dtn_ship_model_t *ship);

/* DTN_OK, DTN_ERR_NULL, DTN_ERR_NOT_FINITE (any field) or DTN_ERR_RANGE (a
 * field outside the range written beside it). */
dtn_status_t dtn_ship_model_check(const dtn_ship_model_t *ship);

/* True if every field of a equals b's (a module's copy is the bridge's). */
bool dtn_ship_model_equal(const dtn_ship_model_t *a, const dtn_ship_model_t *b);

/* m - a11 of (7.1), kg: the thesis writes (m + a11) with a11 taken positive. */
dtn_real_t dtn_ship_model_surge_mass(const dtn_ship_model_t *ship);

/* x_|u|u of the ITTC line at speed u (Rn floored at reynolds_min, also for a
 * NaN u), kg/m, < 0. */
dtn_real_t dtn_ship_model_quadratic_damping(const dtn_ship_model_t *ship, dtn_real_t u);

/* The linear damping that gives the calm-water resistance at speed u, the
 * secant d(u) = -(x_u + x_|u|u |u|) of (7.1), kg/s, >= 0: R(u) = d(u) u. */
dtn_real_t dtn_ship_model_surge_damping_secant(const dtn_ship_model_t *ship, dtn_real_t u);

/* The steady thrust at speed u, (7.1) with u' = 0 and no wave force: the
 * calm-water resistance -(x_u + x_|u|u |u|) u, N (same sign as u). */
dtn_real_t dtn_ship_model_steady_thrust(const dtn_ship_model_t *ship, dtn_real_t u);

/* T_nn = rho D^4 alpha1 and T_nv = rho D^3 alpha2 of (7.52). */
dtn_real_t dtn_ship_model_thrust_coefficient_nn(const dtn_ship_model_t *ship);
dtn_real_t dtn_ship_model_thrust_coefficient_nv(const dtn_ship_model_t *ship);

/* Effective thrust (7.51) at shaft speed n (rev/s) and ship speed u (m/s), N. */
dtn_real_t dtn_ship_model_effective_thrust(const dtn_ship_model_t *ship, dtn_real_t n, dtn_real_t u);

/* Inverse of (7.51) on its increasing branch: for n >= 0 the thrust is the
 * parabola tau/(1-t_p) = T_nn n^2 + T_nv v_a n with its vertex at
 * n* = -T_nv v_a / (2 T_nn); *n is the root n >= n* that gives tau at speed u
 * (no shaft limits). Returns true if tau is below the parabola's minimum (then
 * *n = n*). */
bool dtn_ship_model_shaft_speed_for_thrust(const dtn_ship_model_t *ship, dtn_real_t tau, dtn_real_t u, dtn_real_t *n);

/* The shaft speed that holds speed u in calm water: the steady thrust through
 * the inverse of (7.51) (n* if the thrust is below the minimum), rev/s, no
 * shaft limits. */
dtn_real_t dtn_ship_model_steady_shaft_speed(const dtn_ship_model_t *ship, dtn_real_t u);

/* k_n / t_n of (7.6), 1/s^2: the yaw acceleration per radian of rudder at
 * r = 0; its sign says which way a positive rudder first turns the ship. */
dtn_real_t dtn_ship_model_rudder_effect(const dtn_ship_model_t *ship);

#ifdef __cplusplus
}
#endif

#endif
