// A node's view of LCM: publish (and log what it publishes), log what it
// receives. Every message a node sends or handles passes through here, so the
// log holds exactly what the nodes saw, in order.
#pragma once

#include "log/event_log.hpp"

#include <lcm/lcm-cpp.hpp>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace detune::sil {

class Bus {
public:
    Bus(lcm::LCM& lcm, EventLog* log) : lcm_(lcm), log_(log) {}

    template <class Message>
    void publish(const char* channel, const Message& message) {
        const int size = message.getEncodedSize();
        buffer_.resize(static_cast<size_t>(size));
        if (message.encode(buffer_.data(), 0, size) != size)
            throw std::logic_error(std::string("encoding failed on ") + channel);
        if (log_) log_->write(channel, message.utime, buffer_.data(), size);
        if (lcm_.publish(channel, buffer_.data(), static_cast<unsigned>(size)) != 0)
            throw std::runtime_error(std::string("LCM publish failed on ") + channel);
    }

    // Publish (and log) bytes already encoded, e.g. a message held back by a fault.
    void publish_raw(const std::string& channel, int64_t utime, const std::vector<uint8_t>& bytes) {
        if (log_) log_->write(channel, utime, bytes.data(), static_cast<int32_t>(bytes.size()));
        if (lcm_.publish(channel, bytes.data(), static_cast<unsigned>(bytes.size())) != 0)
            throw std::runtime_error("LCM publish failed on " + channel);
    }

    template <class Message>
    static std::vector<uint8_t> encode(const Message& message) {
        std::vector<uint8_t> bytes(static_cast<size_t>(message.getEncodedSize()));
        message.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
        return bytes;
    }

    // Record a received message in the log (utime = the message's own utime).
    void record(const std::string& channel, int64_t utime, const lcm::ReceiveBuffer* rbuf) {
        if (log_) log_->write(channel, utime, rbuf->data, static_cast<int32_t>(rbuf->data_size));
    }

    lcm::LCM& lcm() { return lcm_; }
    EventLog* log() { return log_; }

private:
    lcm::LCM& lcm_;
    EventLog* log_;
    std::vector<uint8_t> buffer_;  // reused: encode buffers are sized once per message size
};

// Decode a received message exactly: the whole buffer must be consumed.
template <class Message>
bool decode_exact(const lcm::ReceiveBuffer* rbuf, Message& out) {
    const int size = static_cast<int>(rbuf->data_size);
    return out.decode(rbuf->data, 0, size) == size;
}

}  // namespace detune::sil
