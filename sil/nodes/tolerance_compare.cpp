#include "nodes/tolerance_compare.hpp"

#include "nodes/channels.hpp"
#include "nodes/rejections.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace detune::sil {

// Why each is what it is: docs/pil.md, "Replay tolerances". Measured (a PIL run of ch6-s3,
// ch7-es and ch7-mpc, 300 s each, replayed on host_link): every field equal but the
// Aranovskii estimate (2.2e-16 rad/s: an ulp of newlib's libm against glibc's) and the
// NMPC's (ch7-mpc: its SQP carries that ulp into the speed, heading and omega_e it asks).
// A tolerance is about ten times the largest measured difference, and far below the
// resolution of what the field acts on (the sensors' sentences).
constexpr double kUlps = 1e-12;  // fields measured equal, or a few ulps apart: room for libm, nothing more

const std::vector<RealTolerance>& real_tolerances() {
    static const std::vector<RealTolerance> t{
        {channel::kStatus, "roll_amplitude", kUlps},          // rad
        {channel::kStatus, "omega_e_estimate", kUlps},        // rad/s
        {channel::kStatus, "omega_e_desired", 5e-6},          // rad/s; measured 3.9e-7 (ch7-mpc)
        {channel::kStatus, "omega_0", kUlps},                 // rad/s
        {channel::kStatus, "freq_ratio_estimate", kUlps},     // -
        {channel::kStatus, "speed_setpoint", 5e-4},           // m/s; measured 5.0e-5 (ch7-mpc)
        {channel::kStatus, "heading_setpoint", 1e-5},         // rad; measured 7.1e-7 (ch7-mpc)
        {channel::kStatus, "thrust_demand", 1e4},             // N; measured 1434 (ch7-mpc, of 814 kN)
        {channel::kStatus, "activation_time", kUlps},         // s
        {channel::kStatus, "detuning_cost", 1e-6},            // -; measured 5.1e-8 (ch7-mpc)
        {channel::kStatus, "omega_e_ekf", kUlps},             // rad/s
        {channel::kStatus, "omega_e_ekf_bound", kUlps},       // rad/s
        {channel::kStatus, "omega_0_ekf", kUlps},             // rad/s
        {channel::kStatus, "omega_0_ekf_bound", kUlps},       // rad/s
        {channel::kStatus, "omega_e_aranovskii", kUlps},      // rad/s; measured 2.2e-16
        {channel::kCommand, "shaft_speed_setpoint", 1e-4},    // rev/s; measured 0; the speed's 5e-4 m/s through the law
        {channel::kCommand, "rudder_angle_setpoint", kUlps},  // rad; measured 1.4e-17
        {channel::kCommand, "surge_force", kUlps},            // N (actuator commands only on a serial target)
        {channel::kCommand, "yaw_moment", kUlps}};            // N m
    return t;
}

void ToleranceComparison::fail(const std::string& what, int64_t utime) {
    if (!first_failure_.empty()) return;
    std::ostringstream s;
    s << "first difference beyond tolerance at t = " << std::fixed << std::setprecision(3)
      << static_cast<double>(utime) * 1e-6 << " s: " << what;
    first_failure_ = s.str();
}

void ToleranceComparison::real(const std::string& channel, const char* field, double a, double b, int64_t utime) {
    const std::string key = channel + "." + field;
    if (tolerance_.empty())
        for (const auto& t : real_tolerances()) tolerance_[std::string(t.channel) + "." + t.field] = t.absolute;
    const bool both_nan = std::isnan(a) && std::isnan(b);
    const double d = both_nan ? 0.0 : std::fabs(a - b);
    double& worst = largest_[key];
    worst = std::isnan(d) ? d : std::max(worst, d);
    const auto it = tolerance_.find(key);
    const double tol = it == tolerance_.end() ? 0.0 : it->second;
    if (!(d <= tol)) {
        std::ostringstream s;
        s << key << ": recorded " << std::setprecision(17) << a << ", replayed " << b << " (difference " << d
          << ", tolerance " << tol << ")";
        fail(s.str(), utime);
    }
}

void ToleranceComparison::discrete(const std::string& channel, const char* field, int64_t a, int64_t b, int64_t utime) {
    const std::string key = channel + "." + field;
    double& worst = largest_[key];
    worst = std::max(worst, std::fabs(static_cast<double>(a) - static_cast<double>(b)));
    if (a != b) fail(key + ": recorded " + std::to_string(a) + ", replayed " + std::to_string(b) + " (exact)", utime);
}

void ToleranceComparison::compare_status(const detune::status_t& a, const detune::status_t& b) {
    const std::string c = channel::kStatus;
    const int64_t t = a.utime;
#define DETUNE_EXACT(f) discrete(c, #f, static_cast<int64_t>(a.f), static_cast<int64_t>(b.f), t)
#define DETUNE_REAL(f) real(c, #f, a.f, b.f, t)
    DETUNE_EXACT(utime);
    DETUNE_EXACT(seq);
    DETUNE_EXACT(step);
    DETUNE_EXACT(source_id);
    DETUNE_EXACT(mode);
    DETUNE_EXACT(alarms);
    DETUNE_EXACT(firmware_status);
    DETUNE_EXACT(estimate_source);
    DETUNE_EXACT(aranovskii_parametric);
    DETUNE_REAL(roll_amplitude);
    DETUNE_REAL(omega_e_estimate);
    DETUNE_REAL(omega_e_desired);
    DETUNE_REAL(omega_0);
    DETUNE_REAL(freq_ratio_estimate);
    DETUNE_REAL(speed_setpoint);
    DETUNE_REAL(heading_setpoint);
    DETUNE_REAL(thrust_demand);
    DETUNE_REAL(activation_time);
    DETUNE_REAL(detuning_cost);
    DETUNE_REAL(omega_e_ekf);
    DETUNE_REAL(omega_e_ekf_bound);
    DETUNE_REAL(omega_0_ekf);
    DETUNE_REAL(omega_0_ekf_bound);
    DETUNE_REAL(omega_e_aranovskii);
    // Per-channel arrays: one entry of the report each, their largest difference over the channels.
    for (int i = 0; i < kSensorChannels; ++i) {
        discrete(c, "input_faults", a.input_faults[i], b.input_faults[i], t);
        discrete(c, "input_fault_count", a.input_fault_count[i], b.input_fault_count[i], t);
    }
    for (int i = 0; i < kBridgeInputChannels; ++i) discrete(c, "consumed_seq", a.consumed_seq[i], b.consumed_seq[i], t);
    // What the bus refused as foreign is in no log (replay.cpp, without_foreign_counts).
    for (int i = kForeignReasons; i < kRejectionReasons; ++i)
        discrete(c, "rejected_by_reason", a.rejected_by_reason[i], b.rejected_by_reason[i], t);
#undef DETUNE_EXACT
#undef DETUNE_REAL
}

void ToleranceComparison::compare_command(const detune::command_t& a, const detune::command_t& b) {
    const std::string c = channel::kCommand;
    const int64_t t = a.utime;
    discrete(c, "utime", a.utime, b.utime, t);
    discrete(c, "seq", a.seq, b.seq, t);
    discrete(c, "step", a.step, b.step, t);
    discrete(c, "source_id", a.source_id, b.source_id, t);
    discrete(c, "mode", a.mode, b.mode, t);
    discrete(c, "command_mode", a.command_mode, b.command_mode, t);
    real(c, "shaft_speed_setpoint", a.shaft_speed_setpoint, b.shaft_speed_setpoint, t);
    real(c, "rudder_angle_setpoint", a.rudder_angle_setpoint, b.rudder_angle_setpoint, t);
    real(c, "surge_force", a.surge_force, b.surge_force, t);
    real(c, "yaw_moment", a.yaw_moment, b.yaw_moment, t);
}

bool ToleranceComparison::compare(const std::string& channel, const std::vector<uint8_t>& recorded,
                                  const std::vector<uint8_t>& replayed) {
    const int na = static_cast<int>(recorded.size()), nb = static_cast<int>(replayed.size());
    const std::string before = first_failure_;
    if (channel == channel::kStatus) {
        detune::status_t a{}, b{};
        if (a.decode(recorded.data(), 0, na) != na || b.decode(replayed.data(), 0, nb) != nb)
            fail(channel + ": a message does not decode", 0);
        else
            compare_status(a, b);
    } else {
        detune::command_t a{}, b{};
        if (a.decode(recorded.data(), 0, na) != na || b.decode(replayed.data(), 0, nb) != nb)
            fail(channel + ": a message does not decode", 0);
        else
            compare_command(a, b);
    }
    return first_failure_ == before;
}

}  // namespace detune::sil
