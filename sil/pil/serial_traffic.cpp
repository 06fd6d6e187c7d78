#include "pil/serial_traffic.hpp"

#include <cstring>
#include <stdexcept>

namespace detune::sil::pil {

void put_lines(const std::vector<std::string>& lines, uint8_t* bytes, size_t capacity, int32_t& length,
               const char* what) {
    size_t used = 0;
    for (const std::string& line : lines) {
        if (line.size() > capacity - used)
            throw std::length_error(std::string("PIL_SERIAL: the ") + what + " lines exceed its " +
                                    std::to_string(capacity) + " bytes");
        std::memcpy(bytes + used, line.data(), line.size());
        used += line.size();
    }
    length = static_cast<int32_t>(used);
}

bool get_lines(const uint8_t* bytes, size_t capacity, int32_t length, std::vector<std::string>& lines) {
    lines.clear();
    if (length < 0 || static_cast<size_t>(length) > capacity) return false;
    std::string line;
    for (int32_t i = 0; i < length; ++i) {
        line.push_back(static_cast<char>(bytes[i]));
        if (line.back() != '\n') continue;
        lines.push_back(line);
        line.clear();
    }
    if (!line.empty()) lines.push_back(line);
    return true;
}

}  // namespace detune::sil::pil
