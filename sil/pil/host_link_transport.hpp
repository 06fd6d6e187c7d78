// The serial-line application (firmware/include/detune/link.h) in this process:
// the lines sent go straight into dtn_link_receive, the lines it writes are
// queued for receive(). Its clock is absent (instruction counts 0): the host has
// none that means anything for a target. All its state is one dtn_link_t.
#pragma once

#include "pil/line_transport.hpp"

#include "detune/link.h"

#include <deque>
#include <memory>
#include <string>

namespace detune::sil::pil {

class HostLinkTransport final : public LineTransport {
  public:
    HostLinkTransport();  // the link says $PDTN,HEL at once, as a target at reset
    void send(const std::string& line) override;
    std::string receive(Deadline deadline, const std::string& awaited) override;
    std::string unread() override;

  private:
    static void write_line(void* context, const char* line, size_t length);
    std::unique_ptr<dtn_link_t> link_;  // large (the bridge's state): on the heap, not the stack
    dtn_link_io_t io_{};
    std::deque<std::string> written_;
};

}  // namespace detune::sil::pil
