// A cycle's alert sentences (firmware/src/nmea/cycle_alerts.c), the one function behind the target
// link's and the SIL command gateway's ALF/ALC/HBT; and the one hex pair (firmware/src/nmea/hex.c).
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "detune/nmea_alert.h"
#include "detune/nmea_hex.h"

namespace {
constexpr int64_t kT = 1000000;  // us

std::vector<std::string> texts(const dtn_nmea_alert_lines_t& lines) {
    std::vector<std::string> out;
    for (int i = 0; i < lines.count; ++i) out.emplace_back(lines.text[i], lines.length[static_cast<size_t>(i)]);
    return out;
}

bool starts(const std::string& s, const char* prefix) {
    return s.rfind(prefix, 0) == 0;
}
}  // namespace

TEST_CASE("cycle alerts: ALF per change; ALC pages and HBT only on a heartbeat cycle; HBT's interval clamped") {
    dtn_nmea_alerts_t a;
    dtn_nmea_alerts_init(&a);
    dtn_nmea_alert_lines_t lines;
    // no alert, a heartbeat: one (empty) ALC page and HBT
    dtn_nmea_cycle_alerts(&a, 0u, DTN_MODE_MONITOR, kT, true, 10u, "II", &lines);
    auto got = texts(lines);
    REQUIRE(got.size() == 2u);
    CHECK(starts(got[0], "$IIALC,01,01,"));
    CHECK(starts(got[1], "$IIHBT,10,A,"));
    CHECK(lines.failed == 0u);
    // parametric roll raised and detuning active (two alerts change), no heartbeat: two ALF, nothing else
    const uint32_t alarms = DTN_ALARM_PARAMETRIC_ROLL;
    dtn_nmea_cycle_alerts(&a, alarms, DTN_MODE_ACTIVE, kT + 100000, false, 10u, "II", &lines);
    got = texts(lines);
    REQUIRE(got.size() == 2u);
    for (const auto& l : got) CHECK(starts(l, "$IIALF,"));
    // the same conditions, a heartbeat: no ALF (nothing changed), ALC lists them, HBT
    dtn_nmea_cycle_alerts(&a, alarms, DTN_MODE_ACTIVE, kT + 200000, true, 10u, "II", &lines);
    got = texts(lines);
    REQUIRE(got.size() == 2u);
    CHECK(starts(got[0], "$IIALC,01,01,"));
    CHECK(starts(got[1], "$IIHBT,10,A,"));
    // an interval HBT cannot say is a failed writer, counted, not a line
    dtn_nmea_cycle_alerts(&a, alarms, DTN_MODE_ACTIVE, kT + 300000, true, 0u, "II", &lines);
    CHECK(lines.count == 1);
    CHECK(lines.failed == 1u);
    // the interval: cycles x dt to the nearest second, within HBT's 1 ... 999
    CHECK(dtn_nmea_heartbeat_interval_s(100u, 0.1) == 10u);
    CHECK(dtn_nmea_heartbeat_interval_s(1u, 0.1) == 1u);         // 0.1 s rounds to 0: at least 1
    CHECK(dtn_nmea_heartbeat_interval_s(100000u, 0.1) == 999u);  // 10000 s: at most 999
    CHECK(dtn_nmea_heartbeat_interval_s(15u, 0.1) == 2u);        // 1.5 s: half up
    CHECK(dtn_nmea_heartbeat_interval_s(100u, std::nan("")) == 1u);
}

TEST_CASE("hex: bytes to upper-case digits and back; refusals") {
    const uint8_t bytes[4] = {0x00u, 0x4Cu, 0xA5u, 0xFFu};
    char text[9];
    REQUIRE(dtn_hex_encode(bytes, 4, text, sizeof text));
    CHECK(std::string(text) == "004CA5FF");
    CHECK(!dtn_hex_encode(bytes, 4, text, 8));  // no room for the NUL
    CHECK(std::string(text).empty());
    uint8_t back[4] = {};
    size_t count = 99;
    REQUIRE(dtn_hex_decode("004CA5FF", 8, back, sizeof back, &count));
    CHECK(count == 4u);
    CHECK(std::vector<uint8_t>(back, back + 4) == std::vector<uint8_t>(bytes, bytes + 4));
    CHECK(!dtn_hex_decode("004ca5ff", 8, back, sizeof back, &count));  // lower case
    CHECK(count == 0u);
    CHECK(!dtn_hex_decode("004CA", 5, back, sizeof back, &count));        // odd length
    CHECK(!dtn_hex_decode("004CA5FF00", 10, back, sizeof back, &count));  // 5 bytes into 4
    CHECK(!dtn_hex_decode("0G", 2, back, sizeof back, &count));
    CHECK(dtn_hex_decode("", 0, back, sizeof back, &count));
    CHECK(count == 0u);
}
