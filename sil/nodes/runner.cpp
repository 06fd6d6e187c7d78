#include "nodes/runner.hpp"

#include "log/event_log.hpp"
#include "nodes/bridge_node.hpp"
#include "nodes/bus.hpp"
#include "nodes/plant_node.hpp"
#include "nodes/transport.hpp"
#include "nmea450/port_base.hpp"
#include "log/output_file.hpp"

#include <filesystem>
#include <stdexcept>
#include <system_error>

namespace detune::sil {

std::string bridge_checkpoint_path(const std::string& log_path) {
    return std::filesystem::path(log_path).replace_extension(".checkpoint").string();
}

void remove_earlier_checkpoint(const std::string& checkpoint_path) {
    for (const std::string& p : {checkpoint_path, OutputFile::partial_path(checkpoint_path)}) {
        std::error_code ec;
        std::filesystem::remove(p, ec);
        if (ec) throw std::runtime_error(p + ": cannot remove an earlier run's checkpoint (" + ec.message() + ")");
    }
}

RunSummary run_plant_node(const Scenario& scenario, lcm::LCM& lcm, const std::string& log_path, const RunKey& key,
                          BridgeProcess* bridge_process, uint16_t nmea450_port_base) {
    EventLog log(log_path);
    Bus bus(lcm, &log, key);
    PlantNode plant(scenario, bus, bridge_process, nmea450_port_base);
    plant.run();
    RunSummary summary = plant.summary();
    log.close();  // the integrity record, then renamed onto its name: complete or not, the log is whole
    summary.messages_logged = log.events();
    return summary;
}

RunSummary run_in_process(const Scenario& scenario, const std::string& log_path) {
    if (scenario.string("run.mode") == "realtime")
        throw ScenarioError(
            scenario.source() +
            ": run.mode = \"realtime\" needs run.transport = \"udpm\" (plant and bridge in two processes)");
    auto lcm = open_lcm("memq://");
    const RunKey key = generate_run_key();
    Bus bridge_bus(*lcm, nullptr, key);  // only the plant logs: it sees every message of the run
    // In one process "killing" the bridge destroys its node, firmware state and all.
    const std::string checkpoint = bridge_checkpoint_path(log_path);
    remove_earlier_checkpoint(checkpoint);
    const uint16_t port_base = nmea450::run_port_base(scenario.string("sensors.nmea450.ports"), true);
    class InProcessBridge : public BridgeProcess {
      public:
        InProcessBridge(const Scenario& s, Bus& b, std::string checkpoint, uint16_t port_base)
            : scenario_(s), bus_(b), checkpoint_(std::move(checkpoint)), port_base_(port_base) {
            restart();
        }
        void kill() override { node_.reset(); }
        void restart() override {
            node_.reset();
            bus_.reboot();  // a new bridge: a new boot id, so its old messages cannot be replayed to it
            node_ = std::make_unique<BridgeNode>(scenario_, bus_, checkpoint_, BridgeNode::Datagrams::FromGroups,
                                                 port_base_);
        }
        void idle() override {
            if (node_) (void)node_->watchdog();  // no loop of its own: it cannot give up and exit
        }

      private:
        const Scenario& scenario_;
        Bus& bus_;
        std::string checkpoint_;
        uint16_t port_base_;
        std::unique_ptr<BridgeNode> node_;
    } bridge(scenario, bridge_bus, checkpoint, port_base);
    return run_plant_node(scenario, *lcm, log_path, key, &bridge, port_base);
}

}  // namespace detune::sil
