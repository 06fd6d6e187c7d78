// Why a node refused a message, counted per reason. The first three are the
// bus's (the message never reached a decoder): traffic that is not of this run,
// which makes `detune sim` exit with kExitForeignTraffic unless
// run.tolerate_foreign. The rest are genuine messages the node would not act on.
#pragma once

#include <array>
#include <cstdint>
#include <string>

namespace detune::sil {

enum class Rejection : int {
    Unauthenticated,  // no envelope
    BadMac,           // the tag does not verify under the run key
    Replayed,         // a genuine message again, or sent before the receiving process started
    Malformed,        // does not decode exactly (fingerprint, size)
    ForeignSource,    // authenticated, but not from this node's partner (source id)
    Sequence,         // duplicate, reordered or an implausible jump (SequenceGate)
    WrongStep,        // lockstep: not the answer to the current tick
    InvalidValue,     // non-finite set-point, negative time, unsupported mode
};
inline constexpr int kRejectionReasons = 8;
inline constexpr int kForeignReasons = 3;  // Unauthenticated, BadMac, Replayed

inline const char* rejection_name(int reason) {
    static const char* const names[kRejectionReasons] = {"unauthenticated", "bad_mac",  "replayed",   "malformed",
                                                         "foreign_source",  "sequence", "wrong_step", "invalid_value"};
    return reason >= 0 && reason < kRejectionReasons ? names[reason] : "?";
}

struct RejectionCounts {
    std::array<int64_t, kRejectionReasons> by_reason{};

    void count(Rejection r) { ++by_reason[static_cast<size_t>(r)]; }
    int64_t total() const {
        int64_t n = 0;
        for (auto v : by_reason) n += v;
        return n;
    }
    int64_t foreign() const { return by_reason[0] + by_reason[1] + by_reason[2]; }
    int64_t operator[](Rejection r) const { return by_reason[static_cast<size_t>(r)]; }
};

}  // namespace detune::sil
