// The return to the mission after detuning (bridge.return.*), in the SIL on the reduced plant.
#include "nodes/runner.hpp"
#include "scenario/scenario.hpp"

#include <lcm/lcm-cpp.hpp>
#include <detune/status_t.hpp>
#include <detune/truth_t.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>

using namespace detune::sil;

namespace {
constexpr uint32_t kReturning = 1u << 18;  // DTN_ALARM_RETURNING

// Runs the scenario 2400 s with the return on (quiet 1 deg for 300 s, margin 0.25: ratio <= 1.75)
// and checks: the heading comes home, the speed rises, and neither the roll nor the true
// frequency ratio goes back towards the band the law left.
void check_return(const std::string& scenario) {
    INFO(scenario);
    const std::string log_path = std::string(DETUNE_TEST_OUT) + "/" + scenario + "-return.lcmlog";
    const RunSummary s = run_in_process(
        Scenario::load(std::string(DETUNE_SCENARIO_DIR) + "/" + scenario + ".toml",
                       {"run.transport=memq", "run.duration=2400", "bridge.return.enabled=on"}),
        log_path);
    lcm::LogFile log(log_path, "r");
    double t_return = -1, u_start = 0, psi_end = 0, u_end = 0, max_roll_after = 0, max_ratio_after = 0;
    while (const lcm::LogEvent* e = log.readNextEvent()) {
        if (e->channel == "BRIDGE_STATUS" && t_return < 0) {
            detune::status_t st{};
            REQUIRE(st.decode(e->data, 0, e->datalen) == e->datalen);
            if (st.alarms & kReturning) t_return = static_cast<double>(st.utime) * 1e-6;
        } else if (e->channel == "PLANT_TRUTH") {
            detune::truth_t t{};
            REQUIRE(t.decode(e->data, 0, e->datalen) == e->datalen);
            psi_end = std::remainder(t.eta[5], 2 * M_PI) * 180.0 / M_PI;
            u_end = t.nu[0];
            if (t_return < 0) continue;
            if (u_start == 0) u_start = u_end;
            max_roll_after = std::max(max_roll_after, std::fabs(t.eta[3]) * 180.0 / M_PI);
            max_ratio_after = std::max(max_ratio_after, t.omega_e / t.omega_phi);
        }
    }
    REQUIRE(t_return > 0);
    CHECK(t_return > *s.activation_time_s + 300.0);  // not before 300 s of quiet roll
    CHECK(std::fabs(psi_end) < 0.5);                 // home to the mission heading 0 (measured 0.0)
    CHECK(u_end > u_start + 0.15);                   // faster, as far as the margin allows (measured +0.2-0.9 m/s)
    // Ratio <= 1.75 on the set-points; the true one lags them by the speed loop: +0.01.
    CHECK(max_ratio_after <= 1.76);
    // No re-excitation: the roll after the return began stays below the 1-deg quiet level
    // (measured 0.02-0.09 deg; the abort level is 2 deg).
    CHECK(max_roll_after < 1.0);
    CHECK(s.final_roll_amplitude_deg < 0.05);
}
}  // namespace

TEST_CASE("mission return: after ramp, ES and MPC detuning the ship goes home without re-entering the band") {
    check_return("ch6-s3");
    check_return("ch7-es");
    check_return("ch7-mpc");
}
