// Helpers of the serial link's tests (header only: tests/CMakeLists.txt globs *.cpp), shared with
// the PIL test's stream generator (tests/embedded/pil_link_stream.cpp): the link on the host with
// its lines captured, the host's side of the protocol (docs/pil.md), sensor lines of a rolling ship.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "detune/link.h"
#include "detune/nmea_sentence.h"

namespace linktest {

// The bridge's defaults (derived), the decoder's, lockstep, the SIL's heartbeat (100 cycles) and
// the HTC's rudder limit = the heading loop's stop (sil/nmea450/command_gateway.hpp).
inline dtn_link_config_t default_config() {
    dtn_link_config_t c{};
    dtn_bridge_default_params(&c.bridge);
    dtn_bridge_derive_params(&c.bridge);
    dtn_nmea_decode_default_params(&c.decode);
    c.timing = DTN_LINK_LOCKSTEP;
    c.heartbeat_cycles = 100u;
    c.rudder_limit = c.bridge.heading.delta_max;
    return c;
}

inline std::vector<uint8_t> encoded(const dtn_link_config_t& config) {
    std::vector<uint8_t> block(DTN_LINK_CONFIG_MAX);
    block.resize(dtn_link_config_encode(&config, block.data(), block.size()));
    if (block.empty()) throw std::runtime_error("link config does not encode");
    return block;
}

// "$PDTN,CFG,0" -> "$PDTN,CFG,0*hh\r\n".
inline std::string framed(const std::string& body) {
    char tail[8];
    std::snprintf(tail, sizeof tail, "*%02X\r\n", dtn_nmea_checksum(body.data() + 1, body.size() - 1));
    return body + tail;
}

inline std::string hex(const uint8_t* bytes, size_t count) {
    std::string out;
    char two[3];
    for (size_t i = 0; i < count; ++i) {
        std::snprintf(two, sizeof two, "%02X", bytes[i]);
        out += two;
    }
    return out;
}

// The block as CFG lines of 28 bytes and the CFE.
inline std::string config_lines(const std::vector<uint8_t>& block) {
    std::string out;
    for (size_t at = 0; at < block.size(); at += 28) {
        const size_t n = std::min<size_t>(28, block.size() - at);
        out += framed("$PDTN,CFG," + std::to_string(at) + "," + hex(&block[at], n));
    }
    return out + framed("$PDTN,CFE," + std::to_string(block.size()));
}

inline std::string cycle_line(uint32_t n, int64_t utime_us) {
    return framed("$PDTN,CYC," + std::to_string(n) + "," + std::to_string(utime_us));
}

// `\s:<sfi>,c:<utime>*hh\` and the framed sentence.
inline std::string tagged(const std::string& sfi, int64_t utime_us, const std::string& body) {
    const std::string fields = "s:" + sfi + ",c:" + std::to_string(utime_us);
    char tail[8];
    std::snprintf(tail, sizeof tail, "*%02X\\", dtn_nmea_checksum(fields.data(), fields.size()));
    return "\\" + fields + tail + framed(body);
}

// `\<fields>*hh\` and the framed sentence.
inline std::string with_tag(const std::string& fields, const std::string& body) {
    char tail[8];
    std::snprintf(tail, sizeof tail, "*%02X\\", dtn_nmea_checksum(fields.data(), fields.size()));
    return "\\" + fields + tail + framed(body);
}

// A ship rolling in head seas: roll amplitude_deg at 0.28 rad/s (about the default bridge's
// omega_e / 2), 7.44 m/s on heading 0 with a small yaw, the shaft at its steady speed.
struct Ship {
    double roll_amplitude_deg = 15.0;
    double roll_frequency = 0.28;  // rad/s
    double speed = 7.44;           // m/s
    double shaft_rpm = 121.67;     // 2.0279 rev/s, the steady shaft speed at 7.44 m/s
};

inline std::string fixed(double v, int decimals) {
    char text[40];
    std::snprintf(text, sizeof text, "%.*f", decimals, v);
    return text;
}

// The sensor lines of time t (s), stamped utime_us: MRU (PSXN,23 and 24), gyro (HDT), speed log
// (VBW), shaft (RPM), rudder (RSA).
inline std::string sensor_lines(const Ship& ship, double t, int64_t utime_us) {
    const double roll = ship.roll_amplitude_deg * std::sin(ship.roll_frequency * t);
    const double roll_rate = ship.roll_amplitude_deg * ship.roll_frequency * std::cos(ship.roll_frequency * t);
    const double yaw_deg = 0.5 * std::sin(0.05 * t);
    const double yaw_rate = 0.5 * 0.05 * std::cos(0.05 * t);
    const double heading = yaw_deg < 0.0 ? yaw_deg + 360.0 : yaw_deg;
    std::string out;
    out += tagged("VD0001", utime_us, "$PSXN,23," + fixed(roll, 3) + ",0.500,0.00,0.10");
    out += tagged("VD0001", utime_us, "$PSXN,24," + fixed(roll_rate, 4) + ",0.0000," + fixed(yaw_rate, 4) + ",0.00");
    out += tagged("HE0001", utime_us, "$HEHDT," + fixed(heading, 2) + ",T");
    out += tagged("VW0001", utime_us, "$VWVBW," + fixed(ship.speed / 0.514444, 2) + ",0.00,A,,,V");
    out += tagged("RC0001", utime_us, "$RCRPM,S,0," + fixed(ship.shaft_rpm, 1) + ",,A");
    out += tagged("RI0001", utime_us, "$RIRSA," + fixed(-2.0 * yaw_deg, 1) + ",A,,");
    return out;
}

// The link on the host, its lines captured, its clock advanced 1000 ns a reading.
struct Host {
    dtn_link_t link{};
    dtn_link_io_t io{};
    std::vector<std::string> lines;
    uint64_t now_ns = 0;
    uint64_t busy = 0;  // a test's busy clock (io.busy_ns), if it sets one

    static void write(void* self, const char* line, size_t length) {
        static_cast<Host*>(self)->lines.emplace_back(line, length);
    }
    static uint64_t clock(void* self) { return static_cast<Host*>(self)->now_ns += 1000u; }
    Host() {
        io = {this, &Host::write, &Host::clock, nullptr};  // busy time = the clock
        dtn_link_init(&link, &io);
    }
    void send(const std::string& bytes) { dtn_link_receive(&link, &io, bytes.data(), bytes.size()); }
    std::vector<std::string> take() {
        std::vector<std::string> out;
        out.swap(lines);
        return out;
    }
};

inline std::unique_ptr<Host> configured_host(const dtn_link_config_t& config = default_config()) {
    auto host = std::make_unique<Host>();
    host->send(config_lines(encoded(config)));
    return host;
}

inline bool starts_with(const std::string& s, const std::string& prefix) {
    return s.compare(0, prefix.size(), prefix) == 0;
}

// The output record of a cycle's OUT lines (their hex fields in order); throws if it does not decode.
inline dtn_link_output_t output_of(const std::vector<std::string>& lines) {
    std::vector<uint8_t> record;
    for (const std::string& line : lines) {
        if (!starts_with(line, "$PDTN,OUT,")) continue;
        const size_t comma = line.find(',', 10);
        const size_t star = line.find('*');
        if (std::stoul(line.substr(10, comma - 10)) != record.size()) throw std::runtime_error("OUT out of order");
        for (size_t i = comma + 1; i + 1 < star; i += 2)
            record.push_back(static_cast<uint8_t>(std::stoul(line.substr(i, 2), nullptr, 16)));
    }
    dtn_link_output_t out{};
    if (dtn_link_output_decode(record.data(), record.size(), &out) != DTN_LINK_CONFIG_OK)
        throw std::runtime_error("OUT record does not decode");
    return out;
}

}  // namespace linktest
