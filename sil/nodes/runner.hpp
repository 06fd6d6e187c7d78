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
// bridge_process: what kills and restarts the bridge for [[faults]] bridge_process;
// nmea450_port_base: the run's 61162-450 ports (nmea450/port_base.hpp).
RunSummary run_plant_node(const Scenario& scenario, lcm::LCM& lcm, const std::string& log_path, const RunKey& key,
                          BridgeProcess* bridge_process = nullptr,
                          uint16_t nmea450_port_base = nmea450::kStandardPortBase);

// Plant and bridge in this process on one memq:// LCM; lockstep only. With
// sensors.nmea450.ports = "auto" the run's 61162-450 groups get ports of its own.
RunSummary run_in_process(const Scenario& scenario, const std::string& log_path);

// Where the bridge of the run logged to log_path keeps its checkpoint: beside the log, its
// name with .checkpoint (out/NAME/run.lcmlog -> out/NAME/run.checkpoint).
std::string bridge_checkpoint_path(const std::string& log_path);
// At the start of a run: an earlier run's checkpoint (and its .partial) removed, so that only
// a bridge restarted in this run resumes (from this run's). Throws naming the file if it cannot.
void remove_earlier_checkpoint(const std::string& checkpoint_path);

}  // namespace detune::sil
