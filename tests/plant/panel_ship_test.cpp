// The 6-DOF panel ship on a box barge: calm-water stability (no drift), no allocation in a
// step, free roll decay against 2 pi sqrt(m44/k44), actuators and the generalised-force mode.
#include <catch2/catch.hpp>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <new>

#include "detune/plant/angle.hpp"
#include "detune/plant/panel_ship.hpp"
#include "detune/plant/rk4.hpp"
#include "test_helpers.hpp"

// Every allocation of the test binary is counted; the no-allocation test looks at the count
// around the steps it takes.
namespace {
std::atomic<long> g_allocations{0};
}
void* operator new(std::size_t n) {
    ++g_allocations;
    if (void* p = std::malloc(n ? n : 1)) return p;
    throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
    std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
    std::free(p);
}

using namespace detune::plant;
using S = PanelShip;

namespace {
constexpr double L = 100, B = 20, D = 14, T = 7, KG = 6;

struct Barge {
    Mesh mesh = box_barge(L, B, D, 10, 4, 4, MeshFrame::z_up({L / 2, 0, T}));
    PanelShipParams params;
    Barge() {
        PanelShipParams& p = params;
        p.mass = p.water_density * L * B * T;
        p.cg = Eigen::Vector3d(0, 0, T - KG);
        p.inertia = Eigen::Vector3d(p.mass * std::pow(0.35 * B, 2), p.mass * std::pow(0.25 * L, 2),
                                    p.mass * std::pow(0.25 * L, 2))
                        .asDiagonal();
        p.added_mass.setZero();
        p.damping.setZero();
        const double g = p.gravity, rho = p.water_density;
        const double k33 = rho * g * L * B, gm = T / 2 + B * B / (12 * T) - KG;
        const double k44 = rho * g * L * B * T * gm, k55 = rho * g * L * B * T * (T / 2 + L * L / (12 * T) - KG);
        // 5 % of critical in heave, roll and pitch; some surge/sway/yaw damping.
        p.damping(0, 0) = 1e4;
        p.damping(1, 1) = 1e6;
        p.damping(2, 2) = 0.1 * std::sqrt(k33 * p.mass);
        p.damping(3, 3) = 0.1 * std::sqrt(k44 * p.inertia(0, 0));
        p.damping(4, 4) = 0.1 * std::sqrt(k55 * p.inertia(1, 1));
        p.damping(5, 5) = 1e9;
        p.surge_quadratic_damping = 1e3;
        p.rudder.x = -L / 2;
    }
};

double gm_t() {
    return T / 2 + B * B / (12 * T) - KG;
}
}  // namespace

TEST_CASE("6-DOF: box barge equilibrium and natural roll frequency from its hydrostatics", "[6dof]") {
    const Barge b;
    const PanelShip ship(b.mesh, b.params, WaveField::calm());
    CHECK(ship.equilibrium().converged);
    CHECK(ship.equilibrium().pose.heave == Approx(0.0).margin(1e-9));
    CHECK(ship.equilibrium().gm_t == Approx(gm_t()).epsilon(1e-9));
    const double m44 = b.params.inertia(0, 0);
    const double k44 = b.params.water_density * b.params.gravity * L * B * T * gm_t();
    CHECK(ship.natural_roll_frequency() == Approx(std::sqrt(k44 / m44)).epsilon(1e-9));
    // The calm equilibrium state is a fixed point: the derivative is zero to rounding.
    const S::State x = ship.initial_state(0.0, 0.3, 0.0);
    const S::State dx = ship.derivative(x, PanelShipInput{}, 0.0);
    CHECK(dx.segment<6>(S::U).cwiseAbs().maxCoeff() < 1e-9);
    CHECK(ship.last_restoring_force().cwiseAbs().maxCoeff() < 1e-6 * b.params.mass * 9.81);
    CHECK(ship.kinematics(x, 0.0).heading == Approx(0.3));
}

TEST_CASE("6-DOF: calm water, no commands: 3600 s without drift", "[6dof]") {
    const Barge b;
    const PanelShip ship(b.mesh, b.params, WaveField::calm());
    S::State x = ship.initial_state(0.0, 0.0, 0.0);
    const double z0 = x[S::Down];
    Rk4<PanelShip> rk;
    const PanelShipInput in{};
    double max_dz = 0, max_roll = 0, max_pitch = 0;
    const double dt = 0.05;
    for (int i = 0; i < 72000; ++i) {
        rk.step(ship, x, in, i * dt, dt);
        const Eigen::Vector3d e = ship.euler(x);
        max_dz = std::max(max_dz, std::abs(x[S::Down] - z0));
        max_roll = std::max(max_roll, std::abs(e.x()));
        max_pitch = std::max(max_pitch, std::abs(e.y()));
    }
    std::printf("calm 3600 s box barge: max |dz| = %.3e m, max |roll| = %.3e deg\n", max_dz, max_roll / kDegToRad);
    CHECK(max_dz < 1e-3);
    CHECK(max_roll < 0.01 * kDegToRad);
    CHECK(max_pitch < 0.01 * kDegToRad);
    CHECK(std::abs(x.segment<4>(S::Qw).norm() - 1.0) < 1e-9);
}

TEST_CASE("6-DOF: nothing is allocated in a step", "[6dof]") {
    const Barge b;
    IrregularSeaParams sea;
    sea.significant_height = 3.0;
    sea.peak_period = 9.0;
    sea.spreading_exponent = 2.0;
    sea.components = 20;
    for (const WaveField& w : {WaveField::regular(RegularWave::make(1.5, 80.0, kPi)), WaveField::irregular(sea)}) {
        PanelShipParams p = b.params;
        p.panels.waterline_refinement = 2;
        const PanelShip ship(b.mesh, p, w);
        S::State x = ship.initial_state(3.0, 0.0, 0.05, CommandMode::generalised_force);
        Rk4<PanelShip> rk;
        const PanelShipInput in = PanelShipInput::generalised_force(1e5, 1e6);
        rk.step(ship, x, in, 0.0, 0.05);
        const long before = g_allocations.load();
        for (int i = 1; i <= 100; ++i) rk.step(ship, x, in, i * 0.05, 0.05);
        const long after = g_allocations.load();
        CHECK(after - before == 0);
        CHECK(ship.panels().partial_panels() > 0);  // the waterline was really cut
        CHECK(x.allFinite());
    }
}

TEST_CASE("6-DOF: free roll decay period within 5 % of 2 pi sqrt(m44/k44)", "[6dof]") {
    const Barge b;
    const PanelShip ship(b.mesh, b.params, WaveField::calm());
    S::State x = ship.initial_state(0.0, 0.0, 5.0 * kDegToRad);
    Rk4<PanelShip> rk;
    test::Series roll;
    const double dt = 0.05;
    for (int i = 0; i <= 2400; ++i) {
        roll.t.push_back(i * dt);
        roll.y.push_back(ship.euler(x).x());
        rk.step(ship, x, PanelShipInput{}, i * dt, dt);
    }
    const auto up = test::up_crossings(roll);
    REQUIRE(up.size() >= 4);
    const double period = (up.back() - up.front()) / (up.size() - 1);
    const double expected = 2.0 * kPi / ship.natural_roll_frequency();
    std::printf("box barge roll decay: period %.3f s, 2 pi sqrt(m44/k44) = %.3f s\n", period, expected);
    CHECK(period == Approx(expected).epsilon(0.05));
}

TEST_CASE("6-DOF: propeller, rudder and generalised-force inputs act as documented", "[6dof]") {
    const Barge b;
    const PanelShip ship(b.mesh, b.params, WaveField::calm());
    const S::State x = ship.initial_state(4.0, 0.0, 0.0);
    // At the steady shaft speed the surge acceleration vanishes (thrust = D11(u) u).
    ActuatorInput a{x[S::ShaftSpeed], 0.0};
    S::State dx = ship.derivative(x, PanelShipInput::actuators(a), 0.0);
    CHECK(std::abs(dx[S::U]) < 1e-9);
    // Shaft (7.53) and steering gear (7.54) as in the reduced ship: first order, rate-limited.
    a.shaft_speed_setpoint = x[S::ShaftSpeed] + 1.0;
    a.rudder_angle_setpoint = 30.0 * kDegToRad;  // 30 deg / 5 s > 2.3 deg/s: rate-limited
    dx = ship.derivative(x, PanelShipInput::actuators(a), 0.0);
    CHECK(dx[S::ShaftSpeed] == Approx(1.0 / b.params.shaft_time_constant));
    CHECK(dx[S::Rudder] == Approx(b.params.rudder_rate_max));
    // A positive rudder angle at the stern: sway force to starboard, yaw moment to port, small
    // heel to port (the rudder is below the origin).
    const Eigen::Vector3d yrn = ship.rudder_force(10.0 * kDegToRad, 4.0);
    CHECK(yrn[0] == Approx(b.params.rudder.lift_coefficient * 16.0 * 10.0 * kDegToRad));
    CHECK(yrn[1] == Approx(-b.params.rudder.z * yrn[0]));
    CHECK(yrn[2] == Approx(-L / 2 * yrn[0]));
    S::State xr = x;
    xr[S::Rudder] = 10.0 * kDegToRad;
    dx = ship.derivative(xr, PanelShipInput::actuators({x[S::ShaftSpeed], xr[S::Rudder]}), 0.0);
    CHECK(dx[S::R] < 0.0);
    // Generalised force: surge force and yaw moment directly, no propeller or rudder force.
    const S::State d0 = ship.derivative(x, PanelShipInput::generalised_force(0.0, 0.0), 0.0);
    const S::State d1 = ship.derivative(x, PanelShipInput::generalised_force(1e6, 1e9), 0.0);
    const Eigen::Matrix<double, 6, 1> dnu = d1.segment<6>(S::U) - d0.segment<6>(S::U);
    Eigen::Matrix<double, 6, 1> tau = Eigen::Matrix<double, 6, 1>::Zero();
    tau[0] = 1e6;
    tau[5] = 1e9;
    CHECK((ship.mass_matrix() * dnu - tau).norm() < 1e-6 * tau.norm());
    // The steady state in that mode: surge force = resistance.
    CHECK(std::abs(ship.derivative(x, PanelShipInput::generalised_force(ship.surge_resistance(4.0), 0.0), 0.0)[S::U]) <
          1e-9);
}
