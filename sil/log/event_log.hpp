// The run's LCM event log, written by the node itself (not by a separate
// lcm-logger) so that nothing can be dropped and the log is deterministic:
// event timestamps are simulation time (us), events are in handling order.
#pragma once

#include <lcm/lcm-cpp.hpp>

#include <cstdint>
#include <memory>
#include <string>

namespace detune::sil {

class EventLog {
public:
    explicit EventLog(const std::string& path);  // throws std::runtime_error naming the path
    void write(const std::string& channel, int64_t utime, const void* data, int32_t size);
    int64_t events() const { return events_; }
    const std::string& path() const { return path_; }
    void flush();

private:
    std::string path_;
    std::unique_ptr<lcm::LogFile> file_;
    int64_t events_ = 0;
};

}  // namespace detune::sil
