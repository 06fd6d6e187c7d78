// The IEC 61162-450 transmission groups the SIL gateway uses (docs/nmea.md, "SIL
// gateway"): each group's multicast address and port (61162-450: port = 60000 +
// the address' last octet; a run may move the base, port_base.hpp) and which
// sensors the plant sends on it. The order of this table is the order in which
// the bridge hands a step's groups to the parser, which keeps lockstep
// deterministic.
#pragma once

#include "nodes/channels.hpp"

#include <cstdint>
#include <string>

namespace detune::sil::nmea450 {

enum class Group : int { Misc, Satd, Navd, Prop, Usr1, Bam1 };
inline constexpr int kGroups = 6;
inline constexpr int kSensorGroups = 5;  // Misc ... Usr1: those the plant's sensors use

struct GroupSpec {
    Group group;
    const char* name;    // as 61162-450 names it
    uint8_t last_octet;  // of 239.192.0.x
};

inline constexpr GroupSpec kGroupTable[kGroups] = {
    {Group::Misc, "MISC", 1}, {Group::Satd, "SATD", 3}, {Group::Navd, "NAVD", 4},
    {Group::Prop, "PROP", 8}, {Group::Usr1, "USR1", 9}, {Group::Bam1, "BAM1", 17},
};

inline const GroupSpec& spec(Group g) {
    return kGroupTable[static_cast<int>(g)];
}
// Host byte order: 239.192.0.x.
inline constexpr uint32_t address_of(const GroupSpec& g) {
    return (239u << 24) | (192u << 16) | g.last_octet;
}
// 61162-450's ports are 60000 + the last octet; a run with sensors.nmea450.ports = "auto"
// moves them all to another base of its own (port_base.hpp).
inline constexpr uint16_t kStandardPortBase = 60000;
inline constexpr uint16_t port_of(const GroupSpec& g, uint16_t base = kStandardPortBase) {
    return static_cast<uint16_t>(base + g.last_octet);
}

// The group each sensor channel's sentences travel on.
inline Group group_of(SensorChannel c) {
    switch (c) {
        case kMruChannel:
            return Group::Usr1;  // proprietary $PSXN: a user group
        case kGyroChannel:
            return Group::Satd;  // heading: HE talkers
        case kSpeedLogChannel:
            return Group::Navd;  // VW talkers
        case kGnssChannel:
            return Group::Navd;  // GP talkers
        case kShaftChannel:
            return Group::Prop;  // propulsion
        case kRudderChannel:
            return Group::Misc;  // no steering group exists
        default:
            return Group::Misc;
    }
}

// The log channel of a group's datagrams: NMEA450_<GROUP>.
inline std::string log_channel(Group g) {
    return std::string("NMEA450_") + spec(g).name;
}
// The group whose datagrams a log channel holds, or -1 (not an NMEA450_<GROUP> channel).
inline int group_of_log_channel(const std::string& channel) {
    for (const GroupSpec& g : kGroupTable)
        if (channel == log_channel(g.group)) return static_cast<int>(g.group);
    return -1;
}

}  // namespace detune::sil::nmea450
