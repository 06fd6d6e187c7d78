// Message authentication of the SIL bus: every message travels in an envelope
//
//   "DTN1" | sender boot id (8) | sender counter (8) | send time (8) | payload | tag (32)
//
// whose tag is HMAC-SHA-512-256 (libsodium crypto_auth) under the run key over
// the channel name, the header and the payload. The boot id is drawn afresh by
// every node instance, the counter rises by one per message it sends, and the
// send time is the host's monotonic clock, so a recorded genuine message is
// refused when it comes again: with a counter not above the last one seen from
// its sender, or sent before the receiving process started (a message from
// before a restart). Nothing is encrypted: the bus stays readable (lcm-spy, the
// log), it just cannot be written to without the key. The clock rule assumes
// both nodes on one host, which the SIL's ttl=0 transport guarantees.
#pragma once

#include "auth/run_key.hpp"

#include <sodium.h>

#include <chrono>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

namespace detune::sil {

enum class AuthVerdict {
    Accepted,
    OwnMessage,       // our own message looped back by the transport: not an error
    Unauthenticated,  // no envelope (too short, wrong magic)
    BadMac,           // an envelope whose tag does not verify under the run key
    Replayed,         // a genuine message seen before, or sent before this node started
};

class Authenticator {
  public:
    static constexpr size_t kHeaderBytes = 4 + 8 + 8 + 8;
    static constexpr size_t kTagBytes = 32;  // crypto_auth_BYTES
    static constexpr size_t kOverheadBytes = kHeaderBytes + kTagBytes;

    explicit Authenticator(const RunKey& key);
    // A node that counts as started at `start_ns` (steady clock): tests of the restart rule.
    Authenticator(const RunKey& key, int64_t start_ns);
    static int64_t now_ns();

    // A new boot id and counter: a node restarted in the same process (the bridge
    // of a memq run). The process's start time and what was heard stay: in one
    // process, messages queued across the restart are genuine, not replays.
    void reboot();

    // Envelope `payload` for `channel` into `out` (resized; reuse it to avoid allocation).
    void seal(const std::string& channel, const uint8_t* payload, size_t size, std::vector<uint8_t>& out);

    // Check an envelope; on Accepted, payload/payload_size point into `data`.
    AuthVerdict open(const std::string& channel, const uint8_t* data, size_t size, const uint8_t*& payload,
                     size_t& payload_size);

    uint64_t boot_id() const { return boot_id_; }

  private:
    using Clock = std::chrono::steady_clock;
    struct Peer {
        uint64_t last_counter = 0;
        int64_t last_seen = 0;  // our clock, ns: the least recently heard peer is forgotten first
    };
    static constexpr size_t kMaxPeers = 64;  // boot ids remembered (restarts in one run)

    void tag(const std::string& channel, const uint8_t* header_and_payload, size_t size, uint8_t* out) const;
    void remember(uint64_t boot, uint64_t counter);

    crypto_auth_hmacsha512256_state keyed_;  // the HMAC state after the key (never the key itself)
    uint64_t boot_id_ = 0;
    uint64_t counter_ = 0;
    int64_t start_ns_;  // the process's start
    std::unordered_map<uint64_t, Peer> peers_;
};

const char* auth_verdict_name(AuthVerdict v);

}  // namespace detune::sil
