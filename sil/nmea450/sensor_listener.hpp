// The bridge's side of the 61162-450 gateway: it listens to the sensor groups
// and checks every datagram as a 61162-450 listener must (docs/nmea.md, "SIL
// gateway", listener checks) before the firmware's input path
// (dtn_nmea_read_sentence) sees a line; a refused line changes no sample and is
// counted by reason. In lockstep, take_step(k) reads each group, in the group
// table's order, up to the plant's $PDTN,TCK of step k, so a cycle holds exactly
// what the plant sent up to it, whatever the timing.
#pragma once

#include "detune/nmea_decode.h"
#include "detune/samples.h"
#include "nmea450/multicast_socket.hpp"
#include "nmea450/sources.hpp"
#include "nodes/rejections.hpp"
#include "nmea450/line_count_gate.hpp"

#include <array>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <string>

namespace detune::sil::nmea450 {

// Why the listener refused a line (or a datagram), before or in the firmware.
enum class Refusal : int { Header, TagBlock, NotWhitelisted, WrongChannel, LineCount, RateLimit, Sentence };
inline constexpr int kRefusals = 7;
const char* refusal_name(Refusal r);
// The bus's reason a refusal is reported under in status_t.rejected_by_reason.
Rejection rejection_of(Refusal r);

class SensorListener {
  public:
    using Count = std::function<void(Rejection)>;
    // live: open the sockets on the groups' ports of port_base (a run, port_base.hpp);
    // false: datagrams only through push() (replay). Throws ScenarioError (SFIs) or
    // std::runtime_error (a socket).
    SensorListener(const Scenario& scenario, bool live, Count count, uint16_t port_base = kStandardPortBase);

    // A datagram of `group` from elsewhere than the sockets (replay feeds the logged ones);
    // one of a group the listener does not hear (BAM1) is dropped, as the sockets would.
    void push(Group group, std::string datagram);
    // Reads every sensor group up to the plant's marker of `step` (at utime), applying
    // each accepted line to `inputs`. Throws std::runtime_error naming the group and the
    // step if a marker does not come within timeout_s of wall time.
    void take_step(int64_t step, int64_t utime, dtn_bridge_inputs_t& inputs, double timeout_s);

    const std::array<int64_t, kRefusals>& refusals() const { return refusals_; }
    const dtn_nmea_counters_t& counters() const { return counters_; }

  private:
    bool next_datagram(Group group, std::string& datagram, int timeout_ms);
    // Returns the step of the plant's marker if the datagram held one, else -1.
    int64_t read_datagram(Group group, const std::string& datagram, dtn_bridge_inputs_t& inputs);
    bool admit(Group group, const std::string& sfi, bool has_line_count, uint32_t line_count);
    void refuse(Refusal r);

    Sources sources_;
    dtn_nmea_decode_params_t params_{};
    dtn_nmea_decode_state_t state_{};
    dtn_nmea_counters_t counters_{};
    Count count_;
    std::array<std::unique_ptr<MulticastSocket>, kSensorGroups> sockets_;
    std::array<std::deque<std::string>, kSensorGroups> pushed_;
    std::map<std::string, LineCountGate> line_gates_;  // n: per source
    int64_t step_utime_ = 0;                           // of the step being read: the n: gates' clock
    std::map<std::string, int64_t> lines_this_cycle_;  // per source, for the rate limit
    std::map<std::string, int64_t> line_limit_;        // per source, lines per bridge cycle
    std::array<int64_t, kRefusals> refusals_{};
};

}  // namespace detune::sil::nmea450
