// A JSON string literal of any text: quotes and backslashes escaped, control characters as
// \u00XX. The one escaper of the SIL's JSON (summary.json, detune nmea, detune ship).
#pragma once

#include <cstdio>
#include <string>
#include <string_view>

namespace detune::sil {

inline std::string json_string(std::string_view text) {
    std::string out = "\"";
    for (const char c : text) {
        if (c == '"' || c == '\\') {
            out += '\\';
            out += c;
        } else if (static_cast<unsigned char>(c) < 0x20) {
            char u[8];
            std::snprintf(u, sizeof u, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
            out += u;
        } else {
            out += c;
        }
    }
    return out + "\"";
}

}  // namespace detune::sil
