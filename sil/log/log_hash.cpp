#include "log/log_hash.hpp"

#include <stdexcept>

namespace detune::sil {

LogHash::LogHash() {
    if (sodium_init() < 0) throw std::runtime_error("libsodium cannot initialise (sodium_init failed)");
    crypto_generichash_init(&state_, nullptr, 0, log_format::kHashSize);
}

void LogHash::update(const uint8_t* data, size_t size) {
    crypto_generichash_update(&state_, data, size);
}

LogDigest LogHash::digest() const {
    // final() consumes the state: finish a copy, the stream goes on.
    crypto_generichash_state copy = state_;
    LogDigest d{};
    crypto_generichash_final(&copy, d.data(), d.size());
    return d;
}

}  // namespace detune::sil
