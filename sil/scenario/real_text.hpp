// A real number as the scenario prints it (effective TOML, RUN_CONFIG, `detune keys`).
#pragma once

#include <array>
#include <charconv>
#include <stdexcept>
#include <string>
#include <system_error>

namespace detune::sil {

// The shortest text that parses back to exactly v (std::to_chars without a precision):
// `0.05`, not the 17 digits `0.050000000000000003` of setprecision(17), and still
// bit-exact when read back. A whole number keeps a ".0" so that TOML reads a float.
inline std::string real_text(double v) {
    std::array<char, 32> buffer{};  // the longest shortest double, "-2.2250738585072014e-308", is 24
    const auto [end, error] = std::to_chars(buffer.data(), buffer.data() + buffer.size(), v);
    if (error != std::errc()) throw std::logic_error("real_text: 32 characters do not hold a double");
    std::string text(buffer.data(), end);
    if (text.find_first_of(".eEn") == std::string::npos) text += ".0";
    return text;
}

}  // namespace detune::sil
