// The run's LCM event log, written by the node itself (not by a separate
// lcm-logger) so that nothing can be dropped and the log is deterministic:
// event timestamps are simulation time (us), events are in handling order.
//
// The bytes are LCM's event-log format (log/log_format.hpp), written through an
// OutputFile: every write is checked, and the log is under its real name only
// after close(), which appends the final integrity record and commits. A log
// never closed (an exception, a kill) stays `<path>.partial`. Every
// kCheckpointInterval messages a checkpoint record goes in, so that a reader
// can say where a damaged log breaks (log/log_verifier.hpp).
#pragma once

#include "log/log_hash.hpp"
#include "log/output_file.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace detune::sil {

class EventLog {
  public:
    explicit EventLog(const std::string& path);  // throws std::runtime_error naming the path
    // One message event. A failed write throws std::runtime_error naming the
    // file; a channel or size the format cannot hold is a std::logic_error.
    void write(const std::string& channel, int64_t utime, const void* data, int32_t size);
    // Messages written (integrity records not counted).
    int64_t events() const { return messages_; }
    const std::string& path() const { return file_.path(); }
    // Hand what is buffered to the operating system (checked).
    void flush() { file_.flush(); }
    // The final integrity record, then commit (flush, fsync, rename onto
    // path()). Idempotent; throws naming the file if any of it fails.
    void close();
    bool closed() const { return file_.committed(); }

  private:
    void write_frame(const std::string& channel, int64_t utime, const void* data, int32_t size);
    void write_integrity_record(bool final);

    OutputFile file_;
    LogHash hash_;
    int64_t frames_ = 0;    // every event: the next event number
    int64_t messages_ = 0;  // message events
    uint64_t bytes_ = 0;    // bytes written: the next event's offset
    int64_t last_utime_ = 0;
    std::vector<uint8_t> frame_;  // reused header + channel + data
};

}  // namespace detune::sil
