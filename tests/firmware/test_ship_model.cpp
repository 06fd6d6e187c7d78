// The bridge's one ship model (firmware/src/control/ship_model.c): surge and ITTC
// resistance (7.1), propeller (7.51)-(7.53), Nomoto (7.6), Table 7.1 defaults.
#include <catch2/catch.hpp>

#include <cmath>

#include "detune/bridge.h"
#include "detune/ship_model.h"

TEST_CASE("ship model: the Table 7.1 defaults pass their own check") {
    dtn_ship_model_t s;
    dtn_ship_model_default(&s);
    CHECK(dtn_ship_model_check(&s) == DTN_OK);
    CHECK(dtn_ship_model_check(nullptr) == DTN_ERR_NULL);
    // m - a11 = 7.6654e7 + 7.746e6 (Table 7.1, a11 < 0 by the thesis' sign).
    CHECK(dtn_ship_model_surge_mass(&s) == Approx(8.44e7).epsilon(1e-15));
    // k_n / t_n = -0.1986 / -160.15 > 0: a positive rudder turns the Table 7.1 ship to starboard.
    CHECK(dtn_ship_model_rudder_effect(&s) == Approx(1.2401e-3).epsilon(1e-4));
}

TEST_CASE("ship model: the check refuses each field outside its range") {
    dtn_ship_model_t d;
    dtn_ship_model_default(&d);
    auto code = [&](auto mutate) {
        dtn_ship_model_t s = d;
        mutate(s);
        return dtn_ship_model_check(&s);
    };
    CHECK(code([](auto& s) { s.nomoto_k = NAN; }) == DTN_ERR_NOT_FINITE);
    CHECK(code([](auto& s) { s.mass = 0.0; }) == DTN_ERR_RANGE);
    CHECK(code([](auto& s) { s.added_mass = 1e8; }) == DTN_ERR_RANGE);  // m - a11 < 0
    CHECK(code([](auto& s) { s.x_u = 1.0; }) == DTN_ERR_RANGE);         // damping must not push
    CHECK(code([](auto& s) { s.form_factor = -1.0; }) == DTN_ERR_RANGE);
    CHECK(code([](auto& s) { s.reynolds_min = 10.0; }) == DTN_ERR_RANGE);  // log10 Rn - 2 < 0
    CHECK(code([](auto& s) { s.wake_fraction = 1.0; }) == DTN_ERR_RANGE);
    CHECK(code([](auto& s) { s.alpha2 = 0.5; }) == DTN_ERR_RANGE);
    CHECK(code([](auto& s) { s.shaft_time_constant = 0.0; }) == DTN_ERR_RANGE);
    CHECK(code([](auto& s) { s.nomoto_t = 0.0; }) == DTN_ERR_RANGE);
    CHECK(code([](auto& s) { s.nomoto_k = 0.0; }) == DTN_ERR_RANGE);
}

TEST_CASE("ship model: resistance secant and steady thrust") {
    dtn_ship_model_t s;
    dtn_ship_model_default(&s);
    // At 5.66 m/s (the Chapter 8 speed): Rn = 1.047e9, (log10 Rn - 2)^2 = 49.28,
    // x_|u|u = -0.5 * 1025 * 11800 * 1.1 * 0.075 / 49.28 = -1.0124e4 kg/m, secant 5.7303e4 kg/s.
    CHECK(dtn_ship_model_quadratic_damping(&s, 5.66) == Approx(-1.01242e4).epsilon(1e-5));
    CHECK(dtn_ship_model_surge_damping_secant(&s, 5.66) == Approx(5.73029e4).epsilon(1e-5));
    CHECK(dtn_ship_model_steady_thrust(&s, 5.66) ==
          dtn_ship_model_surge_damping_secant(&s, 5.66) * 5.66);  // R(u) = d(u) u, exactly
    CHECK(dtn_ship_model_steady_thrust(&s, -5.66) == -dtn_ship_model_steady_thrust(&s, 5.66));
    // The steady shaft speed's thrust (7.51) is the resistance, to rounding.
    const double n = dtn_ship_model_steady_shaft_speed(&s, 5.66);
    CHECK(dtn_ship_model_effective_thrust(&s, n, 5.66) ==
          Approx(dtn_ship_model_steady_thrust(&s, 5.66)).epsilon(1e-12));
}

TEST_CASE("ship model: the bridge gives every module its ship, and refuses a copy that differs") {
    dtn_bridge_params_t p;
    dtn_bridge_default_params(&p);
    p.ship.form_factor = 2.195;  // the DTC hull's (docs/chapter7.md)
    p.ship.nomoto_t = 6.6;
    p.ship.nomoto_k = -0.00288;
    dtn_bridge_derive_params(&p);
    CHECK(p.speed.ship.form_factor == 2.195);
    CHECK(p.l1_speed.ship.form_factor == 2.195);
    CHECK(p.mpc.ship.nomoto_t == 6.6);
    CHECK(p.heading.ship.nomoto_k == -0.00288);
    CHECK(p.ekf.ship.form_factor == 2.195);
    CHECK(dtn_heading_controller_place_poles(&p.heading, 0.03, 2.5) == DTN_OK);
    p.heading.omega_ref = 0.01;  // below the placed loop (ch7-mpc-6dof.toml)
    static dtn_bridge_state_t st;
    CHECK(dtn_bridge_init(&st, &p) == DTN_OK);
    p.mpc.ship.form_factor = 9.8;  // a module's own copy: refused
    CHECK(dtn_bridge_init(&st, &p) == DTN_ERR_RANGE);
    CHECK(st.refused == DTN_BRIDGE_PARAM_SHIP);
}
