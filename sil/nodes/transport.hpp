// Creating the LCM instance, with a clear message when multicast cannot work.
#pragma once

#include <lcm/lcm-cpp.hpp>

#include <memory>
#include <string>

namespace detune::sil {

// Throws std::runtime_error explaining the fix (multicast route) if LCM cannot start.
std::unique_ptr<lcm::LCM> open_lcm(const std::string& url);

}  // namespace detune::sil
