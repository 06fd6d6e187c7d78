#include "pil/config_lines.hpp"

#include "nmea450/command_gateway.hpp"
#include "pil/serial_line.hpp"

#include "detune/nmea_hex.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>

namespace detune::sil::pil {
namespace {

constexpr size_t kBytesPerLine = 28;  // "$PDTN,CFG,8191," and 56 hex digits fit the 82 characters

// The firmware's encoder (the target decodes with its pair).
std::string hex_of(const uint8_t* bytes, size_t count) {
    std::string text(2 * count + 1, '\0');
    if (!dtn_hex_encode(bytes, count, text.data(), text.size()))
        throw std::logic_error("config_lines: hex of " + std::to_string(count) + " bytes does not fit");
    text.pop_back();  // the NUL
    return text;
}

}  // namespace

dtn_link_config_t link_config_of(const dtn_bridge_params_t& params, const Scenario& scenario) {
    dtn_link_config_t config;
    std::memset(&config, 0, sizeof config);
    config.bridge = params;
    dtn_nmea_decode_default_params(&config.decode);
    config.decode.reference_latitude =
        static_cast<dtn_real_t>(scenario.radians("sensors.nmea450.reference_latitude_deg"));
    config.decode.reference_longitude =
        static_cast<dtn_real_t>(scenario.radians("sensors.nmea450.reference_longitude_deg"));
    config.timing = DTN_LINK_LOCKSTEP;
    config.heartbeat_cycles = static_cast<uint32_t>(nmea450::CommandGateway::kHeartbeatCycles);
    config.rudder_limit = params.heading.delta_max;
    return config;
}

std::vector<uint8_t> encode_block(const dtn_link_config_t& config) {
    std::vector<uint8_t> block(DTN_LINK_CONFIG_MAX);
    const size_t length = dtn_link_config_encode(&config, block.data(), block.size());
    if (length == 0) throw std::logic_error("dtn_link_config_encode: the block exceeds DTN_LINK_CONFIG_MAX");
    block.resize(length);
    return block;
}

std::vector<std::string> configuration_lines(const std::vector<uint8_t>& block) {
    std::vector<std::string> lines;
    for (size_t offset = 0; offset < block.size(); offset += kBytesPerLine) {
        const size_t count = std::min(kBytesPerLine, block.size() - offset);
        lines.push_back(
            sentence_line("PDTN,CFG," + std::to_string(offset) + "," + hex_of(block.data() + offset, count)));
    }
    lines.push_back(sentence_line("PDTN,CFE," + std::to_string(block.size())));
    return lines;
}

}  // namespace detune::sil::pil
