// The ports of a run's 61162-450 groups (scenario key sensors.nmea450.ports).
// "standard": 61162-450's own, 60000 + the group address' last octet, what a
// real ship's equipment sends to and listens on. "auto": `detune sim` (and a run
// in one process) moves every group's port by one offset of its own, chosen from
// ports free on this host when the run starts, so two runs on one host never hear
// each other's datagrams (as run.lcm_url = "auto" does for LCM); nodes started by
// hand (`detune plant`, `detune bridge`) meet on the standard ports.
#pragma once

#include "nmea450/groups.hpp"

#include <cstdint>
#include <string>

namespace detune::sil::nmea450 {

// The base B of the run's ports (group port = B + last octet): kStandardPortBase for
// "standard" or a run of nodes started by hand (own_ports false); for "auto" with
// own_ports, a B whose every group port was free on this host. Throws
// std::runtime_error if no such B is found, std::invalid_argument on another value.
uint16_t run_port_base(const std::string& configured, bool own_ports);

}  // namespace detune::sil::nmea450
