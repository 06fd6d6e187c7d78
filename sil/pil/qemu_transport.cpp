#include "pil/qemu_transport.hpp"

#include "nodes/stop_request.hpp"

#include <cerrno>
#include <chrono>
#include <cstring>
#include <poll.h>
#include <stdexcept>
#include <sys/socket.h>
#include <thread>
#include <unistd.h>

namespace detune::sil::pil {
namespace {

constexpr size_t kLongestLine = 1024;  // far above the link's 168: a target that never ends a line is broken

}  // namespace

void QemuTransport::fail(const std::string& what, const std::string& awaited) {
    // A closed socket is usually qemu ending: give it a moment, so the error can say how.
    bool alive = qemu_.running();
    for (int i = 0; alive && i < 20; ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
        alive = qemu_.running();
    }
    throw std::runtime_error("bridge.target = \"qemu\": " + what + " while " + awaited + " was awaited" +
                             (alive ? std::string() : "; qemu-system-arm " + qemu_.exit_description()) +
                             "; qemu's stderr: " + qemu_.stderr_text());
}

void QemuTransport::send(const std::string& line) {
    size_t sent = 0;
    while (sent < line.size()) {
        const ssize_t n = ::send(qemu_.serial_fd(), line.data() + sent, line.size() - sent, MSG_NOSIGNAL);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) fail(std::string("the serial socket refused a line (") + std::strerror(errno) + ")", "sending");
        sent += static_cast<size_t>(n);
    }
}

// Polls in slices, so that SIGINT/SIGTERM (detune sim's stop) ends the wait too.
std::string QemuTransport::receive(Deadline deadline, const std::string& awaited) {
    while (true) {
        const size_t end = pending_.find('\n');
        if (end != std::string::npos) {
            std::string line = pending_.substr(0, end + 1);
            pending_.erase(0, end + 1);
            return line;
        }
        if (pending_.size() > kLongestLine) fail("the target sent a line longer than 1024 bytes", awaited);
        if (stop_requested() != 0) fail("asked to stop", awaited);
        if (std::chrono::steady_clock::now() > deadline) fail("the cycle's run.command_timeout ran out", awaited);
        read_available(50, awaited);
    }
}

// Appends what the socket holds after waiting up to wait_ms for it.
void QemuTransport::read_available(int wait_ms, const std::string& awaited) {
    pollfd p{qemu_.serial_fd(), POLLIN, 0};
    const int ready = ::poll(&p, 1, wait_ms);
    if (ready <= 0) return;  // nothing yet, or a signal: the caller's loop looks again
    char buffer[512];
    const ssize_t n = ::recv(qemu_.serial_fd(), buffer, sizeof buffer, 0);
    if (n < 0 && errno == EINTR) return;
    if (n <= 0) fail("the serial socket closed", awaited);
    pending_.append(buffer, static_cast<size_t>(n));
}

// Nothing waited for: what the socket holds now and was not taken.
std::string QemuTransport::unread() {
    read_available(0, "nothing");
    return pending_;
}

}  // namespace detune::sil::pil
