#include "nmea450/sources.hpp"

#include "nmea450/datagram.hpp"

namespace detune::sil::nmea450 {

std::string sfi_key(int channel) {
    return std::string("sensors.nmea450.sfi.") + kSensorFaultNames[channel];
}

Sources Sources::from(const Scenario& scenario) {
    Sources s;
    for (int c = 0; c < kSensorChannels; ++c) {
        const std::string key = sfi_key(c);
        s.sensor[static_cast<size_t>(c)] = scenario.string(key);
        const std::string& sfi = s.sensor[static_cast<size_t>(c)];
        if (auto problem = sfi_problem(sfi); !problem.empty())
            throw ScenarioError(scenario.source() + ": '" + key + "' = \"" + sfi + "\": " + problem);
        if (sfi == kPlantTickSfi)
            throw ScenarioError(scenario.source() + ": '" + key + "' = \"" + sfi +
                                "\" is the plant's lockstep source; give the sensor another SFI");
        for (int d = 0; d < c; ++d)
            if (s.sensor[static_cast<size_t>(d)] == sfi)
                throw ScenarioError(scenario.source() + ": '" + key + "' = \"" + sfi + "\" is also '" + sfi_key(d) +
                                    "': every source needs an SFI of its own");
    }
    s.bridge = scenario.string("bridge.nmea450.sfi");
    const auto refuse = [&](const std::string& why) {
        throw ScenarioError(scenario.source() + ": 'bridge.nmea450.sfi' = \"" + s.bridge + "\": " + why);
    };
    if (auto problem = sfi_problem(s.bridge); !problem.empty()) refuse(problem);
    if (s.bridge == kPlantTickSfi) refuse("is the plant's lockstep source; give the bridge another SFI");
    if (const int c = s.channel_of(s.bridge); c >= 0)
        refuse("is also '" + sfi_key(c) + "': every source needs an SFI of its own");
    return s;
}

int Sources::channel_of(const std::string& sfi) const {
    for (int c = 0; c < kSensorChannels; ++c)
        if (sensor[static_cast<size_t>(c)] == sfi) return c;
    return -1;
}

}  // namespace detune::sil::nmea450
