#include "log/output_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <system_error>

namespace detune::sil {
namespace fs = std::filesystem;

namespace {

// Large enough that an event log costs one write(2) per ~64 KiB, small
// enough that a killed run loses little.
constexpr size_t kBufferSize = 64 * 1024;

void create_parent_directories(const std::string& path) {
    const fs::path parent = fs::path(path).parent_path();
    if (parent.empty()) return;
    std::error_code ec;
    fs::create_directories(parent, ec);
    if (ec)
        throw std::runtime_error(path + ": cannot create its directory " + parent.string() + " (" + ec.message() + ")");
}

// The file to rename onto: a symbolic link to a regular file is followed, so
// that the link stays and its target is replaced.
std::string rename_target(const std::string& path) {
    std::error_code ec;
    if (!fs::is_symlink(fs::symlink_status(path, ec))) return path;
    const fs::path target = fs::canonical(path, ec);
    return ec ? path : target.string();
}

}  // namespace

OutputFile::OutputFile(const std::string& path) : path_(path) {
    if (path.empty()) throw std::runtime_error("an output file needs a path (got an empty one)");
    create_parent_directories(path);
    struct stat st {};
    if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
        throw std::runtime_error(path + ": is a directory, not a file to write");
    direct_ = ::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode);
    if (direct_) {
        writing_path_ = path;
        fd_ = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
    } else {
        writing_path_ = partial_path(rename_target(path));
        fd_ = ::open(writing_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    }
    if (fd_ < 0) fail("cannot open " + writing_path_ + " for writing", errno);
    buffer_.reserve(kBufferSize);
}

OutputFile::~OutputFile() {
    if (fd_ < 0) return;
    // Not committed (an exception, an interrupted run): keep what was written
    // under the .partial name, ignoring errors -- there is no one to tell.
    if (!failed_ && !buffer_.empty()) {
        const uint8_t* p = buffer_.data();
        size_t left = buffer_.size();
        while (left > 0) {
            const ssize_t n = ::write(fd_, p, left);
            if (n < 0 && errno == EINTR) continue;
            if (n <= 0) break;
            p += n;
            left -= static_cast<size_t>(n);
        }
    }
    ::close(fd_);
}

void OutputFile::fail(const std::string& what, int error_number) {
    failed_ = true;
    throw std::runtime_error(path_ + ": " + what + " (" + std::strerror(error_number) + ")");
}

void OutputFile::write_all(const uint8_t* data, size_t size) {
    while (size > 0) {
        const ssize_t n = ::write(fd_, data, size);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) fail("write failed after " + std::to_string(bytes_written_) + " bytes", errno);
        if (n == 0) fail("write failed after " + std::to_string(bytes_written_) + " bytes", EIO);
        data += n;
        size -= static_cast<size_t>(n);
        bytes_written_ += static_cast<uint64_t>(n);
    }
}

void OutputFile::write(const void* data, size_t size) {
    if (failed_) throw std::runtime_error(path_ + ": an earlier write failed; nothing more is written");
    if (committed_ || fd_ < 0) throw std::logic_error(path_ + ": write after commit");
    const auto* bytes = static_cast<const uint8_t*>(data);
    if (buffer_.size() + size > kBufferSize) flush();
    if (size >= kBufferSize) {
        write_all(bytes, size);  // larger than the buffer: straight through
        return;
    }
    buffer_.insert(buffer_.end(), bytes, bytes + size);
}

void OutputFile::flush() {
    if (failed_) throw std::runtime_error(path_ + ": an earlier write failed; nothing more is written");
    if (fd_ < 0) return;
    write_all(buffer_.data(), buffer_.size());
    buffer_.clear();
}

void OutputFile::close_checked() {
    const int fd = fd_;
    fd_ = -1;
    if (::close(fd) != 0) fail("close failed (the last writes may be lost)", errno);
}

void OutputFile::commit() {
    if (committed_) return;
    flush();
    if (direct_) {
        // A device or pipe: no fsync to ask for (EINVAL there), the writes were checked.
        close_checked();
        committed_ = true;
        return;
    }
    if (::fsync(fd_) != 0) fail("fsync of " + writing_path_ + " failed", errno);
    close_checked();
    const std::string target = rename_target(path_);
    if (std::rename(writing_path_.c_str(), target.c_str()) != 0)
        fail("cannot rename " + writing_path_ + " onto " + target, errno);
    committed_ = true;
    // The rename is durable only once the directory is on disk too.
    const fs::path parent = fs::path(target).parent_path();
    const int dir = ::open(parent.empty() ? "." : parent.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dir < 0) fail("cannot open its directory to fsync the rename", errno);
    const int synced = ::fsync(dir);
    const int error_number = errno;
    ::close(dir);
    if (synced != 0) fail("fsync of its directory failed", error_number);
}

void write_file_atomically(const std::string& path, const std::string& text) {
    OutputFile file(path);
    file.write(text.data(), text.size());
    file.commit();
}

}  // namespace detune::sil
