#include "nmea450/command_listener.hpp"

#include "detune/nmea_tag_block.h"
#include "nmea450/sensor_sentences.hpp"

#include <chrono>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace detune::sil::nmea450 {
namespace {

constexpr double kRad = M_PI / 180.0;

double wall_seconds() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

bool field_is(const dtn_nmea_sentence_t& s, int index, const char* text) {
    const size_t n = std::strlen(text);
    return index < s.field_count && s.field[index].length == n && std::memcmp(s.field[index].text, text, n) == 0;
}

// HTC, rudder order (docs/nmea.md, HTC table): field 2 |delta| deg, 3 direction L (delta > 0) or R,
// 4 steering mode R, 14 status A. Nullopt if it is not a usable rudder order.
std::optional<double> htc_rudder(const dtn_nmea_sentence_t& s) {
    dtn_real_t degrees = 0;
    char direction = 0, mode = 0, status = 0;
    if (dtn_nmea_field_real(&s, 1, &degrees) != DTN_NMEA_OK || dtn_nmea_field_char(&s, 2, &direction) != DTN_NMEA_OK ||
        dtn_nmea_field_char(&s, 3, &mode) != DTN_NMEA_OK || dtn_nmea_field_char(&s, 13, &status) != DTN_NMEA_OK)
        return std::nullopt;
    if (mode != 'R' || status != 'A' || (direction != 'L' && direction != 'R') || !(degrees >= 0 && degrees <= 90))
        return std::nullopt;
    return (direction == 'L' ? 1.0 : -1.0) * static_cast<double>(degrees) * kRad;
}

// $PDTN,SSP,<shaft>,<rev/min>,<A|V>: the set-point of shaft 0, valid (A). Nullopt otherwise.
std::optional<double> shaft_setpoint(const dtn_nmea_sentence_t& s) {
    uint32_t shaft = 0;
    dtn_real_t rpm = 0;
    char status = 0;
    if (dtn_nmea_field_uint(&s, 1, 9, &shaft) != DTN_NMEA_OK || dtn_nmea_field_real(&s, 2, &rpm) != DTN_NMEA_OK ||
        dtn_nmea_field_char(&s, 3, &status) != DTN_NMEA_OK)
        return std::nullopt;
    if (shaft != 0 || status != 'A' || !std::isfinite(rpm)) return std::nullopt;
    return static_cast<double>(rpm) / 60.0;
}

}  // namespace

CommandListener::CommandListener(const Scenario& scenario, uint16_t port_base, EventLog* log, Count count)
    : sources_(Sources::from(scenario)), log_(log), count_(std::move(count)) {
    for (int i = 0; i < kCommandGroupCount; ++i)
        sockets_[static_cast<size_t>(i)] =
            std::make_unique<MulticastSocket>(kCommandGroups[i], MulticastSocket::Role::Listener, port_base);
}

bool CommandListener::take_step(int64_t step, int64_t utime, double timeout_s) {
    step_utime_ = utime;
    for (int i = 0; i < kCommandGroupCount; ++i) {
        const double deadline = wall_seconds() + timeout_s;
        std::string datagram;
        for (;;) {
            const double left = deadline - wall_seconds();
            if (left <= 0.0 ||
                !sockets_[static_cast<size_t>(i)]->receive(datagram, static_cast<int>(std::ceil(left * 1000.0))))
                return false;
            const int64_t marker = read_datagram(kCommandGroups[i], datagram);
            if (marker == -2) continue;  // the plant's own, heard back: not logged twice
            if (log_)
                log_->write(log_channel(kCommandGroups[i]), utime, datagram.data(),
                            static_cast<int32_t>(datagram.size()));
            if (marker == step) break;
        }
    }
    return true;
}

// The bridge's lines: in n: order. The plant's own: skipped. Anyone else: refused.
bool CommandListener::admit(const std::string& source, bool has_line_count, uint32_t line_count) {
    if (source != sources_.bridge) {
        count_(Rejection::ForeignSource);
        return false;
    }
    if (!has_line_count || !line_gate_.accept(static_cast<int64_t>(line_count), step_utime_)) {
        count_(Rejection::Sequence);
        return false;
    }
    return true;
}

void CommandListener::apply(const dtn_nmea_sentence_t& s) {
    if (dtn_nmea_is(&s, "HTC")) {
        if (const auto rudder = htc_rudder(s))
            setpoints_.rudder_angle = rudder;
        else
            count_(Rejection::InvalidValue);
    } else if (s.proprietary && std::strcmp(s.formatter, "DTN") == 0 && field_is(s, 0, "SSP")) {
        if (const auto shaft = shaft_setpoint(s))
            setpoints_.shaft_speed = shaft;
        else
            count_(Rejection::InvalidValue);
    } else if (dtn_nmea_is(&s, "ALF") || dtn_nmea_is(&s, "ALC") || dtn_nmea_is(&s, "HBT")) {
        ++alerts_heard_;  // for the bridge's alert management; the log keeps them
    } else {
        count_(Rejection::InvalidValue);  // a sentence the actuators do not take
    }
}

// -2: a datagram of the plant's own sources only; else the step of the bridge's marker in it, or -1.
int64_t CommandListener::read_datagram(Group group, const std::string& datagram) {
    if (dtn_nmea450_check_header(datagram.data(), datagram.size()) != DTN_NMEA_OK) {
        count_(Rejection::Malformed);
        return -1;
    }
    int64_t marker = -1;
    bool own_only = true;
    size_t offset = DTN_NMEA450_HEADER_LENGTH;
    dtn_nmea450_line_t line{};
    dtn_nmea_error_t error = DTN_NMEA_OK;
    while (dtn_nmea450_next_line(datagram.data(), datagram.size(), &offset, &line, &error)) {
        if (error != DTN_NMEA_OK) {
            own_only = false;
            count_(Rejection::Malformed);
            continue;
        }
        const std::string source(line.source);
        // The plant's own, heard back: its markers, and its sensors' lines on their own group
        // (the speed log and the GNSS on NAVD, the shaft on PROP). A sensor's SFI on another
        // group (none sends on BAM1) is not the plant's: refused as a foreign source.
        const int channel = sources_.channel_of(source);
        if (source == kPlantTickSfi || (channel >= 0 && group_of(static_cast<SensorChannel>(channel)) == group))
            continue;
        own_only = false;
        if (channel >= 0) {
            count_(Rejection::ForeignSource);
            continue;
        }
        if (!admit(source, line.has_line_count, line.line_count)) continue;
        const std::string text(line.sentence, line.sentence_length);
        if (const int64_t tick = tick_step(text); tick >= 0) {
            marker = tick;
            continue;
        }
        dtn_nmea_sentence_t parsed{};
        if (dtn_nmea_parse(line.sentence, line.sentence_length, &parsed) != DTN_NMEA_OK) {
            count_(Rejection::Malformed);
            continue;
        }
        apply(parsed);
    }
    return own_only ? -2 : marker;
}

}  // namespace detune::sil::nmea450
