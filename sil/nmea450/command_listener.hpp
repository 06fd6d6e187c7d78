// The plant's side of the bridge's commands over 61162-450 (docs/nmea.md, "SIL
// gateway"): the ship's actuators listen on NAVD (HTC), PROP ($PDTN,SSP) and
// BAM1 (the alerts, which a ship's alert management would show; here logged),
// and take a set-point only from the configured bridge SFI, in n: order, as
// sentences the firmware's parser accepts (dtn_nmea_parse and its field
// readers: the plant reuses the firmware's parser, not a second one). Lines of
// the plant's own sources (its sensors and DT0001, heard back on the shared
// groups) are skipped; any other source is refused and counted. On BRIDGE_CMD{k}
// take_step(k) reads each group up to the bridge's $PDTN,TCK of step k.
#pragma once

#include "log/event_log.hpp"
#include "nmea450/command_gateway.hpp"
#include "nmea450/multicast_socket.hpp"
#include "nmea450/sources.hpp"
#include "nodes/rejections.hpp"
#include "nmea450/line_count_gate.hpp"

#include "detune/nmea_sentence.h"

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

namespace detune::sil::nmea450 {

// The set-points last taken from the bridge (nullopt: none yet).
struct CommandedSetpoints {
    std::optional<double> rudder_angle;  // rad, the bridge's sign (positive to port)
    std::optional<double> shaft_speed;   // rev/s
};

class CommandListener {
  public:
    using Count = std::function<void(Rejection)>;
    // log may be null: every datagram read is logged on NMEA450_<GROUP>. Throws
    // ScenarioError (SFIs) or std::runtime_error (a socket).
    CommandListener(const Scenario& scenario, uint16_t port_base, EventLog* log, Count count);

    // Reads NAVD, PROP, BAM1 up to the bridge's marker of `step` (utime: the log's
    // time). False if a marker did not come within timeout_s (the set-points hold).
    bool take_step(int64_t step, int64_t utime, double timeout_s);

    const CommandedSetpoints& setpoints() const { return setpoints_; }
    int64_t alerts_heard() const { return alerts_heard_; }

  private:
    // The step of the bridge's marker if the datagram held one, else -1.
    int64_t read_datagram(Group group, const std::string& datagram);
    bool admit(const std::string& source, bool has_line_count, uint32_t line_count);
    void apply(const dtn_nmea_sentence_t& sentence);

    Sources sources_;
    EventLog* log_;
    Count count_;
    std::array<std::unique_ptr<MulticastSocket>, kCommandGroupCount> sockets_;
    LineCountGate line_gate_;  // n: of the bridge's source
    int64_t step_utime_ = 0;   // of the step being read: the n: gate's clock
    CommandedSetpoints setpoints_;
    int64_t alerts_heard_ = 0;
};

}  // namespace detune::sil::nmea450
