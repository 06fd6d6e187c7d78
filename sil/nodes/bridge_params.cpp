// Scenario -> firmware parameters. Everything not named by a scenario key keeps
// the firmware's documented defaults (dtn_*_default_params). And back: the one
// table from a parameter dtn_bridge_init refuses to the keys it is made from.
#include "nodes/bridge_params.hpp"

#include "detune/encounter.h"
#include "detune/plant/reduced_ship_params.hpp"
#include "nodes/bridge_node.hpp"

#include <cmath>
#include <map>
#include <sstream>

namespace detune::sil {

dtn_bridge_params_t bridge_params_from(const Scenario& s) {
    dtn_bridge_params_t p;
    dtn_bridge_default_params(&p);
    const double dt = 1.0 / s.real("bridge.rate_hz");
    dtn_bridge_set_dt(&p, dt);

    const std::string& detuning = s.string("bridge.detuning");
    p.detuning = detuning == "ramp"     ? DTN_DETUNING_RAMP
                 : detuning == "es"     ? DTN_DETUNING_ES
                 : detuning == "es_lcm" ? DTN_DETUNING_ES_LCM
                 : detuning == "mpc"    ? DTN_DETUNING_MPC
                                        : DTN_DETUNING_NONE;
    p.omega_phi = s.real("bridge.omega_phi");
    p.command_mode =
        s.string("bridge.command") == "generalised_force" ? DTN_COMMAND_GENERALISED_FORCE : DTN_COMMAND_ACTUATORS;
    p.nominal_speed = s.real("ship.speed");
    p.nominal_heading = s.radians("ship.heading_deg");
    p.mission_speed_change = s.real("bridge.mission.speed_change");
    p.mission_change_start = s.real("bridge.mission.change_start");
    p.mission_change_duration = s.real("bridge.mission.change_duration");

    // Chapter 6: the sea state is known to the bridge. Deep water (7.13): omega_0 = sqrt(g 2 pi / lambda).
    p.omega_0 = std::sqrt(p.gravity * 2.0 * M_PI / s.real("waves.length"));
    p.wave_direction = s.radians("waves.direction_deg");

    p.supervisor.kind = s.string("bridge.activation") == "time" ? DTN_ACTIVATION_TIME : DTN_ACTIVATION_ROLL;
    p.supervisor.activate_roll = s.radians("bridge.activate_roll_deg");
    p.supervisor.activate_time = s.real("bridge.activate_time");
    p.ramp.eps = s.real("bridge.ramp.rate");
    p.ramp.duration = s.real("bridge.ramp.duration");
    p.speed.u_dot_max = s.real("bridge.max_acceleration");
    p.speed.k_ui = s.real("bridge.speed.k_ui");
    p.speed.integral_thrust_max = s.real("bridge.speed.integral_thrust_max");
    // The bridge's one ship model (defaults: Table 7.1; dtn_bridge_derive_params gives it to the
    // speed loops, the MPC, the heading loop and the EKF): the ITTC form factor of (7.1) and the
    // Nomoto model (7.6), on which the PD heading gains (7.43) are placed below. The MPC predicts
    // in the sea it is in: its resistance is the ship's times bridge.mpc.resistance_factor.
    p.ship.form_factor = s.real("bridge.form_factor");
    p.ship.nomoto_t = s.real("bridge.nomoto_t");
    p.ship.nomoto_k = s.real("bridge.nomoto_k");
    p.mpc.resistance_factor = s.real("bridge.mpc.resistance_factor");
    p.heading.omega_ref = s.real("bridge.heading.omega_ref");
    p.lces.es.demod_phase = s.radians("bridge.lces.demod_phase_deg");
    p.lces.es.gain = s.real("bridge.lces.gain");
    p.lces.es.theta_rate_max = s.real("bridge.lces.rate_max");
    p.lces.hold_amplitude = s.radians("bridge.lces.hold_roll_deg");
    const std::string& speed_law = s.string("bridge.speed_law");
    p.speed_law = speed_law == "auto" ? dtn_bridge_default_speed_law(p.detuning)
                  : speed_law == "l1" ? DTN_SPEED_LAW_L1
                                      : DTN_SPEED_LAW_FEEDBACK_LINEARISING;
    p.heading_law = s.string("bridge.heading_law") == "l1" ? DTN_HEADING_LAW_L1 : DTN_HEADING_LAW_PD;
    {
        // A_m = [0 1; -omega_m^2, -2 zeta_m omega_m] (7.65); the rudder-effect bounds come from the
        // Nomoto model (dtn_bridge_derive_params).
        const double w = s.real("bridge.l1_heading.omega_m"), z = s.real("bridge.l1_heading.zeta_m");
        p.l1_heading.a_m1 = -w * w;
        p.l1_heading.a_m2 = -2.0 * z * w;
        p.l1_heading.k = s.real("bridge.l1_heading.k");
        p.l1_heading.gamma = s.real("bridge.l1_heading.gamma");
    }
    p.allocation.psi_dev_max = s.radians("bridge.allocation.heading_band_deg");

    auto& r = p.mission_return;
    r.enabled = s.string("bridge.return.enabled") == "on";
    r.roll_quiet = s.radians("bridge.return.roll_quiet_deg");
    r.quiet_time = s.real("bridge.return.quiet_time");
    r.roll_abort = s.radians("bridge.return.roll_abort_deg");
    r.speed_rate = s.real("bridge.return.speed_rate");
    r.heading_rate = s.radians("bridge.return.heading_rate_deg");
    r.ratio_margin = s.real("bridge.return.ratio_margin");
    p.mpc.psi_dev_max = s.radians("bridge.mpc.heading_band_deg");
    p.mpc.u_min = s.real("bridge.mpc.speed_min");
    p.mpc.u_max = s.real("bridge.mpc.speed_max");

    const std::string& source = s.string("bridge.estimate_source");
    p.estimate_source = source == "ekf"          ? DTN_ESTIMATE_EKF
                        : source == "aranovskii" ? DTN_ESTIMATE_ARANOVSKII
                        : source == "fused"      ? DTN_ESTIMATE_FUSED
                                                 : DTN_ESTIMATE_KNOWN;
    p.ekf_always = s.string("observer.ekf.run") == "always";
    // EKF: prior (8.26) for the frequencies, the scenario's own speed and sea direction.
    p.ekf.wave_direction = p.wave_direction;
    p.ekf.x0[DTN_EKF_SPEED] = s.real("ship.speed");
    if (s.string("observer.ekf.roll_model") == "gm") {
        // (7.4) with Table 7.1 (the vessel data the plant's gm law is built from): the
        // metacentric form, linear damping only (the EKF's model is linear in phi_dot),
        // GM_a cos(integral omega_e) without a phase (7.3).
        const plant::ReducedShipParams ship;
        p.ekf.m44 = ship.roll_inertia - ship.added_inertia_roll;
        p.ekf.d44 = -ship.roll_damping_linear;
        p.ekf.gamma2 = ship.water_density * ship.gravity * ship.displacement * ship.gm_mean;
        p.ekf.gamma1 = ship.gm_amplitude / ship.gm_mean;
        p.ekf.alpha = 0.0;
        p.ekf.k3 = ship.gm_cubic;
    }
    p.ekf.x0[DTN_EKF_OMEGA_0] = s.real("observer.ekf.omega_0_prior");
    p.ekf.x0[DTN_EKF_OMEGA_E] = s.real("observer.ekf.omega_e_prior");
    // Aranovskii: the switching gain (9.15), or one fixed gain.
    auto& a = p.aranovskii;
    const double ko = s.real("observer.aranovskii.ko");
    a.ko1 = ko > 0 ? ko : s.real("observer.aranovskii.ko1");
    a.ko2 = ko > 0 ? ko : s.real("observer.aranovskii.ko2");
    a.ko3 = ko > 0 ? ko : s.real("observer.aranovskii.ko3");
    a.t_init = s.real("observer.aranovskii.t_init");
    a.sigma_r = s.radians("observer.aranovskii.sigma_r_deg");
    a.t_lp = s.real("observer.aranovskii.t_lp");
    const std::string& assume = s.string("observer.aranovskii.assume");
    a.assume = assume == "parametric" ? DTN_ARANOVSKII_PARAMETRIC
               : assume == "direct"   ? DTN_ARANOVSKII_DIRECT
                                      : DTN_ARANOVSKII_AUTO;
    dtn_bridge_derive_params(&p);
    // After the derivation: the gains are placed on the heading loop's copy of the ship model.
    if (dtn_heading_controller_place_poles(&p.heading, s.real("bridge.heading.omega_n"),
                                           s.real("bridge.heading.zeta")) != DTN_OK) {
        throw ScenarioError(
            s.source() + ": bridge.heading.omega_n = " + std::to_string(s.real("bridge.heading.omega_n")) +
            " and bridge.heading.zeta = " + std::to_string(s.real("bridge.heading.zeta")) +
            " give no PD heading gains (7.43) on the Nomoto model bridge.nomoto_t = " +
            std::to_string(p.ship.nomoto_t) + " s, bridge.nomoto_k = " + std::to_string(p.ship.nomoto_k) + " 1/s");
    }
    return p;
}

namespace {

// The keys of each refusable parameter, as bridge_params_from() above fills it. Every
// group includes bridge.rate_hz when its checks involve dt (Nyquist, discretisation).
const std::map<dtn_bridge_param_t, std::vector<std::string>>& keys_table() {
    static const std::vector<std::string> allocation_reach{"bridge.allocation.heading_band_deg", "waves.length",
                                                           "waves.direction_deg", "ship.heading_deg"};
    auto with = [](std::vector<std::string> a, const std::vector<std::string>& b) {
        a.insert(a.end(), b.begin(), b.end());
        return a;
    };
    static const std::map<dtn_bridge_param_t, std::vector<std::string>> table{
        {DTN_BRIDGE_PARAM_DT, {"bridge.rate_hz"}},
        {DTN_BRIDGE_PARAM_MISSION,
         {"bridge.mission.speed_change", "bridge.mission.change_start", "bridge.mission.change_duration"}},
        {DTN_BRIDGE_PARAM_NOMINAL, {"ship.speed", "ship.heading_deg"}},
        {DTN_BRIDGE_PARAM_SEA, {"waves.length", "waves.direction_deg"}},
        {DTN_BRIDGE_PARAM_OMEGA_PHI, {"bridge.omega_phi"}},
        {DTN_BRIDGE_PARAM_ESTIMATE_SOURCE, {"bridge.estimate_source"}},
        {DTN_BRIDGE_PARAM_COMMAND_MODE, {"bridge.command"}},
        {DTN_BRIDGE_PARAM_DETUNING, {"bridge.detuning"}},
        {DTN_BRIDGE_PARAM_AMPLITUDE, {"bridge.rate_hz"}},
        {DTN_BRIDGE_PARAM_SUPERVISOR, {"bridge.activation", "bridge.activate_roll_deg", "bridge.activate_time"}},
        {DTN_BRIDGE_PARAM_RAMP, {"bridge.ramp.rate", "bridge.ramp.duration", "bridge.rate_hz"}},
        {DTN_BRIDGE_PARAM_SPEED,
         {"bridge.max_acceleration", "bridge.speed.k_ui", "bridge.speed.integral_thrust_max", "bridge.detuning",
          "bridge.rate_hz"}},
        {DTN_BRIDGE_PARAM_HEADING,
         {"bridge.nomoto_t", "bridge.nomoto_k", "bridge.heading.omega_n", "bridge.heading.zeta",
          "bridge.heading.omega_ref", "bridge.rate_hz"}},
        {DTN_BRIDGE_PARAM_INPUTS, {}},
        {DTN_BRIDGE_PARAM_EKF,
         {"observer.ekf.roll_model", "observer.ekf.omega_0_prior", "observer.ekf.omega_e_prior", "ship.speed",
          "waves.direction_deg", "bridge.rate_hz"}},
        {DTN_BRIDGE_PARAM_GENERALISED_FORCE, {"bridge.command", "bridge.rate_hz"}},
        {DTN_BRIDGE_PARAM_ACTUATORS, {"bridge.rate_hz"}},
        {DTN_BRIDGE_PARAM_ARANOVSKII,
         {"observer.aranovskii.ko", "observer.aranovskii.ko1", "observer.aranovskii.ko2", "observer.aranovskii.ko3",
          "observer.aranovskii.t_init", "observer.aranovskii.sigma_r_deg", "observer.aranovskii.t_lp",
          "observer.aranovskii.assume", "bridge.rate_hz"}},
        {DTN_BRIDGE_PARAM_ES, with({"bridge.omega_phi", "bridge.rate_hz"}, allocation_reach)},
        {DTN_BRIDGE_PARAM_ALLOCATION, {"bridge.allocation.heading_band_deg", "bridge.rate_hz"}},
        {DTN_BRIDGE_PARAM_LCES, with({"bridge.lces.demod_phase_deg", "bridge.lces.gain", "bridge.lces.rate_max",
                                      "bridge.lces.hold_roll_deg", "bridge.rate_hz"},
                                     allocation_reach)},
        {DTN_BRIDGE_PARAM_L1_SPEED, {"bridge.rate_hz"}},
        {DTN_BRIDGE_PARAM_L1_HEADING,
         {"bridge.l1_heading.omega_m", "bridge.l1_heading.zeta_m", "bridge.l1_heading.k", "bridge.l1_heading.gamma",
          "bridge.nomoto_t", "bridge.nomoto_k", "bridge.rate_hz"}},
        {DTN_BRIDGE_PARAM_MPC,
         {"bridge.mpc.heading_band_deg", "bridge.mpc.speed_min", "bridge.mpc.speed_max", "bridge.mpc.resistance_factor",
          "bridge.nomoto_t", "bridge.nomoto_k", "bridge.omega_phi", "bridge.rate_hz"}},
        {DTN_BRIDGE_PARAM_MISSION_RETURN,
         {"bridge.return.enabled", "bridge.return.roll_quiet_deg", "bridge.return.quiet_time",
          "bridge.return.roll_abort_deg", "bridge.return.speed_rate", "bridge.return.heading_rate_deg",
          "bridge.return.ratio_margin", "bridge.omega_phi", "bridge.rate_hz"}},
        {DTN_BRIDGE_PARAM_RUDDER_RATE, {"bridge.rate_hz"}},
        {DTN_BRIDGE_PARAM_GNSS_HEADING_SOG, {}},
        {DTN_BRIDGE_PARAM_SPEED_RANGE, {"ship.speed", "bridge.mission.speed_change"}},
        {DTN_BRIDGE_PARAM_DETECTOR_CORNERS, {"bridge.omega_phi"}},
        {DTN_BRIDGE_PARAM_ES_TIME_SCALE, {"bridge.detuning"}},
        {DTN_BRIDGE_PARAM_OBJECTIVE_OMEGA_PHI, {"bridge.omega_phi"}},
        {DTN_BRIDGE_PARAM_RAMP_GEOMETRY, {"waves.direction_deg", "ship.heading_deg"}},
        {DTN_BRIDGE_PARAM_RAMP_RATE,
         {"bridge.ramp.rate", "bridge.max_acceleration", "waves.length", "waves.direction_deg", "ship.heading_deg"}},
        {DTN_BRIDGE_PARAM_INNER_LOOPS, {"bridge.speed_law", "bridge.heading_law"}},
        {DTN_BRIDGE_PARAM_SHIP, {"bridge.form_factor", "bridge.nomoto_t", "bridge.nomoto_k"}},
    };
    return table;
}

// Why a cross-module check refused, with the firmware's own limits; empty for the rest.
std::string why_refused(const dtn_bridge_params_t& p, dtn_bridge_param_t refused) {
    std::ostringstream w;
    if (refused == DTN_BRIDGE_PARAM_SPEED_RANGE) {
        w << "the nominal speed and the mission's end speed must lie in the speed controller's set-point range ["
          << p.speed.u_d_min << ", " << p.speed.u_d_max << "] m/s";
    } else if (refused == DTN_BRIDGE_PARAM_DETECTOR_CORNERS) {
        w << "the roll-amplitude detector's filter corners (" << p.amplitude.omega_h << " and " << p.amplitude.omega_l
          << " rad/s) must lie below the bridge's omega_phi = " << p.omega_phi << " rad/s";
    } else if (refused == DTN_BRIDGE_PARAM_RAMP_GEOMETRY) {
        w << "the ramp detunes by speed, which has no authority on omega_e near beam seas: |cos(wave direction - "
             "heading)| = "
          << std::fabs(std::cos(p.wave_direction - p.nominal_heading)) << " is below " << p.ramp.min_abs_cos;
    } else if (refused == DTN_BRIDGE_PARAM_RAMP_RATE) {
        const dtn_sea_t sea{p.omega_0, p.gravity, p.wave_direction};
        const double c = std::fabs(std::cos(p.wave_direction - p.nominal_heading));
        w << "the ramp asks the speed set-point for |eps| / (k cos) = "
          << std::fabs(p.ramp.eps) / (dtn_wave_number(&sea) * c) << " m/s^2, more than 1.05 x its rate limit "
          << p.speed.u_dot_max << " m/s^2";
    }
    return w.str();
}

// 'key' = value unit, as the scenario holds it.
std::string key_and_value(const Scenario& s, const std::string& key) {
    for (const auto& spec : scenario_schema()) {
        if (spec.key != key) continue;
        std::ostringstream v;
        v << "'" << key << "' = ";
        switch (spec.type) {
            case KeyType::Real:
                v << s.real(key);
                break;
            case KeyType::Integer:
                v << s.integer(key);
                break;
            case KeyType::Boolean:
                v << (s.boolean(key) ? "true" : "false");
                break;
            case KeyType::String:
                v << '"' << s.string(key) << '"';
                break;
        }
        if (!spec.unit.empty() && spec.unit != "-") v << " " << spec.unit;
        return v.str();
    }
    throw std::logic_error("bridge_params.cpp names a key the schema does not have: " + key);
}

}  // namespace

const std::vector<std::string>& scenario_keys_of(dtn_bridge_param_t param) {
    static const std::vector<std::string> none;
    const auto it = keys_table().find(param);
    return it == keys_table().end() ? none : it->second;
}

std::string describe_bridge_refusal(const Scenario& scenario, const dtn_bridge_params_t& params,
                                    dtn_bridge_param_t refused, dtn_status_t status) {
    std::ostringstream m;
    m << "the bridge firmware refuses its " << dtn_bridge_param_name(refused) << " (" << dtn_status_name(status) << ")";
    const std::string why = why_refused(params, refused);
    if (!why.empty()) m << ": " << why;
    const auto& keys = scenario_keys_of(refused);
    if (keys.empty()) {
        m << "; no scenario key sets it (the firmware's own defaults)";
        return m.str();
    }
    m << "; from ";
    for (size_t i = 0; i < keys.size(); ++i) m << (i ? ", " : "") << key_and_value(scenario, keys[i]);
    return m.str();
}

}  // namespace detune::sil
