// The n: check of a 61162-450 listener (docs/nmea.md, listener checks): a line
// of a source is read only if its line count is ahead of the last one accepted
// from that source, by 1 to kMaxJump modulo 10^9 (n: wraps there; a jump of up
// to 100 lines is lines lost, not an attack). Unlike the LCM channels' SequenceGate,
// it never re-synchronises to a stream of lower numbers while the source is alive:
// on 61162-450 such a stream is what a replay of the source's own datagrams looks
// like (there is no authentication to tell them apart), and following it read
// every replayed line a second time. A source that restarted its count is taken
// again once nothing has been accepted from it for kSilence of the node's time
// (the plant's steps: deterministic): the first line after that is a new start,
// as the very first one is.
#pragma once

#include <cstdint>

namespace detune::sil::nmea450 {

class LineCountGate {
  public:
    static constexpr int64_t kModulus = 1000000000;  // n: has up to 9 digits
    static constexpr int64_t kMaxJump = 100;
    static constexpr int64_t kSilenceUs = 2000000;  // 2 s: above every sensor's period (GNSS 1 Hz)

    // `now_us`: the node's time (lockstep: the step's). True: read the line.
    bool accept(int64_t line_count, int64_t now_us);

  private:
    bool started_ = false;
    int64_t last_ = 0;
    int64_t accepted_us_ = 0;
};

}  // namespace detune::sil::nmea450
