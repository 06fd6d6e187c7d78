#include "pil/serial_traffic.hpp"

namespace detune::sil::pil {

std::vector<uint8_t> joined_lines(const std::vector<std::string>& lines) {
    std::vector<uint8_t> bytes;
    for (const std::string& line : lines)
        for (const char c : line) bytes.push_back(static_cast<uint8_t>(c));
    return bytes;
}

std::vector<std::string> split_lines(const std::vector<uint8_t>& bytes) {
    std::vector<std::string> lines;
    std::string line;
    for (const uint8_t b : bytes) {
        line.push_back(static_cast<char>(b));
        if (line.back() != '\n') continue;
        lines.push_back(line);
        line.clear();
    }
    if (!line.empty()) lines.push_back(line);
    return lines;
}

}  // namespace detune::sil::pil
