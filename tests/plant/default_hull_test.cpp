// The default hull (data/hulls/dtc281.stl, made by tools/prepare_hull.py through tools/setup.sh):
// calm-water equilibrium and GM_T as in docs/hull.md, free roll decay, calm-water stability,
// parametric roll in head seas at u = 7.9 m/s and none at omega_e/omega_phi = 1.5.
// Without the hull file these tests pass with a SKIP warning.
// The [long] cases (3600 s calm, 1500 s parametric roll: ~8 s of CPU) run in ctest as well;
// alone: build/bin/test_plant "[long]".
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <string>

#include "detune/plant/angle.hpp"
#include "detune/plant/default_hull.hpp"
#include "detune/plant/rk4.hpp"
#include "test_helpers.hpp"

using namespace detune::plant;
using S = PanelShip;

namespace {

const Mesh* hull() {
    static const std::string path = find_default_hull();
    static const Mesh* m = path.empty() ? nullptr : new Mesh(load_dtc281(path));
    return m;
}

#define REQUIRE_HULL()                                                                   \
    if (!hull()) {                                                                       \
        WARN("SKIP: " << kDefaultHullPath << " not found (tools/setup.sh makes it with " \
                      << "tools/prepare_hull.py; or set DETUNE_HULL)");                  \
        return;                                                                          \
    }

RegularWave wave(double direction) {
    return RegularWave::make(2.5, 281.0, direction);
}

struct RollRun {
    test::Series roll;
    double max_abs_roll = 0.0;
    double ratio = 0.0;  // omega_e / omega_phi at the start
};

// Holds u_d and psi_d = 0 with the (3.15) PID of Section 3.2.1 in generalised-force mode.
RollRun run_held(const PanelShip& ship, double u, double t_end, double roll0 = 0.5 * kDegToRad) {
    S::State x = ship.initial_state(u, 0.0, roll0, CommandMode::generalised_force);
    SurgeYawPid pid;
    pid.preload_surge(ship.surge_resistance(u));
    Rk4<PanelShip> rk;
    RollRun r;
    r.ratio = ship.encounter_frequency(x) / ship.natural_roll_frequency();
    const double dt = 0.05;
    const long n = std::lround(t_end / dt);
    for (long i = 0; i <= n; ++i) {
        const double t = i * dt;
        const double phi = ship.euler(x).x();
        r.roll.t.push_back(t);
        r.roll.y.push_back(phi);
        r.max_abs_roll = std::max(r.max_abs_roll, std::abs(phi));
        const double psi = ship.continuous_heading(x);
        rk.step(ship, x, pid.command(x[S::U], u, psi, 0.0, x[S::R]), t, dt);
        pid.step(x[S::U], u, ship.continuous_heading(x), 0.0, dt);
    }
    return r;
}

// Mean of |roll| at the positive and negative peaks with t in [t0, t1].
double mean_peak(const test::Series& s, double t0, double t1) {
    const test::Series neg = [&] {
        test::Series n = s;
        for (double& v : n.y) v = -v;
        return n;
    }();
    double sum = 0.0;
    int n = 0;
    for (const test::Series* q : {&s, &neg}) {
        const test::Series p = test::positive_peaks(*q);
        for (std::size_t i = 0; i < p.t.size(); ++i)
            if (p.t[i] >= t0 && p.t[i] <= t1) {
                sum += p.y[i];
                ++n;
            }
    }
    return n ? sum / n : 0.0;
}

}  // namespace

TEST_CASE("default hull: calm-water equilibrium and GM_T as in docs/hull.md", "[default_hull]") {
    REQUIRE_HULL();
    const PanelShipParams p = dtc281_params(*hull());
    const PanelShip ship(*hull(), p, WaveField::calm());
    const Equilibrium& e = ship.equilibrium();
    REQUIRE(e.converged);
    // Displacement = m / rho exactly; GM_T = 1.84 m by construction of the CG; even keel.
    CHECK(e.props.volume == Approx(p.mass / p.water_density).epsilon(1e-9));
    CHECK(e.gm_t == Approx(1.84).epsilon(1e-6));
    CHECK(std::abs(e.pose.pitch) < 1e-6 * kDegToRad);
    CHECK(std::abs(e.pose.roll) < 1e-6 * kDegToRad);
    // docs/hull.md: draught 12.42 m at mid-length (even keel),
    // within 1 cm (the prepared mesh depends on the decimation, not on this code).
    const HydrostaticReport r =
        hydrostatics(*hull(), std::nullopt, MassProperties{p.mass, hull()->frame.to_file(p.cg)});
    std::printf("default hull: %s\n", r.to_json().c_str());
    CHECK(r.draught_m == Approx(12.418).margin(0.01));
    CHECK(r.gm_t_m == Approx(1.84).epsilon(1e-6));
    CHECK(ship.natural_roll_frequency() == Approx(0.2927).margin(0.001));
    const HydrostaticReport d = hydrostatics(*hull(), 11.8, std::nullopt);
    CHECK(d.volume_m3 == Approx(70662.0).epsilon(0.005));  // docs/hull.md, T = 11.8 m
}

TEST_CASE("default hull: free roll decay period within 5 % of 2 pi sqrt(m44/k44)", "[default_hull]") {
    REQUIRE_HULL();
    const PanelShip ship(*hull(), dtc281_params(*hull()), WaveField::calm());
    S::State x = ship.initial_state(0.0, 0.0, 5.0 * kDegToRad);
    Rk4<PanelShip> rk;
    test::Series roll;
    const double dt = 0.05;
    for (int i = 0; i <= 2600; ++i) {  // 130 s, six periods
        roll.t.push_back(i * dt);
        roll.y.push_back(ship.euler(x).x());
        rk.step(ship, x, PanelShipInput{}, i * dt, dt);
    }
    const auto up = test::up_crossings(roll);
    REQUIRE(up.size() >= 4);
    const double period = (up.back() - up.front()) / (up.size() - 1);
    const double expected = 2.0 * kPi * std::sqrt(ship.roll_inertia() / ship.roll_stiffness());
    std::printf("default hull roll decay: period %.3f s, 2 pi sqrt(m44/k44) = %.3f s\n", period, expected);
    CHECK(period == Approx(expected).epsilon(0.05));
}

namespace {
void calm_run(double seconds) {
    const PanelShip ship(*hull(), dtc281_params(*hull()), WaveField::calm());
    S::State x = ship.initial_state(0.0, 0.0, 0.0);
    const double z0 = x[S::Down];
    Rk4<PanelShip> rk;
    double dz = 0.0, roll = 0.0;
    const long n = std::lround(seconds / 0.05);
    for (long i = 0; i < n; ++i) {
        rk.step(ship, x, PanelShipInput{}, i * 0.05, 0.05);
        dz = std::max(dz, std::abs(x[S::Down] - z0));
        roll = std::max(roll, std::abs(ship.euler(x).x()));
    }
    std::printf("default hull calm %.0f s: max |dz| %.3e m, max |roll| %.3e deg\n", seconds, dz, roll / kDegToRad);
    CHECK(dz < 1e-3);
    CHECK(roll < 0.01 * kDegToRad);
}
}  // namespace

TEST_CASE("default hull: calm water, no commands, 600 s without drift", "[default_hull]") {
    REQUIRE_HULL();
    calm_run(600.0);
}

TEST_CASE("default hull: calm water, no commands, 3600 s without drift", "[default_hull][long]") {
    REQUIRE_HULL();
    calm_run(3600.0);
}

TEST_CASE("default hull: parametric roll builds up in head seas at u = 7.9 m/s", "[default_hull]") {
    REQUIRE_HULL();
    const PanelShip ship(*hull(), dtc281_params(*hull()), WaveField::regular(wave(kPi)));
    const RollRun r = run_held(ship, 7.9, 450.0);
    const double late = mean_peak(r.roll, 350.0, 450.0);
    std::printf(
        "default hull u = 7.9 m/s: omega_e/omega_phi = %.3f, max |roll| %.1f deg, "
        "mean peak 350-450 s %.1f deg\n",
        r.ratio, r.max_abs_roll / kDegToRad, late / kDegToRad);
    // From 0.5 deg the resonance has built the roll past 15 deg by 350 s (docs/hull.md).
    CHECK(late > 15.0 * kDegToRad);
    CHECK(r.max_abs_roll < 45.0 * kDegToRad);
}

TEST_CASE("default hull: parametric roll reaches a steady 15-35 deg (1500 s)", "[default_hull][long]") {
    REQUIRE_HULL();
    const PanelShip ship(*hull(), dtc281_params(*hull()), WaveField::regular(wave(kPi)));
    const RollRun r = run_held(ship, 7.9, 1500.0);
    const double a1 = mean_peak(r.roll, 900.0, 1200.0), a2 = mean_peak(r.roll, 1200.0, 1500.0);
    std::printf("default hull u = 7.9 m/s, 1500 s: mean peak 900-1200 s %.1f deg, 1200-1500 s %.1f deg\n",
                a1 / kDegToRad, a2 / kDegToRad);
    CHECK(a2 > 15.0 * kDegToRad);
    CHECK(a2 < 35.0 * kDegToRad);
    CHECK(std::abs(a2 - a1) < 0.1 * a2);  // steady: the two windows agree within 10 %
}

TEST_CASE("default hull: no parametric roll at omega_e/omega_phi = 1.5", "[default_hull]") {
    REQUIRE_HULL();
    // With omega_phi = 0.293 rad/s, 1.5 omega_phi = 0.439 rad/s is below omega_0 = 0.468 rad/s of
    // the 281 m wave: unreachable in head seas; in following seas (waves towards psi = 0)
    // omega_e = omega_0 - k u gives it at u = 1.3 m/s.
    const PanelShip ship(*hull(), dtc281_params(*hull()), WaveField::regular(wave(0.0)));
    const double k = wave(0.0).wave_number();
    const double u = (wave(0.0).omega0() - 1.5 * ship.natural_roll_frequency()) / k;
    const RollRun r = run_held(ship, u, 600.0);
    std::printf("default hull following seas u = %.2f m/s: omega_e/omega_phi = %.3f, max |roll| %.2f deg\n", u, r.ratio,
                r.max_abs_roll / kDegToRad);
    CHECK(r.ratio == Approx(1.5).epsilon(0.01));
    CHECK(r.max_abs_roll < 2.0 * kDegToRad);
}
