#include "nmea450/sensor_listener.hpp"

#include "detune/nmea_sentence.h"
#include "detune/nmea_tag_block.h"
#include "nmea450/sensor_sentences.hpp"

#include <chrono>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace detune::sil::nmea450 {
namespace {

// Sentences one sample of each sensor is sent as (sensor_sentences.hpp).
constexpr int kLinesPerSample[kSensorChannels] = {2, 1, 1, 2, 1, 1};  // MRU, gyro, log, GNSS, shaft, rudder
const char* const kRateKeys[kSensorChannels] = {"sensors.mru.rate_hz",      "sensors.gyro.rate_hz",
                                                "sensors.speedlog.rate_hz", "sensors.gnss.rate_hz",
                                                "sensors.shaft.rate_hz",    "sensors.rudder.rate_hz"};

double wall_seconds() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

const char* refusal_name(Refusal r) {
    static const char* const names[kRefusals] = {"header",     "tag_block",  "not_whitelisted", "wrong_channel",
                                                 "line_count", "rate_limit", "sentence"};
    return names[static_cast<int>(r)];
}

Rejection rejection_of(Refusal r) {
    switch (r) {
        case Refusal::NotWhitelisted:
        case Refusal::WrongChannel:
            return Rejection::ForeignSource;
        case Refusal::LineCount:
            return Rejection::Sequence;
        case Refusal::RateLimit:
            return Rejection::InvalidValue;
        default:
            return Rejection::Malformed;
    }
}

SensorListener::SensorListener(const Scenario& scenario, bool live, Count count, uint16_t port_base)
    : sources_(Sources::from(scenario)), count_(std::move(count)) {
    dtn_nmea_decode_default_params(&params_);
    params_.reference_latitude = scenario.radians("sensors.nmea450.reference_latitude_deg");
    params_.reference_longitude = scenario.radians("sensors.nmea450.reference_longitude_deg");
    if (dtn_nmea_decode_init(&state_, &params_) != DTN_OK)
        throw ScenarioError(scenario.source() +
                            ": sensors.nmea450.reference_*: the firmware refuses the reference point");
    std::memset(&counters_, 0, sizeof counters_);
    // A source may send twice what its rate puts into one bridge cycle (one cycle's jitter of
    // a real instrument); more is a flood. The plant's marker: one per sensor group.
    const double bridge_rate = scenario.real("bridge.rate_hz");
    for (int c = 0; c < kSensorChannels; ++c) {
        const double per_cycle = std::max(1.0, std::ceil(scenario.real(kRateKeys[c]) / bridge_rate - 1e-9));
        line_limit_[sources_.sensor[static_cast<size_t>(c)]] = 2 * kLinesPerSample[c] * static_cast<int64_t>(per_cycle);
    }
    line_limit_[kPlantTickSfi] = 2 * kSensorGroups;
    if (live)
        for (int g = 0; g < kSensorGroups; ++g)
            sockets_[static_cast<size_t>(g)] =
                std::make_unique<MulticastSocket>(static_cast<Group>(g), MulticastSocket::Role::Listener, port_base);
}

void SensorListener::refuse(Refusal r) {
    ++refusals_[static_cast<size_t>(r)];
    count_(rejection_of(r));
}

void SensorListener::push(Group group, std::string datagram) {
    if (static_cast<int>(group) >= kSensorGroups) return;  // BAM1: no sensor sends there, the listener hears it not
    pushed_[static_cast<size_t>(group)].push_back(std::move(datagram));
}

bool SensorListener::next_datagram(Group group, std::string& datagram, int timeout_ms) {
    auto& queue = pushed_[static_cast<size_t>(group)];
    if (!queue.empty()) {
        datagram = std::move(queue.front());
        queue.pop_front();
        return true;
    }
    const auto& socket = sockets_[static_cast<size_t>(group)];
    return socket && socket->receive(datagram, timeout_ms);
}

void SensorListener::take_step(int64_t step, int64_t utime, dtn_bridge_inputs_t& inputs, double timeout_s) {
    lines_this_cycle_.clear();
    step_utime_ = utime;
    for (int g = 0; g < kSensorGroups; ++g) {
        const Group group = static_cast<Group>(g);
        const double deadline = wall_seconds() + timeout_s;
        std::string datagram;
        for (;;) {
            const double left = deadline - wall_seconds();
            if (left <= 0.0 || !next_datagram(group, datagram, static_cast<int>(std::ceil(left * 1000.0))))
                throw std::runtime_error(std::string("nmea450: no $PDTN,TCK of step ") + std::to_string(step) +
                                         " from " + kPlantTickSfi + " on group " + spec(group).name + " within " +
                                         std::to_string(timeout_s) + " s");
            if (read_datagram(group, datagram, inputs) == step) break;
        }
    }
}

// Whitelist, line count, rate: may this source's line be read at all?
bool SensorListener::admit(Group group, const std::string& sfi, bool has_line_count, uint32_t line_count) {
    const int channel = sources_.channel_of(sfi);
    const bool tick_source = sfi == kPlantTickSfi;
    if (!tick_source && (channel < 0 || group_of(static_cast<SensorChannel>(channel)) != group)) {
        refuse(Refusal::NotWhitelisted);
        return false;
    }
    if (!has_line_count || !line_gates_[sfi].accept(static_cast<int64_t>(line_count), step_utime_)) {
        refuse(Refusal::LineCount);
        return false;
    }
    if (++lines_this_cycle_[sfi] > line_limit_[sfi]) {
        refuse(Refusal::RateLimit);
        return false;
    }
    return true;
}

int64_t SensorListener::read_datagram(Group group, const std::string& datagram, dtn_bridge_inputs_t& inputs) {
    if (dtn_nmea450_check_header(datagram.data(), datagram.size()) != DTN_NMEA_OK) {
        refuse(Refusal::Header);
        return -1;
    }
    int64_t marker = -1;
    size_t offset = DTN_NMEA450_HEADER_LENGTH;
    dtn_nmea450_line_t line{};
    dtn_nmea_error_t error = DTN_NMEA_OK;
    while (dtn_nmea450_next_line(datagram.data(), datagram.size(), &offset, &line, &error)) {
        if (error != DTN_NMEA_OK || !line.has_time) {
            refuse(Refusal::TagBlock);
            continue;
        }
        const std::string sfi(line.source);
        if (sfi == sources_.bridge) continue;  // the bridge's own commands, heard back on a shared group
        if (!admit(group, sfi, line.has_line_count, line.line_count)) continue;
        const std::string sentence(line.sentence, line.sentence_length);
        if (sfi == kPlantTickSfi) {
            const int64_t tick = tick_step(sentence);
            if (tick < 0)
                refuse(Refusal::Sentence);  // not a $PDTN,TCK marker: a malformed sentence (Rejection::Malformed)
            else
                marker = tick;
            continue;
        }
        dtn_nmea_sentence_t parsed{};
        if (dtn_nmea_parse(line.sentence, line.sentence_length, &parsed) == DTN_NMEA_OK &&
            dtn_nmea_channel_of(&parsed) != sources_.channel_of(sfi)) {
            refuse(Refusal::WrongChannel);  // e.g. the GNSS' SFI sending a heading
            continue;
        }
        if (dtn_nmea_read_sentence(&state_, &params_, line.sentence, line.sentence_length, line.time * 1000, &inputs,
                                   &counters_) != DTN_NMEA_OK)
            refuse(Refusal::Sentence);
    }
    return marker;
}

}  // namespace detune::sil::nmea450
