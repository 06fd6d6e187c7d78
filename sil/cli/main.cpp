// detune — the command line: run the SIL (plant + bridge), either node alone,
// and inspect scenarios.
#include "log/event_log.hpp"
#include "nodes/bridge_node.hpp"
#include "nodes/bus.hpp"
#include "nodes/plant_node.hpp"
#include "nodes/replay.hpp"
#include "nodes/runner.hpp"
#include "nodes/transport.hpp"
#include "scenario/scenario.hpp"

#include "detune/plant/hydrostatics.hpp"
#include "detune/plant/mesh.hpp"

#include <CLI/CLI.hpp>

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <optional>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>

extern char** environ;

namespace {

using detune::sil::Scenario;

struct RunOptions {
    std::string scenario_path;
    std::vector<std::string> overrides;
    std::string log_path, summary_path, out_dir;
};

void add_scenario_options(CLI::App* cmd, RunOptions& o) {
    cmd->add_option("SCENARIO", o.scenario_path, "scenario file (TOML)")->required();
    cmd->add_option("--set", o.overrides, "override a scenario key: section.key=value (repeatable)");
}

void add_output_options(CLI::App* cmd, RunOptions& o) {
    cmd->add_option("--log", o.log_path, "LCM event log to write (default OUT/run.lcmlog)");
    cmd->add_option("--summary", o.summary_path, "summary JSON to write (default OUT/summary.json)");
    cmd->add_option("--out", o.out_dir, "output folder (default out/<scenario name>)");
}

void resolve_outputs(RunOptions& o, const Scenario& s) {
    if (o.out_dir.empty()) o.out_dir = "out/" + s.name();
    if (o.log_path.empty()) o.log_path = o.out_dir + "/run.lcmlog";
    if (o.summary_path.empty()) o.summary_path = o.out_dir + "/summary.json";
}

void write_summary(const detune::sil::RunSummary& summary, const std::string& path) {
    const auto parent = std::filesystem::path(path).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent);
    std::ofstream out(path);
    out << summary.to_json();
    if (!out) throw std::runtime_error(path + ": cannot write the summary");
}

void print_summary(const detune::sil::RunSummary& s, const std::string& summary_path) {
    std::cout << "detune: " << s.scenario << " (" << s.plant_model << "/" << s.roll_law << ", detuning " << s.detuning
              << "): " << s.steps << " steps in " << s.wall_time_s << " s wall\n"
              << "  max |roll| " << s.max_abs_roll_deg << " deg, final amplitude " << s.final_roll_amplitude_deg
              << " deg, activation "
              << (s.activation_time_s ? std::to_string(*s.activation_time_s) + " s" : std::string("never"))
              << ", freq ratio " << s.initial_freq_ratio << " -> " << s.final_freq_ratio << "\n"
              << "  missed commands " << s.missed_commands << ", rejected messages " << s.rejected_messages << ", "
              << s.messages_logged << " messages in " << s.log_file << ", summary " << summary_path << "\n";
}

std::vector<std::string> bridge_arguments(const RunOptions& o) {
    std::vector<std::string> args{"detune", "bridge", o.scenario_path};
    for (const auto& s : o.overrides) {
        args.push_back("--set");
        args.push_back(s);
    }
    return args;
}

pid_t spawn_bridge(const RunOptions& o) {
    const std::string self = std::filesystem::read_symlink("/proc/self/exe").string();
    auto args = bridge_arguments(o);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t pid = 0;
    if (posix_spawn(&pid, self.c_str(), nullptr, nullptr, argv.data(), environ) != 0)
        throw std::runtime_error("cannot start the bridge process " + self);
    return pid;
}

// The bridge as a child process: `detune sim` starts it, and kills and restarts
// it for a [[faults]] bridge_process entry.
class ChildBridge : public detune::sil::BridgeProcess {
public:
    explicit ChildBridge(const RunOptions& o) : options_(o), pid_(spawn_bridge(o)) {}
    // pid_ <= 0 (no child): nothing to kill; ::kill(-1, ...) would signal every
    // process of the user.
    void kill() override {
        if (pid_ <= 0) return;
        ::kill(pid_, SIGKILL);  // no goodbye: the bridge computer just dies
        waitpid(pid_, nullptr, 0);
        pid_ = -1;
    }
    // One child at a time: a bridge still running is killed (and reaped) first.
    void restart() override {
        if (pid_ > 0) kill();
        pid_ = spawn_bridge(options_);
    }
    pid_t pid() const { return pid_; }

private:
    RunOptions options_;
    pid_t pid_;
};

// Wait for the child; kill it if it does not end within `timeout` seconds.
int reap(pid_t pid, double timeout) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
    int status = 0;
    while (waitpid(pid, &status, WNOHANG) == 0) {
        if (std::chrono::steady_clock::now() > deadline) {
            kill(pid, SIGTERM);
            waitpid(pid, &status, 0);
            return -1;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

int cmd_sim(RunOptions o) {
    const Scenario scenario = Scenario::load(o.scenario_path, o.overrides);
    resolve_outputs(o, scenario);
    detune::sil::RunSummary summary;
    if (scenario.string("run.transport") == "memq") {
        summary = detune::sil::run_in_process(scenario, o.log_path);
    } else {
        auto lcm = detune::sil::open_lcm(scenario.string("run.lcm_url"));
        ChildBridge bridge(o);
        try {
            summary = detune::sil::run_plant_node(scenario, *lcm, o.log_path, &bridge);
        } catch (...) {
            if (bridge.pid() > 0) {
                kill(bridge.pid(), SIGTERM);
                waitpid(bridge.pid(), nullptr, 0);
            }
            throw;
        }
        // A bridge killed for good by a fault (duration 0) has nothing to report.
        const int rc = bridge.pid() > 0 ? reap(bridge.pid(), 10.0) : 0;
        if (rc != 0) throw std::runtime_error("the bridge process ended with status " + std::to_string(rc));
    }
    write_summary(summary, o.summary_path);
    print_summary(summary, o.summary_path);
    return 0;
}

int cmd_plant(RunOptions o) {
    const Scenario scenario = Scenario::load(o.scenario_path, o.overrides);
    resolve_outputs(o, scenario);
    auto lcm = detune::sil::open_lcm(scenario.string("run.lcm_url"));
    const auto summary = detune::sil::run_plant_node(scenario, *lcm, o.log_path);
    write_summary(summary, o.summary_path);
    print_summary(summary, o.summary_path);
    return 0;
}

int cmd_bridge(const RunOptions& o) {
    const Scenario scenario = Scenario::load(o.scenario_path, o.overrides);
    auto lcm = detune::sil::open_lcm(scenario.string("run.lcm_url"));
    detune::sil::Bus bus(*lcm, nullptr);
    detune::sil::BridgeNode bridge(scenario, bus);
    return scenario.string("run.mode") == "realtime" ? bridge.run_realtime() : bridge.run_lockstep();
}

int cmd_replay(const detune::sil::ReplayOptions& o) {
    const auto r = detune::sil::replay(o);
    std::cout << "detune replay: " << o.log_path << ": " << r.input_events << " bridge inputs, " << r.replayed_outputs
              << " outputs replayed (" << r.recorded_outputs << " recorded)";
    if (!o.out_path.empty()) std::cout << ", written to " << o.out_path;
    std::cout << "\n";
    if (!r.note.empty()) std::cout << "  note: " << r.note << "\n";
    if (!o.compare) return 0;
    if (r.identical) {
        std::cout << "  identical: " << r.compared << " BRIDGE_STATUS/BRIDGE_CMD messages equal bit for bit";
        if (r.unmatched_replayed) std::cout << " (+" << r.unmatched_replayed << " replayed after the recording ended)";
        std::cout << "\n";
        return 0;
    }
    std::cout << "  DIVERGED: " << r.first_divergence << "\n";
    return 4;
}

struct HydrostaticsOptions {
    std::string mesh;
    std::optional<double> draught, mass;
    std::string cg, convention = "z-up";
};

// The figures a naval architect checks first, as JSON. The mesh file is x forward,
// z up with the keel at z = 0 (--convention body: already x forward, y starboard, z down).
int cmd_hydrostatics(const HydrostaticsOptions& o) {
    using detune::plant::MeshFrame;
    const MeshFrame frame = o.convention == "body" ? MeshFrame::body() : MeshFrame::z_up();
    const auto mesh = detune::plant::load_mesh(o.mesh, frame);
    std::optional<detune::plant::MassProperties> mass;
    if (o.mass.has_value() != !o.cg.empty())
        throw std::invalid_argument("--mass and --cg go together (the CG as X,Y,Z in the mesh file's frame, m)");
    if (o.mass) {
        double c[3];
        if (std::sscanf(o.cg.c_str(), "%lf,%lf,%lf", &c[0], &c[1], &c[2]) != 3)
            throw std::invalid_argument("--cg '" + o.cg + "': expected X,Y,Z in metres");
        mass = detune::plant::MassProperties{*o.mass, Eigen::Vector3d(c[0], c[1], c[2])};
    }
    if (!o.draught && !mass) throw std::invalid_argument("give --draught T, or --mass KG --cg X,Y,Z (or both)");
    std::cout << detune::plant::hydrostatics(mesh, o.draught, mass).to_json() << "\n";
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"detune: frequency detuning of parametric roll — software in the loop"};
    app.require_subcommand(1);
    RunOptions sim, plant, bridge, show;

    auto* sim_cmd = app.add_subcommand("sim", "run plant and bridge (two processes, or one with run.transport=memq)");
    add_scenario_options(sim_cmd, sim);
    add_output_options(sim_cmd, sim);
    auto* plant_cmd = app.add_subcommand("plant", "run the plant node alone (waits for a bridge on LCM)");
    add_scenario_options(plant_cmd, plant);
    add_output_options(plant_cmd, plant);
    auto* bridge_cmd = app.add_subcommand("bridge", "run the bridge node alone (answers a plant on LCM)");
    add_scenario_options(bridge_cmd, bridge);
    auto* scenario_cmd = app.add_subcommand("scenario", "print the effective scenario (defaults and overrides applied)");
    add_scenario_options(scenario_cmd, show);
    app.add_subcommand("keys", "print every scenario key as a Markdown table");
    detune::sil::ReplayOptions replay;
    std::string replay_config;
    auto* replay_cmd = app.add_subcommand(
        "replay", "re-run the bridge on a recorded log; --compare checks every command and status bit for bit");
    replay_cmd->add_option("LOG", replay.log_path, "recorded LCM event log")->required()->check(CLI::ExistingFile);
    replay_cmd->add_option("--config", replay_config, "run this scenario instead of the recorded one (what-if)");
    replay_cmd->add_option("--set", replay.overrides, "override a key of the recorded (or given) scenario");
    replay_cmd->add_flag("--compare", replay.compare, "compare with the recorded outputs; exit 4 on any difference");
    replay_cmd->add_option("--out", replay.out_path, "write the recorded inputs and the replayed outputs to this log");

    HydrostaticsOptions hydro;
    auto* hydro_cmd = app.add_subcommand("hydrostatics", "calm-water hydrostatics of a hull mesh (JSON)");
    hydro_cmd->add_option("MESH", hydro.mesh, "hull mesh: STL (ASCII or binary) or Wavefront OBJ")
        ->required()->check(CLI::ExistingFile);
    hydro_cmd->add_option("--draught", hydro.draught, "draught above the mesh's lowest point, m");
    hydro_cmd->add_option("--mass", hydro.mass, "displacement mass, kg (with --cg: static equilibrium and GM)");
    hydro_cmd->add_option("--cg", hydro.cg, "centre of gravity X,Y,Z in the mesh file's frame, m");
    hydro_cmd->add_option("--convention", hydro.convention, "mesh axes: z-up (x fwd, z up, keel at 0) or body")
        ->check(CLI::IsMember({"z-up", "body"}));

    CLI11_PARSE(app, argc, argv);
    try {
        if (*sim_cmd) return cmd_sim(sim);
        if (*plant_cmd) return cmd_plant(plant);
        if (*bridge_cmd) return cmd_bridge(bridge);
        if (*hydro_cmd) return cmd_hydrostatics(hydro);
        if (*replay_cmd) {
            if (!replay_config.empty()) replay.config_path = replay_config;
            return cmd_replay(replay);
        }
        if (*scenario_cmd) {
            std::cout << Scenario::load(show.scenario_path, show.overrides).effective_toml();
            return 0;
        }
        if (app.got_subcommand("keys")) {
            std::cout << detune::sil::schema_markdown();
            return 0;
        }
    } catch (const detune::sil::ScenarioError& e) {
        std::cerr << "detune: " << e.what() << "\n";
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "detune: error: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
