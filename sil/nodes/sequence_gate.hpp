// Sequence numbers that one message cannot poison (plant and bridge, every
// channel). A stream's expectation is the last accepted number; the next one is
// accepted when it lies in (last, last + max_jump]. Anything else -- a duplicate,
// an older number, or an implausible jump (a corrupt or forged 10^15) -- is held
// as suspect and never moves the expectation on its own. Suspects that form a
// consistent stream of their own (each within (previous, previous + max_jump])
// for `confirm` messages in a row become the new expectation: a source that
// restarted from a lower number, or resumed after losing more than max_jump
// messages, is re-accepted after `confirm` messages, and one stray number is
// forgotten as soon as the genuine stream goes on. The very first number of a
// stream is accepted as it comes (a node joining a run in progress meets numbers
// far from 0); a bad first one is outvoted the same way, after `confirm`.
#pragma once

#include <cstdint>

namespace detune::sil {

class SequenceGate {
  public:
    // Defaults: 100 messages is 5 s of the fastest stream (MRU at 20 Hz) lost in a
    // row; 3 consistent messages is 0.15 s of it, and what a reordering fault
    // (pairs swapped) can never produce.
    static constexpr int64_t kDefaultMaxJump = 100;
    static constexpr int kDefaultConfirm = 3;

    explicit SequenceGate(int64_t max_jump = kDefaultMaxJump, int confirm = kDefaultConfirm)
        : max_jump_(max_jump), confirm_(confirm) {}

    // True: accept `seq` (the expectation moves to it). False: refuse it (held as
    // suspect). Sequence numbers count from 0: a negative one is always refused.
    bool accept(int64_t seq);

    // Forget everything (a new session announced by the partner).
    void reset() { *this = SequenceGate(max_jump_, confirm_); }

    bool started() const { return started_; }
    int64_t last() const { return last_; }  // last accepted, -1 before the first

  private:
    // In unsigned arithmetic: a forged 2^63 - 1 must not overflow the difference.
    bool follows(int64_t previous, int64_t seq) const {
        return seq > previous &&
               static_cast<uint64_t>(seq) - static_cast<uint64_t>(previous) <= static_cast<uint64_t>(max_jump_);
    }

    int64_t max_jump_;
    int confirm_;
    bool started_ = false;
    int64_t last_ = -1;
    int64_t suspect_last_ = 0;  // the suspects' own stream
    int suspect_run_ = 0;
};

}  // namespace detune::sil
