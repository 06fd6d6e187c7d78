#include "pil/serial_line.hpp"

#include "nmea450/datagram.hpp"

namespace detune::sil::pil {

std::string sentence_line(std::string_view body) {
    return "$" + std::string(body) + nmea450::checksum_suffix(body) + "\r\n";
}

std::string tagged_line(std::string_view sfi, int64_t utime_us, std::string_view sentence) {
    const std::string tag = "s:" + std::string(sfi) + ",c:" + std::to_string(utime_us);
    return "\\" + tag + nmea450::checksum_suffix(tag) + "\\" + std::string(sentence);
}

std::string line_problem(std::string_view line) {
    if (line.size() < 6 || line.substr(line.size() - 2) != "\r\n") return "no CR LF";
    if (line[0] != '$' && line[0] != '!') return "no $ at its start";
    const size_t star = line.size() - 5;
    if (line[star] != '*') return "no *hh checksum";
    const std::string expected = nmea450::checksum_suffix(line.substr(1, star - 1));
    if (line.substr(star, 3) != expected)
        return "checksum " + std::string(line.substr(star, 3)) + ", expected " + expected;
    return {};
}

std::vector<std::string> line_fields(std::string_view line) {
    std::vector<std::string> fields;
    const size_t star = line.find('*');
    const std::string_view body = line.substr(1, (star == std::string_view::npos ? line.size() : star) - 1);
    size_t start = 0;
    while (true) {
        const size_t comma = body.find(',', start);
        fields.emplace_back(
            body.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
        if (comma == std::string_view::npos) return fields;
        start = comma + 1;
    }
}

std::string printable(std::string_view line) {
    while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.remove_suffix(1);
    return std::string(line);
}

}  // namespace detune::sil::pil
