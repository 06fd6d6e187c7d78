#include "cli/node_commands.hpp"

#include "auth/run_key.hpp"
#include "cli/output_paths.hpp"
#include "log/output_file.hpp"
#include "nodes/bridge_node.hpp"
#include "nodes/bus.hpp"
#include "nodes/runner.hpp"
#include "nodes/stop_request.hpp"
#include "nodes/transport.hpp"
#include "nmea450/port_base.hpp"
#include "scenario/scenario.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <thread>

extern char** environ;

namespace detune::cli {
namespace {

using sil::RunKey;
using sil::RunSummary;
using sil::Scenario;

// The child's end of the key pipe: the same number in every child, whatever the parent's is.
constexpr int kChildKeyFd = 3;

void resolve_outputs(RunOptions& o, const Scenario& s) {
    if (o.out_dir.empty()) o.out_dir = "out/" + s.name();
    if (o.log_path.empty()) o.log_path = o.out_dir + "/run.lcmlog";
    if (o.summary_path.empty()) o.summary_path = o.out_dir + "/summary.json";
}

std::string counts_line(const sil::RejectionCounts& r) {
    std::string s = std::to_string(r.total());
    std::string parts;
    for (int i = 0; i < sil::kRejectionReasons; ++i)
        if (const auto n = r.by_reason[static_cast<size_t>(i)])
            parts += (parts.empty() ? "" : ", ") + std::string(sil::rejection_name(i)) + " " + std::to_string(n);
    return parts.empty() ? s : s + " (" + parts + ")";
}

void print_summary(const RunSummary& s, const std::string& summary_path) {
    std::cout << "detune: " << s.scenario << " (" << s.plant_model << "/" << s.roll_law << ", detuning " << s.detuning
              << "): " << s.steps << " steps in " << s.wall_time_s << " s wall"
              << (s.complete ? "" : " -- INCOMPLETE: " + s.incomplete_reason) << "\n"
              << "  max |roll| " << s.max_abs_roll_deg << " deg, final amplitude " << s.final_roll_amplitude_deg
              << " deg, activation "
              << (s.activation_time_s ? std::to_string(*s.activation_time_s) + " s" : std::string("never"))
              << ", freq ratio " << s.initial_freq_ratio << " -> " << s.final_freq_ratio << "\n"
              << "  missed commands " << s.missed_commands << ", lost messages " << s.lost_messages
              << (s.realtime_lag_s > 0 ? ", real time up to " + std::to_string(s.realtime_lag_s * 1e3) + " ms late"
                                       : "")
              << ", rejected messages: plant " << counts_line(s.plant_rejections) << ", bridge "
              << counts_line(s.bridge_rejections) << "\n"
              << "  " << s.messages_logged << " messages in " << s.log_file << ", summary " << summary_path << "\n";
    if (s.foreign_messages() > 0)
        std::cout
            << "  WARNING: " << s.foreign_messages()
            << " messages on the bus were not this run's (unauthenticated, bad MAC or replayed) and were refused\n";
}

void write_summary(const RunSummary& summary, const std::string& path) {
    sil::write_file_atomically(path, summary.to_json());
}

// What the run's outcome means for the exit status (README, "Command line").
int exit_status_of(const RunSummary& s, const Scenario& scenario) {
    if (!s.complete) return stop_requested_status();
    if (s.foreign_messages() > 0 && !scenario.boolean("run.tolerate_foreign")) {
        std::cerr << "detune: the bus carried " << s.foreign_messages()
                  << " messages that were not this run's; the run is complete, but exits with status "
                  << kExitForeignTraffic << " (--set run.tolerate_foreign=true to accept that)\n";
        return kExitForeignTraffic;
    }
    return kExitOk;
}

std::vector<std::string> bridge_arguments(const RunOptions& o, const std::string& url) {
    std::vector<std::string> args{"detune",
                                  "bridge",
                                  o.scenario_path,
                                  "--key-fd",
                                  std::to_string(kChildKeyFd),
                                  "--lcm-url",
                                  url,
                                  "--summary",
                                  o.summary_path,
                                  "--checkpoint",
                                  sil::bridge_checkpoint_path(o.log_path)};
    for (const auto& s : o.overrides) {
        args.push_back("--set");
        args.push_back(s);
    }
    if (o.nmea450_port_base >= 0) {
        args.push_back("--nmea450-port-base");
        args.push_back(std::to_string(o.nmea450_port_base));
    }
    return args;
}

// The bridge child gets the key on its descriptor kChildKeyFd, a pipe nothing else holds.
pid_t spawn_bridge(const RunOptions& o, const std::string& url, const RunKey& key) {
    const std::string self = std::filesystem::read_symlink("/proc/self/exe").string();
    auto args = bridge_arguments(o, url);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    const int key_fd = sil::key_pipe_for_child(key);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, key_fd, kChildKeyFd);
    pid_t pid = 0;
    const int rc = posix_spawn(&pid, self.c_str(), &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    ::close(key_fd);
    if (rc != 0) throw std::runtime_error("cannot start the bridge process " + self);
    return pid;
}

// The bridge as a child process: `detune sim` starts it, and kills and restarts
// it for a [[faults]] bridge_process entry.
class ChildBridge : public sil::BridgeProcess {
  public:
    ChildBridge(const RunOptions& o, std::string url, const RunKey& key)
        : options_(o), url_(std::move(url)), key_(key), pid_(spawn_bridge(options_, url_, key_)) {}
    ~ChildBridge() override { stop(); }
    // pid_ <= 0 (no child): nothing to kill; ::kill(-1, ...) would signal every process of the user.
    void kill() override {
        if (pid_ <= 0) return;
        ::kill(pid_, SIGKILL);  // no goodbye: the bridge computer just dies
        waitpid(pid_, nullptr, 0);
        pid_ = -1;
    }
    // One child at a time: a bridge still running is killed (and reaped) first.
    void restart() override {
        if (pid_ > 0) kill();
        pid_ = spawn_bridge(options_, url_, key_);
    }
    // Ask the bridge to stop (SIGTERM), and wait for it.
    void stop() {
        if (pid_ <= 0) return;
        ::kill(pid_, SIGTERM);
        waitpid(pid_, nullptr, 0);
        pid_ = -1;
    }
    // Wait for the bridge to end by itself; SIGTERM if it has not within `timeout` s.
    // Its exit status, or -1 if it had to be stopped or died by a signal.
    int reap(double timeout) {
        if (pid_ <= 0) return 0;  // killed for good by a fault (duration 0): nothing to report
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
        int status = 0;
        while (waitpid(pid_, &status, WNOHANG) == 0) {
            if (std::chrono::steady_clock::now() > deadline) {
                stop();
                return -1;
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(10));
        }
        pid_ = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    }

  private:
    RunOptions options_;
    std::string url_;
    RunKey key_;
    pid_t pid_;
};

RunKey key_of(const RunOptions& o, const char* command) {
    if (o.key_fd >= 0) return sil::read_key_fd(o.key_fd);
    if (!o.key_file.empty()) return sil::read_key_file(o.key_file);
    throw std::invalid_argument(std::string("detune ") + command +
                                " needs the run key shared with its partner: --key-file FILE "
                                "(make one with `detune keygen FILE`; `detune sim` does all this itself)");
}

// A bridge whose plant went silent for good (its process killed): what the bridge
// saw, marked incomplete, so that the run leaves a summary all the same.
RunSummary orphan_summary(const Scenario& scenario, const sil::BridgeNode& bridge, const RunOptions& o) {
    RunSummary s;
    s.complete = false;
    s.incomplete_reason = "the plant went silent at t = " + std::to_string(bridge.latest_time()) +
                          " s and the bridge gave up after run.command_timeout (plant process killed?); "
                          "this summary is the bridge's: the plant's figures are missing";
    s.scenario = scenario.name();
    s.plant_model = scenario.string("plant.model");
    s.roll_law = scenario.string("plant.roll_law");
    s.detuning = scenario.string("bridge.detuning");
    s.duration_s = scenario.real("run.duration");
    s.steps = bridge.last_step();
    if (bridge.activation_time()) s.activation_time_s = bridge.activation_time();
    s.bridge_rejections = bridge.rejections();
    s.log_file = sil::OutputFile::partial_path(o.log_path.empty() ? "run.lcmlog" : o.log_path);
    return s;
}

}  // namespace

int stop_requested_status() {
    const int sig = sil::stop_requested();
    return sig ? exit_interrupted(sig) : kExitIncomplete;
}

void add_scenario_options(CLI::App* cmd, RunOptions& o) {
    cmd->add_option("SCENARIO", o.scenario_path, "scenario file (TOML)")->required();
    cmd->add_option("--set", o.overrides, "override a scenario key: section.key=value (repeatable)");
}

void add_output_options(CLI::App* cmd, RunOptions& o) {
    cmd->add_option("--log", o.log_path, "LCM event log to write (default OUT/run.lcmlog)");
    cmd->add_option("--summary", o.summary_path, "summary JSON to write (default OUT/summary.json)");
    cmd->add_option("--out", o.out_dir, "output folder (default out/<scenario name>)");
}

void add_key_options(CLI::App* cmd, RunOptions& o, bool child_options) {
    cmd->add_option("--key-file", o.key_file, "run key shared with the other node (0600, from `detune keygen`)");
    if (!child_options) return;
    cmd->add_option("--checkpoint", o.checkpoint_path,
                    "keep the bridge's checkpoint in FILE and resume from it when restarted (docs/faults.md)");
    // Set by `detune sim` for its child; not for people.
    cmd->add_option("--key-fd", o.key_fd, "read the run key from this inherited descriptor")->group("");
    cmd->add_option("--lcm-url", o.lcm_url, "the run's LCM URL (instead of run.lcm_url)")->group("");
    cmd->add_option("--nmea450-port-base", o.nmea450_port_base, "the run's 61162-450 port base")
        ->check(CLI::Range(0, 65535 - int{sil::nmea450::kGroupTable[sil::nmea450::kGroups - 1].last_octet}))
        ->group("");
    cmd->add_option("--summary", o.summary_path, "where to leave a summary if the plant dies")->group("");
}

int cmd_sim(RunOptions o) {
    const Scenario scenario = Scenario::load(o.scenario_path, o.overrides);
    resolve_outputs(o, scenario);
    // The bridge child keeps its checkpoint beside the log (removed at start, rewritten during the run).
    refuse_colliding_paths({{"log", o.log_path},
                            {"summary", o.summary_path},
                            {"bridge checkpoint", sil::bridge_checkpoint_path(o.log_path)}},
                           scenario_inputs(scenario, o.scenario_path));
    sil::install_stop_handlers();
    RunSummary summary;
    if (scenario.string("run.transport") == "memq") {
        summary = sil::run_in_process(scenario, o.log_path);
    } else {
        const std::string url = sil::run_lcm_url(scenario.string("run.lcm_url"), true);
        auto lcm = sil::open_lcm(url);
        const RunKey key = sil::generate_run_key();
        sil::remove_earlier_checkpoint(sil::bridge_checkpoint_path(o.log_path));
        o.nmea450_port_base = sil::nmea450::run_port_base(scenario.string("sensors.nmea450.ports"), true);
        ChildBridge bridge(o, url, key);
        summary =
            sil::run_plant_node(scenario, *lcm, o.log_path, key, &bridge, static_cast<uint16_t>(o.nmea450_port_base));
        if (!summary.complete) {
            bridge.stop();
        } else if (const int rc = bridge.reap(10.0); rc != 0) {
            summary.complete = false;
            summary.incomplete_reason = "the bridge process ended with status " + std::to_string(rc);
        }
    }
    write_summary(summary, o.summary_path);
    print_summary(summary, o.summary_path);
    return exit_status_of(summary, scenario);
}

int cmd_plant(RunOptions o) {
    const Scenario scenario = Scenario::load(o.scenario_path, o.overrides);
    resolve_outputs(o, scenario);
    refuse_colliding_paths(o.log_path, o.summary_path, scenario, o.scenario_path);
    const RunKey key = key_of(o, "plant");
    sil::install_stop_handlers();
    auto lcm = sil::open_lcm(sil::run_lcm_url(scenario.string("run.lcm_url"), false));
    const auto summary = sil::run_plant_node(scenario, *lcm, o.log_path, key);
    write_summary(summary, o.summary_path);
    print_summary(summary, o.summary_path);
    return exit_status_of(summary, scenario);
}

int cmd_bridge(const RunOptions& o) {
    const Scenario scenario = Scenario::load(o.scenario_path, o.overrides);
    if (!o.checkpoint_path.empty()) {
        auto inputs = scenario_inputs(scenario, o.scenario_path);
        inputs.push_back({"key file (--key-file)", o.key_file});
        refuse_colliding_paths({{"checkpoint (--checkpoint)", o.checkpoint_path}}, inputs);
    }
    const RunKey key = key_of(o, "bridge");
    sil::install_stop_handlers();
    const std::string url = o.lcm_url.empty() ? sil::run_lcm_url(scenario.string("run.lcm_url"), false) : o.lcm_url;
    auto lcm = sil::open_lcm(url);
    sil::Bus bus(*lcm, nullptr, key);
    const uint16_t port_base = o.nmea450_port_base >= 0
                                   ? static_cast<uint16_t>(o.nmea450_port_base)
                                   : sil::nmea450::run_port_base(scenario.string("sensors.nmea450.ports"), false);
    sil::BridgeNode bridge(scenario, bus, o.checkpoint_path, sil::BridgeNode::Datagrams::FromGroups, port_base);
    const int rc = scenario.string("run.mode") == "realtime" ? bridge.run_realtime() : bridge.run_lockstep();
    if (rc == kExitIncomplete && !o.summary_path.empty()) {
        const RunSummary s = orphan_summary(scenario, bridge, o);
        write_summary(s, o.summary_path);
        std::cerr << "detune bridge: " << s.incomplete_reason << "; summary " << o.summary_path << "\n";
    }
    return rc;
}

int cmd_keygen(const std::string& path) {
    sil::write_key_file(path, sil::generate_run_key());
    std::cout << "detune keygen: " << path << " (mode 0600): give it to both nodes with --key-file " << path << "\n";
    return kExitOk;
}

}  // namespace detune::cli
