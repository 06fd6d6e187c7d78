#include "nmea450/command_gateway.hpp"

#include "detune/nmea_encode.h"
#include "nmea450/datagram.hpp"
#include "nmea450/sensor_sentences.hpp"

#include <stdexcept>

namespace detune::sil::nmea450 {
namespace {

// One sentence from a firmware writer of the shape (buffer, capacity, &length, ...).
template <class Writer>
std::string written(const char* what, Writer&& writer) {
    char buffer[DTN_NMEA_MAX_LENGTH + 1];
    size_t length = 0;
    const dtn_nmea_error_t e = writer(buffer, sizeof buffer, &length);
    if (e != DTN_NMEA_OK)
        throw std::invalid_argument(std::string("nmea450 bridge: ") + what + ": " + dtn_nmea_error_name(e));
    return std::string(buffer, length);
}

}  // namespace

CommandGateway::CommandGateway(const Scenario& scenario, uint16_t port_base, double rudder_limit)
    : sources_(Sources::from(scenario)),
      rudder_limit_(rudder_limit),
      heartbeat_s_(static_cast<double>(kHeartbeatCycles) / scenario.real("bridge.rate_hz")) {
    dtn_nmea_alerts_init(&alerts_);
    for (int i = 0; i < kCommandGroupCount; ++i)
        sockets_[static_cast<size_t>(i)] =
            std::make_unique<MulticastSocket>(kCommandGroups[i], MulticastSocket::Role::Sender, port_base);
}

void CommandGateway::send_lines(Group group, int64_t utime, const std::vector<std::string>& sentences) {
    Datagram d;
    for (const auto& s : sentences) d.add_line(sources_.bridge, "", line_count_++ % 1000000000u, utime / 1000, s);
    for (int i = 0; i < kCommandGroupCount; ++i)
        if (kCommandGroups[i] == group) sockets_[static_cast<size_t>(i)]->send(d.bytes());
}

// ALF for each alert whose state changed this cycle; ALC (the active alerts) and HBT on heartbeat cycles.
std::vector<std::string> CommandGateway::alert_sentences(const dtn_bridge_status_t& status, int64_t utime) {
    std::vector<std::string> out;
    const uint32_t changed = dtn_nmea_alerts_update(&alerts_, status.alarms, status.mode, utime);
    for (int i = 0; i < DTN_NMEA_ALERT_COUNT; ++i)
        if ((changed >> i) & 1u)
            out.push_back(written(
                "ALF", [&](char* b, size_t c, size_t* n) { return dtn_nmea_write_alf(&alerts_, i, "II", b, c, n); }));
    if (cycles_ % kHeartbeatCycles == 0) {
        int pages = 1;
        for (int page = 0; page < pages; ++page)
            out.push_back(written("ALC", [&](char* b, size_t c, size_t* n) {
                return dtn_nmea_write_alc(&alerts_, page, "II", b, c, n, &pages);
            }));
        out.push_back(written("HBT", [&](char* b, size_t c, size_t* n) {
            return dtn_nmea_write_hbt(&alerts_, static_cast<uint32_t>(heartbeat_s_ + 0.5), "II", b, c, n);
        }));
    }
    return out;
}

void CommandGateway::send(const dtn_bridge_command_t& command, const dtn_bridge_status_t& status, int64_t step,
                          int64_t utime) {
    const std::string tick = tick_sentence(step);
    send_lines(Group::Navd, utime,
               {written("HTC",
                        [&](char* b, size_t c, size_t* n) {
                            return dtn_nmea_write_htc_rudder(b, c, n, "II", command.rudder_angle_setpoint,
                                                             static_cast<dtn_real_t>(rudder_limit_));
                        }),
                tick});
    send_lines(Group::Prop, utime,
               {written("$PDTN,SSP",
                        [&](char* b, size_t c, size_t* n) {
                            return dtn_nmea_write_shaft_setpoint(b, c, n, 0, command.shaft_speed_setpoint, true);
                        }),
                tick});
    std::vector<std::string> bam = alert_sentences(status, utime);
    bam.push_back(tick);
    send_lines(Group::Bam1, utime, bam);
    ++cycles_;
}

}  // namespace detune::sil::nmea450
