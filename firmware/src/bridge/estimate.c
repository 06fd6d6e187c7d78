/* Detune firmware — bridge stage 2: observe. The roll amplitude (limit-cycle
 * detector), the EKF of Chapter 8 and the signal-based estimate of Chapter 9,
 * and from the selected source the encounter frequency omega_e and the modal
 * wave frequency omega_0 the detuning law uses. */
#include "bridge_cycle.h"

#include <stddef.h>

#include "detune/encounter.h"

dtn_sea_t dtn_bridge_known_sea(const dtn_bridge_params_t *params)
{
    const dtn_sea_t sea = {params->omega_0, params->gravity, params->wave_direction};
    return sea;
}

/* The EKF, most of a cycle's cost, runs only when the source needs it or
 * ekf_always asks for its estimate anyway; otherwise its last output stands. */
static void run_ekf(dtn_bridge_state_t *state, const dtn_bridge_params_t *params, const dtn_bridge_inputs_t *inputs,
                    dtn_bridge_cycle_t *cycle)
{
    const bool needed = params->ekf_always || params->estimate_source == DTN_ESTIMATE_EKF ||
                        params->estimate_source == DTN_ESTIMATE_FUSED;
    if (!needed) {
        cycle->ekf_out = state->ekf.out; /* its last estimate (the prior until it runs) */
        return;
    }
    const dtn_input_monitor_output_t *mon = &cycle->mon;
    dtn_ekf_input_t in;
    in.roll = inputs->mru.roll;
    in.roll_rate = inputs->mru.roll_rate;
    in.speed = state->measured_speed;
    in.heading = state->measured_heading;
    in.tau_surge = state->last_thrust;
    in.roll_fresh = mon->usable[DTN_INPUT_MRU];
    in.roll_rate_fresh = mon->usable[DTN_INPUT_MRU];
    in.speed_fresh =
        cycle->speed_ok && state->have_speed && (mon->usable[DTN_INPUT_SPEEDLOG] || mon->usable[DTN_INPUT_GNSS]);
    in.heading_valid = cycle->heading_ok && state->have_heading;
    (void)dtn_ekf_step(&state->ekf, &params->ekf, &in, &cycle->ekf_out);
}

/* FUSED: the EKF once its omega_0 bound is tight, the signal-based estimate before. */
static dtn_estimate_source_t resolve_source(const dtn_bridge_params_t *params, const dtn_ekf_output_t *ekf_out)
{
    if (params->estimate_source != DTN_ESTIMATE_FUSED) {
        return params->estimate_source;
    }
    const dtn_real_t w0 = ekf_out->x[DTN_EKF_OMEGA_0];
    return (ekf_out->bound[DTN_EKF_OMEGA_0] < params->fused_bound_ratio * w0) ? DTN_ESTIMATE_EKF
                                                                              : DTN_ESTIMATE_ARANOVSKII;
}

/* The roll carries omega_e only while it rolls: once detuning has damped it
 * out the signal-based estimate follows the free roll instead. The sea does
 * not change with the ship's speed, so omega_0 -- from the estimate by (7.16)
 * inverted -- is updated while the amplitude is trustworthy and held after;
 * omega_e then follows from the held omega_0 and the measured u, psi. */
static dtn_real_t signal_based_omega_e(dtn_bridge_state_t *state, const dtn_bridge_params_t *params,
                                       const dtn_bridge_cycle_t *cycle, const dtn_sea_t *known_sea)
{
    const dtn_aranovskii_output_t *ara = &cycle->ara_out;
    const bool trusted = (ara->flags & DTN_ARANOVSKII_AMPLITUDE_VALID) != 0u &&
                         ara->amplitude >= params->aranovskii_min_amplitude &&
                         (dtn_real_t)state->aranovskii.k * params->dt >= params->aranovskii.t_init;
    dtn_real_t w0 = state->omega_0_used;
    if (trusted &&
        dtn_wave_frequency_for_encounter(known_sea, ara->omega_e, cycle->u_meas, cycle->psi_meas, &w0) == DTN_OK) {
        state->omega_0_used = w0;
    }
    dtn_sea_t held = *known_sea;
    held.omega_0 = state->omega_0_used;
    return dtn_encounter_frequency(&held, cycle->u_meas, cycle->psi_meas);
}

void dtn_bridge_estimate(dtn_bridge_state_t *state, const dtn_bridge_params_t *params,
                         const dtn_bridge_inputs_t *inputs, dtn_bridge_cycle_t *cycle)
{
    const bool roll_fresh = cycle->mon.usable[DTN_INPUT_MRU];
    cycle->amplitude = state->amplitude.amplitude;
    if (roll_fresh) { /* only fresh roll: a held value would fake a steady heel */
        cycle->amplitude =
            dtn_amplitude_detector_step(&state->amplitude, &params->amplitude, state->measured_roll, NULL);
    }
    /* (7.16) with the measured speed and heading (nominal ones until measured). */
    cycle->u_meas = state->have_speed ? state->measured_speed : params->nominal_speed;
    cycle->psi_meas = state->have_heading ? state->measured_heading : params->nominal_heading;
    const dtn_sea_t known_sea = dtn_bridge_known_sea(params);
    run_ekf(state, params, inputs, cycle);
    /* The signal-based observer runs every cycle, whatever the source (it is
     * cheap and the status carries it). */
    cycle->ara_out = state->aranovskii.out;
    if (roll_fresh) {
        (void)dtn_aranovskii_step(&state->aranovskii, &params->aranovskii, state->measured_roll, &cycle->ara_out);
    }
    cycle->source = resolve_source(params, &cycle->ekf_out);
    cycle->omega_e = dtn_encounter_frequency(&known_sea, cycle->u_meas, cycle->psi_meas);
    if (cycle->source == DTN_ESTIMATE_EKF) {
        cycle->omega_e = cycle->ekf_out.x[DTN_EKF_OMEGA_E];
        state->omega_0_used = cycle->ekf_out.x[DTN_EKF_OMEGA_0];
    } else if (cycle->source == DTN_ESTIMATE_ARANOVSKII) {
        cycle->omega_e = signal_based_omega_e(state, params, cycle, &known_sea);
    } else {
        state->omega_0_used = params->omega_0;
    }
    cycle->sea = known_sea;
    cycle->sea.omega_0 = state->omega_0_used;
}
