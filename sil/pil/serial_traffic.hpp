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

// PIL_SERIAL carries a direction's lines as one byte array, concatenated (each ends in LF).
std::vector<uint8_t> joined_lines(const std::vector<std::string>& lines);

// The lines of a PIL_SERIAL byte array, each up to and including its LF; bytes after the
// last LF (a cut line) are the last element.
std::vector<std::string> split_lines(const std::vector<uint8_t>& bytes);

}  // namespace detune::sil::pil
