#include "nmea450/datagram.hpp"

#include <cctype>
#include <stdexcept>

namespace detune::sil::nmea450 {

std::string sfi_problem(std::string_view sfi) {
    if (sfi.size() != 6)
        return "an SFI is 6 characters (two for the talker, four digits), not " + std::to_string(sfi.size());
    for (size_t i = 0; i < 2; ++i)
        if (!std::isupper(static_cast<unsigned char>(sfi[i])) && !std::isdigit(static_cast<unsigned char>(sfi[i])))
            return "its first two characters must be upper-case letters or digits";
    for (size_t i = 2; i < 6; ++i)
        if (!std::isdigit(static_cast<unsigned char>(sfi[i]))) return "its last four characters must be digits";
    return "";
}

std::string checksum_suffix(std::string_view text) {
    unsigned sum = 0;
    for (char c : text) sum ^= static_cast<unsigned char>(c);
    static const char hex[] = "0123456789ABCDEF";
    return std::string{'*', hex[(sum >> 4) & 0xF], hex[sum & 0xF]};
}

Datagram::Datagram() : bytes_("UdPbC", 5) {
    bytes_.push_back('\0');
}

void Datagram::add_line(std::string_view source, std::string_view destination, uint32_t line_count, int64_t time_ms,
                        std::string_view sentence) {
    if (auto p = sfi_problem(source); !p.empty())
        throw std::invalid_argument("61162-450 source '" + std::string(source) + "': " + p);
    if (!destination.empty())
        if (auto p = sfi_problem(destination); !p.empty())
            throw std::invalid_argument("61162-450 destination '" + std::string(destination) + "': " + p);
    if (sentence.size() < 2 || sentence.substr(sentence.size() - 2) != "\r\n")
        throw std::invalid_argument("61162-450 line: the sentence does not end CR LF");
    if (time_ms < 0) throw std::invalid_argument("61162-450 line: negative time c:" + std::to_string(time_ms));
    std::string tag = "s:" + std::string(source);
    if (!destination.empty()) tag += ",d:" + std::string(destination);
    tag += ",n:" + std::to_string(line_count) + ",c:" + std::to_string(time_ms);
    bytes_ += '\\';
    bytes_ += tag;
    bytes_ += checksum_suffix(tag);
    bytes_ += '\\';
    bytes_ += sentence;
    ++lines_;
}

}  // namespace detune::sil::nmea450
