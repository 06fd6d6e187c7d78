/* Detune firmware — the field path of each parameter (group) dtn_bridge_init may refuse. */
#include "detune/bridge.h"

const char *dtn_bridge_param_name(dtn_bridge_param_t param)
{
    switch (param) {
    case DTN_BRIDGE_PARAM_NONE:
        return "none";
    case DTN_BRIDGE_PARAM_DT:
        return "dt";
    case DTN_BRIDGE_PARAM_MISSION:
        return "mission_speed_change/mission_change_start/mission_change_duration";
    case DTN_BRIDGE_PARAM_NOMINAL:
        return "nominal_speed/nominal_heading";
    case DTN_BRIDGE_PARAM_SEA:
        return "omega_0/wave_direction/gravity";
    case DTN_BRIDGE_PARAM_OMEGA_PHI:
        return "omega_phi";
    case DTN_BRIDGE_PARAM_ESTIMATE_SOURCE:
        return "estimate_source/fused_bound_ratio/aranovskii_min_amplitude";
    case DTN_BRIDGE_PARAM_COMMAND_MODE:
        return "command_mode";
    case DTN_BRIDGE_PARAM_DETUNING:
        return "detuning";
    case DTN_BRIDGE_PARAM_AMPLITUDE:
        return "amplitude";
    case DTN_BRIDGE_PARAM_SUPERVISOR:
        return "supervisor";
    case DTN_BRIDGE_PARAM_RAMP:
        return "ramp";
    case DTN_BRIDGE_PARAM_SPEED:
        return "speed";
    case DTN_BRIDGE_PARAM_HEADING:
        return "heading";
    case DTN_BRIDGE_PARAM_INPUTS:
        return "inputs";
    case DTN_BRIDGE_PARAM_EKF:
        return "ekf";
    case DTN_BRIDGE_PARAM_GENERALISED_FORCE:
        return "generalised_force";
    case DTN_BRIDGE_PARAM_ACTUATORS:
        return "actuators";
    case DTN_BRIDGE_PARAM_ARANOVSKII:
        return "aranovskii";
    case DTN_BRIDGE_PARAM_ES:
        return "es";
    case DTN_BRIDGE_PARAM_ALLOCATION:
        return "allocation";
    case DTN_BRIDGE_PARAM_LCES:
        return "lces";
    case DTN_BRIDGE_PARAM_L1_SPEED:
        return "l1_speed";
    case DTN_BRIDGE_PARAM_L1_HEADING:
        return "l1_heading";
    case DTN_BRIDGE_PARAM_MPC:
        return "mpc";
    case DTN_BRIDGE_PARAM_MISSION_RETURN:
        return "mission_return";
    case DTN_BRIDGE_PARAM_RUDDER_RATE:
        return "rudder_rate_max";
    case DTN_BRIDGE_PARAM_GNSS_HEADING_SOG:
        return "gnss_heading_min_sog";
    case DTN_BRIDGE_PARAM_SPEED_RANGE:
        return "nominal_speed/mission_speed_change against speed.u_d_min/u_d_max";
    case DTN_BRIDGE_PARAM_DETECTOR_CORNERS:
        return "amplitude.omega_h/omega_l against omega_phi";
    case DTN_BRIDGE_PARAM_ES_TIME_SCALE:
        return "speed.k_up/shaft_time_constant against es.inner_bandwidth";
    case DTN_BRIDGE_PARAM_OBJECTIVE_OMEGA_PHI:
        return "es.cost/mpc.cost/mission_return omega_phi against omega_phi";
    case DTN_BRIDGE_PARAM_RAMP_GEOMETRY:
        return "ramp.min_abs_cos against wave_direction - nominal_heading";
    case DTN_BRIDGE_PARAM_RAMP_RATE:
        return "ramp.eps against speed.u_dot_max";
    case DTN_BRIDGE_PARAM_INNER_LOOPS:
        return "speed_law/heading_law";
    case DTN_BRIDGE_PARAM_SHIP:
        return "ship";
    case DTN_BRIDGE_PARAM_COUNT:
        break;
    }
    return "?";
}
