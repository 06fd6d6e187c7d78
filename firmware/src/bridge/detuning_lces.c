/* Detune firmware — detuning law: Section 7.5.4, the limit-cycle seeker that
 * minimises the detected roll amplitude itself, with no knowledge of the
 * resonant band, then the control allocation (7.39)-(7.40). */
#include "bridge_cycle.h"

#include <stddef.h>

/* Before activation: the seeker's amplitude detector runs on every fresh roll sample. */
void dtn_detuning_lces_observe(dtn_bridge_state_t *state, const dtn_bridge_params_t *params, dtn_bridge_cycle_t *cycle)
{
    if (cycle->mon.usable[DTN_INPUT_MRU]) {
        (void)dtn_lces_observe(&state->lces, &params->lces, state->measured_roll, NULL);
    }
}

/* Without a new omega_e,d (no fresh roll sample) the set-points in force are held. */
void dtn_detuning_lces(dtn_bridge_state_t *state, const dtn_bridge_params_t *params, dtn_bridge_cycle_t *cycle)
{
    cycle->u_d = state->law_speed_setpoint;
    cycle->omega_e_d = state->law_omega_e_desired;
    if (cycle->sup.just_activated) {
        dtn_lces_reset(&state->lces, &params->lces, cycle->omega_e);
        dtn_allocation_reset(&state->allocation, state->law_speed_setpoint, state->heading_setpoint,
                             params->nominal_heading);
    }
    dtn_lces_output_t lc;
    if (cycle->mon.usable[DTN_INPUT_MRU] &&
        dtn_lces_step(&state->lces, &params->lces, state->measured_roll, &lc) == DTN_OK) {
        cycle->omega_e_d = lc.omega_e_desired;
        cycle->cost = lc.amplitude;
        dtn_detuning_allocate(state, params, cycle, lc.limited);
    }
    state->heading_setpoint = cycle->psi_d;
}
