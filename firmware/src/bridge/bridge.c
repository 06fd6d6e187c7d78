/* Detune firmware — the composed bridge cycle: one call per stage, in order
 * (bridge_cycle.h names the stages and the files that hold them). */
#include "bridge_cycle.h"

#include <stddef.h>
#include <string.h>

dtn_status_t dtn_bridge_step(dtn_bridge_state_t *state, const dtn_bridge_params_t *params,
                             const dtn_bridge_inputs_t *inputs, dtn_bridge_command_t *command,
                             dtn_bridge_status_t *status)
{
    if (state == NULL || params == NULL || inputs == NULL || command == NULL || status == NULL) {
        return DTN_ERR_NULL;
    }
    dtn_bridge_cycle_t cycle;
    (void)memset(&cycle, 0, sizeof cycle);
    dtn_bridge_measure_inputs(state, params, inputs, &cycle);
    dtn_bridge_estimate(state, params, inputs, &cycle);
    dtn_bridge_supervise(state, params, &cycle);
    dtn_bridge_detune(state, params, &cycle);
    dtn_bridge_return_to_mission(state, params, &cycle);
    /* What the detuning stage hands on: held when the law pauses (dtn_detuning_hold). */
    state->law_speed_setpoint = cycle.u_d;
    state->law_omega_e_desired = cycle.omega_e_d;
    dtn_bridge_inner_loops(state, params, &cycle);
    dtn_bridge_command_out(state, params, &cycle, command);
    dtn_bridge_status_out(state, params, &cycle, status);
    return cycle.rejected ? DTN_ERR_INPUT : DTN_OK;
}
