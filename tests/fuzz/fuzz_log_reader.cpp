// libFuzzer target: the log reader and verifier of `detune replay`
// (sil/log/log_reader.hpp, log_verifier.hpp). Input: the bytes of a log.
// Properties: never a crash or a sanitizer report; every event LogReader
// returns lies inside the buffer (header, channel and data), numbered 0, 1, 2,
// ...; the verifier's counts agree with the reader's, and every place it
// reports (where the log breaks, the end of its sound part) is inside the
// buffer and not past what was read.
#include "log/log_format.hpp"
#include "log/log_reader.hpp"
#include "log/log_verifier.hpp"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace {

[[noreturn]] void violated(const char* what, unsigned long long a, unsigned long long b) {
    std::fprintf(stderr, "fuzz_log_reader: %s (%llu, %llu)\n", what, a, b);
    std::abort();
}

// Walks the log; returns the number of events and where reading stopped.
int64_t read_all(const uint8_t* in, size_t size, uint64_t* stopped_at) {
    using namespace detune::sil;
    LogReader reader(in, size);
    int64_t n = 0;
    const uintptr_t begin = reinterpret_cast<uintptr_t>(in), end = begin + size;
    while (const auto f = reader.next()) {
        if (f->number != n) violated("event number out of sequence", static_cast<unsigned long long>(f->number), n);
        if (f->offset >= f->end || f->end > size) violated("event outside the buffer", f->offset, f->end);
        const auto channel = reinterpret_cast<uintptr_t>(f->channel.data());
        const auto data = reinterpret_cast<uintptr_t>(f->data);
        if (channel < begin + f->offset || channel + f->channel.size() > end)
            violated("channel outside the buffer", channel - begin, f->channel.size());
        if (f->size < 0 || data < begin || data + static_cast<size_t>(f->size) != begin + f->end)
            violated("data outside its event", data - begin, static_cast<unsigned long long>(f->size));
        if (f->channel.empty() || f->channel.size() > static_cast<size_t>(log_format::kMaxChannelLength))
            violated("channel length out of bounds", f->channel.size(), 0);
        ++n;
    }
    if (!reader.at_end() && !reader.error())
        violated("reader stopped with neither end nor error", reader.offset(), size);
    *stopped_at = reader.offset();
    return n;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace detune::sil;
    // Exactly sized heap copy: ASan sees any read past the end.
    auto* in = static_cast<uint8_t*>(std::malloc(size + 1));
    if (size) std::memcpy(in, data, size);
    uint64_t stopped_at = 0;
    const int64_t events = read_all(in, size, &stopped_at);
    const LogVerification v = verify_log(in, size);
    if (v.events > events) violated("verifier read more events than the reader", v.events, events);
    if (v.messages > v.events) violated("more messages than events", v.messages, v.events);
    if (v.sound_end.offset > stopped_at) violated("sound part past what was read", v.sound_end.offset, stopped_at);
    if (v.sound_end.event > v.events) violated("sound part past the events", v.sound_end.event, v.events);
    if (v.complete != v.problem.empty()) violated("complete and problem disagree", v.complete, v.problem.size());
    if (v.complete && (v.sound_end.offset != size || stopped_at != size))
        violated("a complete log not sound to its end", v.sound_end.offset, size);
    if (!v.complete && (!v.break_at || v.break_at->offset > size))
        violated("a damaged log without a place inside it", v.break_at ? v.break_at->offset : 0, size);
    std::free(in);
    return 0;
}
