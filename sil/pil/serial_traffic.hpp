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

// PIL_SERIAL carries a direction's lines concatenated (each ends in LF) in a fixed array of
// `capacity` bytes, `length` of them used. Throws std::length_error naming `what` if the lines
// do not fit (the message's arrays are sized for the link's largest exchange).
void put_lines(const std::vector<std::string>& lines, uint8_t* bytes, size_t capacity, int32_t& length,
               const char* what);

// The lines of such an array, each up to and including its LF (bytes after the last LF, a cut
// line, are the last one); false if `length` is not within [0, capacity] (a malformed message).
bool get_lines(const uint8_t* bytes, size_t capacity, int32_t length, std::vector<std::string>& lines);

}  // namespace detune::sil::pil
