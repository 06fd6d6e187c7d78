// What went over the serial line in one cycle, both ways, and what the target
// said the cycle cost (its END): the PIL_SERIAL record of the log.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace detune::sil::pil {

struct SerialTraffic {
    int64_t cycle = -1;                    // n of the CYC (-1: the start-up exchange)
    std::vector<std::string> to_target;    // lines sent, CR LF included
    std::vector<std::string> from_target;  // lines received, CR LF included
    int64_t step_instructions = 0;         // END's counts (0 on host_link: no clock)
    int64_t cycle_instructions = 0;
};

}  // namespace detune::sil::pil
