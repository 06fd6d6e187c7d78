// The bridge's side of the 61162-450 gateway for what it sends (docs/nmea.md,
// "SIL gateway"): after every cycle, from the bridge's SFI (bridge.nmea450.sfi),
// the rudder order as HTC on NAVD (where autopilots listen), the shaft-speed
// set-point as $PDTN,SSP on PROP, and on BAM1 an ALF for every alert whose state
// changed, ALC and HBT every kHeartbeatCycles (dtn_nmea_cycle_alerts, the target link's too); then the bridge's own
// lockstep marker $PDTN,TCK,<step> on each of the three groups, so that the plant reads exactly this cycle's datagrams
// whatever the timing. Every sentence is written by the firmware's writers (dtn_nmea_write_htc_rudder, _shaft_setpoint,
// _alf, _alc, _hbt).
#pragma once

#include "detune/bridge.h"
#include "detune/nmea_alert.h"
#include "nmea450/multicast_socket.hpp"
#include "nmea450/sources.hpp"

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace detune::sil::nmea450 {

// The groups the bridge sends on, in the order the plant reads them.
inline constexpr Group kCommandGroups[] = {Group::Navd, Group::Prop, Group::Bam1};
inline constexpr int kCommandGroupCount = 3;

class CommandGateway {
  public:
    // rudder_limit: the HTC's commanded rudder limit (rad, the heading loop's delta_max).
    // Throws ScenarioError (SFIs) or std::runtime_error (a socket).
    CommandGateway(const Scenario& scenario, uint16_t port_base, double rudder_limit);

    // This cycle's command and status (for the alerts), answering `step`. Throws
    // std::runtime_error if a datagram cannot be sent.
    void send(const dtn_bridge_command_t& command, const dtn_bridge_status_t& status, int64_t step, int64_t utime);

    // ALC and HBT go out every this many cycles (the first cycle included): 10 s at 10 Hz.
    static constexpr int64_t kHeartbeatCycles = 100;

  private:
    std::vector<std::string> alert_sentences(const dtn_bridge_status_t& status, int64_t utime);
    void send_lines(Group group, int64_t utime, const std::vector<std::string>& sentences);

    Sources sources_;
    double rudder_limit_;
    uint32_t heartbeat_interval_s_;  // HBT's, kHeartbeatCycles cycles (dtn_nmea_heartbeat_interval_s)
    dtn_nmea_alerts_t alerts_{};
    int64_t cycles_ = 0;
    uint32_t line_count_ = 0;  // n: of the bridge's source
    std::array<std::unique_ptr<MulticastSocket>, kCommandGroupCount> sockets_;
};

}  // namespace detune::sil::nmea450
