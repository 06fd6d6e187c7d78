// A UDP socket on one 61162-450 transmission group, kept on this host: it sends
// on the loopback interface with IP_MULTICAST_TTL 0 (no router forwards it) and
// IP_MULTICAST_LOOP on (so a listener on this host hears it), and listens by
// joining the group on loopback. Tests and runs never put a datagram on a wire.
#pragma once

#include "nmea450/groups.hpp"

#include <cstddef>
#include <cstdint>
#include <string>

namespace detune::sil::nmea450 {

class MulticastSocket {
  public:
    enum class Role { Sender, Listener };
    // On the group's port of `port_base` (port_base.hpp). Throws std::runtime_error
    // naming the group, its address:port and the failing call.
    MulticastSocket(Group group, Role role, uint16_t port_base = kStandardPortBase);
    ~MulticastSocket();
    MulticastSocket(const MulticastSocket&) = delete;
    MulticastSocket& operator=(const MulticastSocket&) = delete;

    // One datagram to the group; throws std::runtime_error if it was not sent whole.
    void send(const std::string& datagram);
    // The next datagram, waiting at most timeout_ms (0: do not wait). False if none came.
    bool receive(std::string& datagram, int timeout_ms);

    Group group() const { return group_; }
    int fd() const { return fd_; }

  private:
    std::string where() const;
    Group group_;
    uint16_t port_base_;
    int fd_ = -1;
};

}  // namespace detune::sil::nmea450
