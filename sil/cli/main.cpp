// detune — the command line: run the SIL (plant + bridge), either node alone,
// and inspect scenarios.
#include "cli/export_command.hpp"
#include "cli/nmea_command.hpp"
#include "cli/key_table.hpp"
#include "cli/node_commands.hpp"
#include "detune_version.hpp"
#include "nodes/replay.hpp"
#include "scenario/scenario.hpp"

#include "detune/plant/hydrostatics.hpp"
#include "detune/plant/angle.hpp"
#include "detune/plant/righting_arm.hpp"
#include "detune/plant/ship_description.hpp"
#include "scenario/real_text.hpp"
#include "nodes/json_string.hpp"
#include "scenario/ship_file.hpp"
#include "detune/plant/mesh.hpp"

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <sstream>

namespace {

using detune::sil::json_string;
using detune::sil::real_text;

using detune::sil::Scenario;
using namespace detune::cli;

// Exit status: 0 replayed (identical with --compare), 4 diverged, 5 the log
// does not prove its integrity (refused; or replayed in part with --allow-truncated: 0/4).
int cmd_replay(const detune::sil::ReplayOptions& o) {
    const auto r = detune::sil::replay(o);
    if (r.refused) {
        std::cerr << "detune replay: " << r.log_problem
                  << "\n  refused: the log does not prove its integrity; --allow-truncated replays its verified part\n";
        return 5;
    }
    std::cout << "detune replay: " << o.log_path << ": " << r.input_events << " bridge inputs, " << r.replayed_outputs
              << " outputs replayed (" << r.recorded_outputs << " recorded)";
    if (!o.out_path.empty()) std::cout << ", written to " << o.out_path;
    std::cout << "\n";
    if (!r.note.empty()) std::cout << "  note: " << r.note << "\n";
    if (!r.log_problem.empty()) std::cout << "  DAMAGED LOG: " << r.log_problem << "\n  " << r.replayed_part << "\n";
    if (!o.compare) return 0;
    if (r.serial_exchanges_compared > 0 || !r.serial_difference.empty())
        std::cout << "  serial line: " << r.serial_exchanges_compared << " exchanges, both ways, "
                  << (r.serial_difference.empty() ? "equal byte for byte" : "DIFFER: " + r.serial_difference) << "\n";
    if (r.tolerance_mode) {
        std::cout
            << "  tolerance mode (a PIL log replayed on bridge.target = host_link): largest difference per field\n";
        for (const auto& [field, difference] : r.largest_differences)
            std::cout << "    " << field << " " << difference << "\n";
    }
    if (r.identical && r.tolerance_mode) {
        std::cout << "  within tolerance: " << r.compared << " BRIDGE_STATUS/BRIDGE_CMD messages\n";
        return 0;
    }
    if (r.identical) {
        std::cout << "  identical: " << r.compared << " BRIDGE_STATUS/BRIDGE_CMD messages equal bit for bit";
        if (r.unmatched_replayed) std::cout << " (+" << r.unmatched_replayed << " replayed after the recording ended)";
        std::cout << "\n";
        return 0;
    }
    std::cout << "  DIVERGED: " << r.first_divergence << "\n";
    return 4;
}

// Numbers as the user typed them: parsed here, strictly, so that a refusal can quote them.
struct HydrostaticsOptions {
    std::string mesh;
    std::optional<std::string> draught, mass;
    std::string cg, convention = "z-up";
    std::string ship;                // a ship file instead of MESH --mass --cg
    std::optional<std::string> rho;  // default 1025 kg/m^3
    std::string heel_max = "60", heel_step = "5";
    std::optional<std::string> wave_length, wave_height, crest_at;
};

// The finite number the whole of `text` spells (std::strtod; "1e5x", "", "nan" refused).
double finite_number(const std::string& option, const std::string& text, const char* unit) {
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v))
        throw std::invalid_argument(option + " '" + text + "': expected a finite number in " + unit);
    return v;
}

// "X,Y,Z": exactly three finite numbers, each named when it is not one.
Eigen::Vector3d parse_cg(const std::string& text) {
    Eigen::Vector3d c;
    std::size_t start = 0;
    for (int i = 0; i < 3; ++i) {
        const std::size_t comma = text.find(',', start);
        if ((i < 2) != (comma != std::string::npos))
            throw std::invalid_argument("--cg '" + text + "': expected X,Y,Z in metres (three numbers)");
        const std::string part = text.substr(start, comma == std::string::npos ? comma : comma - start);
        c[i] = finite_number("--cg " + std::string(1, "XYZ"[i]), part, "m");
        start = comma + 1;
    }
    return c;
}

// The GZ curves of `detune hydrostatics --mass --cg`: calm water, and on a regular head wave
// with its crest at --crest-at (mesh file x; default mid-length of the hull).
void add_gz_curves(const HydrostaticsOptions& o, const detune::plant::Mesh& mesh,
                   const detune::plant::MassProperties& file_cg, double rho, detune::plant::HydrostaticReport& r) {
    using namespace detune::plant;
    const double heel_max = finite_number("--heel-max", o.heel_max, "deg") * kDegToRad;
    const double heel_step = finite_number("--heel-step", o.heel_step, "deg") * kDegToRad;
    if (!(heel_max > 0.0 && heel_max < 0.5 * kPi))
        throw std::invalid_argument("--heel-max '" + o.heel_max + "': must be in (0, 90) deg");
    if (!(heel_step > 0.0 && heel_step <= heel_max))
        throw std::invalid_argument("--heel-step '" + o.heel_step + "': must be in (0, --heel-max] deg");
    std::optional<FrozenWave> wave;
    if (o.wave_length) {
        FrozenWave w;
        w.length = finite_number("--wave-length", *o.wave_length, "m");
        w.height = finite_number("--wave-height", *o.wave_height, "m");
        if (!(w.length > 0.0)) throw std::invalid_argument("--wave-length '" + *o.wave_length + "': must be > 0 m");
        if (!(w.height >= 0.0 && w.height < w.length / 7.0))
            throw std::invalid_argument("--wave-height '" + *o.wave_height +
                                        "': must be in [0, wave length / 7) m (a steeper wave breaks)");
        const double mid = 0.5 * (mesh.min_corner().x() + mesh.max_corner().x());
        w.crest_x = o.crest_at
                        ? mesh.frame.to_body(Eigen::Vector3d(finite_number("--crest-at", *o.crest_at, "m"), 0, 0)).x()
                        : mid;
        wave = w;
    }
    RightingArmOptions calm;
    calm.water_density = rho;
    add_righting_arms(r, mesh, MassProperties{file_cg.mass, mesh.frame.to_body(file_cg.cg)}, heel_max, heel_step, calm,
                      wave);
}

// The figures a naval architect checks first, as JSON. The mesh file is x forward,
// z up with the keel at z = 0 (--convention body: already x forward, y starboard, z down).
// Exit 1 with the message for a bad mesh or argument, a draught outside (0, hull depth]
// and a static equilibrium that did not converge (its residuals named): never a JSON with
// a NaN, an Inf or an unconverged result.
int cmd_hydrostatics(const HydrostaticsOptions& given) {
    using detune::plant::MeshFrame;
    HydrostaticsOptions o = given;
    std::optional<detune::plant::ShipLoading> ship;
    if (!o.ship.empty()) {
        if (!o.mesh.empty() || o.mass || !o.cg.empty() || o.draught || o.rho || o.convention != "z-up")
            throw std::invalid_argument(
                "--ship gives the hull, its convention, the loading and the water: no MESH, --draught, --mass, --cg, "
                "--rho or --convention");
        const detune::plant::ShipDescription d = detune::sil::load_ship_file(o.ship);
        ship = detune::plant::derive_loading(d);
        const Eigen::Vector3d cg = ship->hull.frame.to_file(ship->cg);
        o.mass = real_text(ship->mass);
        o.cg = real_text(cg.x()) + "," + real_text(cg.y()) + "," + real_text(cg.z());
        o.rho = real_text(d.water_density);  // the ship file's water
    } else if (o.mesh.empty()) {
        throw std::invalid_argument("give a hull: MESH (with --draught or --mass/--cg) or --ship FILE");
    }
    if (o.mass.has_value() != !o.cg.empty())
        throw std::invalid_argument("--mass and --cg go together (the CG as X,Y,Z in the mesh file's frame, m)");
    if (!o.draught && !o.mass) throw std::invalid_argument("give --draught T, or --mass KG --cg X,Y,Z (or both)");
    std::optional<double> draught;
    if (o.draught) {
        draught = finite_number("--draught", *o.draught, "m");
        if (!(*draught > 0.0)) throw std::invalid_argument("--draught '" + *o.draught + "': must be > 0 m");
    }
    std::optional<detune::plant::MassProperties> mass;
    if (o.mass) {
        const double kg = finite_number("--mass", *o.mass, "kg");
        if (!(kg > 0.0)) throw std::invalid_argument("--mass '" + *o.mass + "': must be > 0 kg");
        mass = detune::plant::MassProperties{kg, parse_cg(o.cg)};
    }
    const std::string rho_text = o.rho.value_or("1025");
    const double rho = finite_number("--rho", rho_text, "kg/m^3");
    if (!(rho > 0.0)) throw std::invalid_argument("--rho '" + rho_text + "': must be > 0 kg/m^3");
    if (o.wave_length.has_value() != o.wave_height.has_value())
        throw std::invalid_argument("--wave-length and --wave-height go together (a regular head wave, m)");
    if ((o.wave_length || o.crest_at) && !o.mass)
        throw std::invalid_argument("a wave needs the loading: --mass KG --cg X,Y,Z (GZ is at constant displacement)");
    if (o.crest_at && !o.wave_length) throw std::invalid_argument("--crest-at needs --wave-length and --wave-height");
    const MeshFrame frame = o.convention == "body" ? MeshFrame::body() : MeshFrame::z_up();
    const auto mesh = ship ? ship->hull : detune::plant::load_mesh(o.mesh, frame);
    auto report = detune::plant::hydrostatics(mesh, draught, mass, rho);
    if (mass) add_gz_curves(o, mesh, *mass, rho, report);
    for (const std::string& w : report.warnings) std::cerr << "detune: warning: " << w << "\n";
    std::cout << report.to_json() << "\n";
    return 0;
}

// The plant's propulsion, steering gear and hydrodynamics of a ship file, and how each was
// derived (ShipDerivation): what tools/commission.py reports, and starts the bridge's model from.
std::string ship_model_json(const detune::plant::ShipModel& m) {
    const auto& p = m.params;
    std::ostringstream j;
    auto matrix = [&j](const detune::plant::Matrix6d& a) {
        j << "[";
        for (int r = 0; r < 6; ++r) {
            j << (r ? ", [" : "[");
            for (int c = 0; c < 6; ++c) j << (c ? ", " : "") << real_text(a(r, c));
            j << "]";
        }
        j << "]";
    };
    j << "{\"propeller_diameter_m\": " << real_text(p.propeller_diameter)
      << ", \"thrust_deduction\": " << real_text(p.thrust_deduction)
      << ", \"wake_fraction\": " << real_text(p.wake_fraction) << ", \"alpha1\": " << real_text(p.alpha1)
      << ", \"alpha2\": " << real_text(p.alpha2) << ", \"shaft_time_constant_s\": " << real_text(p.shaft_time_constant)
      << ", \"shaft_speed_max_rev_s\": " << real_text(p.shaft_speed_max)
      << ", \"rudder_time_constant_s\": " << real_text(p.rudder_time_constant)
      << ", \"rudder_rate_max_rad_s\": " << real_text(p.rudder_rate_max)
      << ", \"rudder_angle_max_rad\": " << real_text(p.rudder_angle_max)
      << ", \"surge_quadratic_damping_kg_m\": " << real_text(p.surge_quadratic_damping) << ", \"added_mass\": ";
    matrix(p.added_mass);
    j << ", \"damping\": ";
    matrix(p.damping);
    j << ", \"derivation\": [";
    for (size_t i = 0; i < m.derivation.lines.size(); ++i) j << (i ? ", " : "") << json_string(m.derivation.lines[i]);
    j << "]}";
    return j.str();
}

// `detune ship FILE`: the ship the file describes, as the plant derives it (JSON): the mesh and
// its hull.scale, the body origin, mass, draught, GM and CG in the (scaled) mesh file's frame,
// J_b about the origin (body axes), and whether it has its hydrodynamics. What
// tools/ship_hydrodynamics.py starts from.
int cmd_ship(const std::string& path) {
    const detune::plant::ShipDescription d = detune::sil::load_ship_file(path);
    const detune::plant::ShipLoading l = detune::plant::derive_loading(d);
    const Eigen::Vector3d origin = l.hull.frame.to_file(Eigen::Vector3d::Zero()), cg = l.hull.frame.to_file(l.cg);
    auto vec = [](const Eigen::Vector3d& v) {
        return "[" + real_text(v.x()) + ", " + real_text(v.y()) + ", " + real_text(v.z()) + "]";
    };
    std::cout << "{\"source\": " << json_string(d.source) << ", \"mesh\": " << json_string(d.mesh_path)
              << ", \"mesh_scale\": " << real_text(d.scale) << ", \"origin_m\": " << vec(origin)
              << ", \"lpp_m\": " << real_text(d.lpp.value_or(l.hull.max_corner().x() - l.hull.min_corner().x()))
              << ", \"water_density\": " << real_text(d.water_density) << ", \"mass_kg\": " << real_text(l.mass)
              << ", \"draught_m\": " << real_text(l.draught) << ", \"gm_t_m\": " << real_text(l.gm_t)
              << ", \"cg_m\": " << vec(cg) << ", \"inertia_kgm2\": [" << vec(l.inertia.row(0).transpose()) << ", "
              << vec(l.inertia.row(1).transpose()) << ", " << vec(l.inertia.row(2).transpose())
              << "], \"has_hydrodynamics\": " << (d.added_mass && d.damping ? "true" : "false");
    if (d.added_mass && d.damping) std::cout << ", \"model\": " << ship_model_json(detune::plant::make_ship(d));
    std::cout << "}\n";
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"detune: frequency detuning of parametric roll — software in the loop"};
    app.set_version_flag("--version", std::string("detune ") + DETUNE_VERSION,
                         "print the git describe of the sources this detune was built from");
    app.require_subcommand(1);
    RunOptions sim, plant, bridge, show;
    std::string key_path;

    auto* sim_cmd = app.add_subcommand("sim", "run plant and bridge (two processes, or one with run.transport=memq)");
    add_scenario_options(sim_cmd, sim);
    add_output_options(sim_cmd, sim);
    auto* plant_cmd = app.add_subcommand("plant", "run the plant node alone (waits for a bridge on LCM)");
    add_scenario_options(plant_cmd, plant);
    add_output_options(plant_cmd, plant);
    add_key_options(plant_cmd, plant, false);
    auto* bridge_cmd = app.add_subcommand("bridge", "run the bridge node alone (answers a plant on LCM)");
    add_scenario_options(bridge_cmd, bridge);
    add_key_options(bridge_cmd, bridge, true);
    auto* keygen_cmd = app.add_subcommand("keygen", "write a new run key (mode 0600) for nodes started by hand");
    keygen_cmd->add_option("FILE", key_path, "key file to create (an existing file is refused)")->required();
    auto* scenario_cmd =
        app.add_subcommand("scenario", "print the effective scenario (defaults and overrides applied)");
    add_scenario_options(scenario_cmd, show);
    std::string key_prefix;
    auto* keys_cmd = app.add_subcommand("keys", "print the scenario keys as a Markdown table");
    keys_cmd->add_option("PREFIX", key_prefix, "only the keys starting with PREFIX (e.g. plant. or bridge.detuning)");
    detune::sil::ReplayOptions replay;
    std::string replay_config;
    auto* replay_cmd = app.add_subcommand(
        "replay", "re-run the bridge on a recorded log; --compare checks every command and status bit for bit");
    replay_cmd->add_option("LOG", replay.log_path, "recorded LCM event log")->required()->check(CLI::ExistingFile);
    replay_cmd->add_option("--config", replay_config, "run this scenario instead of the recorded one (what-if)");
    replay_cmd->add_option("--set", replay.overrides, "override a key of the recorded (or given) scenario");
    replay_cmd->add_flag("--compare", replay.compare, "compare with the recorded outputs; exit 4 on any difference");
    replay_cmd->add_option("--out", replay.out_path, "write the recorded inputs and the replayed outputs to this log");
    replay_cmd->add_flag("--allow-truncated", replay.allow_truncated,
                         "replay the verified part of a truncated or damaged log instead of refusing it (exit 5)");

    ExportOptions export_options;
    auto* export_cmd = app.add_subcommand(
        "export", "write a log's channels as tables with SI units in the column names (CSV, Parquet or MCAP)");
    export_cmd->add_option("LOG", export_options.log_path, "recorded LCM event log")
        ->required()
        ->check(CLI::ExistingFile);
    export_cmd->add_option("--format", export_options.format, "csv, parquet (pyarrow) or mcap (Foxglove, PlotJuggler)")
        ->required()
        ->check(CLI::IsMember({"csv", "parquet", "mcap"}));
    export_cmd->add_option("--out", export_options.out_dir, "folder for the exported files (created)")->required();

    HydrostaticsOptions hydro;
    auto* hydro_cmd = app.add_subcommand("hydrostatics", "calm-water hydrostatics of a hull mesh (JSON)");
    hydro_cmd->add_option("MESH", hydro.mesh, "hull mesh: STL (ASCII or binary) or Wavefront OBJ")
        ->check(CLI::ExistingFile);
    hydro_cmd->add_option("--ship", hydro.ship, "a ship file (hull and loading) instead of MESH --mass --cg")
        ->check(CLI::ExistingFile);
    hydro_cmd->add_option("--draught", hydro.draught, "draught above the mesh's lowest point, m");
    hydro_cmd->add_option("--mass", hydro.mass, "displacement mass, kg (with --cg: static equilibrium and GM)");
    hydro_cmd->add_option("--cg", hydro.cg, "centre of gravity X,Y,Z in the mesh file's frame, m");
    hydro_cmd->add_option("--convention", hydro.convention, "mesh axes: z-up (x fwd, z up, keel at 0) or body")
        ->check(CLI::IsMember({"z-up", "body"}));
    hydro_cmd->add_option("--rho", hydro.rho, "water density, kg/m^3 (default 1025)");
    hydro_cmd->add_option("--heel-max", hydro.heel_max, "GZ curve (with --mass): up to this heel, deg (default 60)");
    hydro_cmd->add_option("--heel-step", hydro.heel_step, "GZ curve: every this many deg (default 5)");
    hydro_cmd->add_option("--wave-length", hydro.wave_length, "GZ on a regular head wave of this length, m");
    hydro_cmd->add_option("--wave-height", hydro.wave_height, "... and this height (crest to trough), m");
    hydro_cmd->add_option("--crest-at", hydro.crest_at,
                          "x of a crest in the mesh file's frame, m (default mid-length)");

    std::string ship_path;
    auto* ship_cmd = app.add_subcommand("ship", "the ship a ship file describes, as the plant derives it (JSON)");
    ship_cmd->add_option("FILE", ship_path, "ship file (docs/ship-file.md)")->required()->check(CLI::ExistingFile);

    const auto nmea = add_nmea_commands(app);  // detune nmea decode|listen

    CLI11_PARSE(app, argc, argv);
    try {
        if (const int rc = run_nmea_commands(*nmea); rc >= 0) return rc;
        if (*sim_cmd) return cmd_sim(sim);
        if (*plant_cmd) return cmd_plant(plant);
        if (*bridge_cmd) return cmd_bridge(bridge);
        if (*keygen_cmd) return cmd_keygen(key_path);
        if (*hydro_cmd) return cmd_hydrostatics(hydro);
        if (*export_cmd) return cmd_export(export_options);
        if (*ship_cmd) return cmd_ship(ship_path);
        if (*replay_cmd) {
            if (!replay_config.empty()) replay.config_path = replay_config;
            return cmd_replay(replay);
        }
        if (*scenario_cmd) {
            std::cout << Scenario::load(show.scenario_path, show.overrides).effective_toml();
            return 0;
        }
        if (*keys_cmd) {
            std::cout << key_table(key_prefix);
            return 0;
        }
    } catch (const detune::sil::ScenarioError& e) {
        std::cerr << "detune: " << e.what() << "\n";
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "detune: error: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
