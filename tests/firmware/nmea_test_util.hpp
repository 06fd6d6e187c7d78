// Helpers of the NMEA tests (header only: the tests' CMakeLists globs *.cpp).
#pragma once

#include <cstdio>
#include <string>

#include "detune/nmea_sentence.h"

namespace nmeatest {

// "$HEHDT,1.0,T" -> "$HEHDT,1.0,T*hh\r\n" with its checksum.
inline std::string framed(const std::string& body) {
    const unsigned sum = dtn_nmea_checksum(body.data() + 1, body.size() - 1);
    char tail[8];
    std::snprintf(tail, sizeof tail, "*%02X\r\n", sum);
    return body + tail;
}

// A TAG block "\s:GP0001,n:1*hh\" around its fields.
inline std::string tag_block(const std::string& fields) {
    const unsigned sum = dtn_nmea_checksum(fields.data(), fields.size());
    char tail[8];
    std::snprintf(tail, sizeof tail, "*%02X\\", sum);
    return "\\" + fields + tail;
}

inline dtn_nmea_error_t parse(const std::string& line, dtn_nmea_sentence_t& s) {
    return dtn_nmea_parse(line.data(), line.size(), &s);
}

inline std::string field(const dtn_nmea_sentence_t& s, int i) {
    return std::string(s.field[i].text, s.field[i].length);
}

}  // namespace nmeatest
