#include "nmea450/sensor_sentences.hpp"

#include "detune/nmea_encode.h"
#include "nmea450/datagram.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace detune::sil::nmea450 {
namespace {

constexpr double kDeg = 180.0 / M_PI;      // deg per rad
constexpr double kKnot = 3600.0 / 1852.0;  // kn per m/s

// One sentence through the firmware's writer: begin, the fields `body` writes, end.
template <class Body>
std::string write(char start, const char* address, Body&& body) {
    char buffer[DTN_NMEA_MAX_LENGTH + 1];
    dtn_nmea_writer_t w;
    dtn_nmea_write_begin(&w, buffer, sizeof buffer, start, address);
    body(w);
    const dtn_nmea_error_t e = dtn_nmea_write_end(&w);
    if (e != DTN_NMEA_OK) throw std::invalid_argument(std::string("NMEA ") + address + ": " + dtn_nmea_error_name(e));
    return std::string(buffer, w.length);
}

// Degrees in [0, 360) for a heading in rad, so that writing with `decimals` never gives 360.
double compass_degrees(double heading, int decimals) {
    double d = std::fmod(heading * kDeg, 360.0);
    if (d < 0.0) d += 360.0;
    const double top = 360.0 - 0.5 * std::pow(10.0, -decimals);
    return d >= top ? 0.0 : d;
}

// ddmm.mmmmm / dddmm.mmmmm and the hemisphere letter, rounded in whole 1e-5 minutes
// (so 59.999995' carries into the next degree instead of reading 60.00000').
void write_angle(dtn_nmea_writer_t& w, double radians, int degree_digits, char positive, char negative) {
    const double scale = std::pow(10.0, Resolution::kMinutes);
    const long long units = std::llround(std::fabs(radians) * kDeg * 60.0 * scale);
    const long long per_degree = static_cast<long long>(60.0 * scale);
    const long long degrees = units / per_degree, rest = units % per_degree;
    char text[64];
    std::snprintf(text, sizeof text, "%0*lld%02lld.%05lld", degree_digits, degrees,
                  rest / static_cast<long long>(scale), rest % static_cast<long long>(scale));
    dtn_nmea_write_text(&w, text);
    dtn_nmea_write_char(&w, radians < 0.0 ? negative : positive);
}

// hhmmss.ss of the simulation time (within its day).
void write_utc(dtn_nmea_writer_t& w, int64_t utime) {
    const int64_t centis = (utime / 10000) % (24 * 3600 * 100);
    char text[64];
    std::snprintf(text, sizeof text, "%02lld%02lld%02lld.%02lld", static_cast<long long>(centis / 360000),
                  static_cast<long long>(centis / 6000 % 60), static_cast<long long>(centis / 100 % 60),
                  static_cast<long long>(centis % 100));
    dtn_nmea_write_text(&w, text);
}

}  // namespace

// Seapath: roll positive port up (= starboard down, the bridge's phi), pitch bow up, heave down.
std::vector<std::string> SensorSentences::mru(const detune::mru_t& m) const {
    auto attitude = write('$', "PSXN", [&](dtn_nmea_writer_t& w) {
        dtn_nmea_write_text(&w, "23");
        dtn_nmea_write_fixed(&w, m.roll * kDeg, Resolution::kAttitudeDeg);
        dtn_nmea_write_fixed(&w, m.pitch * kDeg, Resolution::kAttitudeDeg);
        dtn_nmea_write_empty(&w);  // heading: the gyrocompass' business
        dtn_nmea_write_fixed(&w, m.heave, Resolution::kHeaveM);
    });
    auto rates = write('$', "PSXN", [&](dtn_nmea_writer_t& w) {
        dtn_nmea_write_text(&w, "24");
        dtn_nmea_write_fixed(&w, m.roll_rate * kDeg, Resolution::kRateDegS);
        dtn_nmea_write_fixed(&w, m.pitch_rate * kDeg, Resolution::kRateDegS);
        dtn_nmea_write_fixed(&w, m.yaw_rate * kDeg, Resolution::kRateDegS);
        dtn_nmea_write_empty(&w);  // vertical velocity: the bridge does not read it
    });
    return {attitude, rates};
}

std::vector<std::string> SensorSentences::gyro(const detune::gyro_t& m) const {
    return {write('$', "HEHDT", [&](dtn_nmea_writer_t& w) {
        dtn_nmea_write_fixed(&w, compass_degrees(m.heading, Resolution::kHeadingDeg), Resolution::kHeadingDeg);
        dtn_nmea_write_char(&w, 'T');
    })};
}

// VBW: longitudinal water speed (negative astern), status A; the transverse and ground fields empty.
std::vector<std::string> SensorSentences::speed_log(const detune::speedlog_t& m) const {
    return {write('$', "VWVBW", [&](dtn_nmea_writer_t& w) {
        dtn_nmea_write_fixed(&w, m.speed * kKnot, Resolution::kSpeedKn);
        dtn_nmea_write_empty(&w);
        dtn_nmea_write_char(&w, 'A');
        dtn_nmea_write_empty(&w);
        dtn_nmea_write_empty(&w);
        dtn_nmea_write_char(&w, 'V');
    })};
}

// GGA (quality 1, a GPS fix) for the position, VTG (mode A) for SOG and COG.
std::vector<std::string> SensorSentences::gnss(const detune::gnss_t& m) const {
    const Geodetic p = plane_.unproject(m.north, m.east);
    auto position = write('$', "GPGGA", [&](dtn_nmea_writer_t& w) {
        write_utc(w, m.utime);
        write_angle(w, p.latitude, 2, 'N', 'S');
        write_angle(w, p.longitude, 3, 'E', 'W');
        dtn_nmea_write_char(&w, '1');
        dtn_nmea_write_text(&w, "08");
        dtn_nmea_write_text(&w, "1.0");
        dtn_nmea_write_text(&w, "0.0");  // antenna height above the geoid: the ship model's waterline
        dtn_nmea_write_char(&w, 'M');
        dtn_nmea_write_empty(&w);
        dtn_nmea_write_char(&w, 'M');
        dtn_nmea_write_empty(&w);
        dtn_nmea_write_empty(&w);
    });
    auto track = write('$', "GPVTG", [&](dtn_nmea_writer_t& w) {
        dtn_nmea_write_fixed(&w, compass_degrees(m.cog, Resolution::kHeadingDeg), Resolution::kHeadingDeg);
        dtn_nmea_write_char(&w, 'T');
        dtn_nmea_write_empty(&w);
        dtn_nmea_write_char(&w, 'M');
        dtn_nmea_write_fixed(&w, std::fabs(m.sog) * kKnot, Resolution::kSpeedKn);
        dtn_nmea_write_char(&w, 'N');
        dtn_nmea_write_fixed(&w, std::fabs(m.sog) * 3.6, Resolution::kSpeedKn);
        dtn_nmea_write_char(&w, 'K');
        dtn_nmea_write_char(&w, 'A');
    });
    return {position, track};
}

// RPM: source S, shaft 0 (single), rev/min (negative counter-clockwise), pitch empty, status A.
std::vector<std::string> SensorSentences::shaft(const detune::shaft_t& m) const {
    return {write('$', "ERRPM", [&](dtn_nmea_writer_t& w) {
        dtn_nmea_write_char(&w, 'S');
        dtn_nmea_write_char(&w, '0');
        dtn_nmea_write_fixed(&w, m.shaft_speed * 60.0, Resolution::kRpm);
        dtn_nmea_write_empty(&w);
        dtn_nmea_write_char(&w, 'A');
    })};
}

// RSA: positive to starboard, the bridge's rudder angle positive to port: RSA = -delta.
std::vector<std::string> SensorSentences::rudder(const detune::rudder_t& m) const {
    return {write('$', "RIRSA", [&](dtn_nmea_writer_t& w) {
        dtn_nmea_write_fixed(&w, -m.angle * kDeg, Resolution::kRudderDeg);
        dtn_nmea_write_char(&w, 'A');
        dtn_nmea_write_empty(&w);
        dtn_nmea_write_empty(&w);
    })};
}

std::string tick_sentence(int64_t step) {
    if (step < 0 || step > 4294967295LL) throw std::invalid_argument("$PDTN,TCK: step " + std::to_string(step));
    return write('$', "PDTN", [&](dtn_nmea_writer_t& w) {
        dtn_nmea_write_text(&w, "TCK");
        dtn_nmea_write_uint(&w, static_cast<uint32_t>(step), 0);
    });
}

int64_t tick_step(const std::string& sentence) {
    const std::string head = "$PDTN,TCK,";
    if (sentence.compare(0, head.size(), head) != 0) return -1;
    const auto star = sentence.find('*', head.size());
    if (star == std::string::npos || star == head.size() || star - head.size() > 10) return -1;
    if (sentence.compare(star, std::string::npos,
                         checksum_suffix(std::string_view(sentence).substr(1, star - 1)) + "\r\n") != 0)
        return -1;
    int64_t step = 0;
    for (size_t i = head.size(); i < star; ++i) {
        if (sentence[i] < '0' || sentence[i] > '9') return -1;
        step = step * 10 + (sentence[i] - '0');
    }
    return step;
}

}  // namespace detune::sil::nmea450
