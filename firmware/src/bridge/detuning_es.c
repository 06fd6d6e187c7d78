/* Detune firmware — detuning law: Section 7.4, extremum seeking on J (7.29)
 * at the estimated omega_e, then the control allocation (7.39)-(7.40). */
#include "bridge_cycle.h"

#include "detune/encounter.h"

/* The seeker moves omega_e,d downhill on J (7.29); the allocation maps it to
 * (u_d, psi_d). Without a new omega_e,d the set-points in force are held. */
void dtn_detuning_es(dtn_bridge_state_t *state, const dtn_bridge_params_t *params, dtn_bridge_cycle_t *cycle)
{
    cycle->u_d = state->law_speed_setpoint;
    cycle->omega_e_d = state->law_omega_e_desired;
    if (cycle->sup.just_activated) {
        dtn_es_reset(&state->es, &params->es, cycle->omega_e,
                     dtn_encounter_frequency(&cycle->sea, params->nominal_speed, params->nominal_heading));
        dtn_allocation_reset(&state->allocation, state->law_speed_setpoint, state->heading_setpoint,
                             params->nominal_heading);
    }
    dtn_es_output_t es_out;
    if (dtn_es_step(&state->es, &params->es, cycle->omega_e, &es_out) == DTN_OK) {
        cycle->omega_e_d = es_out.omega_e_desired;
        cycle->cost = es_out.cost;
        dtn_detuning_allocate(state, params, cycle, es_out.limited);
    }
    state->heading_setpoint = cycle->psi_d;
}
