#include "nodes/sequence_gate.hpp"

namespace detune::sil {

bool SequenceGate::accept(int64_t seq) {
    if (seq < 0) return false;
    if (!started_ || follows(last_, seq)) {
        started_ = true;
        last_ = seq;
        suspect_run_ = 0;
        return true;
    }
    suspect_run_ = suspect_run_ > 0 && follows(suspect_last_, seq) ? suspect_run_ + 1 : 1;
    suspect_last_ = seq;
    if (suspect_run_ < confirm_) return false;
    last_ = seq;  // the suspects are the stream now
    suspect_run_ = 0;
    return true;
}

}  // namespace detune::sil
