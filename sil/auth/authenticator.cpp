#include "auth/authenticator.hpp"

#include <sodium.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>

namespace detune::sil {
namespace {

constexpr uint8_t kMagic[4] = {'D', 'T', 'N', '1'};

void put_u64(uint8_t* p, uint64_t v) {
    for (int i = 7; i >= 0; --i, v >>= 8) p[i] = static_cast<uint8_t>(v & 0xffu);
}

uint64_t get_u64(const uint8_t* p) {
    uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v = (v << 8) | p[i];
    return v;
}

// When this process started (static initialisation, before main opens any socket):
// no message sent before it can be for this process's nodes.
const int64_t g_process_start_ns =
    std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();

}  // namespace

Authenticator::Authenticator(const RunKey& key) : Authenticator(key, g_process_start_ns) {}

Authenticator::Authenticator(const RunKey& key, int64_t start_ns) : start_ns_(start_ns) {
    static_assert(kTagBytes == crypto_auth_BYTES && kRunKeyBytes == crypto_auth_KEYBYTES);
    if (sodium_init() < 0) throw std::runtime_error("libsodium could not initialise");
    crypto_auth_hmacsha512256_init(&keyed_, key.data(), key.size());
    reboot();
}

void Authenticator::reboot() {
    randombytes_buf(&boot_id_, sizeof boot_id_);
    counter_ = 0;
}

int64_t Authenticator::now_ns() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count();
}

// The tag covers the channel name too: a genuine message moved to another channel fails.
void Authenticator::tag(const std::string& channel, const uint8_t* header_and_payload, size_t size,
                        uint8_t* out) const {
    crypto_auth_hmacsha512256_state state = keyed_;  // HMAC's keyed pads, hashed once in the constructor
    const uint8_t length = static_cast<uint8_t>(std::min<size_t>(channel.size(), 255));
    crypto_auth_hmacsha512256_update(&state, &length, 1);
    crypto_auth_hmacsha512256_update(&state, reinterpret_cast<const uint8_t*>(channel.data()), length);
    crypto_auth_hmacsha512256_update(&state, header_and_payload, size);
    crypto_auth_hmacsha512256_final(&state, out);
}

void Authenticator::seal(const std::string& channel, const uint8_t* payload, size_t size, std::vector<uint8_t>& out) {
    out.resize(size + kOverheadBytes);
    uint8_t* p = out.data();
    std::memcpy(p, kMagic, 4);
    put_u64(p + 4, boot_id_);
    put_u64(p + 12, ++counter_);
    put_u64(p + 20, static_cast<uint64_t>(now_ns()));
    if (size) std::memcpy(p + kHeaderBytes, payload, size);
    tag(channel, p, kHeaderBytes + size, p + kHeaderBytes + size);
}

AuthVerdict Authenticator::open(const std::string& channel, const uint8_t* data, size_t size, const uint8_t*& payload,
                                size_t& payload_size) {
    if (size < kOverheadBytes || std::memcmp(data, kMagic, 4) != 0) return AuthVerdict::Unauthenticated;
    const size_t body = size - kTagBytes;
    uint8_t expected[kTagBytes];
    tag(channel, data, body, expected);
    if (crypto_verify_32(expected, data + body) != 0) return AuthVerdict::BadMac;
    const uint64_t boot = get_u64(data + 4), counter = get_u64(data + 12);
    const int64_t sent = static_cast<int64_t>(get_u64(data + 20));
    if (boot == boot_id_) return AuthVerdict::OwnMessage;
    if (sent < start_ns_) return AuthVerdict::Replayed;  // from before this node started
    const auto peer = peers_.find(boot);
    if (peer != peers_.end() && counter <= peer->second.last_counter) return AuthVerdict::Replayed;
    remember(boot, counter);
    payload = data + kHeaderBytes;
    payload_size = body - kHeaderBytes;
    return AuthVerdict::Accepted;
}

void Authenticator::remember(uint64_t boot, uint64_t counter) {
    if (peers_.size() >= kMaxPeers && !peers_.count(boot)) {
        const auto oldest = std::min_element(peers_.begin(), peers_.end(), [](const auto& a, const auto& b) {
            return a.second.last_seen < b.second.last_seen;
        });
        peers_.erase(oldest);
    }
    peers_[boot] = Peer{counter, now_ns()};
}

const char* auth_verdict_name(AuthVerdict v) {
    switch (v) {
        case AuthVerdict::Accepted:
            return "accepted";
        case AuthVerdict::OwnMessage:
            return "own message";
        case AuthVerdict::Unauthenticated:
            return "unauthenticated";
        case AuthVerdict::BadMac:
            return "bad_mac";
        case AuthVerdict::Replayed:
            return "replayed";
    }
    return "?";
}

}  // namespace detune::sil
