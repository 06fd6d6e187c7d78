#include "transport.hpp"

#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace detune::sil {
namespace {

std::string udpm_url(int port) {
    return std::string("udpm://") + kMulticastGroup + ":" + std::to_string(port) + "?ttl=0";
}

// A UDP port nobody on this host has bound: bind port 0 without SO_REUSEADDR
// (which refuses a port another run's LCM socket holds), read what the kernel
// chose, release it for LCM to bind.
int free_udp_port() {
    const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    if (fd < 0) throw std::runtime_error(std::string("cannot open a UDP socket: ") + std::strerror(errno));
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_addr.s_addr = htonl(INADDR_ANY);
    address.sin_port = 0;
    socklen_t length = sizeof address;
    const bool ok = ::bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) == 0 &&
                    ::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length) == 0;
    const int error = errno;
    ::close(fd);
    if (!ok) throw std::runtime_error(std::string("cannot find a free UDP port: ") + std::strerror(error));
    return ntohs(address.sin_port);
}

}  // namespace

std::unique_ptr<lcm::LCM> open_lcm(const std::string& url) {
    auto lcm = std::make_unique<lcm::LCM>(url);
    if (!lcm->good()) {
        std::string message = "cannot open LCM on " + url + ".";
        if (url.rfind("udpm", 0) == 0)
            message +=
                " UDP multicast needs a multicast route; on loopback add one as root with\n"
                "    ip route add 224.0.0.0/4 dev lo\n"
                "or run both nodes in one process with --set run.transport=memq";
        throw std::runtime_error(message);
    }
    return lcm;
}

std::string fixed_lcm_url() {
    return udpm_url(kFixedPort);
}

std::string run_lcm_url(const std::string& configured, bool own_port) {
    if (configured != "auto") return configured;
    return own_port ? udpm_url(free_udp_port()) : fixed_lcm_url();
}

}  // namespace detune::sil
