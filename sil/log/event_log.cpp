#include "log/event_log.hpp"

#include "log/log_format.hpp"

#include <detune/log_integrity_t.hpp>

#include <algorithm>
#include <stdexcept>

namespace detune::sil {
namespace {

void put_be(std::vector<uint8_t>& out, uint64_t value, int bytes) {
    for (int i = bytes - 1; i >= 0; --i) out.push_back(static_cast<uint8_t>(value >> (8 * i)));
}

}  // namespace

EventLog::EventLog(const std::string& path) : file_(path) {}

void EventLog::write_frame(const std::string& channel, int64_t utime, const void* data, int32_t size) {
    // Never write what log_reader would refuse as damaged.
    const auto channel_length = static_cast<int32_t>(channel.size());
    if (channel_length < 1 || channel_length > log_format::kMaxChannelLength)
        throw std::logic_error(file_.path() + ": channel name '" + channel + "' is not 1 to 63 bytes long");
    if (size < 0 || size > log_format::kMaxDataLength)
        throw std::logic_error(file_.path() + ": a " + std::to_string(size) + "-byte message on " + channel +
                               " does not fit a log event (at most 1 MiB)");
    frame_.clear();
    put_be(frame_, log_format::kSyncWord, 4);
    put_be(frame_, static_cast<uint64_t>(frames_), 8);
    put_be(frame_, static_cast<uint64_t>(utime), 8);
    put_be(frame_, static_cast<uint32_t>(channel_length), 4);
    put_be(frame_, static_cast<uint32_t>(size), 4);
    frame_.insert(frame_.end(), channel.begin(), channel.end());
    const auto* bytes = static_cast<const uint8_t*>(data);
    frame_.insert(frame_.end(), bytes, bytes + size);
    file_.write(frame_.data(), frame_.size());
    hash_.update(frame_.data(), frame_.size());
    ++frames_;
    bytes_ += frame_.size();
    last_utime_ = utime;
}

void EventLog::write(const std::string& channel, int64_t utime, const void* data, int32_t size) {
    if (file_.committed()) throw std::logic_error(file_.path() + ": write after close");
    write_frame(channel, utime, data, size);
    ++messages_;
    if (messages_ % log_format::kCheckpointInterval == 0) write_integrity_record(false);
}

void EventLog::write_integrity_record(bool final) {
    detune::log_integrity_t record{};
    record.utime = last_utime_;
    record.events = frames_;
    record.messages = messages_;
    record.bytes = static_cast<int64_t>(bytes_);
    const LogDigest digest = hash_.digest();
    std::copy(digest.begin(), digest.end(), reinterpret_cast<uint8_t*>(record.hash));
    record.final = final;
    std::vector<uint8_t> payload(static_cast<size_t>(record.getEncodedSize()));
    record.encode(payload.data(), 0, static_cast<int>(payload.size()));
    write_frame(log_format::kIntegrityChannel, last_utime_, payload.data(), static_cast<int32_t>(payload.size()));
}

void EventLog::close() {
    if (file_.committed()) return;
    write_integrity_record(true);
    file_.commit();
}

}  // namespace detune::sil
