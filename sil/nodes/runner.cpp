#include "nodes/runner.hpp"

#include "log/event_log.hpp"
#include "nodes/bridge_node.hpp"
#include "nodes/bus.hpp"
#include "nodes/plant_node.hpp"
#include "nodes/transport.hpp"

namespace detune::sil {

RunSummary run_plant_node(const Scenario& scenario, lcm::LCM& lcm, const std::string& log_path) {
    EventLog log(log_path);
    Bus bus(lcm, &log);
    PlantNode plant(scenario, bus);
    plant.run();
    log.flush();
    return plant.summary();
}

RunSummary run_in_process(const Scenario& scenario, const std::string& log_path) {
    if (scenario.string("run.mode") == "realtime")
        throw ScenarioError(scenario.source() +
                            ": run.mode = \"realtime\" needs run.transport = \"udpm\" (plant and bridge in two processes)");
    auto lcm = open_lcm("memq://");
    Bus bridge_bus(*lcm, nullptr);  // only the plant logs: it sees every message of the run
    BridgeNode bridge(scenario, bridge_bus);
    return run_plant_node(scenario, *lcm, log_path);
}

}  // namespace detune::sil
