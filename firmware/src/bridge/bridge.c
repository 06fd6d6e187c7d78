/* Detune firmware — the composed bridge cycle:
 * validate -> observe -> supervise -> detune -> speed/heading control. */
#include "detune/bridge.h"

#include <stddef.h>
#include <string.h>

#include "../math/param_check.h"
#include "detune/angle.h"
#include "detune/encounter.h"
#include "detune/rate_limiter.h"

void dtn_bridge_default_params(dtn_bridge_params_t *p)
{
    if (p == NULL) {
        return;
    }
    memset(p, 0, sizeof *p);
    p->detuning = DTN_DETUNING_RAMP;
    p->nominal_speed = DTN_R(7.44);   /* Table 6.2 */
    p->nominal_heading = DTN_R(0.0);
    p->omega_0 = DTN_R(0.4684);       /* Table 6.1 */
    p->wave_direction = DTN_PI;       /* towards south: head seas at psi = 0 */
    p->gravity = DTN_R(9.81);
    /* sqrt(k44 / (J11 + MA44)) = sqrt(1.7533e9 / 1.63e10), Table 6.1 ship. */
    p->omega_phi = DTN_SQRT(DTN_R(1.7533e9) / DTN_R(1.63e10));
    dtn_amplitude_detector_default_params(&p->amplitude);
    dtn_supervisor_default_params(&p->supervisor);
    dtn_ramp_default_params(&p->ramp);
    dtn_speed_controller_default_params(&p->speed);
    dtn_heading_controller_default_params(&p->heading);
    dtn_input_monitor_default_params(&p->inputs);
    p->command_mode = DTN_COMMAND_ACTUATORS;
    dtn_generalised_force_default_params(&p->generalised_force);
    dtn_actuator_monitor_default_params(&p->actuators);
    p->estimate_source = DTN_ESTIMATE_KNOWN;
    dtn_ekf_default_params(&p->ekf);
    p->ekf.wave_direction = p->wave_direction;
    dtn_aranovskii_default_params(&p->aranovskii);
    /* 5 %: the omega_0 accuracy the Chapter 8 case asks of the EKF. */
    p->fused_bound_ratio = DTN_R(0.05);
    p->aranovskii_min_amplitude = DTN_R(1.0) * DTN_R(0.017453292519943295);
    dtn_es_default_params(&p->es);
    p->es.cost.omega_phi = p->omega_phi;
    dtn_allocation_default_params(&p->allocation);
    dtn_lces_default_params(&p->lces);
    dtn_l1_speed_default_params(&p->l1_speed);
    dtn_l1_heading_default_params(&p->l1_heading);
    /* The bridge's L1 heading design, not the thesis' (the module's defaults, Figure 7.14):
     * with sensor noise (heading 0.1 deg, yaw rate 0.01 deg/s) the thesis' C(s) at ~3 rad/s
     * and Gamma = 100 ask the 2.3 deg/s gear for ~190 deg/s and the ship circles. A_m at
     * 0.05 rad/s (zeta 0.9), k = 250 (C(s) at ~0.3 rad/s) and Gamma = 0.3 keep the rudder
     * demand within the gear for 1/2-2 x the rudder effect and 3 x the noise
     * (tests/firmware/test_l1_adaptive.cpp); (7.74) does not hold for them (docs/chapter7.md). */
    p->l1_heading.a_m1 = -DTN_R(0.05) * DTN_R(0.05);
    p->l1_heading.a_m2 = -DTN_R(2.0) * DTN_R(0.9) * DTN_R(0.05);
    p->l1_heading.k = DTN_R(250.0);
    p->l1_heading.gamma = DTN_R(0.3);
    dtn_mpc_default_params(&p->mpc);
    p->mpc.cost.omega_phi = p->omega_phi;
    dtn_mission_return_default_params(&p->mission_return);
    p->mission_return.omega_phi = p->omega_phi;
    /* The steering gear's own limit (2.3 deg/s, Section 7.5.3's rudder): a
     * set-point faster than the gear only stores a jump in it. */
    p->rudder_rate_max = DTN_R(2.3) * DTN_R(0.017453292519943295);
    p->gnss_heading_min_sog = DTN_R(1.0);
    dtn_bridge_set_dt(p, DTN_R(0.1));
}

void dtn_bridge_set_dt(dtn_bridge_params_t *p, dtn_real_t dt)
{
    if (p == NULL) {
        return;
    }
    p->dt = dt;
    p->amplitude.dt = dt;
    p->ramp.dt = dt;
    p->speed.dt = dt;
    p->heading.dt = dt;
    p->ekf.dt = dt;
    p->aranovskii.dt = dt;
    p->es.dt = dt;
    p->allocation.dt = dt;
    p->lces.detector.dt = dt;
    p->lces.es.dt = dt;
    p->l1_speed.dt = dt;
    p->l1_heading.dt = dt;
    p->mpc.dt = dt;
    p->mission_return.dt = dt;
    p->generalised_force.dt = dt;
    p->actuators.dt = dt;
}

void dtn_bridge_derive_params(dtn_bridge_params_t *p)
{
    if (p == NULL) {
        return;
    }
    p->es.cost.omega_phi = p->omega_phi;
    p->mpc.cost.omega_phi = p->omega_phi;
    p->mission_return.omega_phi = p->omega_phi;
    const dtn_sea_t sea = {p->omega_0, p->gravity, p->wave_direction};
    dtn_real_t lo = DTN_R(0.0);
    dtn_real_t hi = DTN_R(0.0);
    if (dtn_allocation_reachable(&p->allocation, &sea, p->nominal_heading, &lo, &hi) == DTN_OK) {
        p->es.theta_min = lo;
        p->es.theta_max = hi;
        p->lces.es.theta_min = lo;
        p->lces.es.theta_max = hi;
    }
    /* The seeker treats the speed loop as static: its bandwidth sqrt(k_up / T_p,n)
     * (the shaft lag with damping >= 0.5) must reach the seeker's inner bandwidth. */
    const dtn_real_t t_pn = p->speed.shaft_time_constant;
    dtn_real_t k_up_min = p->es.inner_bandwidth * p->es.inner_bandwidth * t_pn;
    if (t_pn > DTN_R(0.0) && k_up_min * t_pn > DTN_R(1.0)) {
        /* Not above the speed controller's damping bound k_up T_p,n <= 1 (rounding at
         * equality included); if that is too slow, init refuses the pair. */
        k_up_min = DTN_R(1.0) / t_pn;
    }
    if (p->detuning == DTN_DETUNING_ES && p->speed.k_up < k_up_min) {
        p->speed.k_up = k_up_min;
    }
    /* One ship model and one set of actuator limits for every module that has a copy:
     * the heading loop's Nomoto model and rudder stop, the bridge's rudder rate (the gear's),
     * the MPC's servo time constant and the speed loop's shaft lag. */
    p->mpc.nomoto_t = p->heading.nomoto_t;
    p->mpc.nomoto_k = p->heading.nomoto_k;
    p->l1_heading.delta_max = p->heading.delta_max;
    p->l1_heading.delta_rate_max = p->rudder_rate_max;
    /* The L1 heading law's rudder effect omega = |k_n/t_n| (7.65) (the bridge turns the rudder
     * round for it where k_n/t_n < 0, see rudder_sign()): known to a factor of 4 either
     * way from the Nomoto model, and started at its lower bound (the cautious guess: more
     * rudder than needed, not less). Bounded away from 0: at omegah = 0 the filter D(s)
     * integrates with no feedback through the rudder, and noise alone winds it up. */
    const dtn_real_t rudder_effect = DTN_FABS(p->heading.nomoto_k / p->heading.nomoto_t);
    if (rudder_effect > DTN_R(0.0)) {
        p->l1_heading.omega_min = DTN_R(0.25) * rudder_effect;
        p->l1_heading.omega_max = DTN_R(4.0) * rudder_effect;
        p->l1_heading.omega0 = p->l1_heading.omega_min;
    }
    p->actuators.rudder_angle_max = p->heading.delta_max;
    p->actuators.rudder_rate_max = p->rudder_rate_max;
    p->actuators.rudder_time_constant = p->mpc.rudder_time_constant;
    p->actuators.shaft_time_constant = p->speed.shaft_time_constant;
}

/* (7.65) takes a rudder whose positive deflection turns the ship to starboard
 * (k_n/t_n > 0, Table 7.1). On a ship whose rudder turns it the other way (the
 * DTC hull, docs/chapter7.md) the law steers a rudder turned round. */
static dtn_real_t rudder_sign(const dtn_bridge_params_t *params)
{
    return params->heading.nomoto_k / params->heading.nomoto_t > DTN_R(0.0) ? DTN_R(1.0) : DTN_R(-1.0);
}

/* Both seekers end in the allocation (7.39)-(7.40): omega_e,d -> (u_d, psi_d)
 * around the measured (u, psi). If it refuses its input the set-points are
 * left untouched. */
static void allocate(dtn_bridge_state_t *state, const dtn_bridge_params_t *params, const dtn_sea_t *sea,
                     dtn_real_t omega_e_d, dtn_real_t u, dtn_real_t psi, bool seeker_limited, dtn_real_t *u_d,
                     dtn_real_t *psi_d, uint32_t *alarms)
{
    dtn_allocation_output_t alloc;
    if (dtn_allocation_step(&state->allocation, &params->allocation, sea, omega_e_d, u, psi, &alloc) != DTN_OK) {
        return;
    }
    *u_d = alloc.speed_setpoint;
    *psi_d = alloc.heading_setpoint;
    if (alloc.speed_limited || alloc.heading_limited || seeker_limited) {
        *alarms |= DTN_ALARM_SETPOINT_LIMIT;
    }
}

/* Section 7.3: the MPC commands thrust and rudder itself. Its prediction
 * starts from the measured speed, heading and yaw rate, the actual thrust
 * (the tachometer through the propeller model (7.51)) and the rudder angle;
 * the roll enters only through inputs_ok (as every law, it stops without the
 * MRU). Returns false (nothing run) when one of its inputs is missing. */
static bool mpc_step(dtn_bridge_state_t *state, const dtn_bridge_params_t *params, const dtn_sea_t *sea,
                     bool just_activated, bool inputs_ok, dtn_real_t u, dtn_real_t n, dtn_real_t delta,
                     dtn_mpc_output_t *out)
{
    if (!inputs_ok) {
        return false;
    }
    const dtn_real_t thrust = dtn_propeller_effective_thrust(&state->speed_ctl, &params->speed, n, u);
    if (just_activated || !state->mpc.primed) {
        /* omega_e,0 of (7.22): the encounter frequency of the cruise the ship
         * was on when the roll set in, at the speed it made (a speed loop that
         * falls short of the nominal speed would otherwise shift the objective). */
        const dtn_real_t omega_e0 = dtn_encounter_frequency(sea, u, params->nominal_heading);
        dtn_mpc_reset(&state->mpc, &params->mpc, params->nominal_heading, omega_e0, thrust, delta);
    } else if (!state->mpc_in_control) {
        /* Back after a hold: from the actuators as they are now, same objective. */
        dtn_mpc_reset(&state->mpc, &params->mpc, params->nominal_heading, state->mpc.omega_e0, thrust, delta);
    }
    return dtn_mpc_step(&state->mpc, &params->mpc, sea, u, state->heading, state->yaw_rate, thrust, delta, out) ==
           DTN_OK;
}

/* The MPC gives thrust and rudder back to the speed and heading loops: the
 * speed loop takes over at the set-point u_d from the shaft in force, the
 * heading loop's reference from the heading the ship is on. */
static void hand_over_from_mpc(dtn_bridge_state_t *state, dtn_real_t u_d)
{
    dtn_speed_controller_reset(&state->speed_ctl, u_d, state->last_command.shaft_speed_setpoint);
    dtn_heading_controller_reset(&state->heading_ctl, state->heading);
}

/* The effective thrust tau asked of the propeller -> shaft set-point, by
 * (7.51) inverted at the measured speed, within the shaft limits. */
static dtn_real_t shaft_for_thrust(const dtn_bridge_state_t *state, const dtn_bridge_params_t *params,
                                   dtn_real_t tau, dtn_real_t u, uint32_t *alarms)
{
    dtn_real_t n = params->speed.n_min;
    const bool below = dtn_propeller_shaft_speed_for_thrust(&state->speed_ctl, &params->speed, tau, u, &n);
    const dtn_real_t n_cl = dtn_saturate(n, params->speed.n_min, params->speed.n_max);
    if (below || n_cl != n) {
        *alarms |= DTN_ALARM_SETPOINT_LIMIT;
    }
    return n_cl;
}

/* The mission speed at bridge time t (the nominal speed with its planned change). */
static dtn_real_t mission_speed(const dtn_bridge_params_t *p, dtn_real_t t)
{
    dtn_real_t f = DTN_R(0.0);
    if (t >= p->mission_change_start) {
        f = p->mission_change_duration > DTN_R(0.0) ? (t - p->mission_change_start) / p->mission_change_duration
                                                    : DTN_R(1.0);
    }
    return p->nominal_speed + p->mission_speed_change * dtn_saturate(f, DTN_R(0.0), DTN_R(1.0));
}

static dtn_sea_t sea_of(const dtn_bridge_params_t *p)
{
    const dtn_sea_t sea = {p->omega_0, p->gravity, p->wave_direction};
    return sea;
}

/* Reports st as a refusal of param (when it is one) and passes it on. */
static dtn_status_t refuse(dtn_bridge_param_t *refused, dtn_bridge_param_t param, dtn_status_t st)
{
    if (st != DTN_OK) {
        *refused = param;
    }
    return st;
}

static dtn_status_t check_dts(const dtn_bridge_params_t *p)
{
    const dtn_status_t st = dtn_check_dt(p->dt);
    if (st != DTN_OK) {
        return st;
    }
    if (p->amplitude.dt != p->dt || p->ramp.dt != p->dt || p->speed.dt != p->dt ||
        p->heading.dt != p->dt || p->ekf.dt != p->dt || p->aranovskii.dt != p->dt || p->es.dt != p->dt ||
        p->allocation.dt != p->dt || p->generalised_force.dt != p->dt || p->actuators.dt != p->dt ||
        p->mpc.dt != p->dt || p->mission_return.dt != p->dt || p->lces.detector.dt != p->dt ||
        p->lces.es.dt != p->dt || p->l1_speed.dt != p->dt || p->l1_heading.dt != p->dt) {
        return DTN_ERR_DT;
    }
    return DTN_OK;
}

static dtn_status_t check_mission(const dtn_bridge_params_t *p)
{
    const dtn_real_t m[] = {p->mission_speed_change, p->mission_change_start, p->mission_change_duration};
    if (dtn_check_finite(m, 3) != DTN_OK || p->mission_change_start < DTN_R(0.0) ||
        p->mission_change_duration < DTN_R(0.0)) {
        return DTN_ERR_RANGE;
    }
    return DTN_OK;
}

static dtn_status_t check_nominal(const dtn_bridge_params_t *p)
{
    const dtn_real_t v[] = {p->nominal_speed, p->nominal_heading};
    return dtn_check_finite(v, 2);
}

static dtn_status_t check_sea(const dtn_bridge_params_t *p)
{
    const dtn_real_t v[] = {p->omega_0, p->wave_direction, p->gravity};
    const dtn_status_t st = dtn_check_finite(v, 3);
    if (st != DTN_OK) {
        return st;
    }
    return (p->omega_0 > DTN_R(0.0) && p->gravity > DTN_R(0.0)) ? DTN_OK : DTN_ERR_RANGE;
}

static dtn_status_t check_omega_phi(const dtn_bridge_params_t *p)
{
    if (!DTN_ISFINITE(p->omega_phi)) {
        return DTN_ERR_NOT_FINITE;
    }
    return (p->omega_phi > DTN_R(0.0)) ? DTN_OK : DTN_ERR_RANGE;
}

static dtn_status_t check_estimate_source(const dtn_bridge_params_t *p)
{
    if ((unsigned)p->estimate_source > (unsigned)DTN_ESTIMATE_FUSED || !DTN_ISFINITE(p->fused_bound_ratio) ||
        !(p->fused_bound_ratio > DTN_R(0.0)) || !DTN_ISFINITE(p->aranovskii_min_amplitude) ||
        p->aranovskii_min_amplitude < DTN_R(0.0)) {
        return DTN_ERR_RANGE;
    }
    return DTN_OK;
}

static dtn_status_t check_kinds(const dtn_bridge_params_t *p, dtn_bridge_param_t *refused)
{
    if ((unsigned)p->command_mode > (unsigned)DTN_COMMAND_GENERALISED_FORCE) {
        return refuse(refused, DTN_BRIDGE_PARAM_COMMAND_MODE, DTN_ERR_RANGE);
    }
    if ((unsigned)p->detuning > (unsigned)DTN_DETUNING_MPC) {
        return refuse(refused, DTN_BRIDGE_PARAM_DETUNING, DTN_ERR_RANGE);
    }
    return DTN_OK;
}

/* The bridge's own params, before any sub-module sees its own. */
static dtn_status_t check_params(const dtn_bridge_params_t *p, dtn_bridge_param_t *refused)
{
    dtn_status_t st = refuse(refused, DTN_BRIDGE_PARAM_DT, check_dts(p));
    if (st == DTN_OK) {
        st = refuse(refused, DTN_BRIDGE_PARAM_MISSION, check_mission(p));
    }
    if (st == DTN_OK) {
        st = refuse(refused, DTN_BRIDGE_PARAM_NOMINAL, check_nominal(p));
    }
    if (st == DTN_OK) {
        st = refuse(refused, DTN_BRIDGE_PARAM_SEA, check_sea(p));
    }
    if (st == DTN_OK) {
        st = refuse(refused, DTN_BRIDGE_PARAM_OMEGA_PHI, check_omega_phi(p));
    }
    if (st == DTN_OK) {
        st = refuse(refused, DTN_BRIDGE_PARAM_ESTIMATE_SOURCE, check_estimate_source(p));
    }
    if (st == DTN_OK) {
        st = check_kinds(p, refused);
    }
    return st;
}

/* The modules every law uses; each checks its own params. */
static dtn_status_t init_common_modules(dtn_bridge_state_t *state, const dtn_bridge_params_t *params)
{
    dtn_bridge_param_t *refused = &state->refused;
    dtn_status_t st = refuse(refused, DTN_BRIDGE_PARAM_AMPLITUDE,
                             dtn_amplitude_detector_init(&state->amplitude, &params->amplitude));
    if (st == DTN_OK) {
        st = refuse(refused, DTN_BRIDGE_PARAM_SUPERVISOR, dtn_supervisor_init(&state->supervisor, &params->supervisor));
    }
    if (st == DTN_OK) {
        st = refuse(refused, DTN_BRIDGE_PARAM_RAMP, dtn_ramp_init(&state->ramp, &params->ramp));
    }
    if (st == DTN_OK) {
        st = refuse(refused, DTN_BRIDGE_PARAM_SPEED, dtn_speed_controller_init(&state->speed_ctl, &params->speed));
    }
    if (st == DTN_OK) {
        st = refuse(refused, DTN_BRIDGE_PARAM_HEADING,
                    dtn_heading_controller_init(&state->heading_ctl, &params->heading));
    }
    if (st == DTN_OK) {
        st = refuse(refused, DTN_BRIDGE_PARAM_INPUTS, dtn_input_monitor_init(&state->monitor, &params->inputs));
    }
    if (st == DTN_OK) {
        st = refuse(refused, DTN_BRIDGE_PARAM_EKF, dtn_ekf_init(&state->ekf, &params->ekf));
    }
    if (st == DTN_OK) {
        st = refuse(refused, DTN_BRIDGE_PARAM_GENERALISED_FORCE,
                    dtn_generalised_force_init(&state->generalised_force, &params->generalised_force));
    }
    if (st == DTN_OK) {
        st = refuse(refused, DTN_BRIDGE_PARAM_ACTUATORS, dtn_actuator_monitor_init(&state->actuators, &params->actuators));
    }
    if (st == DTN_OK) {
        st = refuse(refused, DTN_BRIDGE_PARAM_ARANOVSKII, dtn_aranovskii_init(&state->aranovskii, &params->aranovskii));
    }
    return st;
}

/* The modules only the selected detuning law uses, and the mission return. */
static dtn_status_t init_law_modules(dtn_bridge_state_t *state, const dtn_bridge_params_t *params)
{
    dtn_bridge_param_t *refused = &state->refused;
    const dtn_detuning_kind_t law = params->detuning;
    dtn_status_t st = DTN_OK;
    if (law == DTN_DETUNING_ES) {
        st = refuse(refused, DTN_BRIDGE_PARAM_ES, dtn_es_init(&state->es, &params->es));
    }
    if (st == DTN_OK && (law == DTN_DETUNING_ES || law == DTN_DETUNING_ES_LCM)) {
        st = refuse(refused, DTN_BRIDGE_PARAM_ALLOCATION, dtn_allocation_init(&state->allocation, &params->allocation));
    }
    if (st == DTN_OK && law == DTN_DETUNING_ES_LCM) {
        st = refuse(refused, DTN_BRIDGE_PARAM_LCES, dtn_lces_init(&state->lces, &params->lces));
        if (st == DTN_OK) {
            st = refuse(refused, DTN_BRIDGE_PARAM_L1_SPEED, dtn_l1_speed_init(&state->l1_speed, &params->l1_speed));
        }
        if (st == DTN_OK) {
            st = refuse(refused, DTN_BRIDGE_PARAM_L1_HEADING,
                        dtn_l1_heading_init(&state->l1_heading, &params->l1_heading));
        }
    }
    if (st == DTN_OK && law == DTN_DETUNING_MPC) {
        st = refuse(refused, DTN_BRIDGE_PARAM_MPC, dtn_mpc_init(&state->mpc, &params->mpc));
    }
    if (st == DTN_OK) {
        st = refuse(refused, DTN_BRIDGE_PARAM_MISSION_RETURN,
                    dtn_mission_return_init(&state->mission_return, &params->mission_return));
    }
    return st;
}

/* The set-point rate limiters: the gear's rudder rate and the speed loop's shaft rate. */
static dtn_status_t init_rate_limiters(dtn_bridge_state_t *state, const dtn_bridge_params_t *params)
{
    dtn_bridge_param_t *refused = &state->refused;
    if (!DTN_ISFINITE(params->gnss_heading_min_sog) || params->gnss_heading_min_sog < DTN_R(0.0)) {
        return refuse(refused, DTN_BRIDGE_PARAM_GNSS_HEADING_SOG, DTN_ERR_RANGE);
    }
    if (!DTN_ISFINITE(params->rudder_rate_max) || !(params->rudder_rate_max > DTN_R(0.0))) {
        return refuse(refused, DTN_BRIDGE_PARAM_RUDDER_RATE, DTN_ERR_RANGE);
    }
    const dtn_rate_limiter_params_t rl = {params->dt, params->rudder_rate_max};
    dtn_status_t st = refuse(refused, DTN_BRIDGE_PARAM_RUDDER_RATE, dtn_rate_limiter_init(&state->rudder_limiter, &rl));
    const dtn_rate_limiter_params_t sl = {params->dt, params->speed.n_dot_max};
    if (st == DTN_OK) {
        st = refuse(refused, DTN_BRIDGE_PARAM_SPEED, dtn_rate_limiter_init(&state->shaft_limiter, &sl));
    }
    return st;
}

/* The ramp's own cross-module checks (from (7.16)). */
static dtn_status_t check_ramp_composition(const dtn_bridge_params_t *p, dtn_bridge_param_t *refused)
{
    const dtn_sea_t sea = sea_of(p);
    const dtn_real_t c = DTN_FABS(DTN_COS(p->wave_direction - p->nominal_heading));
    if (c < p->ramp.min_abs_cos) {
        return refuse(refused, DTN_BRIDGE_PARAM_RAMP_GEOMETRY, DTN_ERR_GEOMETRY);
    }
    /* The ramp asks for |du_d/dt| = |eps| / (k_w |cos|) (from (7.16));
     * above the set-point rate limit the ship could not follow it. 5 %
     * slack: the thesis' tables pair eps and the deceleration limit to
     * their printed digits (1.7889e-4 / k_w = 0.0080004 vs 0.008 m/s^2
     * when omega_0 comes from lambda = 281 m), and a limiter that is a
     * few per mille slow only delays the set-point a little. */
    if (DTN_FABS(p->ramp.eps) > DTN_R(1.05) * p->speed.u_dot_max * dtn_wave_number(&sea) * c) {
        return refuse(refused, DTN_BRIDGE_PARAM_RAMP_RATE, DTN_ERR_TIME_SCALE);
    }
    return DTN_OK;
}

/* Cross-module checks, after each module has accepted its own params. */
static dtn_status_t check_composition(const dtn_bridge_params_t *p, dtn_bridge_param_t *refused)
{
    const dtn_real_t u_end = p->nominal_speed + p->mission_speed_change;
    if (p->nominal_speed < p->speed.u_d_min || p->nominal_speed > p->speed.u_d_max ||
        u_end < p->speed.u_d_min || u_end > p->speed.u_d_max) {
        return refuse(refused, DTN_BRIDGE_PARAM_SPEED_RANGE, DTN_ERR_RANGE);
    }
    /* Why: parametric roll is at omega_phi; the detector's filters must sit
     * below the roll frequency to pass the roll and smooth its square. */
    if (!(p->amplitude.omega_h < p->omega_phi) || !(p->amplitude.omega_l < p->omega_phi)) {
        return refuse(refused, DTN_BRIDGE_PARAM_DETECTOR_CORNERS, DTN_ERR_TIME_SCALE);
    }
    /* Why: the seeker treats the speed loop as static; it must be faster than
     * the seeker's own bandwidth (speed loop with the shaft lag: sqrt(k_up / T_p,n)). */
    if (p->detuning == DTN_DETUNING_ES &&
        DTN_SQRT(p->speed.k_up / p->speed.shaft_time_constant) < p->es.inner_bandwidth * (DTN_R(1.0) - DTN_R(1e-9))) {
        return refuse(refused, DTN_BRIDGE_PARAM_ES_TIME_SCALE, DTN_ERR_TIME_SCALE);
    }
    /* The objectives (7.29) and (7.20) must see the resonance where the bridge believes it is. */
    if ((p->detuning == DTN_DETUNING_ES && p->es.cost.omega_phi != p->omega_phi) ||
        (p->detuning == DTN_DETUNING_MPC && p->mpc.cost.omega_phi != p->omega_phi) ||
        (p->mission_return.enabled && p->mission_return.omega_phi != p->omega_phi)) {
        return refuse(refused, DTN_BRIDGE_PARAM_OBJECTIVE_OMEGA_PHI, DTN_ERR_RANGE);
    }
    return (p->detuning == DTN_DETUNING_RAMP) ? check_ramp_composition(p, refused) : DTN_OK;
}

dtn_status_t dtn_bridge_init(dtn_bridge_state_t *state, const dtn_bridge_params_t *params)
{
    if (state == NULL || params == NULL) {
        return DTN_ERR_NULL;
    }
    dtn_bridge_param_t refused = DTN_BRIDGE_PARAM_NONE;
    dtn_status_t st = check_params(params, &refused);
    if (st != DTN_OK) {
        state->refused = refused;
        return st;
    }
    memset(state, 0, sizeof *state);
    state->refused = DTN_BRIDGE_PARAM_NONE;
    st = init_common_modules(state, params);
    if (st == DTN_OK) {
        st = init_law_modules(state, params);
    }
    if (st == DTN_OK) {
        st = init_rate_limiters(state, params);
    }
    if (st == DTN_OK) {
        st = check_composition(params, &state->refused);
    }
    if (st != DTN_OK) {
        return st;
    }
    const dtn_real_t u0 = params->nominal_speed;
    const dtn_sea_t sea_at_init = sea_of(params);
    state->nominal_shaft_speed =
        dtn_speed_controller_steady_shaft_speed(&state->speed_ctl, &params->speed, u0);
    state->nominal_thrust = dtn_speed_controller_steady_thrust(&params->speed, u0);
    dtn_speed_controller_reset(&state->speed_ctl, u0, state->nominal_shaft_speed);
    state->speed = u0;
    state->heading = dtn_wrap_pi(params->nominal_heading);
    state->last_command.shaft_speed_setpoint = state->nominal_shaft_speed;
    state->last_command.rudder_angle_setpoint = DTN_R(0.0);
    state->last_command.mode = DTN_MODE_MONITOR;
    dtn_rate_limiter_reset(&state->rudder_limiter, DTN_R(0.0));
    dtn_rate_limiter_reset(&state->shaft_limiter, state->nominal_shaft_speed);
    state->last_thrust = state->nominal_thrust;
    state->omega_0_used = params->omega_0;
    state->heading_setpoint = dtn_wrap_pi(params->nominal_heading);
    state->law_speed_setpoint = u0;
    state->law_omega_e_desired = dtn_encounter_frequency(&sea_at_init, u0, params->nominal_heading);
    dtn_generalised_force_preload(&state->generalised_force, &params->generalised_force, state->nominal_thrust);
    state->last_command.command_mode = params->command_mode;
    if (params->detuning == DTN_DETUNING_ES_LCM) {
        /* Bumpless start of the L1 loops at the nominal condition. */
        dtn_l1_speed_reset(&state->l1_speed, &params->l1_speed, u0, state->nominal_thrust);
        dtn_l1_heading_reset(&state->l1_heading, &params->l1_heading, state->heading_setpoint,
                             state->heading_setpoint);
    }
    return DTN_OK;
}

/* Bumpless (re)start. A bridge that boots cannot tell a cold start from a
 * restart in mid-voyage, so on its first cycle it starts from where the ship
 * is, not from the nominal condition of init: the output rate limiters at the
 * measured shaft speed and rudder angle, the speed set-point at the measured
 * speed (speed log, else GNSS SOG). From there every set-point moves at its
 * rate limit; a quantity not measured this cycle keeps its init value. */
static void prime_from_measurements(dtn_bridge_state_t *state, const dtn_bridge_params_t *params,
                                    const dtn_bridge_inputs_t *inputs, const dtn_input_monitor_output_t *mon)
{
    if (state->cycles != 0) {
        return;
    }
    if (mon->usable[DTN_INPUT_SHAFT]) {
        const dtn_real_t n = dtn_saturate(inputs->shaft.shaft_speed, params->speed.n_min, params->speed.n_max);
        dtn_rate_limiter_reset(&state->shaft_limiter, n);
        state->last_command.shaft_speed_setpoint = n;
    }
    if (mon->usable[DTN_INPUT_RUDDER]) {
        const dtn_real_t delta =
            dtn_saturate(inputs->rudder.angle, -params->heading.delta_max, params->heading.delta_max);
        dtn_rate_limiter_reset(&state->rudder_limiter, delta);
        state->last_command.rudder_angle_setpoint = delta;
    }
    /* Within 0.2 m/s of the mission speed (4 sigma of a 0.05 m/s speed log) the
     * ship is taken to be at it: one noisy sample must not make a cold start a
     * manoeuvre (the feed-forward of a set-point ramp asks full thrust for it). */
    const dtn_real_t u_mission = mission_speed(params, DTN_R(0.0));
    dtn_real_t u = u_mission;
    if (mon->usable[DTN_INPUT_SPEEDLOG]) {
        u = inputs->speedlog.speed;
    } else if (mon->usable[DTN_INPUT_GNSS]) {
        u = inputs->gnss.sog;
    }
    if (DTN_FABS(u - u_mission) <= DTN_R(0.2)) {
        u = u_mission;
    }
    u = dtn_saturate(u, params->speed.u_d_min, params->speed.u_d_max);
    dtn_speed_controller_reset(&state->speed_ctl, u, state->last_command.shaft_speed_setpoint);
    /* The thrust that holds u: the speed loops' (and (3.15)'s) starting demand. */
    state->last_thrust = dtn_speed_controller_steady_thrust(&params->speed, u);
    dtn_generalised_force_preload(&state->generalised_force, &params->generalised_force, state->last_thrust);
    if (params->detuning == DTN_DETUNING_ES_LCM) {
        dtn_l1_speed_reset(&state->l1_speed, &params->l1_speed, u, state->last_thrust);
    }
}

/* Bridge time from the cycle's utime. Unsigned arithmetic: the difference of
 * two int64 values always fits in uint64 when utime >= start, so no overflow. */
static dtn_real_t bridge_time(dtn_bridge_state_t *s, int64_t utime_us)
{
    if (!s->started) {
        s->started = true;
        s->start_utime_us = utime_us;
        s->time_s = DTN_R(0.0);
        return s->time_s;
    }
    if (utime_us >= s->start_utime_us) {
        const uint64_t d = (uint64_t)utime_us - (uint64_t)s->start_utime_us;
        /* Divide (not multiply by 1e-6) so whole seconds come out exact. */
        const dtn_real_t t = (dtn_real_t)d / DTN_R(1.0e6);
        if (t > s->time_s) {
            s->time_s = t;
        }
    }
    return s->time_s;
}

dtn_status_t dtn_bridge_step(dtn_bridge_state_t *state, const dtn_bridge_params_t *params,
                             const dtn_bridge_inputs_t *inputs, dtn_bridge_command_t *command,
                             dtn_bridge_status_t *status)
{
    if (state == NULL || params == NULL || inputs == NULL || command == NULL || status == NULL) {
        return DTN_ERR_NULL;
    }
    uint32_t alarms = 0u;
    bool rejected = false;

    /* ---- validate ------------------------------------------------------ */
    const dtn_real_t t = bridge_time(state, inputs->utime_us);
    dtn_input_monitor_output_t mon;
    rejected = dtn_input_monitor_step(&state->monitor, &params->inputs, inputs->utime_us, inputs, &mon) ==
               DTN_ERR_INPUT;
    if (rejected) {
        alarms |= DTN_ALARM_INPUT_REJECTED;
    }
    prime_from_measurements(state, params, inputs, &mon);
    static const uint32_t channel_alarm[DTN_INPUT_COUNT] = {
        DTN_ALARM_MRU_FAULT,  DTN_ALARM_GYRO_FAULT,  DTN_ALARM_SPEEDLOG_FAULT,
        DTN_ALARM_GNSS_FAULT, DTN_ALARM_SHAFT_FAULT, DTN_ALARM_RUDDER_FAULT};
    for (int ch = 0; ch < DTN_INPUT_COUNT; ++ch) {
        /* Missing before the channel's first timeout is start-up, not a fault. */
        if (!mon.healthy[ch] && mon.faults[ch] != 0u) {
            alarms |= channel_alarm[ch];
        }
    }
    /* Do the actuators do what the last command asked? (Only in actuator mode:
     * in generalised-force mode the set-points are not what the ship executes.) */
    if (params->command_mode == DTN_COMMAND_ACTUATORS && state->cycles > 0) {
        (void)dtn_actuator_monitor_step(&state->actuators, &params->actuators,
                                        state->last_command.rudder_angle_setpoint,
                                        state->last_command.shaft_speed_setpoint, inputs->rudder.angle,
                                        mon.usable[DTN_INPUT_RUDDER], inputs->shaft.shaft_speed,
                                        mon.usable[DTN_INPUT_SHAFT]);
        if (state->actuators.rudder_fault) {
            alarms |= DTN_ALARM_RUDDER_FAULT;
        }
        if (state->actuators.shaft_fault) {
            alarms |= DTN_ALARM_SHAFT_FAULT;
        }
    }
    const bool mru_ok = mon.healthy[DTN_INPUT_MRU];
    const bool gyro_ok = mon.healthy[DTN_INPUT_GYRO];
    const bool speedlog_ok = mon.healthy[DTN_INPUT_SPEEDLOG];
    const bool gnss_ok = mon.healthy[DTN_INPUT_GNSS];

    if (mon.usable[DTN_INPUT_MRU]) {
        state->roll = dtn_saturate(inputs->mru.roll, -params->amplitude.input_max, params->amplitude.input_max);
        state->yaw_rate = dtn_saturate(inputs->mru.yaw_rate, -params->heading.yaw_rate_max,
                                       params->heading.yaw_rate_max);
        state->have_roll = true;
        state->have_yaw_rate = true;
    }
    /* Heading: gyro, else GNSS course over ground when the ship makes way. */
    bool heading_ok = gyro_ok;
    if (mon.usable[DTN_INPUT_GYRO]) {
        state->heading = dtn_wrap_pi(inputs->gyro.heading);
        state->have_heading = true;
    } else if (!gyro_ok && gnss_ok && inputs->gnss.sog > params->gnss_heading_min_sog) {
        heading_ok = true;
        alarms |= DTN_ALARM_HEADING_FROM_GNSS;
        if (mon.usable[DTN_INPUT_GNSS]) {
            state->heading = dtn_wrap_pi(inputs->gnss.cog);
            state->have_heading = true;
        }
    }
    /* Yaw rate without the MRU: differentiate the heading samples (the heading
     * controller low-passes its yaw-rate input). */
    const bool heading_sample = mon.usable[DTN_INPUT_GYRO] || (heading_ok && mon.usable[DTN_INPUT_GNSS]);
    const int64_t heading_utime = mon.usable[DTN_INPUT_GYRO] ? inputs->gyro.h.utime_us : inputs->gnss.h.utime_us;
    if (!mru_ok && heading_sample && state->have_heading_sample && heading_utime > state->last_heading_utime) {
        const dtn_real_t dts = (dtn_real_t)(heading_utime - state->last_heading_utime) / DTN_R(1.0e6);
        state->yaw_rate = dtn_saturate(dtn_angle_diff(state->heading, state->last_heading_sample) / dts,
                                       -params->heading.yaw_rate_max, params->heading.yaw_rate_max);
    }
    if (heading_sample) {
        state->last_heading_sample = state->heading;
        state->last_heading_utime = heading_utime;
        state->have_heading_sample = true;
    }
    const bool yaw_rate_ok = mru_ok || (heading_ok && state->have_heading_sample);
    /* Speed: speed log, else GNSS speed over ground (no current assumed). */
    bool speed_ok = speedlog_ok;
    if (mon.usable[DTN_INPUT_SPEEDLOG]) {
        state->speed = dtn_saturate(inputs->speedlog.speed, -params->speed.u_abs_max, params->speed.u_abs_max);
        state->have_speed = true;
    } else if (!speedlog_ok && gnss_ok) {
        speed_ok = true;
        alarms |= DTN_ALARM_SPEED_FROM_GNSS;
        if (mon.usable[DTN_INPUT_GNSS]) {
            state->speed = dtn_saturate(inputs->gnss.sog, -params->speed.u_abs_max, params->speed.u_abs_max);
            state->have_speed = true;
        }
    }
    if (!mru_ok || !state->have_roll) {
        alarms |= DTN_ALARM_NO_MRU;
    }
    if (!heading_ok || !state->have_heading) {
        alarms |= DTN_ALARM_NO_HEADING;
    }
    if (!speed_ok || !state->have_speed) {
        alarms |= DTN_ALARM_NO_SPEED;
    }

    /* ---- observe ------------------------------------------------------- */
    dtn_real_t amplitude = state->amplitude.amplitude;
    if (mon.usable[DTN_INPUT_MRU]) { /* only fresh roll: a held value would fake a steady heel */
        amplitude = dtn_amplitude_detector_step(&state->amplitude, &params->amplitude, state->roll, NULL);
    }
    /* (7.16) with the measured speed and heading (nominal ones until measured). */
    const dtn_real_t u_meas = state->have_speed ? state->speed : params->nominal_speed;
    const dtn_real_t psi_meas = state->have_heading ? state->heading : params->nominal_heading;
    const dtn_sea_t known_sea = sea_of(params);

    /* The signal-based observer runs every cycle, whatever the source (it is
     * cheap and the status carries it); the EKF, most of a cycle's cost, only
     * when the source needs it or ekf_always asks for its estimate anyway. */
    const bool run_ekf = params->ekf_always || params->estimate_source == DTN_ESTIMATE_EKF ||
                         params->estimate_source == DTN_ESTIMATE_FUSED;
    dtn_ekf_input_t ekf_in;
    ekf_in.roll = inputs->mru.roll;
    ekf_in.roll_rate = inputs->mru.roll_rate;
    ekf_in.speed = state->speed;
    ekf_in.heading = state->heading;
    ekf_in.tau_surge = state->last_thrust;
    ekf_in.roll_fresh = mon.usable[DTN_INPUT_MRU];
    ekf_in.roll_rate_fresh = mon.usable[DTN_INPUT_MRU];
    ekf_in.speed_fresh = speed_ok && state->have_speed &&
                         (mon.usable[DTN_INPUT_SPEEDLOG] || mon.usable[DTN_INPUT_GNSS]);
    ekf_in.heading_valid = heading_ok && state->have_heading;
    dtn_ekf_output_t ekf_out;
    if (run_ekf) {
        (void)dtn_ekf_step(&state->ekf, &params->ekf, &ekf_in, &ekf_out);
    } else {
        ekf_out = state->ekf.out; /* its last estimate (the prior until it runs) */
    }
    dtn_aranovskii_output_t ara_out = state->aranovskii.out;
    if (mon.usable[DTN_INPUT_MRU]) {
        (void)dtn_aranovskii_step(&state->aranovskii, &params->aranovskii, state->roll, &ara_out);
    }

    /* The estimate the detuning law uses. */
    dtn_estimate_source_t source = params->estimate_source;
    if (source == DTN_ESTIMATE_FUSED) {
        const dtn_real_t w0 = ekf_out.x[DTN_EKF_OMEGA_0];
        source = (ekf_out.bound[DTN_EKF_OMEGA_0] < params->fused_bound_ratio * w0) ? DTN_ESTIMATE_EKF
                                                                                    : DTN_ESTIMATE_ARANOVSKII;
    }
    dtn_real_t omega_e = dtn_encounter_frequency(&known_sea, u_meas, psi_meas);
    if (source == DTN_ESTIMATE_EKF) {
        omega_e = ekf_out.x[DTN_EKF_OMEGA_E];
        state->omega_0_used = ekf_out.x[DTN_EKF_OMEGA_0];
    } else if (source == DTN_ESTIMATE_ARANOVSKII) {
        /* The roll carries omega_e only while it rolls: once detuning has damped it
         * out the signal-based estimate follows the free roll instead. The sea does
         * not change with the ship's speed, so omega_0 -- from the estimate by (7.16)
         * inverted -- is updated while the amplitude is trustworthy and held after;
         * omega_e then follows from the held omega_0 and the measured u, psi. */
        const bool trusted = (ara_out.flags & DTN_ARANOVSKII_AMPLITUDE_VALID) != 0u &&
                             ara_out.amplitude >= params->aranovskii_min_amplitude &&
                             (dtn_real_t)state->aranovskii.k * params->dt >= params->aranovskii.t_init;
        dtn_real_t w0 = state->omega_0_used;
        if (trusted && dtn_wave_frequency_for_encounter(&known_sea, ara_out.omega_e, u_meas, psi_meas, &w0) == DTN_OK) {
            state->omega_0_used = w0;
        }
        dtn_sea_t held = known_sea;
        held.omega_0 = state->omega_0_used;
        omega_e = dtn_encounter_frequency(&held, u_meas, psi_meas);
    } else {
        state->omega_0_used = params->omega_0;
    }
    dtn_sea_t sea = known_sea;
    sea.omega_0 = state->omega_0_used;

    /* ---- supervise ----------------------------------------------------- */
    dtn_supervisor_output_t sup;
    /* Without a healthy MRU the roll is unknown: no activation on it. */
    (void)dtn_supervisor_step(&state->supervisor, &params->supervisor,
                              params->detuning != DTN_DETUNING_NONE && mru_ok, t, amplitude, &sup);
    if (sup.parametric_roll_alarm) {
        alarms |= DTN_ALARM_PARAMETRIC_ROLL;
    }
    const dtn_mode_t mode = sup.active ? DTN_MODE_ACTIVE : DTN_MODE_MONITOR;

    /* ---- detune -------------------------------------------------------- */
    dtn_real_t psi_d = state->heading_setpoint; /* the ramp does not turn; the allocation does */
    dtn_real_t cost = DTN_R(0.0);
    const dtn_real_t u_mission = mission_speed(params, t);
    dtn_real_t u_d = u_mission;
    dtn_real_t omega_e_d = dtn_encounter_frequency(&sea, u_d, psi_d);
    /* Actuators as they are (the command in force when an indicator is lost). */
    const dtn_real_t n_meas = mon.usable[DTN_INPUT_SHAFT] ? inputs->shaft.shaft_speed
                                                          : state->last_command.shaft_speed_setpoint;
    const dtn_real_t delta_meas =
        mon.usable[DTN_INPUT_RUDDER] ? inputs->rudder.angle : state->last_command.rudder_angle_setpoint;
    /* Once the return to the mission has begun, the law's set-points are no longer used. */
    const bool returning = state->mission_return.phase != DTN_RETURN_WAITING;
    const bool mpc_law = params->detuning == DTN_DETUNING_MPC && sup.active && !returning;
    dtn_mpc_output_t mpc_out;
    bool mpc_ran = false;
    if (mpc_law) {
        /* u_d, psi_d and omega_e,d are what the plan predicts for the end of
         * this sample and of the horizon (for the status and a fallback). */
        const bool inputs_ok = mru_ok && speed_ok && state->have_speed && heading_ok && state->have_heading &&
                               yaw_rate_ok && state->have_yaw_rate;
        mpc_ran = mpc_step(state, params, &sea, sup.just_activated, inputs_ok, u_meas, n_meas, delta_meas,
                           &mpc_out);
        if (mpc_ran) {
            u_d = mpc_out.speed_predicted;
            psi_d = mpc_out.heading_predicted;
            omega_e_d = mpc_out.omega_e_final;
            cost = mpc_out.cost;
            if (mpc_out.plan_stale || mpc_out.no_plan) {
                alarms |= DTN_ALARM_MPC_NO_FRESH_PLAN;
            }
        } else {
            /* Without one of its inputs (the roll among them, as for every law)
             * the MPC stops and the speed and heading loops hold the speed and
             * heading it last predicted, taking over from the shaft in force and
             * the heading the ship is on; the MPC restarts from the actuators as
             * they are when its inputs return. */
            alarms |= DTN_ALARM_DETUNING_HELD;
            u_d = state->law_speed_setpoint;
            omega_e_d = state->law_omega_e_desired;
            if (state->mpc_in_control) {
                hand_over_from_mpc(state, u_d);
            }
        }
        state->heading_setpoint = psi_d;
    } else if (sup.active && !mru_ok) {
        /* Lost MRU: stop detuning where it is (speed and heading set-points held,
         * the law paused) until the roll is measured again; then it resumes from
         * the same point, so nothing jumps. Whatever the law: the set-points are
         * the ones the detuning stage last handed on. */
        alarms |= DTN_ALARM_DETUNING_HELD;
        u_d = state->law_speed_setpoint;
        omega_e_d = state->law_omega_e_desired;
    } else if (params->detuning == DTN_DETUNING_ES_LCM && !sup.active) {
        if (mon.usable[DTN_INPUT_MRU]) { /* the detector runs before activation too */
            (void)dtn_lces_observe(&state->lces, &params->lces, state->roll, NULL);
        }
    } else if ((params->detuning == DTN_DETUNING_ES || params->detuning == DTN_DETUNING_ES_LCM) && sup.active) {
        /* Section 7.4: the seeker moves omega_e,d downhill on J (7.29); Section
         * 7.5.4: the limit-cycle seeker minimises the detected roll amplitude
         * itself, with no knowledge of the resonant band. Either way the
         * allocation maps omega_e,d to (u_d, psi_d). Without a new omega_e,d the
         * set-points in force are held. */
        u_d = state->law_speed_setpoint;
        omega_e_d = state->law_omega_e_desired;
        if (params->detuning == DTN_DETUNING_ES) {
            if (sup.just_activated) {
                dtn_es_reset(&state->es, &params->es, omega_e,
                             dtn_encounter_frequency(&sea, params->nominal_speed, params->nominal_heading));
            }
        } else if (sup.just_activated) {
            dtn_lces_reset(&state->lces, &params->lces, omega_e);
        }
        if (sup.just_activated) {
            dtn_allocation_reset(&state->allocation, state->law_speed_setpoint, state->heading_setpoint,
                                 params->nominal_heading);
        }
        dtn_es_output_t es_out;
        dtn_lces_output_t lc;
        bool seeker_ok = false, limited = false;
        if (params->detuning == DTN_DETUNING_ES) {
            seeker_ok = dtn_es_step(&state->es, &params->es, omega_e, &es_out) == DTN_OK;
            if (seeker_ok) {
                omega_e_d = es_out.omega_e_desired;
                cost = es_out.cost;
                limited = es_out.limited;
            }
        } else {
            seeker_ok = mon.usable[DTN_INPUT_MRU] &&
                        dtn_lces_step(&state->lces, &params->lces, state->roll, &lc) == DTN_OK;
            if (seeker_ok) {
                omega_e_d = lc.omega_e_desired;
                cost = lc.amplitude;
                limited = lc.limited;
            }
        }
        if (seeker_ok) {
            allocate(state, params, &sea, omega_e_d, u_meas, psi_meas, limited, &u_d, &psi_d, &alarms);
        }
        state->heading_setpoint = psi_d;
    } else if (params->detuning == DTN_DETUNING_RAMP) {
        /* omega_e,0 is taken from the current (rate-limited) speed set-point. */
        const dtn_real_t u_ref = sup.active ? state->speed_ctl.u_d_limiter.y : u_mission;
        dtn_ramp_output_t ramp;
        const dtn_status_t rst =
            dtn_ramp_step(&state->ramp, &params->ramp, &sea, sup.active, u_ref, psi_d, &ramp);
        if (rst == DTN_ERR_GEOMETRY) {
            alarms |= DTN_ALARM_NO_DETUNING_AUTHORITY;
        }
        if (ramp.limited) {
            alarms |= DTN_ALARM_SETPOINT_LIMIT;
        }
        if (DTN_ISFINITE(ramp.speed_setpoint) && DTN_ISFINITE(ramp.omega_e_desired)) {
            u_d = ramp.speed_setpoint;
            omega_e_d = ramp.omega_e_desired;
        }
    }

    /* ---- return to the mission ----------------------------------------- */
    /* Once the roll has stayed quiet, the set-points go back towards the
     * mission as far as they stay clear of the band the law left (only with a
     * healthy MRU: the return watches the roll). */
    if (sup.active && params->mission_return.enabled && mru_ok) {
        dtn_mission_return_output_t ret;
        if (dtn_mission_return_step(&state->mission_return, &params->mission_return, &sea, amplitude, u_d, psi_d,
                                    u_mission, params->nominal_heading, &ret) == DTN_OK &&
            ret.in_control) {
            if (mpc_ran || state->mpc_in_control) {
                mpc_ran = false;
                hand_over_from_mpc(state, ret.speed_setpoint);
            }
            u_d = ret.speed_setpoint;
            psi_d = ret.heading_setpoint;
            omega_e_d = dtn_encounter_frequency(&sea, u_d, psi_d);
            state->heading_setpoint = psi_d;
            alarms |= (state->mission_return.phase == DTN_RETURN_STOPPED) ? DTN_ALARM_DETUNING_HELD
                                                                          : DTN_ALARM_RETURNING;
        }
    }

    state->law_speed_setpoint = u_d;
    state->law_omega_e_desired = omega_e_d;

    /* ---- speed control ------------------------------------------------- */
    /* Without any speed measurement the shaft set-point is held (open loop). */
    dtn_real_t shaft = state->last_command.shaft_speed_setpoint;
    dtn_real_t thrust = state->last_thrust;
    dtn_real_t speed_sp = state->speed_ctl.u_d_limiter.primed ? state->speed_ctl.u_d_limiter.y : params->nominal_speed;
    const bool l1 = params->detuning == DTN_DETUNING_ES_LCM; /* Section 7.5: L1 adaptive inner loops */
    if (mpc_ran) {
        thrust = mpc_out.thrust_setpoint;
        shaft = shaft_for_thrust(state, params, thrust, u_meas, &alarms);
        speed_sp = mpc_out.speed_predicted;
    } else if (l1 && speed_ok && state->have_speed) {
        dtn_l1_speed_output_t lo;
        if (dtn_l1_speed_step(&state->l1_speed, &params->l1_speed, u_d, state->speed, n_meas, &lo) == DTN_OK) {
            shaft = lo.shaft_speed_setpoint;
            thrust = lo.thrust_demand;
            speed_sp = u_d;
            if (lo.shaft_limited) {
                alarms |= DTN_ALARM_SETPOINT_LIMIT;
            }
        }
    } else if (speed_ok && state->have_speed) {
        dtn_speed_controller_output_t so;
        if (dtn_speed_controller_step(&state->speed_ctl, &params->speed, u_d, state->speed, &so) ==
            DTN_OK) {
            shaft = so.shaft_speed_setpoint;
            thrust = so.thrust_demand;
            speed_sp = so.speed_setpoint;
            if (so.shaft_limited) {
                alarms |= DTN_ALARM_SETPOINT_LIMIT;
            }
        }
    }

    /* ---- heading control ----------------------------------------------- */
    /* Without heading or yaw rate: rudder to midships (through the rate limit). */
    dtn_real_t rudder = DTN_R(0.0);
    dtn_real_t psi_sp = dtn_wrap_pi(psi_d);
    if (mpc_ran) {
        rudder = mpc_out.rudder_setpoint;
        psi_sp = dtn_wrap_pi(mpc_out.heading_predicted);
    } else if (l1 && params->l1_heading_enabled && heading_ok && yaw_rate_ok && state->have_heading &&
               state->have_yaw_rate) {
        dtn_l1_heading_output_t ho;
        const dtn_real_t sign = rudder_sign(params);
        if (dtn_l1_heading_step(&state->l1_heading, &params->l1_heading, psi_d, state->heading, state->yaw_rate,
                                sign * delta_meas, &ho) == DTN_OK) {
            rudder = sign * ho.rudder_setpoint;
            if (ho.saturated) {
                alarms |= DTN_ALARM_SETPOINT_LIMIT;
            }
        }
    } else if (heading_ok && yaw_rate_ok && state->have_heading && state->have_yaw_rate) {
        dtn_heading_controller_output_t ho;
        if (dtn_heading_controller_step(&state->heading_ctl, &params->heading, psi_d, state->heading,
                                        state->yaw_rate, &ho) == DTN_OK) {
            rudder = ho.rudder_setpoint;
            psi_sp = ho.psi_r;
            if (ho.saturated) {
                alarms |= DTN_ALARM_SETPOINT_LIMIT;
            }
        }
    }

    /* Last line of defence: a command is never non-finite. */
    if (!DTN_ISFINITE(shaft)) {
        shaft = state->last_command.shaft_speed_setpoint;
    }
    if (!DTN_ISFINITE(rudder)) {
        rudder = state->last_command.rudder_angle_setpoint;
    }
    /* No set-point jump, whatever the cause (an input returning, a fallback, a law
     * whose own controller has no rate limit, as the L1 speed loop). For the
     * feedback-linearising speed controller, limited at the same rate inside, the
     * shaft limiter changes nothing. */
    rudder = dtn_rate_limiter_step(&state->rudder_limiter, rudder);
    shaft = dtn_rate_limiter_step(&state->shaft_limiter, shaft);
    state->mpc_in_control = mpc_ran;

    command->shaft_speed_setpoint = shaft;
    command->rudder_angle_setpoint = rudder;
    command->mode = mode;
    command->command_mode = params->command_mode;
    command->surge_force = DTN_R(0.0);
    command->yaw_moment = DTN_R(0.0);
    if (params->command_mode == DTN_COMMAND_GENERALISED_FORCE) {
        /* (3.15) on the same set-points; without speed or heading the last forces are held. */
        dtn_generalised_force_output_t gf = {state->last_command.surge_force, state->last_command.yaw_moment};
        if (speed_ok && heading_ok && state->have_speed && state->have_heading && state->have_yaw_rate) {
            (void)dtn_generalised_force_step(&state->generalised_force, &params->generalised_force, state->speed,
                                             u_d, state->heading, psi_d, state->yaw_rate, DTN_R(0.0), &gf);
        }
        command->surge_force = gf.surge_force;
        command->yaw_moment = gf.yaw_moment;
        thrust = gf.surge_force; /* what the ship is asked to push: the EKF's tau_1c, the status's thrust */
    }
    state->last_thrust = thrust;
    state->last_command = *command;
    state->cycles++;

    status->mode = mode;
    status->alarms = alarms;
    status->roll_amplitude = amplitude;
    status->omega_e_estimate = omega_e;
    status->omega_e_desired = omega_e_d;
    status->omega_0 = sea.omega_0;
    status->estimate_source = source;
    status->omega_e_ekf = ekf_out.x[DTN_EKF_OMEGA_E];
    status->omega_e_ekf_bound = ekf_out.bound[DTN_EKF_OMEGA_E];
    status->omega_0_ekf = ekf_out.x[DTN_EKF_OMEGA_0];
    status->omega_0_ekf_bound = ekf_out.bound[DTN_EKF_OMEGA_0];
    status->omega_e_aranovskii = ara_out.omega_e;
    status->aranovskii_parametric = ara_out.assumed == DTN_ARANOVSKII_ASSUMED_PARAMETRIC;
    status->freq_ratio_estimate = omega_e / params->omega_phi;
    status->speed_setpoint = speed_sp;
    status->heading_setpoint = psi_sp;
    status->thrust_demand = thrust;
    status->activation_time = sup.activation_time;
    status->detuning_cost = cost;
    for (int ch = 0; ch < DTN_INPUT_COUNT; ++ch) {
        status->input_faults[ch] = mon.faults[ch];
        uint32_t n = 0u;
        for (int k = 0; k < DTN_FAULT_KINDS; ++k) {
            n += state->monitor.channel[ch].counts[k];
        }
        status->input_fault_count[ch] = n;
    }
    return rejected ? DTN_ERR_INPUT : DTN_OK;
}
