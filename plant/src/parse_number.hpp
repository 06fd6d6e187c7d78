#pragma once
// Strict text-to-number conversion for the mesh parsers (private to the plant library): the
// whole token must be the number, and a coordinate must be finite. std::istream >> double
// stops at the first bad character and sets nothing readable on failure; std::stoi accepts
// "2x" as 2. Both let a corrupt file through or blame the wrong thing.
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <optional>
#include <string>

namespace detune::plant::detail {

// The double the whole of `token` spells (strtod syntax, C locale), or nullopt. Tokens come
// from splitting on white space, so strtod's skipping of leading blanks never applies.
inline std::optional<double> parse_double(const std::string& token) {
    if (token.empty()) return std::nullopt;
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(token.c_str(), &end);
    if (end != token.c_str() + token.size()) return std::nullopt;
    // ERANGE on underflow gives a denormal or 0, a finite value: accepted. Overflow gives
    // +-HUGE_VAL, which the caller's finiteness check refuses with the token in the message.
    return v;
}

// The int the whole of `token` spells (optional sign, decimal digits), or nullopt (also when
// it does not fit an int).
inline std::optional<int> parse_int(const std::string& token) {
    if (token.empty()) return std::nullopt;
    char* end = nullptr;
    errno = 0;
    const long v = std::strtol(token.c_str(), &end, 10);
    if (end != token.c_str() + token.size() || errno == ERANGE) return std::nullopt;
    if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) return std::nullopt;
    return static_cast<int>(v);
}

}  // namespace detune::plant::detail
