// The bridge computer a node adapts, by bridge.target (docs/pil.md): "host"
// is the firmware in the node (InProcessBridgeCore, built by the node);
// "host_link" and "qemu" a SerialTargetCore over the link in this process or
// the PIL image on qemu-system-arm.
#pragma once

#include "nodes/bridge_core.hpp"
#include "pil/serial_target_core.hpp"
#include "scenario/scenario.hpp"

#include <memory>
#include <string>

namespace detune::sil::pil {

// Throws ScenarioError for a combination a serial target cannot run (real time; the
// generalised-force command), naming the keys. The bridge node and the plant node both ask,
// so that `detune sim` refuses at once rather than after the plant's wait for a bridge.
void refuse_unsupported(const Scenario& scenario);

// The image bridge.qemu.image names, or by default <directory of
// detune>/../firmware-arm/detune_pil_link_mps2_an500.elf.
std::string qemu_image_of(const Scenario& scenario);

// bridge.target is "host_link" or "qemu": its core, configured (throws as SerialTargetCore does).
std::unique_ptr<SerialTargetCore> make_serial_target(const Scenario& scenario, const dtn_bridge_params_t& params);

}  // namespace detune::sil::pil
