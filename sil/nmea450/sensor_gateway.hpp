// The plant's side of the 61162-450 gateway (sensors.interface = "nmea450"):
// each sensor message the plant would publish on LCM (after the fault injector)
// becomes that sensor's sentences in one datagram from its SFI, sent to its
// group; every bridge-cycle step ends with a $PDTN,TCK datagram on every sensor
// group (the lockstep marker, docs/nmea.md). What is sent is logged byte for
// byte on NMEA450_<GROUP>, and the sample it was made from on its sensor
// channel (logged, not published), so tools read the log as any other.
#pragma once

#include "log/event_log.hpp"
#include "nmea450/multicast_socket.hpp"
#include "nmea450/sensor_sentences.hpp"
#include "nmea450/sources.hpp"
#include "nmea450/tangent_plane.hpp"

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace detune::sil::nmea450 {

class SensorGateway {
  public:
    // log may be null; port_base: the run's (port_base.hpp). Throws ScenarioError (bad
    // SFI) or std::runtime_error (a socket).
    SensorGateway(const Scenario& scenario, EventLog* log, uint16_t port_base);

    // One encoded sensor message of LCM channel `channel` (SENSOR_*); throws
    // std::logic_error on a channel that is not a sensor's or bytes that do not decode.
    void send(const std::string& channel, int64_t utime, const std::vector<uint8_t>& bytes);
    // The lockstep marker of `step` on every sensor group.
    void end_step(int64_t step, int64_t utime);

  private:
    void send_lines(Group group, const std::string& sfi, int64_t utime, const std::vector<std::string>& sentences);
    void log(const std::string& channel, int64_t utime, const void* data, size_t size);

    Sources sources_;
    TangentPlane plane_;
    SensorSentences compose_;
    EventLog* log_;
    std::array<std::unique_ptr<MulticastSocket>, kSensorGroups> sockets_;
    std::map<std::string, uint32_t> line_count_;  // n: per source
};

}  // namespace detune::sil::nmea450
