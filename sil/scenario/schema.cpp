// The scenario schema: the one list of keys that validation, defaults, the
// effective (logged) scenario and the README table are all made from.
#include "real_text.hpp"
#include "scenario.hpp"

#include <sstream>

namespace detune::sil {
namespace {

KeySpec real(std::string key, double def, double lo, double hi, std::string unit, std::string help,
             bool lo_open = false) {
    return KeySpec{std::move(key),  KeyType::Real,  real_text(def), lo, hi, lo_open, {},
                   std::move(unit), std::move(help)};
}
KeySpec integer(std::string key, int64_t def, double lo, double hi, std::string help) {
    return KeySpec{std::move(key), KeyType::Integer, std::to_string(def), lo, hi, false, {}, "", std::move(help)};
}
KeySpec choice(std::string key, std::string def, std::vector<std::string> choices, std::string help) {
    return KeySpec{std::move(key), KeyType::String, "\"" + def + "\"", 0, 0, false, std::move(choices), "",
                   std::move(help)};
}
KeySpec boolean(std::string key, bool def, std::string help) {
    return KeySpec{std::move(key), KeyType::Boolean, def ? "true" : "false", 0, 0, false, {}, "", std::move(help)};
}
KeySpec text(std::string key, std::string def, std::string help) {
    return KeySpec{std::move(key), KeyType::String, "\"" + def + "\"", 0, 0, false, {}, "", std::move(help)};
}

std::vector<KeySpec> make_schema() {
    return {
        // run
        text("run.name", "", "scenario name (default: the file name without .toml)"),
        real("run.duration", 1000.0, 0.0, 1e6, "s", "simulated time", true),
        choice("run.mode", "lockstep", {"lockstep", "realtime"},
               "lockstep: plant waits for every bridge answer; realtime: plant paces to the wall clock"),
        real("run.speed_factor", 1.0, 0.0, 1000.0, "-", "real time only: simulated seconds per wall second", true),
        integer("run.seed", 1, 0, 9.0e15, "seed of every sensor-noise generator"),
        real("run.command_timeout", 10.0, 0.0, 600.0, "s (wall)", "lockstep: how long the plant waits for BRIDGE_CMD",
             true),
        integer("run.max_missed_commands", 3, 0, 1e9,
                "lockstep: the plant gives up after this many bridge cycles in a row without a command (0 = never); "
                "cycles while an injected bridge_process fault has the bridge down do not count"),
        choice("run.transport", "udpm", {"udpm", "memq"},
               "udpm: plant and bridge are two processes; memq: one process (tests, no multicast route)"),
        text("run.lcm_url", "auto",
             "LCM URL for udpm; auto: `detune sim` gives each run a free port of its own on udpm://239.255.76.67 "
             "(ttl=0 keeps traffic on this host), nodes started by hand meet on port 7667"),
        boolean("run.tolerate_foreign", false,
                "a run whose bus carried refused traffic (unauthenticated, bad MAC, replayed) exits 0 instead of 6"),
        real("report.mse_start", 0.0, 0.0, 1e6, "s", "start of the window of summary.json's estimator_mse"),
        real("report.mse_end", 1e6, 0.0, 1e6, "s", "end of that window (clipped to run.duration)"),
        choice("report.mse_estimate", "used", {"used", "ekf", "aranovskii"},
               "which omega_e estimate estimator_mse judges: the one the detuning law used, or one observer's"),
        // plant
        choice("plant.model", "reduced", {"reduced", "6dof"},
               "ship model: reduced (Section 7.1 surge-roll-yaw) or 6dof (Chapter 3 panel model)"),
        text("plant.ship", "",
             "6dof: ship file (hull, loading, hydrodynamics: docs/ship-file.md); empty = data/ships/dtc281.toml"),
        text("plant.hull", "",
             "6dof: hull mesh replacing the ship file's (STL/OBJ, x fwd, z up, keel at 0); empty = the ship's"),
        choice("plant.roll_law", "timevarying", {"gm", "timevarying", "mathieu", "heading"},
               "roll equation: gm (7.4), timevarying (4.10)/(6.6), mathieu (4.11), heading (5.1) with (5.6)-(5.9)"),
        real("plant.dt", 0.05, 0.0, 1.0, "s", "fixed RK4 step of the plant", true),
        real(
            "plant.m44", 1.63e10, 1e8, 1e12, "kg m^2",
            "timevarying/mathieu roll inertia m44 (J_b11 + M_A44 = 1.63e10; Table 9.1 lists 1.41e10, docs/choices.md)"),
        real("plant.k44", 1.7533e9, 0.0, 1e12, "N m/rad", "timevarying/mathieu linear restoring k44 (4.10) (Table 6.1)",
             true),
        real(
            "plant.k_phi_t", 7.1373e8, 0.0, 1e12, "N m/rad",
            "timevarying/mathieu amplitude k_phi_t of the parametric term (4.10) at waves.amplitude 2.5 m (Table 6.1)"),
        real("plant.alpha_phi", 0.2741, -10.0, 10.0, "rad", "timevarying/mathieu phase alpha_phi (4.10) (Table 6.1)"),
        real("plant.k_phi3", 2.2627e9, 0.0, 1e12, "N m/rad^3",
             "timevarying/mathieu cubic restoring k_phi3 (4.10) (Table 6.1)"),
        real("plant.d44", 2.48e8, 0.0, 1e12, "kg m^2/s",
             "timevarying/mathieu/heading linear roll damping d44 (D44, Section 3.2.1)"),
        text("plant.heading_file", "",
             "heading law: TOML file of (5.6)-(5.9) from tools/identify.py --kappa; empty = the timevarying law's "
             "coefficients (plant.k44, plant.k_phi_t, ...) at every heading"),
        real("plant.mathieu_filter_time", 50.0, 0.0, 1e4, "s", "mathieu law: time constant of the low-pass on omega_e",
             true),
        real("plant.direct_roll_moment", 0.0, 0.0, 1e11, "N m",
             "k_wphi of the direct wave roll moment (9.27); 0 = off"),
        real("plant.direct_roll_phase", 0.2741, -10.0, 10.0, "rad", "alpha_wphi of the direct wave roll moment (9.27)"),
        real("plant.command_hold_s", 5.0, 0.0, 1e4, "s",
             "without a command the actuators hold the last one this long, then go to their safe state: "
             "rudder (or yaw moment) to midships, shaft speed (or surge force) held"),
        // ship
        real("ship.speed", 7.44, 0.0, 15.0, "m/s", "initial and nominal surge speed"),
        real("ship.heading_deg", 0.0, -360.0, 360.0, "deg", "initial and nominal heading (NED, from north)"),
        real("ship.initial_roll_deg", 0.5, -60.0, 60.0, "deg", "roll angle at t = 0"),
        // waves
        real("waves.amplitude", 2.5, 0.0, 20.0, "m", "regular-wave amplitude zeta_0"),
        real("waves.length", 281.0, 10.0, 2000.0, "m",
             "wave length lambda (deep water: omega_0 = sqrt(2 pi g / lambda))"),
        real("waves.direction_deg", 180.0, -360.0, 360.0, "deg",
             "direction the waves travel towards, beta_w (180 with heading 0 = head seas)"),
        real("waves.phase_deg", 0.0, -360.0, 360.0, "deg", "wave phase alpha_zeta at the origin"),
        choice("waves.kind", "regular", {"regular", "jonswap", "ittc"},
               "regular (amplitude, length, direction) or an irregular sea from a spectrum (6dof only)"),
        real("waves.hs", 5.0, 0.0, 30.0, "m", "irregular: significant wave height", true),
        real("waves.tp", 12.0, 1.0, 30.0, "s", "irregular: peak period"),
        real("waves.gamma", 3.3, 1.0, 10.0, "-", "JONSWAP peak enhancement"),
        real("waves.spreading", 0.0, 0.0, 100.0, "-", "cos^2s directional spreading exponent s (0 = long-crested)"),
        integer("waves.components", 50, 1, 1000, "irregular: number of regular components"),
        // bridge
        text("bridge.config", "",
             "bridge configuration file (only [bridge...] and [observer...] keys, e.g. tools/commission.py's "
             "bridge.toml), relative to the working directory; its values apply where the scenario and --set do "
             "not set the key; empty = none"),
        text("bridge.config_sha256", "",
             "recorded, not set: SHA-256 of the bridge.config file whose values the configuration holds (a "
             "recorded configuration is replayed without the file); a scenario giving it must match the file"),
        real("bridge.rate_hz", 10.0, 0.0, 1000.0, "Hz", "bridge cycle rate; 1/(rate*plant.dt) must be an integer",
             true),
        choice("bridge.detuning", "ramp", {"none", "ramp", "es", "es_lcm", "mpc"},
               "detuning law: none (monitor only), ramp (Chapter 6), es (Section 7.4 extremum seeking + allocation), "
               "es_lcm (Section 7.5: limit-cycle ES + allocation; inner loops by bridge.speed_law and "
               "bridge.heading_law), "
               "mpc (Section 7.3: nonlinear MPC on thrust and rudder)"),
        real("bridge.omega_phi", 0.32797, 0.01, 3.0, "rad/s",
             "natural roll frequency the bridge assumes (Table 6.1 ship; Table 7.1: 0.3012)"),
        real("bridge.allocation.heading_band_deg", 25.0, 0.0, 90.0, "deg",
             "es: how far the allocation may turn the ship from the mission heading"),
        real("bridge.mpc.heading_band_deg", 30.0, 0.0, 90.0, "deg",
             "mpc: state bound (7.25) on |psi - psi_0| (Figure 7.4 turns to 30 deg)", true),
        real("bridge.mpc.speed_min", 3.0, 0.0, 30.0, "m/s", "mpc: lower speed bound of (7.25)"),
        real("bridge.mpc.speed_max", 12.0, 0.0, 30.0, "m/s", "mpc: upper speed bound of (7.25)", true),
        choice("bridge.return.enabled", "off", {"off", "on"},
               "return slowly to the mission speed and heading once the roll has stayed quiet, never closer to "
               "omega_e = 2 omega_phi than the margin (firmware/include/detune/mission_return.h)"),
        real("bridge.return.roll_quiet_deg", 1.0, 0.0, 45.0, "deg", "return: quiet means an amplitude below this",
             true),
        real("bridge.return.quiet_time", 300.0, 0.0, 1e5, "s", "return: how long the roll must stay quiet first"),
        real("bridge.return.roll_abort_deg", 2.0, 0.0, 45.0, "deg", "return: it stops (set-points held) above this",
             true),
        real("bridge.return.speed_rate", 0.005, 0.0, 1.0, "m/s^2", "return: rate of the speed set-point", true),
        real("bridge.return.heading_rate_deg", 0.1, 0.0, 10.0, "deg/s", "return: rate of the heading set-point", true),
        real("bridge.return.ratio_margin", 0.25, 0.0, 0.99, "-",
             "return: omega_e/omega_phi kept <= 2 - margin (detuned below) or >= 2 + margin (above)"),
        choice("bridge.activation", "roll", {"roll", "time"},
               "when detuning starts: roll amplitude above activate_roll_deg, or at activate_time"),
        real("bridge.activate_roll_deg", 3.0, 0.0, 45.0, "deg", "roll-amplitude activation level", true),
        real("bridge.activate_time", 0.0, 0.0, 1e6, "s", "activation time for activation = \"time\" (t1 of (6.10))"),
        real("bridge.ramp.rate", -1.7889e-4, -0.01, 0.01, "rad/s^2", "epsilon of (6.10): rate of change of omega_e"),
        real("bridge.ramp.duration", 288.0, 0.0, 1e5, "s", "t2 - t1 of (6.10)"),
        choice("bridge.estimate_source", "known", {"known", "ekf", "aranovskii", "fused"},
               "omega_e / omega_0 for the detuning law: known (omega_0 given, (7.16)), ekf (Chapter 8), "
               "aranovskii (Chapter 9), fused (EKF once its omega_0 bound < 5 %, Aranovskii before)"),
        real("bridge.mission.speed_change", 0.0, -15.0, 15.0, "m/s", "planned change of the mission speed (0 = none)"),
        real("bridge.mission.change_start", 0.0, 0.0, 1e6, "s", "when the planned speed change starts"),
        real("bridge.mission.change_duration", 0.0, 0.0, 1e6, "s", "over how long it ramps (0 = a step)"),
        choice("bridge.command", "actuators", {"actuators", "generalised_force"},
               "what BRIDGE_CMD asks: shaft/rudder set-points, or surge force and yaw moment by (3.15) (6dof only)"),
        real("bridge.max_acceleration", 0.02, 0.0, 1.0, "m/s^2", "rate limit of the speed set-point", true),
        real("bridge.speed.k_ui", 0.0, 0.0, 1.0, "1/s^2",
             "integral gain of the feedback-linearising speed loop (7.41)-(7.42) on u - u_d, with anti-windup "
             "(held while the shaft set-point is at a limit or its rate limit); 0 = off, the thesis' law; "
             "below k_up / T_p,n = 1e-3 (Routh); design value 1e-4: PI zero at k_up / 4 = 0.005 rad/s"),
        real("bridge.speed.integral_thrust_max", 3.0e6, 0.0, 1e8, "N",
             "bound of the speed loop integral's thrust (m - a11) k_ui |z|", true),
        // The bridge's ship model (defaults: Table 7.1, the reduced plant's ship); docs/chapter7.md
        // "6-DOF" for the DTC hull's, identified by tools/identify_manoeuvring.py.
        real("bridge.form_factor", 0.1, -1.0, 100.0, "-",
             "k_f of the ITTC resistance (7.1) of the bridge's ship model (speed loops, MPC, EKF)", true),
        real("bridge.mpc.resistance_factor", 1.0, 0.0, 100.0, "-",
             "mpc: the resistance in the sea it predicts in, as a multiple of the ship model's calm-water "
             "resistance (1 = calm water)",
             true),
        real("bridge.nomoto_t", -160.15, -1e4, 1e4, "s",
             "t_n of the ship model's Nomoto model (7.6) (nonzero): the MPC's and the heading loops'"),
        real("bridge.nomoto_k", -0.1986, -10.0, 10.0, "1/s",
             "k_n of the ship model's Nomoto model (7.6) (nonzero): the MPC's and the heading loops'"),
        // The rest of the bridge's ship model (firmware/include/detune/ship_model.h, Table 7.1 and
        // Section 7.5.2's propeller): what a commissioning measured or identified for the ship.
        real("bridge.ship.mass", 7.6654e7, 0.0, 1e10, "kg", "m of the ship model's surge equation (7.1) (Table 7.1)",
             true),
        real("bridge.ship.added_mass_surge", -7.746e6, -1e10, 1e10, "kg",
             "a11(0) of (7.1), the thesis' sign (Table 7.1: -7.746e6): m - a11 is the surge mass, > 0"),
        real("bridge.ship.wetted_surface", 11800.0, 0.0, 1e6, "m^2", "S of the ITTC resistance (7.1) (Table 7.1)"),
        real("bridge.ship.lpp", 281.0, 0.0, 1e4, "m",
             "length between perpendiculars of the ITTC Reynolds number (7.1) (Table 7.1)", true),
        real("bridge.ship.prop_diameter", 8.0, 0.0, 100.0, "m", "propeller diameter D_p of (7.52) (Section 7.5.2)",
             true),
        real("bridge.ship.shaft_time_constant", 20.0, 0.0, 1e4, "s",
             "first-order shaft lag T_p,n of (7.53) (Section 7.5.2)", true),
        real("bridge.ship.thrust_deduction", 0.1, 0.0, 0.99, "-", "thrust deduction t_p of (7.51) (Section 7.5.2)"),
        real("bridge.ship.wake_fraction", 0.1, 0.0, 0.99, "-", "wake fraction w_f of (7.51) (Section 7.5.2)"),
        real("bridge.ship.alpha1", 0.4243, 0.0, 10.0, "-", "alpha1 of T_nn = rho D^4 alpha1 (7.52) (Section 7.5.2)",
             true),
        real("bridge.ship.alpha2", -0.9435, -10.0, 0.0, "-",
             "alpha2 of T_nv = rho D^3 alpha2 (7.52) (Section 7.5.2), <= 0"),
        // The ship's actuators and speed range as the bridge's laws bound them (the firmware's
        // defaults: Section 7.5's ship); a second ship has its own.
        real("bridge.speed.setpoint_max", 12.0, 0.0, 30.0, "m/s",
             "upper limit of the speed loops' set-point (the ship's top speed)", true),
        real("bridge.speed.shaft_speed_max", 2.5, 0.0, 100.0, "rev/s",
             "upper limit of the shaft speed set-point (speed loop and L1 speed law)", true),
        real("bridge.speed.shaft_rate_max", 0.05, 0.0, 100.0, "rev/s^2", "rate limit of the shaft speed set-point",
             true),
        real("bridge.rudder.angle_max_deg", 35.0, 0.0, 90.0, "deg",
             "rudder stop: the heading loops', the MPC's and the actuator monitor's", true),
        real("bridge.rudder.rate_max_deg", 2.3, 0.0, 90.0, "deg/s",
             "the steering gear's rate (Section 7.5.3): rate limit of the rudder set-point", true),
        real("bridge.rudder.time_constant", 5.0, 0.0, 1e3, "s",
             "first-order rudder servo t_delta of (7.54): the MPC's and the actuator monitor's", true),
        real("bridge.mpc.thrust_min", -1.5e6, -1e9, 0.0, "N", "mpc: lower bound of the effective thrust it commands"),
        real("bridge.mpc.thrust_max", 3.0e6, 0.0, 1e9, "N", "mpc: upper bound of the effective thrust it commands",
             true),
        real("bridge.mpc.thrust_rate_max", 4.0e5, 0.0, 1e9, "N",
             "mpc: largest change of thrust from one MPC sample to the next", true),
        real("bridge.allocation.speed_min", 3.0, 0.0, 30.0, "m/s", "es, es_lcm: lowest speed the allocation asks"),
        real("bridge.allocation.speed_max", 12.0, 0.0, 30.0, "m/s", "es, es_lcm: highest speed the allocation asks",
             true),
        real("bridge.l1_speed.theta_max", 3.0e5, 0.0, 1e9, "kg/s",
             "speed_law = l1: projection bound theta_max = -theta_min of the adaptive surge damping (7.56)", true),
        real("bridge.l1_speed.sigma_max", 3.0e6, 0.0, 1e10, "N",
             "speed_law = l1: projection bound sigma_max = -sigma_min of the adaptive surge force (7.56)", true),
        real("bridge.generalised_force.k_p", 7.7358e7, 0.0, 1e12, "N s/m",
             "generalised_force: surge gain k_p of tau_1 (Section 3.2.1)"),
        real("bridge.generalised_force.k_i", 7.7358e6, 0.0, 1e12, "N/m",
             "generalised_force: surge integral gain k_i of tau_1 (Section 3.2.1)"),
        real("bridge.generalised_force.kappa_p", 8.18e11, 0.0, 1e16, "N m/rad",
             "generalised_force: yaw gain kappa_p of tau_6 (Section 3.2.1)"),
        real("bridge.generalised_force.surge_force_max", 2.0e7, 0.0, 1e10, "N",
             "generalised_force: limit of the surge force tau_1 (either sign)", true),
        real("bridge.generalised_force.yaw_moment_max", 1.0e11, 0.0, 1e15, "N m",
             "generalised_force: limit of the yaw moment tau_6 (either sign)", true),
        real("bridge.heading.omega_n", 0.04, 0.0, 1.0, "rad/s",
             "closed-loop natural frequency of the PD heading loop (7.43)-(7.44), placed on the Nomoto model", true),
        real("bridge.heading.zeta", 0.9, 0.0, 10.0, "-", "closed-loop damping of the PD heading loop (7.44)", true),
        real("bridge.heading.omega_ref", 0.03, 0.0, 1.0, "rad/s",
             "natural frequency of the heading reference model (at most bridge.heading.omega_n)", true),
        real("bridge.lces.demod_phase_deg", 0.0, -90.0, 90.0, "deg",
             "es_lcm: demodulation phase phi_d of the seeker (Figure 7.15), the lag of the roll amplitude "
             "behind the perturbation"),
        real("bridge.lces.gain", 2.0e-4, 0.0, 1.0, "-",
             "es_lcm: integrator gain k of the seeker (Figure 7.15), whose cost is the detected roll amplitude in deg",
             true),
        real("bridge.lces.rate_max", 2.0e-4, 0.0, 0.1, "rad/s^2",
             "es_lcm: largest rate of the seeker's omega_e,d (the allocation then moves speed and heading at most "
             "this fast divided by d omega_e / d u)",
             true),
        real("bridge.lces.hold_roll_deg", 0.0, 0.0, 45.0, "deg",
             "es_lcm: the seeker holds omega_e,d while the detected roll amplitude is below this (0: never); "
             "below it the amplitude is no longer the limit cycle's"),
        choice("bridge.speed_law", "auto", {"auto", "feedback_linearising", "l1"},
               "speed loop, whatever the detuning law (the MPC commands thrust itself while it runs): the "
               "feedback-linearising controller (7.41)-(7.42) or the L1 adaptive law of Section 7.5; auto = l1 "
               "with es_lcm, feedback_linearising with every other law"),
        choice("bridge.heading_law", "pd", {"pd", "l1"},
               "heading loop, whatever the detuning law (the MPC steers itself while it runs): the PD (7.43) or "
               "the L1 adaptive law (7.65)-(7.74) with bridge.l1_heading.*"),
        // The bridge's L1 heading design (docs/chapter7.md "The L1 heading loop"): the thesis' A_m,
        // k_hd and Gamma_hd (0.1 rad/s, 0.7, 2500, 100; the firmware's defaults, Figure 7.14)
        // turn the ship in circles under the default sensor noise.
        real("bridge.l1_heading.omega_m", 0.05, 0.0, 1.0, "rad/s",
             "heading_law = l1: natural frequency of the desired closed loop A_m of (7.65) (thesis 0.1)", true),
        real("bridge.l1_heading.zeta_m", 0.9, 0.0, 10.0, "-", "heading_law = l1: damping of A_m (thesis 0.7)", true),
        real("bridge.l1_heading.k", 250.0, 0.0, 1e6, "-",
             "heading_law = l1: feedback gain k_hd of (7.72) (thesis 2500); C(s) of (7.73) at about k k_n/t_n rad/s",
             true),
        real("bridge.l1_heading.gamma", 0.3, 0.0, 1e6, "-",
             "heading_law = l1: adaptation rate Gamma_hd of (7.69)-(7.71) (thesis 100)", true),
        integer("bridge.source_id", 7, 2, 2147483647,
                "source id carried by BRIDGE_CMD / BRIDGE_STATUS (1 is the plant's, on its RUN_CONFIG)"),
        real("bridge.plant_timeout", 0.5, 0.0, 60.0, "s (wall)",
             "the bridge raises PLANT_SILENT when nothing has come from the plant for this long", true),
        real("bridge.checkpoint_period", 1.0, 0.0, 3600.0, "s",
             "the bridge writes its checkpoint (beside the log, its name with .checkpoint) every this much bridge time "
             "and on "
             "every activation and return to the mission; a restarted bridge of the run resumes from it "
             "(docs/faults.md); 0 = no checkpoint, a restarted bridge starts fresh"),
        real("bridge.checkpoint_max_age", 60.0, 0.0, 86400.0, "s",
             "a restarted bridge refuses a checkpoint older than this (stale) and starts fresh", true),
        text("bridge.nmea450.sfi", "II0001",
             "nmea450: SFI (s:) of the bridge: its HTC (NAVD), $PDTN,SSP (PROP) and ALF/ALC/HBT (BAM1); the plant "
             "applies commands from this source only"),
        // Where the bridge computer runs (docs/pil.md): these are the node's, not the firmware's parameters.
        choice("bridge.target", "host", {"host", "host_link", "qemu"},
               "host: the firmware in the bridge node; host_link: its serial-line application (dtn_link) in the "
               "node, fed the lines a target would be (the host twin of a PIL run); qemu: the PIL image on "
               "qemu-system-arm -M mps2-an500, NMEA over its UART (processor in the loop; lockstep only)"),
        integer("bridge.qemu.icount_shift", 0, 0, 10,
                "qemu: one target instruction is 2^shift ns of the target's virtual time (-icount shift=)"),
        text("bridge.qemu.image", "",
             "qemu: the PIL image (ELF); empty = <directory of detune>/../firmware-arm/detune_pil_link_mps2_an500.elf "
             "(built by make pil)"),
        // observers
        real("observer.aranovskii.ko", 0.0, 0.0, 1e4, "-",
             "fixed gain of (9.14) for the whole run; 0 = the switching gain (9.15)"),
        real("observer.aranovskii.ko1", 10.0, 0.0, 1e4, "-", "(9.15) gain while t < t_init", true),
        real("observer.aranovskii.ko2", 0.5, 0.0, 1e4, "-", "(9.15) gain while the roll amplitude > sigma_r", true),
        real("observer.aranovskii.ko3", 100.0, 0.0, 1e4, "-", "(9.15) gain while the roll amplitude <= sigma_r", true),
        real("observer.aranovskii.t_init", 100.0, 0.0, 1e5, "s", "(9.15) initial period with ko1"),
        real("observer.aranovskii.sigma_r_deg", 8.0, 0.0, 45.0, "deg", "(9.15) amplitude threshold sigma_r", true),
        real("observer.aranovskii.t_lp", 40.0, 0.0, 1e4, "s", "window of the amplitude estimator (9.1.2)", true),
        choice("observer.aranovskii.assume", "auto", {"auto", "parametric", "direct"},
               "roll at omega_e/2 (parametric), at omega_e (direct), or switched on the amplitude (auto)"),
        choice("observer.ekf.run", "when_used", {"when_used", "always"},
               "when_used: the EKF steps only with bridge.estimate_source = ekf or fused (it is ~24k of a "
               "cycle's instructions); always: every cycle, for its estimate in the status"),
        choice("observer.ekf.roll_model", "timevarying", {"timevarying", "gm"},
               "the EKF's roll model (8.2): Table 6.1 coefficients (timevarying, the firmware's) or (7.4) with "
               "observer.ekf.m44, d44, c44, gm_ratio, k3 (gm; defaults Table 7.1)"),
        // The EKF's gm roll model (7.4) (Table 7.1's ship, the reduced plant's: the defaults are
        // its products, computed as bridge_params.cpp once computed them from the plant).
        real("observer.ekf.m44", 1.4014e10 - -2.17e9, 0.0, 1e14, "kg m^2",
             "roll_model = gm: roll inertia with added inertia, I_x - a44 of Table 7.1 (a44 < 0, the thesis' sign)",
             true),
        real("observer.ekf.d44", 3.20e8, 0.0, 1e13, "N m s",
             "roll_model = gm: linear roll damping (positive; Table 7.1's k_p = -3.20e8 with the thesis' sign)"),
        real("observer.ekf.c44", 1025.0 * 9.81 * 76468.0 * 1.91, 0.0, 1e14, "N m/rad",
             "roll_model = gm: mean restoring rho g nabla GM_m (7.4) (Table 7.1: 1025 9.81 76468 1.91)", true),
        real("observer.ekf.gm_ratio", 0.84 / 1.91, 0.0, 10.0, "-",
             "roll_model = gm: GM_a / GM_m (7.4), the parametric amplitude (Table 7.1: 0.84 / 1.91)"),
        real("observer.ekf.k3", 2.9740e9, 0.0, 1e14, "N m/rad^3",
             "roll_model = gm: cubic restoring k_phi3 of (7.4) (Table 7.1)"),
        real("observer.ekf.omega_0_prior", 0.5, 0.05, 3.0, "rad/s", "initial omega_0 of the EKF ((8.26): 0.5)"),
        real("observer.ekf.omega_e_prior", 0.62, 0.05, 3.0, "rad/s", "initial omega_e of the EKF ((8.26): 0.62)"),
        // sensors
        real("sensors.mru.rate_hz", 20.0, 0.0, 1000.0, "Hz", "MRU rate", true),
        real("sensors.mru.angle_noise_deg", 0.02, 0.0, 10.0, "deg", "MRU roll/pitch noise (1 sigma)"),
        real("sensors.mru.rate_noise_deg_s", 0.01, 0.0, 10.0, "deg/s", "MRU angular-rate noise (1 sigma)"),
        real("sensors.mru.heave_noise", 0.05, 0.0, 10.0, "m", "MRU heave noise (1 sigma)"),
        real("sensors.gyro.rate_hz", 10.0, 0.0, 1000.0, "Hz", "gyrocompass rate", true),
        real("sensors.gyro.noise_deg", 0.1, 0.0, 10.0, "deg", "heading noise (1 sigma)"),
        real("sensors.speedlog.rate_hz", 2.0, 0.0, 1000.0, "Hz", "speed-log rate", true),
        real("sensors.speedlog.noise", 0.05, 0.0, 10.0, "m/s", "speed-log noise (1 sigma)"),
        real("sensors.speedlog.quantum", 0.01, 0.0, 1.0, "m/s", "speed-log resolution (0 = none)"),
        real("sensors.gnss.rate_hz", 1.0, 0.0, 1000.0, "Hz", "GNSS rate", true),
        real("sensors.gnss.position_noise", 1.5, 0.0, 100.0, "m", "GNSS position noise (1 sigma)"),
        real("sensors.gnss.sog_noise", 0.05, 0.0, 10.0, "m/s", "speed-over-ground noise (1 sigma)"),
        real("sensors.gnss.cog_noise_deg", 0.3, 0.0, 30.0, "deg", "course-over-ground noise (1 sigma)"),
        real("sensors.shaft.rate_hz", 10.0, 0.0, 1000.0, "Hz", "shaft tachometer rate", true),
        real("sensors.shaft.noise", 0.005, 0.0, 1.0, "rev/s", "shaft-speed noise (1 sigma)"),
        real("sensors.rudder.rate_hz", 10.0, 0.0, 1000.0, "Hz", "rudder indicator rate", true),
        real("sensors.rudder.quantum_deg", 0.1, 0.0, 5.0, "deg", "rudder indicator resolution (0 = none)"),
        choice("sensors.interface", "lcm", {"lcm", "nmea450"},
               "lcm: Detune's sensor types on LCM; nmea450: NMEA 0183 sentences as IEC 61162-450 datagrams on "
               "loopback multicast (TTL 0), parsed by the firmware (docs/nmea.md, SIL gateway)"),
        real("sensors.nmea450.reference_latitude_deg", 60.0, -85.0, 85.0, "deg",
             "nmea450: latitude of the north/east origin (GGA positions are projected around it)"),
        real("sensors.nmea450.reference_longitude_deg", 5.0, -180.0, 180.0, "deg",
             "nmea450: longitude of the north/east origin"),
        choice("sensors.nmea450.ports", "standard", {"standard", "auto"},
               "nmea450: standard: 61162-450's ports (60000 + the group's last octet), a real ship's; auto: detune "
               "sim gives the run ports of its own, free on this host, so runs at once never hear each other (tests, "
               "CI); nodes started by hand use the standard ones"),
        text("sensors.nmea450.sfi.mru", "SX0001", "nmea450: SFI (s:) of the motion sensor ($PSXN,23/24, group USR1)"),
        text("sensors.nmea450.sfi.gyro", "HE0001", "nmea450: SFI of the gyrocompass (HDT, group SATD)"),
        text("sensors.nmea450.sfi.speedlog", "VW0001", "nmea450: SFI of the speed log (VBW, group NAVD)"),
        text("sensors.nmea450.sfi.gnss", "GP0001", "nmea450: SFI of the GNSS (GGA + VTG, group NAVD)"),
        text("sensors.nmea450.sfi.shaft", "ER0001", "nmea450: SFI of the shaft tachometer (RPM, group PROP)"),
        text("sensors.nmea450.sfi.rudder", "RI0001", "nmea450: SFI of the rudder indicator (RSA, group MISC)"),
    };
}

}  // namespace

const std::vector<KeySpec>& scenario_schema() {
    static const std::vector<KeySpec> schema = make_schema();
    return schema;
}

std::string schema_markdown() {
    std::ostringstream out;
    out << "| key | type | default | allowed | unit | meaning |\n|---|---|---|---|---|---|\n";
    for (const auto& k : scenario_schema()) {
        std::string type = k.type == KeyType::Real      ? "real"
                           : k.type == KeyType::Integer ? "integer"
                           : k.type == KeyType::Boolean ? "bool"
                                                        : "string";
        std::string allowed;
        if (!k.choices.empty()) {
            for (size_t i = 0; i < k.choices.size(); ++i) allowed += (i ? " \\| " : "") + k.choices[i];
        } else if (k.type == KeyType::Real || k.type == KeyType::Integer) {
            std::ostringstream r;
            r << (k.min_open ? "(" : "[") << k.min << ", " << k.max << "]";
            allowed = r.str();
        }
        out << "| `" << k.key << "` | " << type << " | `" << k.default_toml << "` | " << allowed << " | " << k.unit
            << " | " << k.help << " |\n";
    }
    return out.str();
}

const std::vector<RetiredKey>& retired_keys() {
    static const std::vector<RetiredKey> retired = {
        {"bridge.mpc.form_factor",
         "the MPC's copy of the ship's form factor; the MPC now predicts with the bridge's one ship model "
         "(bridge.form_factor) times bridge.mpc.resistance_factor"},
    };
    return retired;
}

}  // namespace detune::sil
