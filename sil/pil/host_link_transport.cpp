#include "pil/host_link_transport.hpp"

#include <cstring>
#include <stdexcept>

namespace detune::sil::pil {

HostLinkTransport::HostLinkTransport() : link_(std::make_unique<dtn_link_t>()) {
    std::memset(link_.get(), 0, sizeof *link_);
    io_.context = this;
    io_.write_line = &HostLinkTransport::write_line;
    io_.clock_ns = nullptr;
    dtn_link_init(link_.get(), &io_);
}

void HostLinkTransport::write_line(void* context, const char* line, size_t length) {
    static_cast<HostLinkTransport*>(context)->written_.emplace_back(line, length);
}

void HostLinkTransport::send(const std::string& line) {
    dtn_link_receive(link_.get(), &io_, line.data(), line.size());
}

// Everything the link says in answer to a line it says at once: nothing to wait for.
std::string HostLinkTransport::receive(Deadline, const std::string& awaited) {
    if (written_.empty())
        throw std::runtime_error("bridge.target = \"host_link\": the link wrote nothing more while " + awaited +
                                 " was awaited");
    std::string line = std::move(written_.front());
    written_.pop_front();
    return line;
}

std::string HostLinkTransport::unread() {
    std::string text;
    for (const std::string& line : written_) text += line;
    return text;
}

}  // namespace detune::sil::pil
