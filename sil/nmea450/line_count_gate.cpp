#include "nmea450/line_count_gate.hpp"

namespace detune::sil::nmea450 {

bool LineCountGate::accept(int64_t line_count, int64_t now_us) {
    if (line_count < 0 || line_count >= kModulus) return false;
    const int64_t ahead = ((line_count - last_) % kModulus + kModulus) % kModulus;
    const bool fresh_start = !started_ || now_us - accepted_us_ > kSilenceUs;
    if (!fresh_start && (ahead < 1 || ahead > kMaxJump)) return false;
    started_ = true;
    last_ = line_count;
    accepted_us_ = now_us;
    return true;
}

}  // namespace detune::sil::nmea450
