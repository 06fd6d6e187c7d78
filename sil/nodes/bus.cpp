#include "nodes/bus.hpp"

namespace detune::sil {

Bus::~Bus() {
    for (auto& e : entries_)
        if (e.subscription) lcm_.unsubscribe(e.subscription);
}

lcm::Subscription* Bus::subscribe(const std::string& channel, Handler handler) {
    entries_.push_back(Entry{this, channel, std::move(handler)});
    Entry* entry = &entries_.back();
    entry->subscription = lcm_.subscribeFunction(channel, &Bus::on_raw, entry);
    return entry->subscription;
}

void Bus::unsubscribe(lcm::Subscription* subscription) {
    for (auto it = entries_.begin(); it != entries_.end(); ++it)
        if (it->subscription == subscription) {
            lcm_.unsubscribe(subscription);
            entries_.erase(it);
            return;
        }
}

void Bus::on_raw(const lcm::ReceiveBuffer* rbuf, const std::string& channel, Entry* entry) {
    Bus& bus = *entry->bus;
    const uint8_t* payload = nullptr;
    size_t size = 0;
    switch (bus.auth_.open(channel, static_cast<const uint8_t*>(rbuf->data), rbuf->data_size, payload, size)) {
        case AuthVerdict::Accepted:
            break;
        case AuthVerdict::OwnMessage:
            return;
        case AuthVerdict::Unauthenticated:
            bus.count(Rejection::Unauthenticated);
            return;
        case AuthVerdict::BadMac:
            bus.count(Rejection::BadMac);
            return;
        case AuthVerdict::Replayed:
            bus.count(Rejection::Replayed);
            return;
    }
    lcm::ReceiveBuffer inner{};
    inner.data = const_cast<uint8_t*>(payload);  // ReceiveBuffer's field is non-const; handlers only read
    inner.data_size = static_cast<uint32_t>(size);
    inner.recv_utime = rbuf->recv_utime;
    entry->handler(&inner, channel);
}

void Bus::publish_bytes(const std::string& channel, int64_t utime, const uint8_t* data, size_t size, bool logged) {
    if (logged && log_) log_->write(channel, utime, data, static_cast<int32_t>(size));
    auth_.seal(channel, data, size, sealed_);
    if (lcm_.publish(channel, sealed_.data(), static_cast<unsigned>(sealed_.size())) != 0)
        throw std::runtime_error("LCM publish failed on " + channel);
}

}  // namespace detune::sil
