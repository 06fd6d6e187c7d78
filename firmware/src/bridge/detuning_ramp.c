/* Detune firmware — detuning law: the Chapter 6 ramp (6.10)-(6.12) on the speed set-point. */
#include "bridge_cycle.h"

/* In both modes: the ramp keeps its omega_e,0 while monitoring and ramps once active. */
void dtn_detuning_ramp(dtn_bridge_state_t *state, const dtn_bridge_params_t *params, dtn_bridge_cycle_t *cycle)
{
    const bool active = cycle->sup.active;
    /* omega_e,0 is taken from the current (rate-limited) speed set-point. */
    const dtn_real_t u_ref = active ? state->speed.u_d_limiter.y : cycle->u_mission;
    dtn_ramp_output_t ramp;
    const dtn_status_t st = dtn_ramp_step(&state->ramp, &params->ramp, &cycle->sea, active, u_ref, cycle->psi_d, &ramp);
    if (st == DTN_ERR_GEOMETRY) {
        cycle->alarms |= DTN_ALARM_NO_DETUNING_AUTHORITY;
    }
    if (ramp.limited) {
        cycle->alarms |= DTN_ALARM_SETPOINT_LIMIT;
    }
    if (DTN_ISFINITE(ramp.speed_setpoint) && DTN_ISFINITE(ramp.omega_e_desired)) {
        cycle->u_d = ramp.speed_setpoint;
        cycle->omega_e_d = ramp.omega_e_desired;
    }
}
