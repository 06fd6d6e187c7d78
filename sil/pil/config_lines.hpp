// The configuration block a target is told before its first cycle
// (docs/pil.md "The configuration block"), from the node's own parameters, and
// the lines that carry it: $PDTN,CFG,<offset>,<hex> (28 bytes a line), then
// $PDTN,CFE,<length>.
#pragma once

#include "detune/link_config.h"
#include "scenario/scenario.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace detune::sil::pil {

// The bridge's parameters as the node made them; the NMEA decoder's as the nmea450
// SensorListener makes them (the reference point, the default rudder scale and shaft);
// lockstep; ALC/HBT every CommandGateway::kHeartbeatCycles; the HTC's rudder limit
// params.heading.delta_max (as the CommandGateway says it).
dtn_link_config_t link_config_of(const dtn_bridge_params_t& params, const Scenario& scenario);

// The encoded block (throws std::logic_error if this build cannot encode it).
std::vector<uint8_t> encode_block(const dtn_link_config_t& config);

// The lines that carry `block`.
std::vector<std::string> configuration_lines(const std::vector<uint8_t>& block);

}  // namespace detune::sil::pil
