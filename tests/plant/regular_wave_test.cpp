// RegularWave: dispersion (7.13), elevation (3.16), encounter frequency (7.16).
#include <catch2/catch.hpp>
#include <cmath>
#include <stdexcept>

#include "detune/plant/angle.hpp"
#include "detune/plant/regular_wave.hpp"

using namespace detune::plant;

TEST_CASE("regular wave: wave number and deep-water dispersion", "[wave]") {
    const RegularWave w = RegularWave::make(2.5, 281.0, kPi);
    // Table 6.1: k_w = 0.0224 rad/m and omega0 = 0.4684 rad/s for lambda = 281 m (4 digits).
    CHECK(w.wave_number() == Approx(2.0 * kPi / 281.0).epsilon(1e-15));
    CHECK(w.wave_number() == Approx(0.0224).margin(5e-5));
    CHECK(w.omega0() == Approx(0.4684).margin(5e-5));
    CHECK(w.omega0() * w.omega0() / 9.81 == Approx(w.wave_number()).epsilon(1e-14));
}

TEST_CASE("regular wave: encounter frequency in head, beam and following seas", "[wave]") {
    const RegularWave w = RegularWave::make(2.5, 281.0, kPi);  // travelling south
    const double k = w.wave_number();
    const double w0 = w.omega0();
    // Head seas (psi = 0, beta = pi): omega0 + k u; Table 6.2 gives 0.6346 at 7.44 m/s with its
    // rounded k_w = 0.0224, our exact k gives 0.63472 (rounding 0.6348 quoted in the brief).
    CHECK(w.encounter_frequency(7.44, 0.0) == Approx(w0 + k * 7.44).epsilon(1e-14));
    CHECK(w.encounter_frequency(7.44, 0.0) == Approx(0.6347).margin(1e-4));
    // Beam seas: the ship's velocity has no component along the wave vector.
    CHECK(w.encounter_frequency(7.44, kPi / 2.0) == Approx(w0).margin(1e-14));
    CHECK(w.encounter_frequency(7.44, -kPi / 2.0) == Approx(w0).margin(1e-14));
    // Following seas (psi = pi): omega0 - k u = 0.30199 rad/s.
    CHECK(w.encounter_frequency(7.44, kPi) == Approx(w0 - k * 7.44).epsilon(1e-14));
    CHECK(w.encounter_frequency(7.44, kPi) == Approx(0.3020).margin(1e-4));
    // At zero speed an observer sees the modal frequency.
    CHECK(w.encounter_frequency(0.0, 0.3) == Approx(w0).epsilon(1e-15));
}

TEST_CASE("regular wave: elevation phase advances at omega_e along the ship track", "[wave]") {
    const RegularWave w = RegularWave::make(1.0, 200.0, 2.0, 0.4);
    const double u = 6.0, psi = 0.7;
    // A point moving at u along psi: elevation = cos(omega_e t + phase) exactly, by (3.16)+(7.16).
    const double we = w.encounter_frequency(u, psi);
    for (double t : {0.0, 13.7, 250.0}) {
        const double n = u * std::cos(psi) * t, e = u * std::sin(psi) * t;
        CHECK(w.elevation(t, n, e) == Approx(std::cos(we * t + 0.4)).margin(1e-12));  // fp only
    }
    CHECK(w.elevation(0.0, 0.0, 0.0) == Approx(std::cos(0.4)).epsilon(1e-15));
}

TEST_CASE("regular wave: non-physical fields rejected by name", "[wave]") {
    CHECK_THROWS_WITH(RegularWave::make(-1.0, 281.0, 0.0), Catch::Contains("amplitude"));
    CHECK_THROWS_WITH(RegularWave::make(1.0, 0.0, 0.0), Catch::Contains("length"));
    CHECK_THROWS_WITH(RegularWave::make(1.0, 281.0, NAN), Catch::Contains("direction"));
    CHECK_THROWS_WITH(RegularWave::make(1.0, 281.0, 0.0, INFINITY), Catch::Contains("phase"));
    CHECK_THROWS_WITH(RegularWave::make(1.0, 281.0, 0.0, 0.0, 0.0), Catch::Contains("gravity"));
    CHECK_THROWS_AS(RegularWave::make(1.0, -5.0, 0.0), std::invalid_argument);
}
