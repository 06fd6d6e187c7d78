// The return to the mission after detuning (bridge.return.*), in the SIL on the reduced plant.
#include "sil_test_util.hpp"

#include "detune/bridge.h"

#include <algorithm>
#include <cmath>
#include <string>

using namespace detune::sil;
using namespace siltest;

namespace {
// Runs the scenario 2400 s with the return on (quiet 1 deg for 300 s, margin 0.25: ratio <= 1.75)
// and checks: the heading comes home, the speed rises, and neither the roll nor the true
// frequency ratio goes back towards the band the law left.
void check_return(const std::string& scenario) {
    INFO(scenario);
    const std::string log_name = scenario + "-return";
    const RunSummary s = run_scenario(scenario, {"run.duration=2400", "bridge.return.enabled=on"}, log_name);
    const Log log = read_log(out_path(log_name));
    REQUIRE(log.undecodable == 0);
    // The first status with RETURNING set: when the return began. It answers the step whose
    // truth has its utime; "after" is the truth from the next step on.
    int64_t return_utime = -1;
    for (const auto& st : log.status)
        if (static_cast<uint32_t>(st.alarms) & DTN_ALARM_RETURNING) {
            return_utime = st.utime;
            break;
        }
    const double t_return = return_utime < 0 ? -1.0 : seconds(return_utime);
    double u_start = 0, psi_end = 0, u_end = 0, max_roll_after = 0, max_ratio_after = 0;
    for (const auto& t : log.truth) {
        psi_end = std::remainder(t.eta[5], 2 * M_PI) * 180.0 / M_PI;
        u_end = t.nu[0];
        if (return_utime < 0 || t.utime <= return_utime) continue;
        if (u_start == 0) u_start = u_end;
        max_roll_after = std::max(max_roll_after, std::fabs(t.eta[3]) * 180.0 / M_PI);
        max_ratio_after = std::max(max_ratio_after, t.omega_e / t.omega_phi);
    }
    REQUIRE(t_return > 0);
    CHECK(t_return > *s.activation_time_s + 300.0);  // not before 300 s of quiet roll
    // Home to the mission heading 0: the heading reference (bridge.heading.omega_n = 0.04 rad/s)
    // settles within minutes of the return's start, long before 2400 s; what is left is the
    // gyro's noise through the heading loop (sensors.gyro.noise_deg = 0.1 deg, 1 sigma): 0.5 deg
    // is five sigma of it (measured 0.004 deg).
    CHECK(std::fabs(psi_end) < 0.5);
    // Faster, as far as the margin allows: the return stops at the speed whose ratio set-point is
    // 1.75 (4.72-4.75 m/s in these scenarios), and the laws leave the ship 0.18 m/s (MPC, at ratio
    // 1.72) to 0.91 m/s (ES) below it. 0.15 m/s is the smallest of those gaps less 0.03 m/s of
    // margin (a sample of the true speed, which the waves and the speed loop move a little), so a
    // return that did not raise the speed fails it on every law.
    CHECK(u_end > u_start + 0.15);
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
