// The running hash of a log's bytes: BLAKE2b-256 (libsodium's
// crypto_generichash, unkeyed). A log is hashed as it is written or read, and
// digest() gives the hash of every byte so far without ending the stream, so
// that each checkpoint covers the whole log before it.
#pragma once

#include "log/log_format.hpp"

#include <sodium.h>

#include <array>
#include <cstddef>
#include <cstdint>

namespace detune::sil {

using LogDigest = std::array<uint8_t, log_format::kHashSize>;

class LogHash {
  public:
    LogHash();  // throws std::runtime_error if libsodium cannot initialise
    void update(const uint8_t* data, size_t size);
    LogDigest digest() const;  // of everything updated so far

  private:
    crypto_generichash_state state_;
};

}  // namespace detune::sil
