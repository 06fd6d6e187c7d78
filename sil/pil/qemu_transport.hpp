// The PIL target's serial line: qemu's UART0 socket, split into lines.
#pragma once

#include "pil/line_transport.hpp"
#include "pil/qemu_process.hpp"

#include <string>

namespace detune::sil::pil {

class QemuTransport final : public LineTransport {
  public:
    explicit QemuTransport(const QemuOptions& options) : qemu_(options) {}
    void send(const std::string& line) override;
    std::string receive(Deadline deadline, const std::string& awaited) override;
    std::string unread() override;

  private:
    // Throws naming `awaited`, with how qemu ended and its stderr.
    [[noreturn]] void fail(const std::string& what, const std::string& awaited);
    void read_available(int wait_ms, const std::string& awaited);
    QemuProcess qemu_;
    std::string pending_;  // bytes received after the last whole line
};

}  // namespace detune::sil::pil
