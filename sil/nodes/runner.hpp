// Running the nodes: the plant to completion with its log, and the whole SIL
// in one process over memq (tests, machines without a multicast route).
#pragma once

#include "auth/run_key.hpp"
#include "nodes/plant_node.hpp"
#include "nodes/run_summary.hpp"
#include "scenario/scenario.hpp"

#include <lcm/lcm-cpp.hpp>

#include <string>

namespace detune::sil {

// The plant node on `lcm` (a bridge must answer on it), logging to log_path;
// bridge_process: what kills and restarts the bridge for [[faults]] bridge_process.
RunSummary run_plant_node(const Scenario& scenario, lcm::LCM& lcm, const std::string& log_path, const RunKey& key,
                          BridgeProcess* bridge_process = nullptr);

// Plant and bridge in this process on one memq:// LCM; lockstep only.
RunSummary run_in_process(const Scenario& scenario, const std::string& log_path);

}  // namespace detune::sil
