// The SIL gateway's plant side (sil/nmea450/, docs/nmea.md "SIL gateway"): every
// sentence a simulated sensor sample becomes, framed as a 61162-450 datagram,
// reads back through the firmware's own TAG reader and input path
// (dtn_nmea450_next_line, dtn_nmea_read_sentence) to the sample, within half the
// resolution the composer writes (rounded half away from zero: the largest error
// is half a digit), plus 1e-9 relative for the doubles' own rounding.
#include "nmea450/datagram.hpp"
#include "nmea450/groups.hpp"
#include "nmea450/sensor_sentences.hpp"
#include "nmea450/tangent_plane.hpp"
#include "sil_test_util.hpp"

#include "detune/nmea_decode.h"
#include "detune/nmea_tag_block.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <tuple>
#include <vector>

namespace n450 = detune::sil::nmea450;

namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kKnot = 1852.0 / 3600.0;
constexpr double kLat0 = 60.0 * kDeg, kLon0 = 5.0 * kDeg;

// Half a written digit of `decimals` places, in SI through `scale` (SI per field unit).
double half_digit(int decimals, double scale) {
    return 0.5 * std::pow(10.0, -decimals) * scale * (1.0 + 1e-9) + 1e-12;
}

double angle_difference(double a, double b) {
    return std::remainder(a - b, 2.0 * M_PI);
}

// The firmware's input path for every line of one datagram from `sfi`; returns the
// inputs as the bridge holds them after it.
struct Bridge {
    dtn_nmea_decode_params_t params{};
    dtn_nmea_decode_state_t state{};
    dtn_nmea_counters_t counters{};
    dtn_bridge_inputs_t inputs{};
    Bridge() {
        dtn_nmea_decode_default_params(&params);
        params.reference_latitude = kLat0;
        params.reference_longitude = kLon0;
        REQUIRE(dtn_nmea_decode_init(&state, &params) == DTN_OK);
        std::memset(&inputs, 0, sizeof inputs);
    }
    void read(const std::vector<std::string>& sentences, const char* sfi, int64_t utime) {
        n450::Datagram d;
        for (size_t i = 0; i < sentences.size(); ++i)
            d.add_line(sfi, "", static_cast<uint32_t>(i + 1), utime / 1000, sentences[i]);
        const std::string& bytes = d.bytes();
        REQUIRE(dtn_nmea450_check_header(bytes.data(), bytes.size()) == DTN_NMEA_OK);
        size_t offset = DTN_NMEA450_HEADER_LENGTH;
        dtn_nmea450_line_t line{};
        dtn_nmea_error_t error = DTN_NMEA_OK;
        size_t lines = 0;
        while (dtn_nmea450_next_line(bytes.data(), bytes.size(), &offset, &line, &error)) {
            INFO(bytes);
            REQUIRE(error == DTN_NMEA_OK);
            CHECK(std::string(line.source) == sfi);
            CHECK(line.line_count == lines + 1);
            CHECK(line.time == utime / 1000);
            const dtn_nmea_error_t e =
                dtn_nmea_read_sentence(&state, &params, line.sentence, line.sentence_length, utime, &inputs, &counters);
            INFO(std::string(line.sentence, line.sentence_length));
            REQUIRE(std::string(dtn_nmea_error_name(e)) == dtn_nmea_error_name(DTN_NMEA_OK));
            ++lines;
        }
        CHECK(lines == sentences.size());
    }
};

}  // namespace

TEST_CASE("nmea450 gateway: a datagram's exact bytes, TAG checksum included") {
    n450::Datagram d;
    d.add_line("HE0001", "", 7, 1234, "$HEHDT,90.0,T*16\r\n");
    // The TAG checksum: XOR of "s:HE0001,n:7,c:1234" = 0x7B (computed by hand in Python).
    const std::string tag = "s:HE0001,n:7,c:1234";
    const std::string expected =
        std::string("UdPbC\0", 6) + "\\" + tag + n450::checksum_suffix(tag) + "\\" + "$HEHDT,90.0,T*16\r\n";
    CHECK(d.bytes() == expected);
    CHECK(n450::checksum_suffix("s:HE0001,n:7,c:1234") == "*7B");
    CHECK(d.lines() == 1);
}

TEST_CASE("nmea450 gateway: malformed SFIs and lines are refused naming what is wrong") {
    n450::Datagram d;
    CHECK_THROWS_WITH(d.add_line("HE001", "", 1, 0, "$HEHDT,90.0,T*16\r\n"),
                      "61162-450 source 'HE001': an SFI is 6 characters (two for the talker, four digits), not 5");
    CHECK_THROWS_WITH(d.add_line("he0001", "", 1, 0, "$HEHDT,90.0,T*16\r\n"),
                      "61162-450 source 'he0001': its first two characters must be upper-case letters or digits");
    CHECK_THROWS_WITH(d.add_line("HE00A1", "", 1, 0, "$HEHDT,90.0,T*16\r\n"),
                      "61162-450 source 'HE00A1': its last four characters must be digits");
    CHECK_THROWS_WITH(d.add_line("HE0001", "", 1, 0, "$HEHDT,90.0,T*16"),
                      "61162-450 line: the sentence does not end CR LF");
    CHECK(d.empty());
}

TEST_CASE("nmea450 gateway: the lockstep marker $PDTN,TCK reads back to its step and nothing else") {
    CHECK(n450::tick_sentence(0) == "$PDTN,TCK,0*62\r\n");
    for (int64_t step : {0LL, 1LL, 20000LL, 4294967295LL}) CHECK(n450::tick_step(n450::tick_sentence(step)) == step);
    std::string bad = n450::tick_sentence(42);
    bad[10] = '3';  // 32: the checksum no longer matches
    CHECK(n450::tick_step(bad) == -1);
    CHECK(n450::tick_step("$HEHDT,90.0,T*16\r\n") == -1);
    CHECK_THROWS_WITH(n450::tick_sentence(-1), "$PDTN,TCK: step -1");
}

TEST_CASE("nmea450 gateway: the tangent plane's inverse projects back to 0.1 mm over 20 km") {
    const n450::TangentPlane plane(kLat0, kLon0);
    double worst = 0.0;
    for (double north = -10000.0; north <= 10000.0; north += 2000.0)
        for (double east = -10000.0; east <= 10000.0; east += 2000.0) {
            double n, e;
            plane.project(plane.unproject(north, east), n, e);
            worst = std::max(worst, std::hypot(n - north, e - east));
        }
    CHECK(worst < 1e-4);
    double n, e;
    plane.project({kLat0, kLon0}, n, e);
    CHECK(n == Approx(0.0).margin(1e-9));
    CHECK(e == Approx(0.0).margin(1e-9));
}

TEST_CASE("nmea450 gateway: every sensor's sentences read back in the firmware to the sample within resolution") {
    const n450::TangentPlane plane(kLat0, kLon0);
    const n450::SensorSentences compose(plane);
    using R = n450::Resolution;
    std::mt19937_64 rng(15);
    auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
    for (int i = 0; i < 500; ++i) {
        Bridge b;
        const int64_t utime = 50000LL * i;
        const detune::mru_t mru{utime,
                                i,
                                uniform(-0.8, 0.8),
                                uniform(-0.3, 0.3),
                                uniform(-9, 9),
                                uniform(-0.5, 0.5),
                                uniform(-0.5, 0.5),
                                uniform(-0.2, 0.2)};
        b.read(compose.mru(mru), "SX0001", utime);
        CHECK(std::fabs(b.inputs.mru.roll - mru.roll) <= half_digit(R::kAttitudeDeg, kDeg));
        CHECK(std::fabs(b.inputs.mru.pitch - mru.pitch) <= half_digit(R::kAttitudeDeg, kDeg));
        CHECK(std::fabs(b.inputs.mru.heave - mru.heave) <= half_digit(R::kHeaveM, 1.0));
        CHECK(std::fabs(b.inputs.mru.roll_rate - mru.roll_rate) <= half_digit(R::kRateDegS, kDeg));
        CHECK(std::fabs(b.inputs.mru.pitch_rate - mru.pitch_rate) <= half_digit(R::kRateDegS, kDeg));
        CHECK(std::fabs(b.inputs.mru.yaw_rate - mru.yaw_rate) <= half_digit(R::kRateDegS, kDeg));
        CHECK(b.inputs.mru.h.utime_us == utime);

        const detune::gyro_t gyro{utime, i, uniform(-M_PI, M_PI)};
        b.read(compose.gyro(gyro), "HE0001", utime);
        CHECK(std::fabs(angle_difference(b.inputs.gyro.heading, gyro.heading)) <= half_digit(R::kHeadingDeg, kDeg));

        const detune::speedlog_t log{utime, i, uniform(-3.0, 12.0)};
        b.read(compose.speed_log(log), "VW0001", utime);
        CHECK(std::fabs(b.inputs.speedlog.speed - log.speed) <= half_digit(R::kSpeedKn, kKnot));

        const detune::gnss_t gnss{
            utime, i, uniform(-10000, 10000), uniform(-10000, 10000), uniform(0, 12), uniform(-M_PI, M_PI)};
        b.read(compose.gnss(gnss), "GP0001", utime);
        // Half a 1e-5 minute of latitude (M(60 deg) = 6.394e6 m: 0.0093 m) and of longitude
        // (N cos 60 deg: 0.0047 m), the inverse's 0.1 mm, and the firmware's projection, 1 um of the textbook's.
        CHECK(std::fabs(b.inputs.gnss.north - gnss.north) <= 0.0093 + 1e-4 + 1e-6);
        CHECK(std::fabs(b.inputs.gnss.east - gnss.east) <= 0.0047 + 1e-4 + 1e-6);
        CHECK(std::fabs(b.inputs.gnss.sog - gnss.sog) <= half_digit(R::kSpeedKn, kKnot));
        CHECK(std::fabs(angle_difference(b.inputs.gnss.cog, gnss.cog)) <= half_digit(R::kHeadingDeg, kDeg));

        const detune::shaft_t shaft{utime, i, uniform(-2.5, 2.5)};
        b.read(compose.shaft(shaft), "ER0001", utime);
        CHECK(std::fabs(b.inputs.shaft.shaft_speed - shaft.shaft_speed) <= half_digit(R::kRpm, 1.0 / 60.0));

        const detune::rudder_t rudder{utime, i, uniform(-0.6, 0.6)};
        b.read(compose.rudder(rudder), "RI0001", utime);
        CHECK(std::fabs(b.inputs.rudder.angle - rudder.angle) <= half_digit(R::kRudderDeg, kDeg));
    }
}

TEST_CASE("nmea450 gateway: groups and ports are 61162-450's") {
    CHECK(n450::port_of(n450::spec(n450::Group::Satd)) == 60003);
    CHECK(n450::address_of(n450::spec(n450::Group::Navd)) == 0xEFC00004u);  // 239.192.0.4
    CHECK(n450::port_of(n450::spec(n450::Group::Bam1)) == 60017);
    CHECK(n450::log_channel(n450::Group::Usr1) == "NMEA450_USR1");
    CHECK(n450::group_of(detune::sil::kGnssChannel) == n450::Group::Navd);
    CHECK(n450::group_of(detune::sil::kMruChannel) == n450::Group::Usr1);
}

// The Chapter 7 laws' criteria (chapter7_test.cpp's check_chapter7, activation at 3 deg), met
// with the sensors over 61162-450: the gateway changes only the sensors' resolution (0.1 deg
// heading, 0.01 kn, 0.001 deg attitude), well inside what the criteria leave. One process
// (memq) for the lockstep messages; the datagrams on loopback multicast (TTL 0) all the same.
// Not replayed here: replay of nmea450 logs is not done yet (docs/nmea.md, SIL gateway).
TEST_CASE("nmea450 gateway: ch7-es and ch7-mpc over 61162-450 meet the criteria of their LCM runs") {
    for (auto [scenario, band_edge, heading_band_deg] :
         {std::tuple<const char*, double, double>{"ch7-es", 1.785, 25.0}, {"ch7-mpc", 1.785, 30.0}}) {
        INFO(scenario << " with sensors.interface = nmea450");
        const auto on = siltest::run_scenario(
            scenario, {"sensors.interface=nmea450", "sensors.nmea450.ports=auto", "bridge.activate_roll_deg=3"},
            std::string(scenario) + "-nmea450");
        REQUIRE(on.activation_time_s.has_value());
        CHECK(*on.activation_time_s < 500.0);
        REQUIRE(on.roll_below_2deg_after_s.has_value());
        CHECK(*on.roll_below_2deg_after_s <= 600.0);
        CHECK(on.max_abs_roll_deg_after_activation.value_or(0.0) >= 3.0);
        CHECK(on.final_freq_ratio < band_edge);
        CHECK(on.final_roll_amplitude_deg < 0.05);
        CHECK(on.missed_commands == 0);
        CHECK(on.bridge_rejections.total() == 0);  // every genuine line passed the listener's checks
        const auto log = siltest::read_log(siltest::out_path(std::string(scenario) + "-nmea450"));
        REQUIRE(log.undecodable == 0);
        double max_heading = 0;
        for (const auto& t : log.truth) max_heading = std::max(max_heading, std::fabs(t.eta[5]) * 180.0 / M_PI);
        CHECK(max_heading <= heading_band_deg + 0.6);
    }
}
