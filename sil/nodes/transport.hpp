// Creating the LCM instance, with a clear message when multicast cannot work,
// and the transport address of a run.
#pragma once

#include <lcm/lcm-cpp.hpp>

#include <memory>
#include <string>

namespace detune::sil {

// Throws std::runtime_error explaining the fix (multicast route) if LCM cannot start.
std::unique_ptr<lcm::LCM> open_lcm(const std::string& url);

// The multicast group of Detune's runs, and the port of nodes started by hand.
inline constexpr const char* kMulticastGroup = "239.255.76.67";
inline constexpr int kFixedPort = 7667;

// run.lcm_url = "auto": `detune sim` gives every run a port of its own (a UDP
// port free on this host when the run starts, chosen by the kernel), so two
// runs never hear each other -- as ROS_DOMAIN_ID or PX4 SITL's instance do by
// hand; nodes started by hand meet on kFixedPort. Any other value is used as it is.
std::string run_lcm_url(const std::string& configured, bool own_port);
std::string fixed_lcm_url();

}  // namespace detune::sil
