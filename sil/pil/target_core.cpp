#include "pil/target_core.hpp"

#include "pil/config_lines.hpp"
#include "pil/host_link_transport.hpp"
#include "pil/qemu_transport.hpp"

#include <climits>
#include <unistd.h>

namespace detune::sil::pil {
namespace {

std::string directory_of_this_executable() {
    char path[PATH_MAX];
    const ssize_t n = readlink("/proc/self/exe", path, sizeof path - 1);
    if (n <= 0) return ".";
    std::string p(path, static_cast<size_t>(n));
    const auto slash = p.rfind('/');
    return slash == std::string::npos ? "." : p.substr(0, slash);
}

}  // namespace

void refuse_unsupported(const Scenario& scenario) {
    const std::string target = scenario.string("bridge.target");
    if (target == "host") return;
    const std::string prefix = scenario.source() + ": bridge.target = \"" + target + "\"";
    if (scenario.string("run.mode") != "lockstep")
        throw ScenarioError(prefix +
                            " runs in lockstep only (run.mode = \"lockstep\"): the target's cycles are "
                            "paced by $PDTN,CYC");
    if (scenario.string("bridge.command") != "actuators")
        throw ScenarioError(prefix +
                            " commands set-points over its serial line (HTC, $PDTN,SSP): "
                            "bridge.command = \"generalised_force\" needs bridge.target = \"host\"");
}

std::string qemu_image_of(const Scenario& scenario) {
    const std::string& image = scenario.string("bridge.qemu.image");
    if (!image.empty()) return image;
    return directory_of_this_executable() + "/../firmware-arm/detune_pil_link_mps2_an500.elf";
}

std::unique_ptr<SerialTargetCore> make_serial_target(const Scenario& scenario, const dtn_bridge_params_t& params) {
    const std::string target = scenario.string("bridge.target");
    std::unique_ptr<LineTransport> transport;
    int64_t ns_per_instruction = 1;
    if (target == "qemu") {
        QemuOptions options;
        options.image = qemu_image_of(scenario);
        options.icount_shift = static_cast<int>(scenario.integer("bridge.qemu.icount_shift"));
        ns_per_instruction = int64_t{1} << options.icount_shift;
        options.timeout_s = scenario.real("run.command_timeout");
        transport = std::make_unique<QemuTransport>(options);
    } else {
        transport = std::make_unique<HostLinkTransport>();
    }
    return std::make_unique<SerialTargetCore>(std::move(transport), target, link_config_of(params, scenario), scenario,
                                              nullptr, ns_per_instruction);
}

}  // namespace detune::sil::pil
