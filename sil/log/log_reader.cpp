#include "log/log_reader.hpp"

#include "log/log_format.hpp"

#include <cstdio>

namespace detune::sil {
namespace {

uint64_t be(const uint8_t* p, int bytes) {
    uint64_t v = 0;
    for (int i = 0; i < bytes; ++i) v = (v << 8) | p[i];
    return v;
}

std::string hex(uint64_t v) {
    char s[24];
    std::snprintf(s, sizeof s, "0x%08llx", static_cast<unsigned long long>(v));
    return s;
}

}  // namespace

std::optional<LogFrame> LogReader::refuse(std::string what) {
    error_ = std::move(what);
    return std::nullopt;
}

std::optional<LogFrame> LogReader::next() {
    using namespace log_format;
    if (error_ || offset_ == size_) return std::nullopt;
    const size_t left = size_ - offset_;
    const uint8_t* p = data_ + offset_;
    // The sync word first: a file that is no log at all is told as such, not as a short header.
    if (left >= 4 && be(p, 4) != kSyncWord)
        return refuse("sync word " + hex(be(p, 4)) + ", expected " + hex(kSyncWord));
    if (left < kHeaderSize)
        return refuse("the log ends inside an event header (" + std::to_string(left) + " of " +
                      std::to_string(kHeaderSize) + " bytes)");
    LogFrame f;
    f.number = static_cast<int64_t>(be(p + 4, 8));
    f.utime = static_cast<int64_t>(be(p + 12, 8));
    const auto channel_length = static_cast<int32_t>(static_cast<uint32_t>(be(p + 20, 4)));
    f.size = static_cast<int32_t>(static_cast<uint32_t>(be(p + 24, 4)));
    if (f.number != frames_)
        return refuse("event number " + std::to_string(f.number) + ", expected " + std::to_string(frames_));
    if (channel_length < 1 || channel_length > kMaxChannelLength)
        return refuse("channel length " + std::to_string(channel_length) + " outside [1, " +
                      std::to_string(kMaxChannelLength) + "]");
    if (f.size < 0 || f.size > kMaxDataLength)
        return refuse("data length " + std::to_string(f.size) + " outside [0, " + std::to_string(kMaxDataLength) + "]");
    const uint64_t frame_size = kHeaderSize + static_cast<uint64_t>(channel_length) + static_cast<uint64_t>(f.size);
    if (frame_size > left)
        return refuse("the log ends inside the event (" + std::to_string(left) + " of its " +
                      std::to_string(frame_size) + " bytes)");
    const auto* channel = reinterpret_cast<const char*>(p + kHeaderSize);
    for (int32_t i = 0; i < channel_length; ++i)
        if (channel[i] < 0x21 || channel[i] > 0x7e)
            return refuse("channel name byte " + std::to_string(i) + " is " + hex(static_cast<uint8_t>(channel[i])) +
                          ", not printable ASCII");
    f.channel = std::string_view(channel, static_cast<size_t>(channel_length));
    f.data = p + kHeaderSize + channel_length;
    f.offset = offset_;
    f.end = offset_ + frame_size;
    offset_ = f.end;
    ++frames_;
    return f;
}

}  // namespace detune::sil
