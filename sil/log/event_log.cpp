#include "event_log.hpp"

#include <filesystem>
#include <stdexcept>

namespace detune::sil {

EventLog::EventLog(const std::string& path) : path_(path) {
    const auto parent = std::filesystem::path(path).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent);
    file_ = std::make_unique<lcm::LogFile>(path, "w");
    if (!file_->good()) throw std::runtime_error(path + ": cannot open the event log for writing");
}

void EventLog::write(const std::string& channel, int64_t utime, const void* data, int32_t size) {
    lcm::LogEvent event;
    event.eventnum = events_;
    event.timestamp = utime;
    event.channel = channel;
    event.datalen = size;
    event.data = const_cast<void*>(data);  // LogFile::writeEvent takes a non-const event, it only reads it
    if (file_->writeEvent(&event) != 0) throw std::runtime_error(path_ + ": write failed (disk full?)");
    ++events_;
}

void EventLog::flush() { std::fflush(file_->getFilePtr()); }

}  // namespace detune::sil
