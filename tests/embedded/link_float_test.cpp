// The serial link in the single-precision firmware (DTN_REAL_IS_FLOAT): the configuration block
// still carries every real as a double (one layout for both builds, link_config.h), so a float
// build reads what it wrote exactly, refuses a double it cannot hold (VALUE_BAD, the field named),
// and runs cycles whose output record decodes to what it wrote.
#include <catch2/catch.hpp>

#include <cstring>
#include <type_traits>

#include "../firmware/link_test_util.hpp"
#include "detune/checkpoint.h"

static_assert(std::is_same<dtn_real_t, float>::value, "this test is built against detune_firmware_float");

TEST_CASE(
    "embedded: float build: the link's block is the double build's layout, and refuses what a float cannot hold") {
    const dtn_link_config_t sent = linktest::default_config();
    std::vector<uint8_t> block = linktest::encoded(sent);
    // the same size as the double build's (test_link_config.cpp: 3578 bytes): reals are doubles
    CHECK(block.size() == 3578u);
    dtn_link_config_t got{};
    REQUIRE(dtn_link_config_decode(block.data(), block.size(), &got, nullptr) == DTN_LINK_CONFIG_OK);
    CHECK(std::memcmp(&got.bridge, &sent.bridge, sizeof got.bridge) == 0);  // float -> double -> float: exact
    // bridge.dt is the first field after the 16-byte header: 1e300 s is a finite double, not a float
    const double huge = 1e300;
    std::memcpy(&block[16], &huge, sizeof huge);
    const uint32_t crc = dtn_checkpoint_crc32(block.data(), block.size() - 4);
    for (int i = 0; i < 4; ++i) block[block.size() - 4 + static_cast<size_t>(i)] = static_cast<uint8_t>(crc >> (8 * i));
    const char* bad = nullptr;
    CHECK(dtn_link_config_decode(block.data(), block.size(), &got, &bad) == DTN_LINK_CONFIG_VALUE_BAD);
    REQUIRE(bad != nullptr);
    CHECK(std::string(bad) == "bridge.dt");
}

TEST_CASE("embedded: float build: the link runs cycles and its records decode") {
    auto host = linktest::configured_host();
    REQUIRE(host->take().back() == linktest::framed("$PDTN,CFA,A"));
    for (uint32_t n = 0; n < 50; ++n) {
        const int64_t utime = 1000000 + static_cast<int64_t>(n) * 100000;
        host->send(linktest::sensor_lines(linktest::Ship{}, 0.1 * n, utime));
        host->send(linktest::cycle_line(n, utime));
        const dtn_link_output_t out = linktest::output_of(host->take());
        CHECK(out.cycle == n);
        CHECK(out.counters.sensor_accepted == 6u * (n + 1u));
        CHECK(std::isfinite(out.command.shaft_speed_setpoint));
    }
}
