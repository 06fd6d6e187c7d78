#include "transport.hpp"

#include <stdexcept>

namespace detune::sil {

std::unique_ptr<lcm::LCM> open_lcm(const std::string& url) {
    auto lcm = std::make_unique<lcm::LCM>(url);
    if (!lcm->good()) {
        std::string message = "cannot open LCM on " + url + ".";
        if (url.rfind("udpm", 0) == 0)
            message += " UDP multicast needs a multicast route; on loopback add one as root with\n"
                       "    ip route add 224.0.0.0/4 dev lo\n"
                       "or run both nodes in one process with --set run.transport=memq";
        throw std::runtime_error(message);
    }
    return lcm;
}

}  // namespace detune::sil
