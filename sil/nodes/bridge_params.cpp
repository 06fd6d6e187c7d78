// Scenario -> firmware parameters. Everything not named by a scenario key keeps
// the firmware's documented defaults (dtn_*_default_params).
#include "nodes/bridge_node.hpp"

#include <cmath>

namespace detune::sil {

dtn_bridge_params_t bridge_params_from(const Scenario& s) {
    dtn_bridge_params_t p;
    dtn_bridge_default_params(&p);
    const double dt = 1.0 / s.real("bridge.rate_hz");
    p.dt = dt;
    p.amplitude.dt = dt;
    p.ramp.dt = dt;
    p.speed.dt = dt;
    p.heading.dt = dt;

    const std::string& detuning = s.string("bridge.detuning");
    p.detuning = detuning == "ramp" ? DTN_DETUNING_RAMP : DTN_DETUNING_NONE;
    p.nominal_speed = s.real("ship.speed");
    p.nominal_heading = s.radians("ship.heading_deg");

    // Chapter 6: the sea state is known to the bridge. Deep water (7.13): omega_0 = sqrt(g 2 pi / lambda).
    p.omega_0 = std::sqrt(p.gravity * 2.0 * M_PI / s.real("waves.length"));
    p.wave_direction = s.radians("waves.direction_deg");

    p.supervisor.kind = s.string("bridge.activation") == "time" ? DTN_ACTIVATION_TIME : DTN_ACTIVATION_ROLL;
    p.supervisor.activate_roll = s.radians("bridge.activate_roll_deg");
    p.supervisor.activate_time = s.real("bridge.activate_time");
    p.ramp.eps = s.real("bridge.ramp.rate");
    p.ramp.duration = s.real("bridge.ramp.duration");
    p.speed.u_dot_max = s.real("bridge.max_acceleration");
    return p;
}

}  // namespace detune::sil
