// The 61162-450 listeners' n: check (sil/nmea450/line_count_gate.hpp): ahead by 1 to
// 100 modulo 10^9, never following a replayed stream of lower numbers while the
// source is alive, a new start after 2 s without an accepted line.
#include "nmea450/line_count_gate.hpp"

#include <catch2/catch.hpp>

using detune::sil::nmea450::LineCountGate;

TEST_CASE("nmea450 line count: a replayed stream is refused line by line however long it runs") {
    LineCountGate gate;
    CHECK(gate.accept(500, 0));  // the first as it comes
    int64_t refused = 0;
    for (int64_t n = 501; n <= 600; ++n) {
        CHECK(gate.accept(n, n * 1000));           // the genuine source, one line a ms
        refused += !gate.accept(n - 2, n * 1000);  // each of its lines again, two behind
        refused += !gate.accept(n - 1, n * 1000);
    }
    CHECK(refused == 200);  // SequenceGate would have followed three consistent replays
}

TEST_CASE("nmea450 line count: lost lines up to 100, the wrap at 10^9, jumps and silence") {
    LineCountGate gate;
    CHECK(gate.accept(999999990, 0));
    CHECK(gate.accept(5, 1000));           // 15 ahead across the wrap
    CHECK_FALSE(gate.accept(106, 2000));   // 101 ahead: an implausible jump
    CHECK(gate.accept(105, 2000));         // 100 ahead
    CHECK_FALSE(gate.accept(105, 3000));   // the same line again
    CHECK_FALSE(gate.accept(0, 2002000));  // a restarted source, 2.000 s after the last accepted line: not yet
    CHECK(gate.accept(0, 2003000));        // 2.001 s: a new start
    CHECK(gate.accept(1, 2004000));
    CHECK_FALSE(gate.accept(-1, 2005000));
    CHECK_FALSE(gate.accept(LineCountGate::kModulus, 2005000));
}
