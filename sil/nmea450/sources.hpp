// Who sends what on the 61162-450 groups (docs/nmea.md, "SIL gateway"): the SFI
// of each simulated sensor (scenario keys sensors.nmea450.sfi.*) and of the
// plant's lockstep marker. The plant sends from these; the bridge's whitelist is
// made of the same table, so the two can never disagree.
#pragma once

#include "nodes/channels.hpp"
#include "scenario/scenario.hpp"

#include <array>
#include <string>

namespace detune::sil::nmea450 {

// The plant's own source: the $PDTN,TCK lockstep marker, nothing else.
inline constexpr const char* kPlantTickSfi = "DT0001";

struct Sources {
    std::array<std::string, kSensorChannels> sensor;  // SFI per sensor channel
    std::string bridge;                               // the bridge's SFI (bridge.nmea450.sfi): its commands and alerts

    // From the scenario; throws ScenarioError naming the key if an SFI is malformed
    // or two sources (the plant's DT0001 and the bridge included) share one.
    static Sources from(const Scenario& scenario);
    // The channel `sfi` is configured for, or -1 (not a sensor of this ship).
    int channel_of(const std::string& sfi) const;
};

// The scenario key of a channel's SFI: sensors.nmea450.sfi.<fault name>.
std::string sfi_key(int channel);

}  // namespace detune::sil::nmea450
