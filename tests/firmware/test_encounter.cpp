// Encounter frequency (7.16) and its inverse (firmware/src/math/encounter.c).
#include <catch2/catch.hpp>

#include <cmath>

#include "detune/encounter.h"
#include "fw_test_util.hpp"

using fwtest::kPi;

TEST_CASE("encounter: head-seas number of Table 6.2 scenario 1") {
    const dtn_sea_t sea{0.4684, 9.81, kPi};  // waves towards south, ship heading north
    CHECK(dtn_wave_number(&sea) == Approx(0.4684 * 0.4684 / 9.81).epsilon(1e-15));
    // omega_e = 0.4684 + 0.4684^2 / 9.81 * 7.44 = 0.634796 rad/s. Table 6.2
    // prints 0.6346 (from rounded inputs): we check our own arithmetic to
    // rounding, the brief's 0.6348 to its last digit, and the thesis within 3e-4.
    const double we = dtn_encounter_frequency(&sea, 7.44, 0.0);
    CHECK(we == Approx(0.4684 + 0.4684 * 0.4684 / 9.81 * 7.44).epsilon(1e-14));
    CHECK(we == Approx(0.6348).margin(5e-5));
    CHECK(we == Approx(0.6346).margin(3e-4));
    // Following seas lower it by the same amount; beam seas leave omega_0.
    CHECK(dtn_encounter_frequency(&sea, 7.44, kPi) == Approx(0.4684 - (we - 0.4684)).epsilon(1e-14));
    CHECK(dtn_encounter_frequency(&sea, 7.44, kPi / 2.0) == Approx(0.4684).epsilon(1e-14));
}

TEST_CASE("encounter: inverse round trip and the authority check") {
    const dtn_sea_t sea{0.4353, 9.81, kPi};
    for (double psi : {0.0, 0.3, -0.9, 2.5}) {
        for (double u : {0.5, 5.14, 7.44, 11.0}) {
            const double we = dtn_encounter_frequency(&sea, u, psi);
            double back = -1.0;
            REQUIRE(dtn_speed_for_encounter_frequency(&sea, we, psi, 0.1, &back) == DTN_OK);
            // Relative rounding of a few operations: 1e-12 is ample.
            CHECK(back == Approx(u).epsilon(1e-12));
        }
    }
    double u = 42.0;
    // Beam seas: |cos| = 0 < 0.1, no authority, u untouched.
    CHECK(dtn_speed_for_encounter_frequency(&sea, 0.5, kPi / 2.0, 0.1, &u) == DTN_ERR_GEOMETRY);
    CHECK(u == 42.0);
    // |cos(pi - 1.5)| = 0.0707 < 0.1: still no authority.
    CHECK(dtn_speed_for_encounter_frequency(&sea, 0.5, 1.5, 0.1, &u) == DTN_ERR_GEOMETRY);
    CHECK(dtn_speed_for_encounter_frequency(&sea, NAN, 0.0, 0.1, &u) == DTN_ERR_INPUT);
    CHECK(dtn_speed_for_encounter_frequency(nullptr, 0.5, 0.0, 0.1, &u) == DTN_ERR_NULL);
    CHECK(u == 42.0);
}
