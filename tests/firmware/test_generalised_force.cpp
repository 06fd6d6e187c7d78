// The generalised-force command (3.15) with the Section 3.2.1 gains.
#include <catch2/catch.hpp>

#include <cmath>

#include "detune/generalised_force.h"

TEST_CASE("generalised force (3.15): PI surge and P yaw with the Section 3.2.1 gains") {
    dtn_generalised_force_params_t p;
    dtn_generalised_force_default_params(&p);
    dtn_generalised_force_state_t s;
    REQUIRE(dtn_generalised_force_init(&s, &p) == DTN_OK);
    dtn_generalised_force_preload(&s, &p, 5.0e5);
    dtn_generalised_force_output_t out{};
    // At u = u_d the preloaded integral alone: exactly the preload.
    REQUIRE(dtn_generalised_force_step(&s, &p, 7.9, 7.9, 0.0, 0.0, 0.0, 0.0, &out) == DTN_OK);
    CHECK(out.surge_force == Approx(5.0e5).epsilon(1e-12));
    CHECK(out.yaw_moment == 0.0);
    // 0.1 m/s too fast: -k_p e on top of the integral, which then grows by e dt.
    REQUIRE(dtn_generalised_force_step(&s, &p, 8.0, 7.9, 0.0, 0.0, 0.0, 0.0, &out) == DTN_OK);
    CHECK(out.surge_force == Approx(5.0e5 - 7.7358e7 * 0.1).epsilon(1e-9));
    REQUIRE(dtn_generalised_force_step(&s, &p, 8.0, 7.9, 0.0, 0.0, 0.0, 0.0, &out) == DTN_OK);
    CHECK(out.surge_force == Approx(5.0e5 - 7.7358e7 * 0.1 - 7.7358e6 * 0.1 * 0.1).epsilon(1e-9));
    // Heading 1 deg to starboard of the set-point: -kappa_p e, wrapped the short way.
    const double e = M_PI / 180.0;
    REQUIRE(dtn_generalised_force_step(&s, &p, 7.9, 7.9, M_PI - e / 2, -M_PI + e / 2, 0.0, 0.0, &out) == DTN_OK);
    CHECK(out.yaw_moment == Approx(8.18e11 * e).epsilon(1e-9));  // psi - psi_d = -1 deg across +-180
    // Limits hold and stop the integral (no wind-up): a huge error saturates, then the force
    // comes back as soon as the error does.
    REQUIRE(dtn_generalised_force_step(&s, &p, 20.0, 7.9, 0.0, 0.0, 0.0, 0.0, &out) == DTN_OK);
    const double integral = s.int_u;  // once the output is at its limit
    for (int k = 0; k < 99; ++k) {
        REQUIRE(dtn_generalised_force_step(&s, &p, 20.0, 7.9, 0.0, 0.0, 0.0, 0.0, &out) == DTN_OK);
        REQUIRE(std::fabs(out.surge_force) == p.surge_force_max);
    }
    CHECK(s.int_u == integral);  // 99 more steps of a 12 m/s error integrated nothing
    REQUIRE(dtn_generalised_force_step(&s, &p, 7.9, 7.9, 0.0, 0.0, 0.0, 0.0, &out) == DTN_OK);
    CHECK(std::fabs(out.surge_force) < p.surge_force_max);
    // Non-finite input is refused.
    CHECK(dtn_generalised_force_step(&s, &p, NAN, 7.9, 0.0, 0.0, 0.0, 0.0, &out) == DTN_ERR_INPUT);
    p.k_p = -1.0;
    CHECK(dtn_generalised_force_init(&s, &p) == DTN_ERR_RANGE);
}
