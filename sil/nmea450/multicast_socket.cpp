#include "nmea450/multicast_socket.hpp"

#include <arpa/inet.h>
#include <cerrno>
#include <cstring>
#include <netinet/in.h>
#include <poll.h>
#include <stdexcept>
#include <sys/socket.h>
#include <unistd.h>

namespace detune::sil::nmea450 {
namespace {

constexpr int kReceiveBuffer = 4 << 20;  // 4 MiB: a whole run's burst of a step never overflows it
constexpr size_t kMaxDatagram = 65507;   // the largest UDP payload over IPv4

sockaddr_in group_address(Group g, uint16_t port_base) {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(address_of(spec(g)));
    a.sin_port = htons(port_of(spec(g), port_base));
    return a;
}

}  // namespace

std::string MulticastSocket::where() const {
    const GroupSpec& g = spec(group_);
    return std::string("61162-450 group ") + g.name + " (239.192.0." + std::to_string(g.last_octet) + ":" +
           std::to_string(port_of(g, port_base_)) + ")";
}

MulticastSocket::MulticastSocket(Group group, Role role, uint16_t port_base) : group_(group), port_base_(port_base) {
    fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    if (fd_ < 0) throw std::runtime_error(where() + ": socket: " + std::strerror(errno));
    auto fail = [&](const char* call) {
        const std::string reason = std::strerror(errno);
        ::close(fd_);
        fd_ = -1;
        throw std::runtime_error(where() + ": " + call + ": " + reason +
                                 " (is there a multicast route on loopback? ip route add 224.0.0.0/4 dev lo)");
    };
    in_addr loopback{};
    loopback.s_addr = htonl(INADDR_LOOPBACK);
    if (role == Role::Sender) {
        const unsigned char ttl = 0, loop = 1;
        if (::setsockopt(fd_, IPPROTO_IP, IP_MULTICAST_TTL, &ttl, sizeof ttl) != 0) fail("IP_MULTICAST_TTL 0");
        if (::setsockopt(fd_, IPPROTO_IP, IP_MULTICAST_LOOP, &loop, sizeof loop) != 0) fail("IP_MULTICAST_LOOP");
        if (::setsockopt(fd_, IPPROTO_IP, IP_MULTICAST_IF, &loopback, sizeof loopback) != 0) fail("IP_MULTICAST_IF lo");
        return;
    }
    const int one = 1;
    if (::setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one) != 0) fail("SO_REUSEADDR");
    if (::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &kReceiveBuffer, sizeof kReceiveBuffer) != 0) fail("SO_RCVBUF");
    // Bound to the group's address, so this socket hears that group only (not every group on the port).
    const sockaddr_in a = group_address(group_, port_base_);
    if (::bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) fail("bind");
    ip_mreq join{};
    join.imr_multiaddr = a.sin_addr;
    join.imr_interface = loopback;
    if (::setsockopt(fd_, IPPROTO_IP, IP_ADD_MEMBERSHIP, &join, sizeof join) != 0) fail("IP_ADD_MEMBERSHIP on lo");
}

MulticastSocket::~MulticastSocket() {
    if (fd_ >= 0) ::close(fd_);
}

void MulticastSocket::send(const std::string& datagram) {
    const sockaddr_in a = group_address(group_, port_base_);
    const ssize_t n =
        ::sendto(fd_, datagram.data(), datagram.size(), 0, reinterpret_cast<const sockaddr*>(&a), sizeof a);
    if (n != static_cast<ssize_t>(datagram.size()))
        throw std::runtime_error(where() + ": sendto: " + (n < 0 ? std::strerror(errno) : "sent in part"));
}

bool MulticastSocket::receive(std::string& datagram, int timeout_ms) {
    pollfd p{fd_, POLLIN, 0};
    const int ready = ::poll(&p, 1, timeout_ms);
    if (ready < 0 && errno != EINTR) throw std::runtime_error(where() + ": poll: " + std::strerror(errno));
    if (ready <= 0) return false;
    datagram.resize(kMaxDatagram);
    const ssize_t n = ::recv(fd_, datagram.data(), datagram.size(), 0);
    if (n < 0) {
        if (errno == EAGAIN || errno == EINTR) return false;
        throw std::runtime_error(where() + ": recv: " + std::strerror(errno));
    }
    datagram.resize(static_cast<size_t>(n));
    return true;
}

}  // namespace detune::sil::nmea450
