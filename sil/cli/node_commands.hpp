// The sub-commands that run nodes: `detune sim` (plant and bridge), `detune
// plant` and `detune bridge` alone, and `detune keygen` for nodes started by hand.
#pragma once

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace detune::cli {

// Exit statuses of the node commands (README, "Command line").
inline constexpr int kExitOk = 0;
inline constexpr int kExitError = 1;
inline constexpr int kExitScenario = 2;
inline constexpr int kExitIncomplete = 3;      // a node was lost: the run ended before run.duration
inline constexpr int kExitForeignTraffic = 6;  // refused traffic on the bus (run.tolerate_foreign = false)
inline int exit_interrupted(int signal) {
    return 128 + signal;
}
// An incomplete run's status: interrupted by a signal (128 + its number), else kExitIncomplete.
int stop_requested_status();

struct RunOptions {
    std::string scenario_path;
    std::vector<std::string> overrides;
    std::string log_path, summary_path, out_dir;
    std::string key_file;         // plant, bridge by hand: the run key (detune keygen)
    int key_fd = -1;              // bridge as a child of `detune sim`: the key on an inherited pipe
    std::string lcm_url;          // bridge as a child: the run's transport (run.lcm_url = "auto" resolved)
    int nmea450_port_base = -1;   // bridge as a child: the run's 61162-450 ports (sensors.nmea450.ports resolved)
    std::string checkpoint_path;  // bridge: where it keeps its checkpoint (docs/faults.md, "Bridge restart")
};

void add_scenario_options(CLI::App* cmd, RunOptions& o);
void add_output_options(CLI::App* cmd, RunOptions& o);
void add_key_options(CLI::App* cmd, RunOptions& o, bool child_options);

int cmd_sim(RunOptions o);
int cmd_plant(RunOptions o);
int cmd_bridge(const RunOptions& o);
int cmd_keygen(const std::string& path);

}  // namespace detune::cli
