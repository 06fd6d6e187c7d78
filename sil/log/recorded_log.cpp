#include "log/recorded_log.hpp"

#include "log/log_format.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace detune::sil {
namespace {

std::vector<uint8_t> read_whole_file(const std::string& path) {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) throw std::runtime_error(path + ": cannot open the log (" + std::strerror(errno) + ")");
    std::vector<uint8_t> bytes;
    uint8_t chunk[1 << 16];
    size_t n = 0;
    while ((n = std::fread(chunk, 1, sizeof chunk, f)) > 0) bytes.insert(bytes.end(), chunk, chunk + n);
    const bool failed = std::ferror(f) != 0;
    std::fclose(f);
    if (failed)
        throw std::runtime_error(path + ": read error in the log after " + std::to_string(bytes.size()) + " bytes");
    return bytes;
}

}  // namespace

RecordedLog::RecordedLog(const std::string& path)
    : path_(path), bytes_(read_whole_file(path)), verification_(verify_log(bytes_.data(), bytes_.size())) {}

bool RecordedLog::is_integrity_record(const LogFrame& frame) {
    return frame.channel == log_format::kIntegrityChannel;
}

std::string RecordedLog::problem() const {
    return verification_.complete ? std::string() : path_ + ": " + verification_.problem;
}

}  // namespace detune::sil
