// `detune replay`: re-run the bridge on a recorded log. The bridge node reads
// nothing but LCM messages, and the plant logs every message the bridge reads
// (its RUN_CONFIG included), so feeding the recorded inputs, in the recorded
// order, to a fresh BridgeNode over an in-process memq LCM reproduces every
// cycle. With --compare each replayed BRIDGE_STATUS and BRIDGE_CMD must equal
// the recorded one byte for byte (ArduPilot's check_replay rule) -- but for a
// PIL log (bridge.target = "qemu"), which replays on the host twin
// ("host_link") and compares in tolerance mode (docs/pil.md, "Replay").
//
// The log is verified first (log/log_verifier.hpp): a truncated or altered
// log is refused, nothing replayed -- a replay of it would compare against
// records nobody can vouch for, and --out would launder it into a log whose
// integrity records verify. With allow_truncated the part proven sound (up
// to its last verified integrity record) is replayed, and the result says so.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace detune::sil {

struct ReplayOptions {
    std::string log_path;
    std::optional<std::string> config_path;  // what-if: run this scenario instead of the recorded one
    std::vector<std::string> overrides;      // --set on top of the recorded (or given) scenario
    bool compare = false;
    bool allow_truncated = false;  // a damaged log: replay its sound part instead of refusing it
    std::string out_path;          // write recorded inputs + replayed outputs here (empty: none)
};

struct ReplayResult {
    int64_t input_events = 0;      // messages fed to the bridge
    int64_t replayed_outputs = 0;  // BRIDGE_STATUS + BRIDGE_CMD produced
    int64_t recorded_outputs = 0;
    int64_t compared = 0;            // pairs compared
    int64_t unmatched_replayed = 0;  // replayed outputs after the recording ended
    bool identical = true;
    std::string first_divergence;  // empty if identical
    std::string note;              // e.g. schema keys added since the recording
    // The log's integrity: empty if it proved it, else what is wrong and where
    // ("<log>: truncated at event #n, byte offset x, t = y s: ...").
    std::string log_problem;
    bool refused = false;       // damaged and not allow_truncated: nothing was replayed
    std::string replayed_part;  // allow_truncated on a damaged log: which part was replayed
    // A serial target's log (PIL_SERIAL): the lines the replayed target was sent against the
    // recorded ones, byte for byte.
    int64_t serial_exchanges_compared = 0;
    std::string serial_difference;  // the first, empty if none
    // A PIL log (bridge.target = "qemu", replayed on "host_link"): outputs compared in
    // tolerance mode (nodes/tolerance_compare.hpp), and the largest difference per field.
    bool tolerance_mode = false;
    std::map<std::string, double> largest_differences;
};

// Throws std::invalid_argument (--out is the log or the --config file),
// std::runtime_error (unreadable log, no bridge RUN_CONFIG) or ScenarioError.
ReplayResult replay(const ReplayOptions& options);

}  // namespace detune::sil
