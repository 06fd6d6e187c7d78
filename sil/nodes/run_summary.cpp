#include "run_summary.hpp"

#include <algorithm>
#include <cmath>
#include "nodes/json_string.hpp"

#include <iomanip>
#include <sstream>

namespace detune::sil {
namespace {
constexpr double kRadToDeg = 180.0 / M_PI;
constexpr double kSettledRollDeg = 2.0;  // issue 5: "final roll amplitude < 2 deg within 600 s of activation"

std::string quoted(const std::string& s) {
    return json_string(s);
}
std::string number(double v) {
    if (!std::isfinite(v)) return "null";
    std::ostringstream o;
    o << std::setprecision(10) << v;
    return o.str();
}
std::string optional_number(const std::optional<double>& v) {
    return v ? number(*v) : "null";
}
std::string counts(const RejectionCounts& r) {
    std::ostringstream o;
    o << "{\"total\": " << r.total();
    for (int i = 0; i < kRejectionReasons; ++i)
        o << ", " << quoted(rejection_name(i)) << ": " << r.by_reason[static_cast<size_t>(i)];
    o << "}";
    return o.str();
}
}  // namespace

void RunSummaryAccumulator::on_truth(double t, double roll, double freq_ratio, double speed) {
    const double a = std::fabs(roll) * kRadToDeg;
    if (!have_first_) {
        initial_ratio_ = freq_ratio;
        have_first_ = true;
    }
    last_ratio_ = freq_ratio;
    last_speed_ = speed;
    max_roll_ = std::max(max_roll_, a);
    if (activation_ && t >= *activation_) {
        max_after_ = std::max(max_after_, a);
        above_2deg_at_end_ = a >= kSettledRollDeg;
        if (above_2deg_at_end_) last_above_2deg_ = t;
    }
    if (t >= duration_ - final_window_ - 1e-9) max_final_ = std::max(max_final_, a);
}

void RunSummaryAccumulator::on_activation(double t) {
    if (!activation_) activation_ = t;
}

void RunSummaryAccumulator::on_estimate(double t, double estimate, double truth) {
    if (t < window_[0] - 1e-9 || t > window_[1] + 1e-9) return;
    sq_error_sum_ += (estimate - truth) * (estimate - truth);
    ++estimates_;
}

void RunSummaryAccumulator::finish(RunSummary& out) const {
    out.estimator_mse =
        estimates_ ? std::optional<double>(sq_error_sum_ / static_cast<double>(estimates_)) : std::nullopt;
    out.estimator_mse_window_s[0] = window_[0];
    out.estimator_mse_window_s[1] = window_[1];
    out.max_abs_roll_deg = max_roll_;
    out.activation_time_s = activation_;
    out.max_abs_roll_deg_after_activation = activation_ ? std::optional<double>(max_after_) : std::nullopt;
    out.final_roll_amplitude_deg = max_final_;
    out.roll_below_2deg_after_s = std::nullopt;
    if (activation_ && !above_2deg_at_end_)
        out.roll_below_2deg_after_s = last_above_2deg_ ? *last_above_2deg_ - *activation_ : 0.0;
    out.initial_freq_ratio = initial_ratio_;
    out.final_freq_ratio = last_ratio_;
    out.final_speed_mps = last_speed_;
}

std::string RunSummary::to_json() const {
    std::ostringstream o;
    o << "{\n"
      << "  \"complete\": " << (complete ? "true" : "false") << ",\n"
      << "  \"incomplete_reason\": " << (complete ? std::string("null") : quoted(incomplete_reason)) << ",\n"
      << "  \"scenario\": " << quoted(scenario) << ",\n"
      << "  \"plant_model\": " << quoted(plant_model) << ",\n"
      << "  \"roll_law\": " << quoted(roll_law) << ",\n"
      << "  \"detuning\": " << quoted(detuning) << ",\n"
      << "  \"duration_s\": " << number(duration_s) << ",\n"
      << "  \"max_abs_roll_deg\": " << number(max_abs_roll_deg) << ",\n"
      << "  \"activation_time_s\": " << optional_number(activation_time_s) << ",\n"
      << "  \"max_abs_roll_deg_after_activation\": " << optional_number(max_abs_roll_deg_after_activation) << ",\n"
      << "  \"final_roll_amplitude_deg\": " << number(final_roll_amplitude_deg) << ",\n"
      << "  \"roll_below_2deg_after_s\": " << optional_number(roll_below_2deg_after_s) << ",\n"
      << "  \"initial_freq_ratio\": " << number(initial_freq_ratio) << ",\n"
      << "  \"final_freq_ratio\": " << number(final_freq_ratio) << ",\n"
      << "  \"final_speed_mps\": " << number(final_speed_mps) << ",\n"
      << "  \"estimator_mse\": " << optional_number(estimator_mse) << ",\n"
      << "  \"estimator_mse_window_s\": [" << number(estimator_mse_window_s[0]) << ", "
      << number(estimator_mse_window_s[1]) << "],\n"
      << "  \"steps\": " << steps << ",\n"
      << "  \"missed_commands\": " << missed_commands << ",\n"
      << "  \"rejected_messages\": {\"plant\": " << counts(plant_rejections) << ",\n"
      << "                        \"bridge\": " << counts(bridge_rejections) << "},\n"
      << "  \"foreign_messages\": " << foreign_messages() << ",\n"
      << "  \"lost_messages\": " << lost_messages << ",\n"
      << "  \"messages_logged\": " << messages_logged << ",\n"
      << "  \"wall_time_s\": " << number(wall_time_s) << ",\n"
      << "  \"realtime_lag_s\": " << number(realtime_lag_s) << ",\n"
      << "  \"log_file\": " << quoted(log_file) << ",\n"
      << "  \"faults\": [";
    for (size_t i = 0; i < faults.size(); ++i) {
        const auto& f = faults[i];
        o << (i ? "," : "") << "\n    {\"channel\": " << quoted(f.channel) << ", \"kind\": " << quoted(f.kind)
          << ", \"start_s\": " << number(f.start_s) << ", \"duration_s\": " << number(f.duration_s)
          << ", \"magnitude\": " << number(f.magnitude) << ", \"detected\": " << (f.detected ? "true" : "false")
          << ", \"detection_delay_s\": " << optional_number(f.detection_delay_s)
          << ", \"max_abs_roll_deg_after\": " << number(f.max_abs_roll_deg_after)
          << ", \"max_shaft_excursion\": " << number(f.max_shaft_excursion)
          << ", \"max_rudder_excursion_deg\": " << number(f.max_rudder_excursion_deg);
        if (f.channel == "bridge_process" || f.channel == "plant_process")
            o << ", \"safe_state_at_s\": " << optional_number(f.safe_state_at_s)
              << ", \"rejoined_after_s\": " << optional_number(f.rejoined_after_s)
              << ", \"first_shaft_offset\": " << optional_number(f.first_shaft_offset)
              << ", \"first_rudder_offset_deg\": " << optional_number(f.first_rudder_offset_deg)
              << ", \"max_shaft_step\": " << optional_number(f.max_shaft_step)
              << ", \"max_rudder_step_deg\": " << optional_number(f.max_rudder_step_deg);
        o << "}";
    }
    o << (faults.empty() ? "" : "\n  ") << "]\n"
      << "}\n";
    return o.str();
}

}  // namespace detune::sil
