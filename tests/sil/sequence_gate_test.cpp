// SequenceGate: no single sequence number moves the expectation; a restart or a
// long loss is re-accepted after `confirm` consistent numbers (sil/nodes/sequence_gate.hpp).
#include "nodes/sequence_gate.hpp"

#include <catch2/catch.hpp>

#include <cstdint>
#include <limits>

using detune::sil::SequenceGate;

TEST_CASE("sequence gate: in order, duplicates and reordering") {
    SequenceGate g;  // max jump 100, confirm 3
    CHECK(g.accept(0));
    CHECK(g.accept(1));
    CHECK_FALSE(g.accept(1));  // duplicate
    CHECK(g.accept(3));        // one lost: a gap within the jump bound
    CHECK_FALSE(g.accept(2));  // the older of a swapped pair
    CHECK(g.accept(4));
    CHECK(g.last() == 4);
    CHECK(g.accept(104));       // exactly max_jump ahead: still plausible
    CHECK_FALSE(g.accept(-1));  // never a negative number
}

TEST_CASE("sequence gate: one huge number cannot poison the stream") {
    SequenceGate g;
    for (int64_t s = 0; s <= 10; ++s) REQUIRE(g.accept(s));
    CHECK_FALSE(g.accept(1000000000000000));                     // 10^15, forged or corrupt: held as suspect
    CHECK(g.last() == 10);                                       // the expectation did not move
    for (int64_t s = 11; s <= 30; ++s) CHECK(g.accept(s));       // every genuine one after it is taken
    CHECK_FALSE(g.accept(std::numeric_limits<int64_t>::max()));  // no overflow in the difference
    CHECK(g.accept(31));
}

TEST_CASE("sequence gate: a restart from a lower number is re-accepted after 3 in a row") {
    SequenceGate g;
    for (int64_t s = 0; s <= 500; ++s) REQUIRE(g.accept(s));
    CHECK_FALSE(g.accept(0));  // the restarted source: suspect 1
    CHECK_FALSE(g.accept(1));  // suspect 2
    CHECK(g.accept(2));        // 3 consistent: the new stream is the expectation
    CHECK(g.last() == 2);
    CHECK(g.accept(3));
    CHECK_FALSE(g.accept(501));  // the old stream is now the suspect one
}

TEST_CASE("sequence gate: a loss longer than max_jump is re-accepted after 3 in a row") {
    SequenceGate g(100, 3);
    REQUIRE(g.accept(0));
    CHECK_FALSE(g.accept(1000));
    CHECK_FALSE(g.accept(1001));
    CHECK(g.accept(1002));
    // Suspects that do not follow each other never confirm: a reordering fault or noise.
    SequenceGate h(100, 3);
    REQUIRE(h.accept(50));
    for (int64_t s : {5000, 9000, 13000, 17000}) CHECK_FALSE(h.accept(s));
    CHECK(h.last() == 50);
    // A genuine number between suspects resets their count.
    SequenceGate k(100, 3);
    REQUIRE(k.accept(10));
    CHECK_FALSE(k.accept(900));
    CHECK_FALSE(k.accept(901));
    CHECK(k.accept(11));
    CHECK_FALSE(k.accept(902));  // a new suspect run of 1, not 3
    CHECK(k.last() == 11);
}

TEST_CASE("sequence gate: the first number is taken as it comes, a bad first one outvoted") {
    SequenceGate g;
    CHECK(g.accept(7000));  // a bridge joining a run in progress
    CHECK(g.accept(7001));
    SequenceGate bad;
    CHECK(bad.accept(1000000000000000));
    CHECK_FALSE(bad.accept(0));
    CHECK_FALSE(bad.accept(1));
    CHECK(bad.accept(2));
    CHECK(bad.last() == 2);
}
