/* Detune firmware — dtn_bridge_init: the bridge's own checks, each module's
 * init (its own checks), the cross-module checks, and the nominal start. */
#include "bridge_cycle.h"

#include <stddef.h>
#include <string.h>

#include "../math/param_check.h"
#include "detune/angle.h"
#include "detune/encounter.h"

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
    if (p->amplitude.dt != p->dt || p->ramp.dt != p->dt || p->speed.dt != p->dt || p->heading.dt != p->dt ||
        p->ekf.dt != p->dt || p->aranovskii.dt != p->dt || p->es.dt != p->dt || p->allocation.dt != p->dt ||
        p->generalised_force.dt != p->dt || p->actuators.dt != p->dt || p->mpc.dt != p->dt ||
        p->mission_return.dt != p->dt || p->lces.detector.dt != p->dt || p->lces.es.dt != p->dt ||
        p->l1_speed.dt != p->dt || p->l1_heading.dt != p->dt) {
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
    if ((unsigned)p->speed_law > (unsigned)DTN_SPEED_LAW_L1 ||
        (unsigned)p->heading_law > (unsigned)DTN_HEADING_LAW_L1) {
        return refuse(refused, DTN_BRIDGE_PARAM_INNER_LOOPS, DTN_ERR_RANGE);
    }
    return DTN_OK;
}

/* The ship model, and every module's copy of it the bridge's (dtn_bridge_derive_params). */
static dtn_status_t check_ship(const dtn_bridge_params_t *p)
{
    const dtn_status_t st = dtn_ship_model_check(&p->ship);
    if (st != DTN_OK) {
        return st;
    }
    const dtn_ship_model_t *s = &p->ship;
    if (!dtn_ship_model_equal(&p->speed.ship, s) || !dtn_ship_model_equal(&p->l1_speed.ship, s) ||
        !dtn_ship_model_equal(&p->mpc.ship, s) || !dtn_ship_model_equal(&p->heading.ship, s) ||
        !dtn_ship_model_equal(&p->ekf.ship, s)) {
        return DTN_ERR_RANGE;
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
    if (st == DTN_OK) {
        st = refuse(refused, DTN_BRIDGE_PARAM_SHIP, check_ship(p));
    }
    return st;
}

/* The modules every law uses; each checks its own params. */
static dtn_status_t init_common_modules(dtn_bridge_state_t *state, const dtn_bridge_params_t *params)
{
    dtn_bridge_param_t *refused = &state->refused;
    dtn_status_t st =
        refuse(refused, DTN_BRIDGE_PARAM_AMPLITUDE, dtn_amplitude_detector_init(&state->amplitude, &params->amplitude));
    if (st == DTN_OK) {
        st = refuse(refused, DTN_BRIDGE_PARAM_SUPERVISOR, dtn_supervisor_init(&state->supervisor, &params->supervisor));
    }
    if (st == DTN_OK) {
        st = refuse(refused, DTN_BRIDGE_PARAM_RAMP, dtn_ramp_init(&state->ramp, &params->ramp));
    }
    if (st == DTN_OK) {
        st = refuse(refused, DTN_BRIDGE_PARAM_SPEED, dtn_speed_controller_init(&state->speed, &params->speed));
    }
    if (st == DTN_OK) {
        st = refuse(refused, DTN_BRIDGE_PARAM_HEADING, dtn_heading_controller_init(&state->heading, &params->heading));
    }
    if (st == DTN_OK) {
        st = refuse(refused, DTN_BRIDGE_PARAM_INPUTS, dtn_input_monitor_init(&state->inputs, &params->inputs));
    }
    if (st == DTN_OK) {
        st = refuse(refused, DTN_BRIDGE_PARAM_EKF, dtn_ekf_init(&state->ekf, &params->ekf));
    }
    if (st == DTN_OK) {
        st = refuse(refused, DTN_BRIDGE_PARAM_GENERALISED_FORCE,
                    dtn_generalised_force_init(&state->generalised_force, &params->generalised_force));
    }
    if (st == DTN_OK) {
        st = refuse(refused, DTN_BRIDGE_PARAM_ACTUATORS,
                    dtn_actuator_monitor_init(&state->actuators, &params->actuators));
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

/* The inner loops the bridge steers with (the PD heading loop and the feedback-linearising
 * speed controller are common modules: the fallbacks after an MPC and the ramp's reference). */
static dtn_status_t init_inner_loops(dtn_bridge_state_t *state, const dtn_bridge_params_t *params)
{
    dtn_bridge_param_t *refused = &state->refused;
    dtn_status_t st = DTN_OK;
    if (params->speed_law == DTN_SPEED_LAW_L1) {
        st = refuse(refused, DTN_BRIDGE_PARAM_L1_SPEED, dtn_l1_speed_init(&state->l1_speed, &params->l1_speed));
    }
    if (st == DTN_OK && params->heading_law == DTN_HEADING_LAW_L1) {
        st = refuse(refused, DTN_BRIDGE_PARAM_L1_HEADING, dtn_l1_heading_init(&state->l1_heading, &params->l1_heading));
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
    const dtn_sea_t sea = dtn_bridge_known_sea(p);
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
    if (p->nominal_speed < p->speed.u_d_min || p->nominal_speed > p->speed.u_d_max || u_end < p->speed.u_d_min ||
        u_end > p->speed.u_d_max) {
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
        DTN_SQRT(p->speed.k_up / p->ship.shaft_time_constant) < p->es.inner_bandwidth * (DTN_R(1.0) - DTN_R(1e-9))) {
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
        st = init_inner_loops(state, params);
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
    const dtn_sea_t sea_at_init = dtn_bridge_known_sea(params);
    state->nominal_shaft_speed = dtn_speed_controller_steady_shaft_speed(&params->speed, u0);
    state->nominal_thrust = dtn_ship_model_steady_thrust(&params->ship, u0);
    dtn_speed_controller_reset(&state->speed, u0, state->nominal_shaft_speed);
    state->measured_speed = u0;
    state->measured_heading = dtn_wrap_pi(params->nominal_heading);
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
    /* Bumpless start of the L1 loops at the nominal condition. */
    if (params->speed_law == DTN_SPEED_LAW_L1) {
        dtn_l1_speed_reset(&state->l1_speed, &params->l1_speed, u0, state->nominal_thrust);
    }
    if (params->heading_law == DTN_HEADING_LAW_L1) {
        dtn_l1_heading_reset(&state->l1_heading, &params->l1_heading, state->heading_setpoint, state->heading_setpoint);
    }
    return DTN_OK;
}
