// The serial line to a bridge computer, as whole lines (CR LF included) both
// ways. Two ends: qemu's UART socket (QemuTransport, the PIL target) and the
// serial-line application compiled for the host, in this process
// (HostLinkTransport: bridge.target = "host_link", and replay of a PIL log).
#pragma once

#include <chrono>
#include <string>

namespace detune::sil::pil {

class LineTransport {
  public:
    virtual ~LineTransport() = default;
    // Sends one line to the target. Throws std::runtime_error if it cannot.
    virtual void send(const std::string& line) = 0;
    using Deadline = std::chrono::steady_clock::time_point;
    // The target's next line. Throws std::runtime_error naming `awaited` if none comes
    // before `deadline` (wall time), or the target is gone.
    virtual std::string receive(Deadline deadline, const std::string& awaited) = 0;
    // What the target has sent that no receive() took yet (without waiting): "" if nothing.
    virtual std::string unread() = 0;
};

}  // namespace detune::sil::pil
