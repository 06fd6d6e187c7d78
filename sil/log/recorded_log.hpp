// A recorded event log, read whole into memory and verified (log_verifier.hpp)
// before anyone uses it: what `detune replay` and the tools' C++ side read.
// Only the part proven sound is handed out -- the whole log when it is
// complete, else the prefix up to its last verified integrity record.
#pragma once

#include "log/log_reader.hpp"
#include "log/log_verifier.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace detune::sil {

class RecordedLog {
  public:
    // Throws std::runtime_error naming the path if it cannot be read.
    explicit RecordedLog(const std::string& path);

    const std::string& path() const { return path_; }
    const LogVerification& verification() const { return verification_; }
    uint64_t size() const { return bytes_.size(); }

    // f(const LogFrame&) for every message of the sound part, in order
    // (integrity records are the log's own, not messages: skipped).
    template <class F>
    void for_each_sound_message(F&& f) const {
        LogReader reader(bytes_.data(), static_cast<size_t>(verification_.sound_end.offset));
        while (const auto frame = reader.next())
            if (!is_integrity_record(*frame)) f(*frame);
    }

    // "event #12, byte offset 3456, t = 1.250 s: ..." with the path in front, or "" if complete.
    std::string problem() const;

  private:
    static bool is_integrity_record(const LogFrame& frame);

    std::string path_;
    std::vector<uint8_t> bytes_;
    LogVerification verification_;
};

}  // namespace detune::sil
