// NMEA sensor sentences into the bridge's samples, one table of units and
// signs (firmware/src/nmea/decode.c, position.c, input_path.c).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "detune/nmea_decode.h"
#include "fw_test_util.hpp"
#include "nmea_test_util.hpp"

using fwtest::kDeg;
using fwtest::kPi;
using nmeatest::framed;

namespace {

constexpr double kKnot = 1852.0 / 3600.0;

// Earth-centred, earth-fixed coordinates of a WGS-84 point at height 0.
void ecef(double lat, double lon, double out[3]) {
    const double e2 = 6.69437999014e-3, n = 6378137.0 / std::sqrt(1 - e2 * std::sin(lat) * std::sin(lat));
    out[0] = n * std::cos(lat) * std::cos(lon);
    out[1] = n * std::cos(lat) * std::sin(lon);
    out[2] = n * (1 - e2) * std::sin(lat);
}

// The textbook local ENU (north, east) of (lat, lon) around (lat0, lon0), in
// double from ECEF differences: the reference of the firmware's formula.
std::pair<double, double> enu(double lat0, double lon0, double lat, double lon) {
    double r[3], p[3];
    ecef(lat0, lon0, r);
    ecef(lat, lon, p);
    const double d[3] = {p[0] - r[0], p[1] - r[1], p[2] - r[2]};
    const double east = -std::sin(lon0) * d[0] + std::cos(lon0) * d[1];
    const double north =
        -std::sin(lat0) * std::cos(lon0) * d[0] - std::sin(lat0) * std::sin(lon0) * d[1] + std::cos(lat0) * d[2];
    return {north, east};
}

struct Decoder {
    dtn_nmea_decode_params_t params;
    dtn_nmea_decode_state_t state;
    dtn_nmea_counters_t counters;
    dtn_bridge_inputs_t inputs;
    explicit Decoder(double lat_deg = 0.0, double lon_deg = 0.0) {
        dtn_nmea_decode_default_params(&params);
        params.reference_latitude = lat_deg * kDeg;
        params.reference_longitude = lon_deg * kDeg;
        REQUIRE(dtn_nmea_decode_init(&state, &params) == DTN_OK);
        std::memset(&counters, 0, sizeof counters);
        std::memset(&inputs, 0, sizeof inputs);
    }
    dtn_nmea_error_t read(const std::string& body, int64_t utime = 1000000) {
        const std::string line = framed(body);
        return dtn_nmea_read_sentence(&state, &params, line.data(), line.size(), utime, &inputs, &counters);
    }
};

}  // namespace

// Every sensor and its sign convention; tolerances: the value is a double
// product of the field (exact decimal -> nearest double) and one scale
// constant, so 4 ulp of the result.
TEST_CASE("nmea decode: gyro HDT and THS, degrees clockwise from north into -pi...pi") {
    Decoder d;
    REQUIRE(d.read("$HEHDT,270.0,T") == DTN_NMEA_OK);
    CHECK(d.inputs.gyro.heading == Approx(-kPi / 2).epsilon(1e-15));
    CHECK(d.inputs.gyro.h.valid);
    CHECK(d.inputs.gyro.h.fresh);
    CHECK(d.inputs.gyro.h.utime_us == 1000000);
    REQUIRE(d.read("$HETHS,90.5,A") == DTN_NMEA_OK);
    CHECK(d.inputs.gyro.heading == Approx(90.5 * kDeg).epsilon(1e-15));
    REQUIRE(d.read("$HEHDT,360.0,T") == DTN_NMEA_OK);
    CHECK(d.inputs.gyro.heading == Approx(0.0).margin(1e-15));
    CHECK(d.read("$HEHDT,90.0,M") == DTN_NMEA_ERR_UNIT);
    CHECK(d.read("$HEHDT,360.1,T") == DTN_NMEA_ERR_FIELD_RANGE);
    CHECK(d.read("$HEHDT,-1.0,T") == DTN_NMEA_ERR_FIELD_RANGE);
    CHECK(d.read("$HEHDT,,T") == DTN_NMEA_ERR_FIELD_EMPTY);
    CHECK(d.read("$HETHS,90.5,V") == DTN_NMEA_ERR_STATUS_INVALID);
    CHECK(d.read("$HETHS,90.5,E") == DTN_NMEA_ERR_STATUS_INVALID);
    CHECK(d.read("$HETHS,90.5,S") == DTN_NMEA_ERR_STATUS_INVALID);
    CHECK(d.read("$HETHS,90.5,") == DTN_NMEA_ERR_FIELD_EMPTY);
    CHECK(d.read("$HETHS,90.5") == DTN_NMEA_ERR_FIELD_COUNT);
    CHECK(d.inputs.gyro.heading == Approx(0.0).margin(1e-15));  // none of the refused ones changed it
    CHECK(d.counters.accepted[DTN_INPUT_GYRO] == 3u);
    CHECK(d.counters.refused[DTN_INPUT_GYRO][DTN_NMEA_ERR_STATUS_INVALID] == 3u);
    CHECK(d.counters.refused[DTN_INPUT_GYRO][DTN_NMEA_ERR_FIELD_RANGE] == 2u);
}

TEST_CASE("nmea decode: ROT deg/min, positive bow to starboard, is the MRU's yaw rate only") {
    Decoder d;
    d.inputs.mru.roll = 0.25;
    REQUIRE(d.read("$TIROT,-30.0,A") == DTN_NMEA_OK);
    CHECK(d.inputs.mru.yaw_rate == Approx(-0.5 * kDeg).epsilon(1e-15));  // -30 deg/min = -0.5 deg/s
    CHECK(d.inputs.mru.roll == 0.25);                                    // not in ROT: unchanged
    CHECK(d.read("$TIROT,12.0,V") == DTN_NMEA_ERR_STATUS_INVALID);
    CHECK(d.read("$TIROT,12.0,X") == DTN_NMEA_ERR_FIELD_SYNTAX);
    CHECK(d.read("$TIROT,3600.1,A") == DTN_NMEA_ERR_FIELD_RANGE);
    CHECK(d.inputs.mru.yaw_rate == Approx(-0.5 * kDeg).epsilon(1e-15));
}

TEST_CASE("nmea decode: speed log VBW and VHW, knots, negative astern") {
    Decoder d;
    REQUIRE(d.read("$VWVBW,12.5,0.3,A,12.4,0.2,A") == DTN_NMEA_OK);
    CHECK(d.inputs.speedlog.speed == Approx(12.5 * kKnot).epsilon(1e-15));
    REQUIRE(d.read("$VWVBW,-1.0,0.3,A,,,V") == DTN_NMEA_OK);  // ground-speed status is not the log's
    CHECK(d.inputs.speedlog.speed == Approx(-kKnot).epsilon(1e-15));
    CHECK(d.read("$VWVBW,12.5,0.3,V,12.4,0.2,A") == DTN_NMEA_ERR_STATUS_INVALID);
    REQUIRE(d.read("$VWVHW,45.0,T,,M,10.2,N,18.9,K") == DTN_NMEA_OK);
    CHECK(d.inputs.speedlog.speed == Approx(10.2 * kKnot).epsilon(1e-15));
    CHECK(d.read("$VWVHW,45.0,T,,M,10.2,K,18.9,K") == DTN_NMEA_ERR_UNIT);
    CHECK(d.read("$VWVHW,45.0,T,,M,,N,18.9,K") == DTN_NMEA_ERR_FIELD_EMPTY);
    CHECK(d.inputs.speedlog.speed == Approx(10.2 * kKnot).epsilon(1e-15));
}

TEST_CASE("nmea decode: rudder RSA, starboard positive in, the ship's scale and sign out") {
    Decoder d;
    REQUIRE(d.read("$RIRSA,10.0,A,,V") == DTN_NMEA_OK);
    CHECK(d.inputs.rudder.angle == Approx(-10.0 * kDeg).epsilon(1e-15));  // 10 deg starboard = -10 deg bridge
    d.params.rudder_scale = -2.0 * kDeg;                                  // an indicator reading half the angle
    REQUIRE(d.read("$RIRSA,-5.0,A,,") == DTN_NMEA_OK);
    CHECK(d.inputs.rudder.angle == Approx(10.0 * kDeg).epsilon(1e-15));
    CHECK(d.read("$RIRSA,50.0,A,,") == DTN_NMEA_ERR_FIELD_RANGE);  // 100 deg after the scale
    CHECK(d.read("$RIRSA,10.0,V,,") == DTN_NMEA_ERR_STATUS_INVALID);
    CHECK(d.inputs.rudder.angle == Approx(10.0 * kDeg).epsilon(1e-15));
}

TEST_CASE("nmea decode: shaft RPM, source S of the configured shaft, rev/min to rev/s") {
    Decoder d;
    REQUIRE(d.read("$RCRPM,S,0,120.0,50.0,A") == DTN_NMEA_OK);
    CHECK(d.inputs.shaft.shaft_speed == Approx(2.0).epsilon(1e-15));
    REQUIRE(d.read("$RCRPM,S,0,-60.0,,A") == DTN_NMEA_OK);  // counter-clockwise: negative, as sent
    CHECK(d.inputs.shaft.shaft_speed == Approx(-1.0).epsilon(1e-15));
    CHECK(d.read("$RCRPM,E,0,120.0,50.0,A") == DTN_NMEA_ERR_SOURCE);
    CHECK(d.read("$RCRPM,S,1,120.0,50.0,A") == DTN_NMEA_ERR_SOURCE);
    CHECK(d.read("$RCRPM,S,0,120.0,50.0,V") == DTN_NMEA_ERR_STATUS_INVALID);
    CHECK(d.inputs.shaft.shaft_speed == Approx(-1.0).epsilon(1e-15));
    CHECK(d.counters.refused[DTN_INPUT_SHAFT][DTN_NMEA_ERR_SOURCE] == 2u);
}

TEST_CASE("nmea decode: motion sensor PSXN,23/24 (Seapath) and HRM, with PSXN,20 quality") {
    Decoder d;
    REQUIRE(d.read("$PSXN,23,2.0,-1.0,123.0,0.5") == DTN_NMEA_OK);
    CHECK(d.inputs.mru.roll == Approx(2.0 * kDeg).epsilon(1e-15));    // port up = starboard down: +
    CHECK(d.inputs.mru.pitch == Approx(-1.0 * kDeg).epsilon(1e-15));  // bow up: +
    CHECK(d.inputs.mru.heave == Approx(0.5).epsilon(1e-15));          // down: +
    REQUIRE(d.read("$PSXN,24,1.0,-2.0,3.0,0.1") == DTN_NMEA_OK);
    CHECK(d.inputs.mru.roll_rate == Approx(1.0 * kDeg).epsilon(1e-15));
    CHECK(d.inputs.mru.pitch_rate == Approx(-2.0 * kDeg).epsilon(1e-15));
    CHECK(d.inputs.mru.yaw_rate == Approx(3.0 * kDeg).epsilon(1e-15));
    CHECK(d.inputs.mru.roll == Approx(2.0 * kDeg).epsilon(1e-15));  // rates only
    REQUIRE(d.read("$PSXN,20,0,0,0,2") == DTN_NMEA_OK);             // roll/pitch invalid from now on
    CHECK(d.read("$PSXN,23,5.0,-1.0,123.0,0.5") == DTN_NMEA_ERR_STATUS_INVALID);
    CHECK(d.read("$PSXN,24,5.0,-2.0,3.0,0.1") == DTN_NMEA_ERR_STATUS_INVALID);
    CHECK(d.read("$PSXN,20,0,0,0,3") == DTN_NMEA_ERR_FIELD_RANGE);
    REQUIRE(d.read("$PSXN,20,0,0,0,1") == DTN_NMEA_OK);     // reduced: still used
    REQUIRE(d.read("$PSXN,23,-3.0,1.0,,") == DTN_NMEA_OK);  // heave not available: not present
    CHECK(d.inputs.mru.roll == Approx(-3.0 * kDeg).epsilon(1e-15));
    CHECK(d.inputs.mru.heave == Approx(0.5).epsilon(1e-15));
    CHECK(d.read("$PSXN,22,1.0,2.0") == DTN_NMEA_ERR_UNKNOWN_SENTENCE);
    REQUIRE(d.read("$IIHRM,5.0,12.0,4.0,6.0,A,,,,,") == DTN_NMEA_OK);
    CHECK(d.inputs.mru.roll == Approx(5.0 * kDeg).epsilon(1e-15));  // heel + starboard
    CHECK(d.read("$IIHRM,5.0,12.0,4.0,6.0,V,,,,,") == DTN_NMEA_ERR_STATUS_INVALID);
    CHECK(d.counters.accepted[DTN_INPUT_MRU] == 6u);
    CHECK(d.counters.refused[DTN_INPUT_MRU][DTN_NMEA_ERR_STATUS_INVALID] == 3u);
    CHECK(d.counters.refused[DTN_NMEA_CHANNEL_UNKNOWN][DTN_NMEA_ERR_UNKNOWN_SENTENCE] == 1u);
}

TEST_CASE("nmea decode: GNSS GGA, RMC and VTG with their validity rules (Signal K #140 and #192, minmea #57)") {
    Decoder d(60.0, 10.0);
    // the reference ENU in double is good to ~1e-9 m here (ECEF values of 6e6 m, differences of
    // 1.9 km); 1 um allows for the firmware's own rounding
    const auto one_minute_north = enu(60.0 * kDeg, 10.0 * kDeg, (60.0 + 1.0 / 60.0) * kDeg, 10.0 * kDeg);
    REQUIRE(d.read("$GPGGA,123519.00,6001.0000,N,01000.0000,E,1,08,0.9,545.4,M,46.9,M,,") == DTN_NMEA_OK);
    CHECK(d.inputs.gnss.north == Approx(one_minute_north.first).margin(1e-6));
    CHECK(d.inputs.gnss.north == Approx(1856.87379).margin(1e-5));  // 1' at 60 deg N, a nautical mile
    CHECK(d.inputs.gnss.east == Approx(0.0).margin(1e-9));
    CHECK(d.read("$GPGGA,123519.00,6002.0000,N,01000.0000,E,0,08,0.9,545.4,M,46.9,M,,") == DTN_NMEA_ERR_STATUS_INVALID);
    CHECK(d.read("$GPGGA,123519.00,6002.0000,N,01000.0000,E,6,08,0.9,545.4,M,46.9,M,,") == DTN_NMEA_ERR_STATUS_INVALID);
    CHECK(d.read("$GPGGA,123519.00,,N,01000.0000,E,1,08,0.9,545.4,M,46.9,M,,") == DTN_NMEA_ERR_FIELD_EMPTY);
    CHECK(d.read("$GPGGA,123519.00,6060.0000,N,01000.0000,E,1,08,,,,,,,") == DTN_NMEA_ERR_FIELD_RANGE);
    CHECK(d.read("$GPGGA,123519.00,9000.0001,N,01000.0000,E,1,08,,,,,,,") == DTN_NMEA_ERR_FIELD_RANGE);
    CHECK(d.read("$GPGGA,123519.00,6001.0000,X,01000.0000,E,1,08,,,,,,,") == DTN_NMEA_ERR_FIELD_SYNTAX);
    CHECK(d.read("$GPGGA,123519.00,-6001.0000,N,01000.0000,E,1,08,,,,,,,") == DTN_NMEA_ERR_FIELD_SYNTAX);
    CHECK(d.inputs.gnss.north == Approx(one_minute_north.first).margin(1e-6));  // never jumped to 0,0

    // RMC: status V refused unless the mode says A or D; mode E/N refused even with status A
    REQUIRE(d.read("$GPRMC,123519,A,6000.0000,S,01000.0000,W,10.0,90.0,230394,,,A") == DTN_NMEA_OK);
    CHECK(d.inputs.gnss.sog == Approx(10.0 * kKnot).epsilon(1e-15));
    CHECK(d.inputs.gnss.cog == Approx(kPi / 2).epsilon(1e-15));
    const auto south = enu(60.0 * kDeg, 10.0 * kDeg, -60.0 * kDeg, -10.0 * kDeg);  // far: the formula still holds
    CHECK(d.inputs.gnss.north == Approx(south.first).margin(1e-6));
    CHECK(d.inputs.gnss.east == Approx(south.second).margin(1e-6));
    REQUIRE(d.read("$GPRMC,123519,V,6000.0000,N,01000.0000,E,5.0,,230394,,,D") == DTN_NMEA_OK);
    CHECK(d.inputs.gnss.sog == Approx(5.0 * kKnot).epsilon(1e-15));
    CHECK(d.inputs.gnss.cog == Approx(kPi / 2).epsilon(1e-15));  // empty COG: not available, not 0
    CHECK(d.read("$GPRMC,123519,A,6000.0000,N,01000.0000,E,5.0,10.0,230394,,,E") == DTN_NMEA_ERR_STATUS_INVALID);
    CHECK(d.read("$GPRMC,123519,V,6000.0000,N,01000.0000,E,5.0,10.0,230394,,,N") == DTN_NMEA_ERR_STATUS_INVALID);
    CHECK(d.read("$GPRMC,123519,V,6000.0000,N,01000.0000,E,5.0,10.0,230394,,") == DTN_NMEA_ERR_STATUS_INVALID);
    REQUIRE(d.read("$GPRMC,123519,A,6000.0000,N,01000.0000,E,5.0,350.0,230394,,") == DTN_NMEA_OK);  // 2.2: no mode
    CHECK(d.inputs.gnss.cog == Approx(-10.0 * kDeg).epsilon(1e-14));

    REQUIRE(d.read("$GPVTG,054.7,T,034.4,M,005.5,N,010.2,K,A") == DTN_NMEA_OK);
    CHECK(d.inputs.gnss.cog == Approx(54.7 * kDeg).epsilon(1e-15));
    CHECK(d.inputs.gnss.sog == Approx(5.5 * kKnot).epsilon(1e-15));
    REQUIRE(d.read("$GPVTG,054.0,034.4,006.5,010.2") == DTN_NMEA_OK);  // before 3.01: no unit letters
    CHECK(d.inputs.gnss.cog == Approx(54.0 * kDeg).epsilon(1e-15));
    CHECK(d.inputs.gnss.sog == Approx(6.5 * kKnot).epsilon(1e-15));
    CHECK(d.read("$GPVTG,,T,,M,,N,,K,N") == DTN_NMEA_ERR_STATUS_INVALID);  // no fix: counted, not 0 knots
    CHECK(d.read("$GPVTG,,T,,M,,N,,K") == DTN_NMEA_ERR_FIELD_EMPTY);
    CHECK(d.read("$GPVTG,054.7,M,034.4,M,005.5,N,010.2,K,A") == DTN_NMEA_ERR_UNIT);
    CHECK(d.inputs.gnss.sog == Approx(6.5 * kKnot).epsilon(1e-15));
    CHECK(d.counters.accepted[DTN_INPUT_GNSS] == 6u);  // GGA 1, RMC 3, VTG 2
}

TEST_CASE("nmea decode: a refused sentence never changes a sample, whatever the reason") {
    Decoder d;
    for (int ch = 0; ch < DTN_INPUT_COUNT; ++ch) {
        d.inputs.mru.roll = 0.1;
    }
    d.inputs.gyro.heading = 0.3;
    d.inputs.gnss.north = 12.0;
    const dtn_bridge_inputs_t before = d.inputs;
    const std::vector<std::string> refused = {
        "$HEHDT,1.0,",        "$HETHS,10.0,V",          "$TIROT,,A",
        "$VWVBW,1,2,V,,,",    "$GPGGA,1,,,,,0,,,,,,,,", "$GPRMC,1,V,6000.0,N,01000.0,E,1.0,1.0,010101,,,N",
        "$RIRSA,95.0,A,,",    "$RCRPM,E,0,1.0,,A",      "$PSXN,23,x,1,1,1",
        "$GPVTG,,T,,M,,N,,K", "$HEHDT,1e3,T",           "$HEHDT," + std::string(60, '9') + ",T"};
    for (const auto& body : refused) {
        INFO(body);
        CHECK(d.read(body) != DTN_NMEA_OK);
    }
    CHECK(std::memcmp(&before, &d.inputs, sizeof before) == 0);
    std::string line = framed("$HEHDT,1.0,T");
    line[9] = '2';  // checksum now wrong
    CHECK(dtn_nmea_read_sentence(&d.state, &d.params, line.data(), line.size(), 0, &d.inputs, &d.counters) ==
          DTN_NMEA_ERR_CHECKSUM);
    CHECK(d.counters.refused[DTN_NMEA_CHANNEL_UNKNOWN][DTN_NMEA_ERR_CHECKSUM] == 1u);
    CHECK(std::memcmp(&before, &d.inputs, sizeof before) == 0);
}

TEST_CASE("nmea decode: params are checked") {
    dtn_nmea_decode_params_t p;
    dtn_nmea_decode_state_t s;
    dtn_nmea_decode_default_params(&p);
    CHECK(p.rudder_scale == Approx(-kDeg).epsilon(1e-15));
    CHECK(dtn_nmea_decode_init(nullptr, &p) == DTN_ERR_NULL);
    p.reference_latitude = 90.1 * kDeg;
    CHECK(dtn_nmea_decode_init(&s, &p) == DTN_ERR_RANGE);
    p.reference_latitude = NAN;
    CHECK(dtn_nmea_decode_init(&s, &p) == DTN_ERR_NOT_FINITE);
    dtn_nmea_decode_default_params(&p);
    p.rudder_scale = 0.0;
    CHECK(dtn_nmea_decode_init(&s, &p) == DTN_ERR_RANGE);
    dtn_nmea_decode_default_params(&p);
    p.shaft_number = 100;
    CHECK(dtn_nmea_decode_init(&s, &p) == DTN_ERR_RANGE);
}

namespace {
std::string gga(double lat_deg, double lon_deg) {
    char text[96];
    const double alat = std::fabs(lat_deg), alon = std::fabs(lon_deg);
    const int dlat = static_cast<int>(alat), dlon = static_cast<int>(alon);
    std::snprintf(text, sizeof text, "$GPGGA,000000,%02d%010.7f,%c,%03d%010.7f,%c,1,08,,,,,,,", dlat,
                  (alat - dlat) * 60.0, lat_deg < 0 ? 'S' : 'N', dlon, (alon - dlon) * 60.0, lon_deg < 0 ? 'W' : 'E');
    return text;
}
}  // namespace

TEST_CASE("nmea decode: the projection's distance error over a 20 km square at 60 deg N") {
    // Distances between every pair of points of an 11 x 11 grid 20 km across
    // (a run of 1000 s at 10 m/s crosses half of it), in the tangent plane,
    // against the straight line between their ECEF positions (shorter than the
    // arc on the ellipsoid by d^3 / (24 R^2) = 8 mm at 28 km, the diagonal).
    const double lat0 = 60.0, lon0 = 10.0;
    Decoder d(lat0, lon0);
    struct Point {
        double north, east, x[3];
    };
    std::vector<Point> points;
    for (int i = -5; i <= 5; ++i) {
        for (int j = -5; j <= 5; ++j) {
            const double lat = lat0 + i * 0.018, lon = lon0 + j * 0.036;  // 2 km x 2 km steps
            REQUIRE(d.read(gga(lat, lon)) == DTN_NMEA_OK);
            Point p{d.inputs.gnss.north, d.inputs.gnss.east, {}};
            ecef(lat * kDeg, lon * kDeg, p.x);
            points.push_back(p);
        }
    }
    double worst = 0.0;
    for (const auto& a : points) {
        for (const auto& b : points) {
            const double projected = std::hypot(a.north - b.north, a.east - b.east);
            const double chord =
                std::sqrt(std::pow(a.x[0] - b.x[0], 2) + std::pow(a.x[1] - b.x[1], 2) + std::pow(a.x[2] - b.x[2], 2));
            worst = std::max(worst, std::fabs(projected - chord));
        }
    }
    WARN("worst distance error over the 20 km square: " << worst << " m");
    CHECK(worst < 0.02);  // measured 0.0103 m (docs/nmea.md): 4e-7 of the diagonal, far below GNSS noise
    CHECK(points[60].north == Approx(0.0).margin(1e-6));  // the reference itself
    CHECK(points[60].east == Approx(0.0).margin(1e-6));
}

TEST_CASE("nmea decode: longitude differences go the short way across the antimeridian") {
    Decoder d(0.0, 179.99);
    REQUIRE(d.read("$GPGGA,000000,0000.0000,N,17959.9999,W,1,08,,,,,,,") == DTN_NMEA_OK);
    // 179.99 E = 179 deg 59.4' E to 179 deg 59.9999' W: 0.6001' east, not 359.99 deg west
    const auto expected = enu(0.0, 179.99 * kDeg, 0.0, -(180.0 - 0.0001 / 60.0) * kDeg);
    CHECK(d.inputs.gnss.east == Approx(expected.second).margin(1e-6));
    CHECK(d.inputs.gnss.east == Approx(1113.38).margin(0.01));
}
