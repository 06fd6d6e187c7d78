#include "plant_simulation.hpp"

#include "scenario/scenario.hpp"
#include "scenario/ship_file.hpp"

#include "detune/plant/default_hull.hpp"
#include "detune/plant/panel_ship.hpp"
#include "detune/plant/ship_description.hpp"
#include "detune/plant/wave_field.hpp"

#include <toml++/toml.h>

#include <cmath>
#include <iostream>
#include <filesystem>
#include <sstream>
#include <stdexcept>

namespace detune::sil {
namespace {

plant::RollLaw roll_law_of(const std::string& name) {
    if (name == "gm") return plant::RollLaw::gm;
    if (name == "mathieu") return plant::RollLaw::mathieu;
    if (name == "heading") return plant::RollLaw::heading;
    return plant::RollLaw::timevarying;
}

// The (5.6)-(5.9) parameter file of tools/identify.py --kappa: a [heading_roll] table with
// kappa1, kappa4 (numbers), kappa2, kappa3, kappa5, kappa6 ([a1, b1, c1, a2, ...] arrays of
// a sin(b psi + c), psi in rad), reference_wave_amplitude, psi_min, psi_max.
// A relative path is looked up from the working directory upwards (as the default hull is),
// so "data/heading_roll/dtc281.toml" works from the repository and from a build folder in it.
plant::HeadingRollParams load_heading_roll(const Scenario& s, const std::string& name) {
    const std::string where = s.source() + ": plant.heading_file = \"" + name + "\"";
    namespace fs = std::filesystem;
    std::string path;
    std::error_code ec;
    if (fs::path(name).is_absolute()) {
        if (fs::exists(name, ec)) path = name;
    } else {
        for (fs::path d = fs::current_path(ec); !ec && !d.empty(); d = d.parent_path()) {
            if (fs::exists(d / name, ec)) {
                path = (d / name).string();
                break;
            }
            if (d == d.parent_path()) break;
        }
    }
    if (path.empty()) throw ScenarioError(where + ": no such file (relative paths: the working directory or a parent)");
    toml::table file;
    try {
        file = toml::parse_file(path);
    } catch (const toml::parse_error& e) {
        std::ostringstream m;
        m << where << ": " << e.description() << " at line " << e.source().begin.line;
        throw ScenarioError(m.str());
    }
    const toml::table* t = file["heading_roll"].as_table();
    if (!t) throw ScenarioError(where + ": no [heading_roll] table");
    auto number = [&](const char* key) {
        const auto v = (*t)[key].value<double>();
        if (!v) throw ScenarioError(where + ": [heading_roll] " + key + " is missing or not a number");
        return *v;
    };
    auto sines = [&](const char* key) {
        const toml::array* a = (*t)[key].as_array();
        if (!a || a->size() % 3 != 0 || a->size() == 0 || a->size() > 3 * plant::SineSum::kMaxTerms)
            throw ScenarioError(where + ": [heading_roll] " + key +
                                " must be an array of 3, 6 or 9 numbers [a1, b1, c1, ...]");
        plant::SineSum f;
        f.terms = static_cast<int>(a->size() / 3);
        for (int j = 0; j < f.terms; ++j) {
            const auto aj = (*a)[3 * j].value<double>(), bj = (*a)[3 * j + 1].value<double>(),
                       cj = (*a)[3 * j + 2].value<double>();
            if (!aj || !bj || !cj) throw ScenarioError(where + ": [heading_roll] " + key + " holds a non-number");
            f.a[j] = *aj;
            f.b[j] = *bj;
            f.c[j] = *cj;
        }
        return f;
    };
    plant::HeadingRollParams h;
    h.kappa1 = number("kappa1");
    h.kappa4 = number("kappa4");
    h.kappa2 = sines("kappa2");
    h.kappa3 = sines("kappa3");
    h.kappa5 = sines("kappa5");
    h.kappa6 = sines("kappa6");
    h.reference_wave_amplitude = number("reference_wave_amplitude");
    h.psi_min = number("psi_min");
    h.psi_max = number("psi_max");
    return h;
}

class ReducedShipSimulation final : public PlantSimulation {
  public:
    ReducedShipSimulation(const plant::ReducedShipParams& params, const plant::RegularWave& wave, double speed,
                          double heading, double roll)
        : ship_(params, wave), x_(ship_.initial_state(speed, heading, roll)) {
        holding_.shaft_speed_setpoint = x_[plant::ReducedShip::ShaftSpeed];
        holding_.rudder_angle_setpoint = 0.0;
    }

    void step(const PlantCommand& command, double dt) override {
        rk4_.step(ship_, x_, command.actuators, t_, dt);
        t_ += dt;
    }
    bool supports_generalised_force() const override { return false; }
    double time() const override { return t_; }
    plant::ShipKinematics kinematics() const override { return ship_.kinematics(x_, t_); }
    double natural_roll_frequency() const override { return ship_.natural_roll_frequency(); }
    plant::ActuatorInput holding_command() const override { return holding_; }

    PlantTruth truth() const override {
        using I = plant::ReducedShip;
        const auto k = ship_.kinematics(x_, t_);
        PlantTruth out{};
        out.eta[0] = k.north;
        out.eta[1] = k.east;
        out.eta[2] = k.down;
        out.eta[3] = k.roll;
        out.eta[4] = k.pitch;
        out.eta[5] = x_[I::Heading];
        out.nu[0] = k.surge;
        out.nu[1] = k.sway;
        out.nu[2] = k.heave_rate;
        out.nu[3] = k.roll_rate;
        out.nu[4] = k.pitch_rate;
        out.nu[5] = k.yaw_rate;
        out.shaft_speed = k.shaft_speed;
        out.rudder_angle = k.rudder_angle;
        out.omega_e = ship_.encounter_frequency(x_);
        out.omega_0 = ship_.wave().omega0();
        out.omega_phi = ship_.natural_roll_frequency();
        out.wave_phase = x_[I::WavePhase];
        out.wave_elevation = ship_.wave().elevation(t_, k.north, k.east);
        out.roll_moment = ship_.restoring_moment(x_, t_);
        for (double& k : out.k) k = 0.0;
        out.k[3] = out.roll_moment;
        return out;
    }

  private:
    plant::ReducedShip ship_;
    plant::Rk4<plant::ReducedShip> rk4_;
    plant::ReducedShip::State x_;
    plant::ActuatorInput holding_{};
    double t_ = 0.0;
};

// The 6-DOF panel model (Chapter 3) on a hull mesh, stepped by the same RK4.
class PanelShipSimulation final : public PlantSimulation {
  public:
    PanelShipSimulation(plant::Mesh hull, const plant::PanelShipParams& params, const plant::WaveField& waves,
                        double speed, double heading, double roll, plant::CommandMode mode)
        : hull_(std::move(hull)), ship_(hull_, params, waves), x_(ship_.initial_state(speed, heading, roll, mode)) {
        holding_.shaft_speed_setpoint = x_[plant::PanelShip::ShaftSpeed];
        holding_.rudder_angle_setpoint = 0.0;
    }
    void step(const PlantCommand& command, double dt) override {
        const auto input = command.generalised_force
                               ? plant::PanelShipInput::generalised_force(command.surge_force, command.yaw_moment)
                               : plant::PanelShipInput::actuators(command.actuators);
        rk4_.step(ship_, x_, input, t_, dt);
        t_ += dt;
    }
    bool supports_generalised_force() const override { return true; }
    double time() const override { return t_; }
    plant::ShipKinematics kinematics() const override { return ship_.kinematics(x_, t_); }
    double natural_roll_frequency() const override { return ship_.natural_roll_frequency(); }
    plant::ActuatorInput holding_command() const override { return holding_; }
    PlantTruth truth() const override {
        using I = plant::PanelShip;
        const auto k = ship_.kinematics(x_, t_);
        const Eigen::Vector3d e = ship_.euler(x_);
        PlantTruth out{};
        out.eta[0] = x_[I::North];
        out.eta[1] = x_[I::East];
        out.eta[2] = x_[I::Down];
        out.eta[3] = e[0];
        out.eta[4] = e[1];
        out.eta[5] = ship_.continuous_heading(x_);
        for (int i = 0; i < 6; ++i) out.nu[i] = x_[I::U + i];
        out.shaft_speed = k.shaft_speed;
        out.rudder_angle = k.rudder_angle;
        out.omega_e = ship_.encounter_frequency(x_);
        out.omega_0 = ship_.waves().is_calm() ? 0.0 : ship_.waves().dominant().omega;
        out.omega_phi = ship_.natural_roll_frequency();
        out.wave_phase = ship_.wave_phase(x_, t_);
        out.wave_elevation = ship_.wave_elevation(x_, t_);
        // k = k_p - k_g at the logged state itself (one more panel evaluation per step):
        // the identification of Chapter 4 fits k4 against the logged roll.
        const auto kk = ship_.restoring_force(x_, t_);
        for (int i = 0; i < 6; ++i) out.k[i] = kk[i];
        out.roll_moment = kk[3];
        return out;
    }

  private:
    plant::Mesh hull_;
    plant::PanelShip ship_;
    plant::Rk4<plant::PanelShip> rk4_;
    plant::PanelShip::State x_;
    plant::ActuatorInput holding_{};
    double t_ = 0.0;
};

plant::WaveField wave_field_of(const Scenario& s, const plant::RegularWave& regular) {
    const std::string& kind = s.string("waves.kind");
    if (kind == "regular")
        return s.real("waves.amplitude") > 0.0 ? plant::WaveField::regular(regular) : plant::WaveField::calm();
    plant::IrregularSeaParams p;
    p.spectrum = kind == "ittc" ? plant::WaveSpectrum::ittc : plant::WaveSpectrum::jonswap;
    p.significant_height = s.real("waves.hs");
    p.peak_period = s.real("waves.tp");
    p.gamma = s.real("waves.gamma");
    p.direction = s.radians("waves.direction_deg");
    p.spreading_exponent = s.real("waves.spreading");
    p.components = static_cast<int>(s.integer("waves.components"));
    p.seed = static_cast<uint64_t>(s.integer("run.seed"));
    return plant::WaveField::irregular(p);
}

// The 6-DOF ship: plant.ship (default data/ships/dtc281.toml), its mesh replaced by plant.hull if set.
plant::ShipDescription ship_description_of(const Scenario& s) {
    std::string path = s.string("plant.ship");
    if (path.empty()) path = plant::find_default_ship();
    if (path.empty())
        throw ScenarioError(s.source() + ": plant.model = \"6dof\" needs a ship: " + plant::kDefaultShipPath +
                            " was not found and plant.ship is empty");
    plant::ShipDescription d = load_ship_file(path);
    if (!s.string("plant.hull").empty()) {
        // Said, not silent: the loading is re-derived on the new hull, but the radii, the roll
        // damping and the [hydrodynamics] matrices are the ship file's, made for its own hull.
        std::cerr << "plant: plant.hull = " << s.string("plant.hull") << " replaces the mesh of " << path
                  << "; its radii of gyration, roll damping and hydrodynamics are kept (give a ship file of its own)\n";
        d.mesh_path = s.string("plant.hull");
    }
    return d;
}

}  // namespace

std::unique_ptr<PlantSimulation> make_plant_simulation(const Scenario& s) {
    plant::ReducedShipParams params;
    params.roll_law = roll_law_of(s.string("plant.roll_law"));
    params.omega_e_filter_time_constant = s.real("plant.mathieu_filter_time");
    params.m44 = s.real("plant.m44");
    params.k_wphi = s.real("plant.direct_roll_moment");
    params.alpha_wphi = s.real("plant.direct_roll_phase");
    params.k44 = s.real("plant.k44");
    params.k_phi_t = s.real("plant.k_phi_t");
    params.alpha_phi = s.real("plant.alpha_phi");
    params.k_phi3 = s.real("plant.k_phi3");
    params.d44 = s.real("plant.d44");
    if (!s.string("plant.heading_file").empty()) params.heading = load_heading_roll(s, s.string("plant.heading_file"));
    try {
        const auto wave = plant::RegularWave::make(s.real("waves.amplitude"), s.real("waves.length"),
                                                   s.radians("waves.direction_deg"), s.radians("waves.phase_deg"));
        if (s.string("plant.model") == "6dof") {
            plant::ShipModel ship = plant::make_ship(ship_description_of(s));
            plant::Mesh hull = std::move(ship.hull);
            const plant::PanelShipParams& params = ship.params;
            // Held by surge force and yaw moment (3.15), the ship may start faster than its shaft
            // could drive it (Chapter 5 runs to 10 m/s): initial_state then clamps the shaft.
            const auto mode = s.string("bridge.command") == "generalised_force" ? plant::CommandMode::generalised_force
                                                                                : plant::CommandMode::actuators;
            return std::make_unique<PanelShipSimulation>(std::move(hull), params, wave_field_of(s, wave),
                                                         s.real("ship.speed"), s.radians("ship.heading_deg"),
                                                         s.radians("ship.initial_roll_deg"), mode);
        }
        // (Scenario::check_consistency refuses generalised_force and irregular seas here.)
        return std::make_unique<ReducedShipSimulation>(
            params, wave, s.real("ship.speed"), s.radians("ship.heading_deg"), s.radians("ship.initial_roll_deg"));
    } catch (const std::invalid_argument& e) {
        throw ScenarioError(s.source() + ": the plant rejects this scenario: " + e.what());
    } catch (const std::runtime_error& e) {
        if (dynamic_cast<const ScenarioError*>(&e)) throw;
        throw ScenarioError(s.source() + ": plant: " + e.what());
    }
}

}  // namespace detune::sil
