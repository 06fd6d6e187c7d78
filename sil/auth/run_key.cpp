#include "auth/run_key.hpp"

#include <sodium.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace detune::sil {
namespace {

void need_sodium() {
    if (sodium_init() < 0) throw std::runtime_error("libsodium could not initialise (no entropy source?)");
}

std::string why() {
    return std::strerror(errno);
}

// Read exactly kRunKeyBytes, then insist on end of file: a longer file is not a key.
RunKey read_exact_key(int fd, const std::string& what) {
    RunKey key{};
    size_t got = 0;
    while (got < key.size()) {
        const ssize_t n = ::read(fd, key.data() + got, key.size() - got);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) throw std::runtime_error(what + ": cannot read the run key: " + why());
        if (n == 0) break;
        got += static_cast<size_t>(n);
    }
    uint8_t extra = 0;
    ssize_t more = 0;
    do more = ::read(fd, &extra, 1);
    while (more < 0 && errno == EINTR);
    if (got != key.size() || more != 0)
        throw std::runtime_error(what + ": a run key is exactly " + std::to_string(kRunKeyBytes) +
                                 " bytes (make one with `detune keygen FILE`)");
    return key;
}

}  // namespace

RunKey generate_run_key() {
    need_sodium();
    RunKey key{};
    crypto_auth_keygen(key.data());
    return key;
}

void write_key_file(const std::string& path, const RunKey& key) {
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
    if (fd < 0) throw std::runtime_error(path + ": cannot create the key file: " + why());
    const ssize_t n = ::write(fd, key.data(), key.size());
    const bool ok = n == static_cast<ssize_t>(key.size()) && ::fsync(fd) == 0;
    const std::string error = ok ? "" : why();
    if (::close(fd) != 0 || !ok) {
        ::unlink(path.c_str());
        throw std::runtime_error(path + ": cannot write the key file: " + error);
    }
}

RunKey read_key_file(const std::string& path) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
    if (fd < 0) throw std::runtime_error(path + ": cannot open the key file: " + why());
    struct stat st {};
    if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        ::close(fd);
        throw std::runtime_error(path + ": the key file is not a regular file");
    }
    if ((st.st_mode & 077) != 0) {
        ::close(fd);
        char mode[8];
        std::snprintf(mode, sizeof mode, "%04o", static_cast<unsigned>(st.st_mode & 07777));
        throw std::runtime_error(path + ": the key file has mode " + mode +
                                 ": others may read it; make it 0600 (chmod 600 " + path + ")");
    }
    try {
        const RunKey key = read_exact_key(fd, path);
        ::close(fd);
        return key;
    } catch (...) {
        ::close(fd);
        throw;
    }
}

int key_pipe_for_child(const RunKey& key) {
    // Close-on-exec, and numbered above 10 so that the spawn's dup2 onto the child's
    // descriptor always makes a fresh, inheritable one: no other child gets the key.
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error("cannot create the key pipe: " + why());
    const int high = ::fcntl(fds[0], F_DUPFD_CLOEXEC, 10);
    ::close(fds[0]);
    fds[0] = high;
    if (high < 0) {
        ::close(fds[1]);
        throw std::runtime_error("cannot create the key pipe: " + why());
    }
    // 32 bytes fit any pipe buffer: the write completes before the child exists.
    const ssize_t n = ::write(fds[1], key.data(), key.size());
    ::close(fds[1]);
    if (n != static_cast<ssize_t>(key.size())) {
        ::close(fds[0]);
        throw std::runtime_error("cannot write the key pipe: " + why());
    }
    return fds[0];
}

RunKey read_key_fd(int fd) {
    const RunKey key = read_exact_key(fd, "key descriptor " + std::to_string(fd));
    ::close(fd);
    return key;
}

}  // namespace detune::sil
