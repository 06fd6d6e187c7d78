// The Chapter 8 and 9 observer scenarios through the whole SIL (plant, noisy
// sensors, LCM, bridge): the figures summary.json reports, and the orderings
// the thesis argues. The observers' own verification (expm, Joseph form,
// equilibrium, convergence times) is in tests/observers/.
#include "sil_test_util.hpp"

#include <cmath>
#include <string>

using namespace detune::sil;

namespace {
RunSummary run(const std::string& name, std::vector<std::string> overrides, const std::string& tag) {
    return siltest::run_scenario(name, std::move(overrides), tag);
}
}  // namespace

TEST_CASE("ch8-ekf: the EKF's omega_e is within 2 % over 500-1000 s while the ship rolls parametrically") {
    const RunSummary r = run("ch8-ekf", {}, "ch8-ekf");
    REQUIRE(r.estimator_mse.has_value());
    CHECK(r.estimator_mse_window_s[0] == 500.0);
    CHECK(r.max_abs_roll_deg > 15.0);  // the resonance lasts: uncontrolled, omega_e/omega_phi = 1.98
    // 2 % of omega_e = 0.595 rad/s at 5.66 m/s, as an rms bound: MSE < (0.0119)^2 = 1.4e-4.
    const double omega_e = 0.4684 + 0.4684 * 0.4684 / 9.81 * 5.66;
    CHECK(std::sqrt(*r.estimator_mse) < 0.02 * omega_e);
}

TEST_CASE("ch9-constant-speed: a larger fixed gain converges sooner but has the larger steady error") {
    double mse[3];
    const char* gains[3] = {"0.5", "1", "5"};
    for (int i = 0; i < 3; ++i) {
        const RunSummary r = run("ch9-constant-speed", {std::string("observer.aranovskii.ko=") + gains[i]},
                                 std::string("ch9-ko") + gains[i]);
        REQUIRE(r.estimator_mse.has_value());
        CHECK(r.estimator_mse_window_s[0] == 400.0);
        CHECK(r.estimator_mse_window_s[1] == 1000.0);
        mse[i] = *r.estimator_mse;
    }
    // Table 9.2's argument: the steady error (MSE over 400-1000 s) grows with ko.
    CHECK(mse[0] < mse[1]);
    CHECK(mse[1] < mse[2]);
    // All converged: rms error below 5 % of omega_e = 0.666 rad/s even for ko = 5.
    CHECK(std::sqrt(mse[2]) < 0.05 * 0.666);
}

TEST_CASE("ch9-switching: after the resonance dies the switching gain re-converges, a fixed gain does not") {
    const RunSummary switching = run("ch9-switching", {}, "ch9-switching");
    const RunSummary fixed = run("ch9-switching", {"observer.aranovskii.ko=0.5"}, "ch9-switching-fixed");
    REQUIRE(switching.estimator_mse.has_value());
    REQUIRE(fixed.estimator_mse.has_value());
    // Over 1250-1400 s at 5 m/s: an order of magnitude apart (measured 6.3e-3 vs 5.7e-2).
    CHECK(*switching.estimator_mse < 0.2 * *fixed.estimator_mse);
}
