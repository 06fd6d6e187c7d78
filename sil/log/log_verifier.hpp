// Does a log prove its integrity? verify_log() reads it with LogReader (every
// frame well formed, event numbers consecutive), recomputes the hash and the
// counts of every integrity record (checkpoints and the final one, see
// log/event_log.hpp), demands the final record as the last event, and checks
// that each RUN_CONFIG's scenario_hash is the FNV-1a 64 of its text. It
// reports the first problem in file order, with where the log breaks (event
// number, byte offset, simulation time), and the prefix that is proven sound:
// everything up to the last integrity record that verified.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

namespace detune::sil {

// A place in a log: an event, where it starts, and the simulation time of the
// last message at or before it.
struct LogPosition {
    int64_t event = 0;
    uint64_t offset = 0;
    int64_t utime = 0;
};

struct LogVerification {
    bool complete = false;                // nothing wrong: final record verified, nothing after it
    std::string problem;                  // empty if complete: what is wrong and where
    std::optional<LogPosition> break_at;  // where the log breaks (if not complete)
    int64_t events = 0;                   // well-formed events read (integrity records included)
    int64_t messages = 0;                 // of which messages
    int64_t verified_records = 0;         // integrity records that verified (final included)
    // The prefix proven by the last verified integrity record (the whole log if complete).
    LogPosition sound_end;  // offset = its size, event = its events, utime = its last message's
    int64_t sound_messages = 0;
};

LogVerification verify_log(const uint8_t* data, size_t size);

// "event #12, byte offset 3456, t = 1.250 s": how problems name a place.
std::string describe(const LogPosition& p);

}  // namespace detune::sil
