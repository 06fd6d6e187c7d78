#include "nmea450/port_base.hpp"

#include <array>
#include <cerrno>
#include <cstring>
#include <netinet/in.h>
#include <stdexcept>
#include <sys/socket.h>
#include <unistd.h>

namespace detune::sil::nmea450 {
namespace {

constexpr int kAttempts = 64;

// A UDP socket bound, without SO_REUSEADDR, to `port` on every address: it binds
// only if no socket on this host holds the port (a listener's SO_REUSEADDR does
// not let a second one without it in). -1 if the port is taken.
int hold_port(uint16_t port) {
    const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    if (fd < 0)
        throw std::runtime_error(std::string("nmea450 ports: cannot open a UDP socket: ") + std::strerror(errno));
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_ANY);
    a.sin_port = htons(port);
    if (::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) == 0) return fd;
    ::close(fd);
    return -1;
}

// A port the kernel calls free (bind to port 0), released at once.
uint16_t kernel_free_port() {
    const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    if (fd < 0)
        throw std::runtime_error(std::string("nmea450 ports: cannot open a UDP socket: ") + std::strerror(errno));
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_ANY);
    socklen_t length = sizeof a;
    const bool ok = ::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) == 0 &&
                    ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &length) == 0;
    const int error = errno;
    ::close(fd);
    if (!ok)
        throw std::runtime_error(std::string("nmea450 ports: cannot find a free UDP port: ") + std::strerror(error));
    return ntohs(a.sin_port);
}

// Are all the group ports of `base` free now? (All held at once, then released.)
bool all_free(uint16_t base) {
    std::array<int, kGroups> held{};
    held.fill(-1);
    bool free = true;
    for (int g = 0; g < kGroups && free; ++g) {
        held[static_cast<size_t>(g)] = hold_port(port_of(kGroupTable[g], base));
        free = held[static_cast<size_t>(g)] >= 0;
    }
    for (int fd : held)
        if (fd >= 0) ::close(fd);
    return free;
}

}  // namespace

uint16_t run_port_base(const std::string& configured, bool own_ports) {
    if (configured == "standard") return kStandardPortBase;
    if (configured != "auto")
        throw std::invalid_argument("sensors.nmea450.ports = \"" + configured +
                                    "\": expected \"standard\" or \"auto\"");
    if (!own_ports) return kStandardPortBase;
    const uint16_t highest_octet = kGroupTable[kGroups - 1].last_octet;
    for (int attempt = 0; attempt < kAttempts; ++attempt) {
        // The kernel's free port is the first group's (last octet 1); the others follow it.
        const uint16_t port = kernel_free_port();
        if (port <= kGroupTable[0].last_octet || port > 65535 - highest_octet) continue;
        const auto base = static_cast<uint16_t>(port - kGroupTable[0].last_octet);
        if (base != kStandardPortBase && all_free(base)) return base;
    }
    throw std::runtime_error("nmea450 ports: no base with all " + std::to_string(kGroups) +
                             " group ports free on this host in " + std::to_string(kAttempts) +
                             " attempts; set sensors.nmea450.ports = \"standard\"");
}

}  // namespace detune::sil::nmea450
