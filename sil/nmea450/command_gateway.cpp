#include "nmea450/command_gateway.hpp"

#include "detune/nmea_encode.h"
#include "nmea450/datagram.hpp"
#include "nmea450/sensor_sentences.hpp"

#include <stdexcept>
#include <string>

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
      heartbeat_interval_s_(dtn_nmea_heartbeat_interval_s(static_cast<uint32_t>(kHeartbeatCycles),
                                                          1.0 / scenario.real("bridge.rate_hz"))) {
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

// The firmware's cycle of alert sentences (dtn_nmea_cycle_alerts), as the target's link writes them.
std::vector<std::string> CommandGateway::alert_sentences(const dtn_bridge_status_t& status, int64_t utime) {
    dtn_nmea_alert_lines_t lines;
    dtn_nmea_cycle_alerts(&alerts_, status.alarms, status.mode, utime, cycles_ % kHeartbeatCycles == 0,
                          heartbeat_interval_s_, "II", &lines);
    if (lines.failed != 0u)
        throw std::invalid_argument("nmea450 bridge: " + std::to_string(lines.failed) + " alert sentence(s) failed");
    std::vector<std::string> out;
    for (int i = 0; i < lines.count; ++i) out.emplace_back(lines.text[i], lines.length[static_cast<size_t>(i)]);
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
