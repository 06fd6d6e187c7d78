// What a run reports in summary.json, accumulated from the plant's truth and
// the bridge's status as the plant node sees them.
#pragma once

#include "nodes/rejections.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace detune::sil {

// What became of one injected fault.
struct FaultReport {
    std::string channel, kind;
    double start_s = 0, duration_s = 0, magnitude = 0;
    bool detected = false;
    std::optional<double> detection_delay_s;  // first bridge alarm on that channel after the start
    double max_abs_roll_deg_after = 0;        // worst roll from the start to the end of the run
    double max_shaft_excursion = 0;           // max |n_d - n_d(start)| afterwards, rev/s
    double max_rudder_excursion_deg = 0;      // max |delta_d - delta_d(start)| afterwards, deg
    // Process faults; detection_delay_s is then wall-clock time (the watchdogs run on it).
    std::optional<double> safe_state_at_s;   // plant time the actuators went to their safe state
    std::optional<double> rejoined_after_s;  // bridge restart -> its first command applied, wall s
    // The restarted bridge's first command against the actuators it found (true shaft
    // speed, rudder angle), and the largest change between its consecutive commands
    // (seq n and n + 1, both applied).
    std::optional<double> first_shaft_offset, first_rudder_offset_deg;
    std::optional<double> max_shaft_step, max_rudder_step_deg;
};

struct RunSummary {
    // false: the run ended before run.duration (interrupted, a node lost); the figures
    // are of what was simulated, and incomplete_reason says why and when.
    bool complete = true;
    std::string incomplete_reason;
    std::string scenario, plant_model, roll_law, detuning;
    double duration_s = 0;
    double max_abs_roll_deg = 0;
    std::optional<double> activation_time_s;
    std::optional<double> max_abs_roll_deg_after_activation;
    double final_roll_amplitude_deg = 0;  // max |roll| over the last 100 s
    // The settling criterion: from activation to the last instant |roll| >= 2 deg
    // (after it the roll stays below 2 deg to the end of the run); 0 if it never reached
    // 2 deg after activation; nullopt without activation or if the last step still had it.
    std::optional<double> roll_below_2deg_after_s;
    double initial_freq_ratio = 0, final_freq_ratio = 0;  // true omega_e / omega_phi
    double final_speed_mps = 0;
    // Mean squared error of the bridge's omega_e estimate against the true omega_e
    // over [window start, end] (rad^2/s^2); nullopt if no bridge cycle fell in it.
    std::optional<double> estimator_mse;
    double estimator_mse_window_s[2] = {0, 0};
    int64_t steps = 0;
    int64_t missed_commands = 0;
    // What each node refused, by reason (the bridge's from its latest authenticated status).
    RejectionCounts plant_rejections, bridge_rejections;
    int64_t lost_messages = 0;  // bridge status/commands never received (sequence gaps)
    int64_t messages_logged = 0;
    double wall_time_s = 0;
    // Real time: the longest the plant published behind its schedule, wall s (0 in lockstep).
    double realtime_lag_s = 0;
    std::string log_file;
    std::vector<FaultReport> faults;

    int64_t foreign_messages() const { return plant_rejections.foreign() + bridge_rejections.foreign(); }
    std::string to_json() const;
};

// Feeds the summary one plant step at a time.
class RunSummaryAccumulator {
  public:
    RunSummaryAccumulator(double duration, double final_window = 100.0)
        : duration_(duration), final_window_(final_window) {}
    void on_truth(double t, double roll, double freq_ratio, double speed);
    void on_activation(double t);  // first ACTIVE status
    void set_estimator_window(double start, double end) {
        window_[0] = start;
        window_[1] = end;
    }
    void on_estimate(double t, double estimate, double truth);
    void finish(RunSummary& out) const;

  private:
    double duration_, final_window_;
    bool have_first_ = false;
    double initial_ratio_ = 0, last_ratio_ = 0, last_speed_ = 0;
    double max_roll_ = 0, max_after_ = 0, max_final_ = 0;
    std::optional<double> last_above_2deg_;  // last t >= activation with |roll| >= 2 deg
    bool above_2deg_at_end_ = false;
    std::optional<double> activation_;
    double window_[2] = {0, 0};
    double sq_error_sum_ = 0;
    int64_t estimates_ = 0;
};

}  // namespace detune::sil
