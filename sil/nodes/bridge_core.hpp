// The narrow seam between the bridge node (LCM, clocks, sequence numbers) and
// the bridge computer it adapts: one cycle in, one command and status out. The
// firmware runs behind it in this process today (InProcessBridgeCore); an
// implementation that speaks to another process or to an emulated processor
// over its serial line takes its place without touching the node.
#pragma once

#include "detune/bridge.h"

#include <memory>

namespace detune::sil {

class BridgeCore {
public:
    virtual ~BridgeCore() = default;
    // One bridge cycle on the inputs as they stand (inputs.utime_us is the cycle's time).
    virtual dtn_status_t step(const dtn_bridge_inputs_t& inputs, dtn_bridge_command_t& command,
                              dtn_bridge_status_t& status) = 0;
};

// dtn_bridge_step() in this process, on its own state. Throws nothing: a refused
// configuration is reported by init_status() (and which parameter by refused()).
class InProcessBridgeCore final : public BridgeCore {
public:
    explicit InProcessBridgeCore(const dtn_bridge_params_t& params) : params_(params) {
        init_status_ = dtn_bridge_init(&state_, &params_);
    }
    dtn_status_t init_status() const { return init_status_; }
    dtn_bridge_param_t refused() const { return state_.refused; }
    dtn_status_t step(const dtn_bridge_inputs_t& inputs, dtn_bridge_command_t& command,
                      dtn_bridge_status_t& status) override {
        return dtn_bridge_step(&state_, &params_, &inputs, &command, &status);
    }

private:
    dtn_bridge_params_t params_;  // the firmware's own copy: const for its whole life
    dtn_bridge_state_t state_{};
    dtn_status_t init_status_;
};

}  // namespace detune::sil
