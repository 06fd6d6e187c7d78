// Sentences the bridge writes: the bounded writer, HTC, $PDTN (firmware/src/nmea/writer.c, setpoints.c).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "detune/nmea_encode.h"
#include "fw_test_util.hpp"
#include "nmea_test_util.hpp"

using fwtest::kDeg;
using nmeatest::framed;

namespace {
std::string fixed(double value, int decimals, dtn_nmea_error_t* error) {
    char buffer[90];
    dtn_nmea_writer_t w;
    dtn_nmea_write_begin(&w, buffer, sizeof buffer, '$', "PDTN");
    dtn_nmea_write_fixed(&w, value, decimals);
    *error = dtn_nmea_write_end(&w);
    const std::string s(buffer, w.length);
    return *error == DTN_NMEA_OK ? s.substr(6, s.size() - 11) : std::string();
}
}  // namespace

TEST_CASE("nmea writer: fixed-point numbers, rounded half away from zero, never -0") {
    const std::vector<std::tuple<double, int, std::string>> table = {{123.456, 1, "123.5"},
                                                                     {-0.04, 1, "0.0"},
                                                                     {-0.06, 1, "-0.1"},
                                                                     {0.0, 0, "0"},
                                                                     {5.0, 3, "5.000"},
                                                                     {0.001, 3, "0.001"},
                                                                     {-12.25, 1, "-12.3"},
                                                                     {359.94, 1, "359.9"},
                                                                     {999999.0, 0, "999999"},
                                                                     {0.5, 0, "1"},
                                                                     {1e14 - 1, 0, "99999999999999"}};
    for (const auto& [value, decimals, expected] : table) {
        INFO(value << " " << decimals);
        dtn_nmea_error_t e;
        CHECK(fixed(value, decimals, &e) == expected);
        CHECK(e == DTN_NMEA_OK);
    }
    for (const auto& [value, decimals] :
         std::vector<std::pair<double, int>>{{NAN, 1}, {INFINITY, 1}, {1e14, 1}, {1e15, 0}, {1.0, 7}, {1.0, -1}}) {
        dtn_nmea_error_t e;
        fixed(value, decimals, &e);
        CHECK(e == DTN_NMEA_ERR_FIELD_RANGE);
    }
}

TEST_CASE("nmea writer: never over 82 characters or the buffer, always a correct checksum") {
    char buffer[100];
    dtn_nmea_writer_t w;
    dtn_nmea_write_begin(&w, buffer, sizeof buffer, '$', "PDTN");
    dtn_nmea_write_text(&w, std::string(71, 'x').c_str());  // 1 + 4 + 1 + 71 + 5 = 82
    REQUIRE(dtn_nmea_write_end(&w) == DTN_NMEA_OK);
    CHECK(w.length == 82u);
    CHECK(std::string(buffer, w.length) == framed("$PDTN," + std::string(71, 'x')));
    dtn_nmea_write_begin(&w, buffer, sizeof buffer, '$', "PDTN");
    dtn_nmea_write_text(&w, std::string(72, 'x').c_str());
    CHECK(dtn_nmea_write_end(&w) == DTN_NMEA_ERR_BUFFER);
    dtn_nmea_write_begin(&w, buffer, 20, '$', "PDTN");  // the caller's buffer is the limit
    dtn_nmea_write_text(&w, "0123456789");
    CHECK(dtn_nmea_write_end(&w) == DTN_NMEA_ERR_BUFFER);
    CHECK(w.length <= 20u);
    dtn_nmea_write_begin(&w, buffer, sizeof buffer, '$', "PDTN");
    dtn_nmea_write_text(&w, "A*B");
    CHECK(dtn_nmea_write_end(&w) == DTN_NMEA_ERR_FIELD_SYNTAX);
    dtn_nmea_write_begin(&w, buffer, sizeof buffer, '$', "PDTN");
    dtn_nmea_write_text(&w, "A,B");
    CHECK(dtn_nmea_write_end(&w) == DTN_NMEA_ERR_FIELD_SYNTAX);
    dtn_nmea_write_begin(&w, nullptr, 0, '$', "PDTN");
    CHECK(dtn_nmea_write_end(&w) == DTN_NMEA_ERR_BUFFER);
}

TEST_CASE("nmea encode: HTC rudder order and heading to steer, exact sentences") {
    char b[83];
    size_t n = 0;
    REQUIRE(dtn_nmea_write_htc_rudder(b, sizeof b, &n, "II", 0.1, 35.0 * kDeg) == DTN_NMEA_OK);
    CHECK(std::string(b, n) == framed("$IIHTC,V,5.7,L,R,,35.0,,,,,,,T,A"));  // +0.1 rad = 5.7 deg to port
    REQUIRE(dtn_nmea_write_htc_rudder(b, sizeof b, &n, "II", -2.0 * kDeg, 35.0 * kDeg) == DTN_NMEA_OK);
    CHECK(std::string(b, n) == framed("$IIHTC,V,2.0,R,R,,35.0,,,,,,,T,A"));
    REQUIRE(dtn_nmea_write_htc_heading(b, sizeof b, &n, "II", -fwtest::kPi / 2, 35.0 * kDeg) == DTN_NMEA_OK);
    CHECK(std::string(b, n) == framed("$IIHTC,V,,,H,N,35.0,,,,270.0,,,T,A"));
    REQUIRE(dtn_nmea_write_htc_heading(b, sizeof b, &n, "II", -0.0001 * kDeg, 35.0 * kDeg) == DTN_NMEA_OK);
    CHECK(std::string(b, n) == framed("$IIHTC,V,,,H,N,35.0,,,,0.0,,,T,A"));  // not 360.0
    CHECK(dtn_nmea_write_htc_heading(b, sizeof b, &n, "II", NAN, 0.6) == DTN_NMEA_ERR_FIELD_RANGE);
    CHECK(n == 0u);
    CHECK(dtn_nmea_write_htc_rudder(b, sizeof b, &n, "II", NAN, 0.6) == DTN_NMEA_ERR_FIELD_RANGE);
    CHECK(dtn_nmea_write_htc_rudder(b, sizeof b, &n, "I", 0.1, 0.6) == DTN_NMEA_ERR_ADDRESS);
    CHECK(dtn_nmea_write_htc_rudder(b, sizeof b, &n, nullptr, 0.1, 0.6) == DTN_NMEA_ERR_ADDRESS);
}

TEST_CASE("nmea encode: the shaft-speed set-point and the status sentence, exact sentences") {
    char b[83];
    size_t n = 0;
    REQUIRE(dtn_nmea_write_shaft_setpoint(b, sizeof b, &n, 0, 1.42, true) == DTN_NMEA_OK);
    CHECK(std::string(b, n) == framed("$PDTN,SSP,0,85.2,A"));
    REQUIRE(dtn_nmea_write_shaft_setpoint(b, sizeof b, &n, 2, -0.5, false) == DTN_NMEA_OK);
    CHECK(std::string(b, n) == framed("$PDTN,SSP,2,-30.0,V"));
    CHECK(dtn_nmea_write_shaft_setpoint(b, sizeof b, &n, 0, INFINITY, true) == DTN_NMEA_ERR_FIELD_RANGE);
    dtn_bridge_status_t st;
    std::memset(&st, 0, sizeof st);
    st.mode = DTN_MODE_ACTIVE;
    st.roll_amplitude = 19.2 * kDeg;
    st.omega_e_estimate = 0.5854;
    st.freq_ratio_estimate = NAN;  // not available: an empty field
    st.speed_setpoint = 5.5;
    st.heading_setpoint = -90.0 * kDeg;
    st.alarms = DTN_ALARM_PARAMETRIC_ROLL | DTN_ALARM_RUDDER_FAULT;
    REQUIRE(dtn_nmea_write_status(b, sizeof b, &n, &st) == DTN_NMEA_OK);
    CHECK(std::string(b, n) == framed("$PDTN,STA,1,19.2,0.585,,5.50,-90.0,00001001"));
    st.alarms = 0xFFFFFFFFu;
    st.roll_amplitude = st.omega_e_estimate = st.freq_ratio_estimate = 99999.0;
    st.speed_setpoint = st.heading_setpoint = -99999.0;
    REQUIRE(dtn_nmea_write_status(b, sizeof b, &n, &st) == DTN_NMEA_OK);  // the longest one fits
    CHECK(n <= 82u);
}
