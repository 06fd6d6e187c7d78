// A node's view of LCM: publish (and log what it publishes), subscribe (and
// log what it handles). Every message a node sends is sealed in an
// authenticated envelope (auth/authenticator.hpp); every message it receives
// is opened first, and one that fails -- no envelope, a bad tag, a replay --
// is dropped and counted here, before any decoder or sequence logic sees it.
// The log holds the payloads (what the nodes saw, in order), never envelopes
// or the key.
#pragma once

#include "auth/authenticator.hpp"
#include "log/event_log.hpp"
#include "nodes/rejections.hpp"

#include <lcm/lcm-cpp.hpp>

#include <cstdint>
#include <functional>
#include <list>
#include <stdexcept>
#include <string>
#include <vector>

namespace detune::sil {

class Bus {
  public:
    using Handler = std::function<void(const lcm::ReceiveBuffer*, const std::string&)>;

    Bus(lcm::LCM& lcm, EventLog* log, const RunKey& key) : lcm_(lcm), log_(log), auth_(key) {}
    ~Bus();
    Bus(const Bus&) = delete;
    Bus& operator=(const Bus&) = delete;

    template <class Message>
    void publish(const char* channel, const Message& message) {
        const int size = message.getEncodedSize();
        buffer_.resize(static_cast<size_t>(size));
        if (message.encode(buffer_.data(), 0, size) != size)
            throw std::logic_error(std::string("encoding failed on ") + channel);
        publish_bytes(channel, message.utime, buffer_.data(), buffer_.size(), true);
    }

    // Publish (and log) bytes already encoded, e.g. a message held back by a fault.
    void publish_raw(const std::string& channel, int64_t utime, const std::vector<uint8_t>& bytes) {
        publish_bytes(channel, utime, bytes.data(), bytes.size(), true);
    }

    // Publish without logging (a repeated hello, whose copies would make the log timing-dependent).
    template <class Message>
    void publish_unlogged(const char* channel, const Message& message) {
        const auto bytes = encode(message);
        publish_bytes(channel, message.utime, bytes.data(), bytes.size(), false);
    }

    template <class Message>
    static std::vector<uint8_t> encode(const Message& message) {
        std::vector<uint8_t> bytes(static_cast<size_t>(message.getEncodedSize()));
        message.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
        return bytes;
    }

    // Authenticated messages on `channel` reach `handler` as their payload; the
    // subscription ends with the Bus (or unsubscribe()).
    lcm::Subscription* subscribe(const std::string& channel, Handler handler);
    template <class Node>
    lcm::Subscription* subscribe(const std::string& channel,
                                 void (Node::*method)(const lcm::ReceiveBuffer*, const std::string&), Node* node) {
        return subscribe(channel,
                         [node, method](const lcm::ReceiveBuffer* r, const std::string& c) { (node->*method)(r, c); });
    }
    void unsubscribe(lcm::Subscription* subscription);

    // Record a received (authenticated) message in the log (utime = the message's own utime).
    void record(const std::string& channel, int64_t utime, const lcm::ReceiveBuffer* rbuf) {
        if (log_) log_->write(channel, utime, rbuf->data, static_cast<int32_t>(rbuf->data_size));
    }

    // A node restarted in this process: a fresh boot id, no memory of its peers.
    void reboot() { auth_.reboot(); }

    // Refusals by reason: the bus's own (authentication) and the node's (count()).
    void count(Rejection r) { rejections_.count(r); }
    const RejectionCounts& rejections() const { return rejections_; }

    lcm::LCM& lcm() { return lcm_; }
    EventLog* log() { return log_; }

  private:
    struct Entry {
        Bus* bus;
        std::string channel;
        Handler handler;
        lcm::Subscription* subscription = nullptr;
    };
    static void on_raw(const lcm::ReceiveBuffer* rbuf, const std::string& channel, Entry* entry);
    void publish_bytes(const std::string& channel, int64_t utime, const uint8_t* data, size_t size, bool logged);

    lcm::LCM& lcm_;
    EventLog* log_;
    Authenticator auth_;
    RejectionCounts rejections_;
    std::list<Entry> entries_;              // stable addresses: LCM holds a pointer to each
    std::vector<uint8_t> buffer_, sealed_;  // reused: sized once per message size
};

// Decode a received message exactly: the whole buffer must be consumed.
template <class Message>
bool decode_exact(const lcm::ReceiveBuffer* rbuf, Message& out) {
    const int size = static_cast<int>(rbuf->data_size);
    return out.decode(rbuf->data, 0, size) == size;
}

}  // namespace detune::sil
