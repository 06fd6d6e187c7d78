#include "nmea450/sentence_report.hpp"

#include "detune/nmea_sentence.h"
#include "detune/nmea_tag_block.h"
#include "nodes/channels.hpp"
#include "nodes/json_string.hpp"
#include "scenario/real_text.hpp"

#include <cmath>
#include <stdexcept>

namespace detune::sil::nmea450 {
namespace {

// In the input monitor's value order (nmea_decode.h), the SI unit in the name.
constexpr const char* kValueNames[DTN_INPUT_COUNT][DTN_INPUT_MAX_VALUES] = {
    {"roll_rad", "pitch_rad", "heave_m", "roll_rate_rad_s", "pitch_rate_rad_s", "yaw_rate_rad_s"},
    {"heading_rad", nullptr, nullptr, nullptr, nullptr, nullptr},
    {"speed_mps", nullptr, nullptr, nullptr, nullptr, nullptr},
    {"north_m", "east_m", "sog_mps", "cog_rad", nullptr, nullptr},
    {"shaft_speed_revps", nullptr, nullptr, nullptr, nullptr, nullptr},
    {"rudder_angle_rad", nullptr, nullptr, nullptr, nullptr, nullptr},
};

std::string quoted(std::string_view text) {
    return json_string(text);
}

std::string number(double v) {
    return std::isfinite(v) ? real_text(v) : "null";
}

// The TAG block's fields, `"source":"HE0001",...` with a trailing comma.
std::string tag_fields(const dtn_nmea450_line_t& line) {
    std::string out = "\"source\":" + quoted(line.source) + ",";
    if (line.has_destination) out += "\"destination\":" + quoted(line.destination) + ",";
    if (line.has_line_count) out += "\"line_count\":" + std::to_string(line.line_count) + ",";
    if (line.has_time) out += "\"time\":" + std::to_string(line.time) + ",";
    return out;
}

std::string refused(const std::string& prefix, dtn_nmea_error_t error) {
    return "{" + prefix + "\"valid\":false,\"error\":" + quoted(dtn_nmea_error_name(error)) + "}";
}

}  // namespace

const char* value_name(dtn_input_channel_t channel, int index) {
    if (channel < 0 || channel >= DTN_INPUT_COUNT || index < 0 || index >= DTN_INPUT_MAX_VALUES) return nullptr;
    return kValueNames[channel][index];
}

SentenceReport::SentenceReport(double reference_latitude, double reference_longitude) {
    dtn_nmea_decode_default_params(&params_);
    params_.reference_latitude = reference_latitude;
    params_.reference_longitude = reference_longitude;
    if (dtn_nmea_decode_init(&state_, &params_) != DTN_OK)
        throw std::invalid_argument("the reference point (" + real_text(reference_latitude) + ", " +
                                    real_text(reference_longitude) + " rad) is refused by the firmware");
}

std::string SentenceReport::json(std::string_view text) {
    std::string prefix;
    std::string_view sentence = text;
    if (!text.empty() && text.front() == '\\') {
        // The firmware's TAG reader reads datagrams: give it this one line as one.
        const std::string datagram = std::string("UdPbC\0", DTN_NMEA450_HEADER_LENGTH) + std::string(text);
        size_t offset = DTN_NMEA450_HEADER_LENGTH;
        dtn_nmea450_line_t line{};
        dtn_nmea_error_t error = DTN_NMEA_OK;
        if (!dtn_nmea450_next_line(datagram.data(), datagram.size(), &offset, &line, &error))
            return refused("\"talker\":null,\"formatter\":null,", DTN_NMEA_ERR_TAG_SYNTAX);
        if (error != DTN_NMEA_OK) return refused("\"talker\":null,\"formatter\":null,", error);
        prefix = tag_fields(line);
        sentence = text.substr(static_cast<size_t>(line.sentence - datagram.data()) - DTN_NMEA450_HEADER_LENGTH,
                               line.sentence_length);
    }
    dtn_nmea_sentence_t parsed{};
    const dtn_nmea_error_t framing = dtn_nmea_parse(sentence.data(), sentence.size(), &parsed);
    if (framing != DTN_NMEA_OK) return refused(prefix + "\"talker\":null,\"formatter\":null,", framing);
    const size_t talker_length = parsed.proprietary ? 1 : 2;
    prefix += "\"talker\":" + quoted(std::string_view(parsed.talker, talker_length)) +
              ",\"formatter\":" + quoted(parsed.formatter) + ",";
    const int channel = dtn_nmea_channel_of(&parsed);
    if (channel >= 0 && channel < DTN_INPUT_COUNT) prefix += "\"channel\":" + quoted(kSensorFaultNames[channel]) + ",";
    dtn_nmea_reading_t reading{};
    const dtn_nmea_error_t decoded = dtn_nmea_decode(&state_, &params_, &parsed, &reading);
    if (decoded != DTN_NMEA_OK) return refused(prefix, decoded);
    std::string out = "{" + prefix + "\"valid\":true,\"error\":null";
    for (int i = 0; i < DTN_INPUT_MAX_VALUES; ++i)
        if ((reading.present >> i) & 1u)
            out += std::string(",\"") + value_name(reading.channel, i) +
                   "\":" + number(static_cast<double>(reading.value[i]));
    return out + "}";
}

}  // namespace detune::sil::nmea450
