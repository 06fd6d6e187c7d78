// The serial link's configuration block and output record (link_config.h, link.h;
// docs/pil.md): sizes, the layout id, the round trip bit for bit, every refusal.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "detune/checkpoint.h"
#include "detune/link.h"
#include "link_test_util.hpp"

#include "../../firmware/src/link/config_fields.h"

namespace {

// Counts of the table's scalars by kind (config_fields.h, as the layout test finds them).
#define COUNT_REAL(path, count) +(count)
#define COUNT_ZERO(path, count) +0
#define COUNT_NO_ENUM(path, count, type, last) +0
#define COUNT_ENUM(path, count, type, last) +(count)
constexpr int kReals = 0 DTN_LINK_CONFIG_FIELDS(COUNT_REAL, COUNT_NO_ENUM, COUNT_ZERO, COUNT_ZERO, COUNT_ZERO);
constexpr int kEnums = 0 DTN_LINK_CONFIG_FIELDS(COUNT_ZERO, COUNT_ENUM, COUNT_ZERO, COUNT_ZERO, COUNT_ZERO);
constexpr int kI32 = 0 DTN_LINK_CONFIG_FIELDS(COUNT_ZERO, COUNT_NO_ENUM, COUNT_REAL, COUNT_ZERO, COUNT_ZERO);
constexpr int kU32 = 0 DTN_LINK_CONFIG_FIELDS(COUNT_ZERO, COUNT_NO_ENUM, COUNT_ZERO, COUNT_REAL, COUNT_ZERO);
constexpr int kBools = 0 DTN_LINK_CONFIG_FIELDS(COUNT_ZERO, COUNT_NO_ENUM, COUNT_ZERO, COUNT_ZERO, COUNT_REAL);

// Every scalar set at random: reals any finite bit pattern (subnormals, -0 included), enums any
// of their kinds, integers any value, bools either.
dtn_link_config_t random_config(std::mt19937_64& rng) {
    dtn_link_config_t c = linktest::default_config();
    auto real = [&rng]() {
        for (;;) {
            const uint64_t bits = rng();
            double d;
            std::memcpy(&d, &bits, sizeof d);
            if (std::isfinite(d)) return d;
        }
    };
#define RANDOM_REAL(path, count) \
    for (int i = 0; i < (count); ++i) (&c.path)[i] = real();
#define RANDOM_ENUM(path, count, type, last) \
    for (int i = 0; i < (count); ++i) (&c.path)[i] = static_cast<type>(rng() % (static_cast<uint64_t>(last) + 1u));
#define RANDOM_I32(path, count) \
    for (int i = 0; i < (count); ++i) (&c.path)[i] = static_cast<int32_t>(static_cast<uint32_t>(rng()));
#define RANDOM_U32(path, count) \
    for (int i = 0; i < (count); ++i) (&c.path)[i] = static_cast<uint32_t>(rng());
#define RANDOM_BOOL(path, count) \
    for (int i = 0; i < (count); ++i) (&c.path)[i] = (rng() & 1u) != 0u;
    DTN_LINK_CONFIG_FIELDS(RANDOM_REAL, RANDOM_ENUM, RANDOM_I32, RANDOM_U32, RANDOM_BOOL)
    return c;
}

// The fields of a and b that differ (bit for bit), by name.
std::vector<std::string> differences(const dtn_link_config_t& a, const dtn_link_config_t& b) {
    std::vector<std::string> out;
#define SAME(path, count)                                                         \
    for (int i = 0; i < (count); ++i)                                             \
        if (std::memcmp(&(&a.path)[i], &(&b.path)[i], sizeof((&a.path)[0])) != 0) \
            out.push_back(#path "+" + std::to_string(i));
#define SAME_ENUM(path, count, type, last) SAME(path, count)
    DTN_LINK_CONFIG_FIELDS(SAME, SAME_ENUM, SAME, SAME, SAME)
    return out;
}

uint32_t le32(const std::vector<uint8_t>& b, size_t at) {
    return static_cast<uint32_t>(b[at]) | static_cast<uint32_t>(b[at + 1]) << 8 |
           static_cast<uint32_t>(b[at + 2]) << 16 | static_cast<uint32_t>(b[at + 3]) << 24;
}
void put32(std::vector<uint8_t>& b, size_t at, uint32_t v) {
    for (int i = 0; i < 4; ++i) b[at + static_cast<size_t>(i)] = static_cast<uint8_t>(v >> (8 * i));
}
// The CRC made right again after an edit (so that the check after it is what refuses).
void fix_crc(std::vector<uint8_t>& b) {
    put32(b, b.size() - 4, dtn_checkpoint_crc32(b.data(), b.size() - 4));
}

// Byte offset of a field in the block: the header and the sizes of the rows before it.
size_t block_offset_of(const char* name) {
    size_t at = DTN_LINK_CONFIG_HEADER;
    bool found = false;
#define OFFSET_OF(path, count, bytes)                          \
    if (!found && std::strcmp(#path, name) == 0) found = true; \
    if (!found) at += (bytes) * static_cast<size_t>(count);
#define OFFSET_REAL(path, count) OFFSET_OF(path, count, 8u)
#define OFFSET_ENUM(path, count, type, last) OFFSET_OF(path, count, 4u)
#define OFFSET_WORD(path, count) OFFSET_OF(path, count, 4u)
#define OFFSET_BOOL(path, count) OFFSET_OF(path, count, 1u)
    DTN_LINK_CONFIG_FIELDS(OFFSET_REAL, OFFSET_ENUM, OFFSET_WORD, OFFSET_WORD, OFFSET_BOOL)
    REQUIRE(found);
    return at;
}

}  // namespace

TEST_CASE("link config: the block's size is its header, every field's bytes and the CRC") {
    // 458 scalars of dtn_link_config_t (the layout test): 436 reals, 9 enums, 5 int32, 2 uint32, 6 bools.
    CHECK(kReals == 436);
    CHECK(kEnums == 9);
    CHECK(kI32 == 5);
    CHECK(kU32 == 2);
    CHECK(kBools == 6);
    CHECK(dtn_link_config_size() == 16u + 436u * 8u + 16u * 4u + 6u + 4u);  // 3578 bytes
    CHECK(dtn_link_config_size() <= DTN_LINK_CONFIG_MAX);
    const auto block = linktest::encoded(linktest::default_config());
    REQUIRE(block.size() == dtn_link_config_size());
    CHECK(le32(block, 0) == DTN_LINK_CONFIG_MAGIC);
    CHECK(le32(block, 4) == DTN_LINK_CONFIG_VERSION);
    CHECK(le32(block, 8) == dtn_link_config_layout_id());
    CHECK(le32(block, 12) == block.size() - 20u);
    CHECK(le32(block, block.size() - 4) == dtn_checkpoint_crc32(block.data(), block.size() - 4));
    uint8_t small[16];
    const dtn_link_config_t config = linktest::default_config();
    CHECK(dtn_link_config_encode(&config, small, sizeof small) == 0u);
}

TEST_CASE("link config: the layout id is FNV-1a 32 of every row's name, kind letter and count") {
    uint32_t h = 2166136261u;
    auto add = [&h](uint8_t byte) { h = (h ^ byte) * 16777619u; };
#define HASH_ROW(path, count, kind)                                             \
    for (const char* c = #path; *c != '\0'; ++c) add(static_cast<uint8_t>(*c)); \
    add(static_cast<uint8_t>(kind));                                            \
    for (int b = 0; b < 4; ++b) add(static_cast<uint8_t>(static_cast<uint32_t>(count) >> (8 * b)));
#define HASH_REAL(path, count) HASH_ROW(path, count, 'R')
#define HASH_ENUM(path, count, type, last) HASH_ROW(path, count, 'E')
#define HASH_I32(path, count) HASH_ROW(path, count, 'I')
#define HASH_U32(path, count) HASH_ROW(path, count, 'U')
#define HASH_BOOL(path, count) HASH_ROW(path, count, 'B')
    DTN_LINK_CONFIG_FIELDS(HASH_REAL, HASH_ENUM, HASH_I32, HASH_U32, HASH_BOOL)
    CHECK(dtn_link_config_layout_id() == h);
}

TEST_CASE("link config: random configurations round-trip bit for bit") {
    std::mt19937_64 rng(16);
    for (int trial = 0; trial < 50; ++trial) {
        const dtn_link_config_t sent = random_config(rng);
        const auto block = linktest::encoded(sent);
        dtn_link_config_t got{};
        const char* bad = "not cleared";
        REQUIRE(dtn_link_config_decode(block.data(), block.size(), &got, &bad) == DTN_LINK_CONFIG_OK);
        CHECK(bad == nullptr);
        const auto diff = differences(sent, got);
        CHECK(diff.empty());
        CHECK(linktest::encoded(got) == block);  // and back to the same bytes
    }
}

TEST_CASE("link config: every refusal is named, and the configuration is not touched") {
    const auto good = linktest::encoded(linktest::default_config());
    dtn_link_config_t untouched{};
    std::memset(&untouched, 0x5A, sizeof untouched);
    auto outcome = [&](const std::vector<uint8_t>& block, const char** bad = nullptr) {
        dtn_link_config_t c;
        std::memset(&c, 0x5A, sizeof c);
        const auto o = dtn_link_config_decode(block.data(), block.size(), &c, bad);
        CHECK(std::memcmp(&c, &untouched, sizeof c) == 0);
        return o;
    };
    SECTION("length") {
        CHECK(outcome(std::vector<uint8_t>(good.begin(), good.begin() + 19)) == DTN_LINK_CONFIG_LENGTH);
        CHECK(outcome(std::vector<uint8_t>(good.begin(), good.end() - 1)) == DTN_LINK_CONFIG_LENGTH);
        auto longer = good;
        longer.push_back(0);
        CHECK(outcome(longer) == DTN_LINK_CONFIG_LENGTH);
        CHECK(outcome(std::vector<uint8_t>(DTN_LINK_CONFIG_MAX + 1u, 0)) == DTN_LINK_CONFIG_LENGTH);
        auto payload = good;
        put32(payload, 12, le32(payload, 12) + 1u);
        fix_crc(payload);
        CHECK(outcome(payload) == DTN_LINK_CONFIG_LENGTH);
        CHECK(std::string(dtn_link_config_outcome_name(DTN_LINK_CONFIG_LENGTH)) == "length");
    }
    SECTION("magic") {
        auto b = good;
        b[0] ^= 1u;
        fix_crc(b);
        CHECK(outcome(b) == DTN_LINK_CONFIG_MAGIC_BAD);
        CHECK(std::string(dtn_link_config_outcome_name(DTN_LINK_CONFIG_MAGIC_BAD)) == "magic");
    }
    SECTION("version") {
        auto b = good;
        put32(b, 4, DTN_LINK_CONFIG_VERSION + 1u);
        fix_crc(b);
        CHECK(outcome(b) == DTN_LINK_CONFIG_VERSION_BAD);
        CHECK(std::string(dtn_link_config_outcome_name(DTN_LINK_CONFIG_VERSION_BAD)) == "version");
    }
    SECTION("layout") {
        auto b = good;
        put32(b, 8, dtn_link_config_layout_id() ^ 0x80000000u);
        fix_crc(b);
        CHECK(outcome(b) == DTN_LINK_CONFIG_LAYOUT_BAD);
        CHECK(std::string(dtn_link_config_outcome_name(DTN_LINK_CONFIG_LAYOUT_BAD)) == "layout");
    }
    SECTION("crc: one bit of one field flipped") {
        auto b = good;
        b[block_offset_of("bridge.omega_phi")] ^= 0x01u;
        CHECK(outcome(b) == DTN_LINK_CONFIG_CRC_BAD);
        CHECK(std::string(dtn_link_config_outcome_name(DTN_LINK_CONFIG_CRC_BAD)) == "crc");
    }
    SECTION("value: a bool not 0/1, an enum outside its kinds, with the field named") {
        const char* bad = nullptr;
        auto b = good;
        b[block_offset_of("bridge.ekf_always")] = 2u;
        fix_crc(b);
        CHECK(outcome(b, &bad) == DTN_LINK_CONFIG_VALUE_BAD);
        CHECK(std::string(bad) == "bridge.ekf_always");
        b = good;
        put32(b, block_offset_of("bridge.detuning"), DTN_DETUNING_MPC + 1u);
        fix_crc(b);
        CHECK(outcome(b, &bad) == DTN_LINK_CONFIG_VALUE_BAD);
        CHECK(std::string(bad) == "bridge.detuning");
        b = good;
        put32(b, block_offset_of("timing"), 0xFFFFFFFFu);  // -1
        fix_crc(b);
        CHECK(outcome(b, &bad) == DTN_LINK_CONFIG_VALUE_BAD);
        CHECK(std::string(bad) == "timing");
        CHECK(std::string(dtn_link_config_outcome_name(DTN_LINK_CONFIG_VALUE_BAD)) == "value");
    }
    SECTION("value: a NaN real is refused naming it; an infinity is not (a bound may be one)") {
        const char* bad = nullptr;
        auto b = good;
        const uint64_t quiet_nan = 0x7FF8000000000000u;
        for (size_t i = 0; i < 8; ++i)
            b[block_offset_of("bridge.omega_phi") + i] = static_cast<uint8_t>(quiet_nan >> (8 * i));
        fix_crc(b);
        CHECK(outcome(b, &bad) == DTN_LINK_CONFIG_VALUE_BAD);
        CHECK(std::string(bad) == "bridge.omega_phi");
        b = good;
        const uint64_t plus_infinity = 0x7FF0000000000000u;
        for (size_t i = 0; i < 8; ++i)
            b[block_offset_of("bridge.omega_phi") + i] = static_cast<uint8_t>(plus_infinity >> (8 * i));
        fix_crc(b);
        dtn_link_config_t c{};
        CHECK(dtn_link_config_decode(b.data(), b.size(), &c, &bad) == DTN_LINK_CONFIG_OK);  // dtn_bridge_init judges it
        CHECK(std::isinf(c.bridge.omega_phi));
    }
}

TEST_CASE("link output: the record round-trips bit for bit and refuses what the config block refuses") {
    dtn_link_output_t sent{};
    sent.cycle = 4000000000u;
    sent.step_status = DTN_ERR_INPUT;
    sent.command.shaft_speed_setpoint = 2.0278885439;
    sent.command.rudder_angle_setpoint = -0.0123456789012345;
    sent.command.mode = DTN_MODE_ACTIVE;
    sent.command.command_mode = DTN_COMMAND_GENERALISED_FORCE;
    sent.command.surge_force = 1.0e6;
    sent.command.yaw_moment = -5.0e-324;  // the smallest subnormal
    sent.status.alarms = 0x4000Eu;
    sent.status.omega_e_estimate = 0.1 + 0.2;
    sent.status.activation_time = -1.0;
    sent.status.estimate_source = DTN_ESTIMATE_FUSED;
    sent.status.aranovskii_parametric = true;
    for (int i = 0; i < DTN_INPUT_COUNT; ++i) {
        sent.status.input_faults[i] = static_cast<uint32_t>(i);
        sent.status.input_fault_count[i] = 100u + static_cast<uint32_t>(i);
    }
    sent.counters = {1u, 2u, 3u, 4u, 5u};
    std::vector<uint8_t> record(DTN_LINK_OUTPUT_MAX);
    record.resize(dtn_link_output_encode(&sent, record.data(), record.size()));
    // magic, version, length; 19 reals, 5 enums, 19 words, 1 bool; CRC: 265 bytes
    REQUIRE(record.size() == 12u + 19u * 8u + 5u * 4u + 19u * 4u + 1u + 4u);
    CHECK(le32(record, 0) == DTN_LINK_OUTPUT_MAGIC);
    dtn_link_output_t got{};
    REQUIRE(dtn_link_output_decode(record.data(), record.size(), &got) == DTN_LINK_CONFIG_OK);
    std::vector<uint8_t> again(DTN_LINK_OUTPUT_MAX);
    again.resize(dtn_link_output_encode(&got, again.data(), again.size()));
    CHECK(again == record);
    CHECK(got.command.yaw_moment == sent.command.yaw_moment);
    CHECK(got.status.omega_e_estimate == sent.status.omega_e_estimate);
    CHECK(got.counters.unexpected == 4u);
    CHECK(got.counters.write_failed == 5u);

    auto b = record;
    b[0] ^= 1u;
    fix_crc(b);
    CHECK(dtn_link_output_decode(b.data(), b.size(), &got) == DTN_LINK_CONFIG_MAGIC_BAD);
    b = record;
    put32(b, 4, DTN_LINK_OUTPUT_VERSION + 1u);
    fix_crc(b);
    CHECK(dtn_link_output_decode(b.data(), b.size(), &got) == DTN_LINK_CONFIG_VERSION_BAD);
    b = record;
    b[20] ^= 0x10u;
    CHECK(dtn_link_output_decode(b.data(), b.size(), &got) == DTN_LINK_CONFIG_CRC_BAD);
    CHECK(dtn_link_output_decode(record.data(), record.size() - 1, &got) == DTN_LINK_CONFIG_LENGTH);
    b = record;
    put32(b, 16, 99u);  // step_status (after magic, version, length, cycle): not a dtn_status_t
    fix_crc(b);
    CHECK(dtn_link_output_decode(b.data(), b.size(), &got) == DTN_LINK_CONFIG_VALUE_BAD);
    uint8_t small[64];
    CHECK(dtn_link_output_encode(&sent, small, sizeof small) == 0u);
}
