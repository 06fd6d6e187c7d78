// RUN_CONFIG, the handshake both nodes send before step 0: the effective
// scenario as text and its hash, so that the log carries the whole
// configuration and a node can refuse a partner that runs another one.
#pragma once

#include "scenario/scenario.hpp"

#include <detune/run_config_t.hpp>

#include <cstdint>
#include <string>

namespace detune::sil {

detune::run_config_t make_run_config(const Scenario& scenario, int32_t source_id, int64_t utime, int64_t seq);

// The text a RUN_CONFIG carries, or "" if its length field is out of range.
std::string run_config_text(const detune::run_config_t& m);

}  // namespace detune::sil
