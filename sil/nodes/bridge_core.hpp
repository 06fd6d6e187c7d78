// The narrow seam between the bridge node (LCM, clocks, sequence numbers) and
// the bridge computer it adapts: one cycle in, one command and status out. The
// firmware runs behind it in this process today (InProcessBridgeCore); an
// implementation that speaks to another process or to an emulated processor
// over its serial line takes its place without touching the node.
#pragma once

#include "detune/bridge.h"
#include "detune/checkpoint.h"

#include <cstdint>
#include <memory>
#include <vector>

namespace detune::sil {

class BridgeCore {
  public:
    virtual ~BridgeCore() = default;
    // One bridge cycle on the inputs as they stand (inputs.utime_us is the cycle's time).
    virtual dtn_status_t step(const dtn_bridge_inputs_t& inputs, dtn_bridge_command_t& command,
                              dtn_bridge_status_t& status) = 0;
    // Its non-volatile memory (firmware/include/detune/checkpoint.h). Before the first step:
    // resume from a record, now_utime_us being the first cycle's time; the age of the record
    // (s, 0 if its header is unreadable) goes to age_s, the first failing value of a record
    // refused as bad content to bad_field (else nullptr). A refusal leaves the core fresh.
    virtual dtn_checkpoint_outcome_t resume(const std::vector<uint8_t>& record, int64_t now_utime_us, double& age_s,
                                            const char*& bad_field) = 0;
    // After a step stamped utime_us: the record to keep, if one is due (else empty).
    virtual std::vector<uint8_t> checkpoint(int64_t utime_us) = 0;
};

// dtn_bridge_step() in this process, on its own state. Throws nothing: a refused
// configuration is reported by init_status() (and which parameter by refused()).
// config_id names the configuration its checkpoints are made with (the effective
// scenario's FNV-1a 64); checkpoint params that init refuses give no checkpoints.
class InProcessBridgeCore final : public BridgeCore {
  public:
    InProcessBridgeCore(const dtn_bridge_params_t& params, const dtn_checkpoint_params_t& checkpoint,
                        uint64_t config_id)
        : params_(params), checkpoint_params_(checkpoint), config_id_(config_id) {
        init_status_ = dtn_bridge_init(&state_, &params_);
        checkpoints_ = dtn_checkpoint_init(&checkpoint_state_, &checkpoint_params_) == DTN_OK;
    }
    dtn_status_t init_status() const { return init_status_; }
    dtn_bridge_param_t refused() const { return state_.refused; }
    dtn_status_t step(const dtn_bridge_inputs_t& inputs, dtn_bridge_command_t& command,
                      dtn_bridge_status_t& status) override {
        return dtn_bridge_step(&state_, &params_, &inputs, &command, &status);
    }
    dtn_checkpoint_outcome_t resume(const std::vector<uint8_t>& record, int64_t now_utime_us, double& age_s,
                                    const char*& bad_field) override {
        dtn_real_t age = 0;
        const auto outcome = dtn_checkpoint_restore(&state_, &params_, &checkpoint_params_, config_id_, now_utime_us,
                                                    record.data(), record.size(), &age, &bad_field);
        age_s = static_cast<double>(age);
        return outcome;
    }
    std::vector<uint8_t> checkpoint(int64_t utime_us) override {
        if (!checkpoints_ || !dtn_checkpoint_due(&checkpoint_state_, &checkpoint_params_, &state_)) return {};
        std::vector<uint8_t> record(DTN_CHECKPOINT_SIZE);
        record.resize(dtn_checkpoint_save(&state_, &params_, config_id_, utime_us, record.data(), record.size()));
        return record;
    }

  private:
    dtn_bridge_params_t params_;  // the firmware's own copy: const for its whole life
    dtn_bridge_state_t state_{};
    dtn_status_t init_status_;
    dtn_checkpoint_params_t checkpoint_params_;
    uint64_t config_id_;
    dtn_checkpoint_state_t checkpoint_state_{};
    bool checkpoints_ = false;
};

}  // namespace detune::sil
