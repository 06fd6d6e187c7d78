// libFuzzer target: every LCM decoder of the nodes (the C++ bindings lcm-gen
// makes of sil/lcmtypes/*.lcm). Input: byte 0 picks the type (low bits, mod
// the number of types) and whether the type's correct 8-byte fingerprint is
// put in front of the rest (bit 7: so that the fuzzer explores the bodies,
// not only the fingerprint check); the rest is the message. Property: decode
// either fails (< 0), or it consumed n bytes and encoding the decoded message
// gives exactly those n bytes back (no field decoded into something else, no
// read past the input -- ASan would see it).
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "lcm_types_all.hpp"

namespace {

template <class T>
void roundtrip(const std::uint8_t* data, std::size_t size, bool with_hash) {
    std::vector<std::uint8_t> buf;
    if (with_hash) {
        const std::int64_t h = T::getHash();
        for (int i = 7; i >= 0; --i) buf.push_back(static_cast<std::uint8_t>(static_cast<std::uint64_t>(h) >> (8 * i)));
    }
    buf.insert(buf.end(), data, data + size);
    // Exactly sized copy on the heap, so that ASan catches any read past it.
    auto* in = static_cast<std::uint8_t*>(std::malloc(buf.size() + 1));
    if (!buf.empty()) std::memcpy(in, buf.data(), buf.size());
    T* msg = new T();  // run_config_t is 16 KiB: not on the fuzzer's stack
    const int n = msg->decode(in, 0, static_cast<int>(buf.size()));
    if (n >= 0) {
        if (static_cast<std::size_t>(n) > buf.size()) {
            std::fprintf(stderr, "%s: decode consumed %d of %zu bytes\n", T::getTypeName(), n, buf.size());
            std::abort();
        }
        const int size_enc = msg->getEncodedSize();
        std::vector<std::uint8_t> out(static_cast<std::size_t>(size_enc));
        const int m = msg->encode(out.data(), 0, size_enc);
        if (m != n || std::memcmp(out.data(), in, static_cast<std::size_t>(n)) != 0) {
            std::fprintf(stderr, "%s: decoded %d bytes re-encode to %d different bytes\n", T::getTypeName(), n, m);
            std::abort();
        }
    }
    delete msg;
    std::free(in);
}

using Fn = void (*)(const std::uint8_t*, std::size_t, bool);
#define DTN_FUZZ_ENTRY(name) &roundtrip<detune::name>,
const Fn kTypes[] = {DTN_FUZZ_LCM_TYPES(DTN_FUZZ_ENTRY)};
constexpr std::size_t kCount = sizeof kTypes / sizeof kTypes[0];

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size < 1) return 0;
    const std::uint8_t sel = data[0];
    kTypes[(sel & 0x7f) % kCount](data + 1, size - 1, (sel & 0x80) != 0);
    return 0;
}
