// A reader of LCM event logs that trusts nothing in them (lcm::LogFile
// believes every length it reads). It walks a log held in memory frame by
// frame and stops at the first frame that is not well formed -- a wrong sync
// word, a channel or data length out of bounds or past the end, an event
// number out of sequence -- saying what is wrong and at which byte offset.
// Every event it returns lies entirely inside the buffer.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace detune::sil {

struct LogFrame {
    int64_t number = 0;  // event number (= its index: checked)
    int64_t utime = 0;   // timestamp
    std::string_view channel;
    const uint8_t* data = nullptr;
    int32_t size = 0;
    uint64_t offset = 0;  // of the frame's sync word
    uint64_t end = 0;     // offset just past its data
};

class LogReader {
  public:
    LogReader(const uint8_t* data, size_t size) : data_(data), size_(size) {}
    // The next frame, or nothing: at the end of the log (at_end()) or at a
    // frame that is not well formed (error()).
    std::optional<LogFrame> next();
    bool at_end() const { return !error_ && offset_ == size_; }
    // What is wrong with the frame at error_offset(), e.g. "sync word 0xeda1da00, expected 0xeda1da01".
    const std::optional<std::string>& error() const { return error_; }
    uint64_t error_offset() const { return offset_; }
    int64_t frames_read() const { return frames_; }
    uint64_t offset() const { return offset_; }

  private:
    std::optional<LogFrame> refuse(std::string what);

    const uint8_t* data_;
    size_t size_;
    uint64_t offset_ = 0;
    int64_t frames_ = 0;
    std::optional<std::string> error_;
};

}  // namespace detune::sil
