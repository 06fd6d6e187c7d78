// A bridge computer on the other end of a serial line (docs/pil.md): the
// BridgeCore the node drives when bridge.target is "qemu" (the PIL image) or
// "host_link" (the same serial-line application in this process).
//
// At construction it waits for the target's $PDTN,HEL (its block version and
// layout id must be this build's), sends the configuration block and requires
// $PDTN,CFA,A. Each step sends the fresh samples' sentences behind their TAG
// blocks, then $PDTN,CYC,<n>,<utime>, and reads the target's lines up to its
// $PDTN,END,<n>,...: the output record ($PDTN,OUT) is the step's command,
// status and return; the HTC and $PDTN,SSP must be what the firmware's writers
// make of it; the other sentences (STA, ALF, ALC, HBT) are kept with the
// traffic. Any violation throws naming the cycle: a bad checksum, another n, a
// line of another kind (a HEL: the target reset), a record beyond
// DTN_LINK_OUTPUT_MAX or that does not decode, no END within
// run.command_timeout of the cycle's start, lines left over after an END. The target keeps no
// checkpoint: resume() finds NONE, checkpoint() gives nothing.
#pragma once

#include "nodes/bridge_core.hpp"
#include "pil/line_transport.hpp"
#include "pil/sample_lines.hpp"
#include "pil/serial_traffic.hpp"

#include "detune/link.h"

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace detune::sil::pil {

class SerialTargetCore final : public BridgeCore {
  public:
    // What the target is called in messages ("qemu", "host_link").
    // tamper: a test's hook on the encoded block before it is sent (null: none).
    // Throws ScenarioError on a refused block (quoting the target's reason), std::runtime_error
    // on a target that does not speak the link.
    // ns_per_instruction: what END's virtual ns are turned into instructions with (qemu
    // -icount shift=S: 2^S; the host twin has no clock, its counts are 0 whatever it is).
    SerialTargetCore(std::unique_ptr<LineTransport> transport, std::string target_name, const dtn_link_config_t& config,
                     const Scenario& scenario, const std::function<void(std::vector<uint8_t>&)>& tamper = nullptr,
                     int64_t ns_per_instruction = 1);

    dtn_status_t step(const dtn_bridge_inputs_t& inputs, dtn_bridge_command_t& command,
                      dtn_bridge_status_t& status) override;
    dtn_checkpoint_outcome_t resume(const std::vector<uint8_t>&, int64_t, double& age_s,
                                    const char*& bad_field) override {
        age_s = 0.0;
        bad_field = nullptr;
        return DTN_CHECKPOINT_NONE;
    }
    std::vector<uint8_t> checkpoint(int64_t) override { return {}; }

    // The last exchange: the start-up one until the first step, then the last cycle's.
    const SerialTraffic& traffic() const { return traffic_; }

  private:
    void handshake(const dtn_link_config_t& config, const std::function<void(std::vector<uint8_t>&)>& tamper);
    void send(const std::string& line);
    std::string receive(const std::string& awaited);
    dtn_link_output_t read_answer(int64_t n, const std::string& where);
    void read_end(const std::vector<std::string>& fields, int64_t n, const std::string& where, const std::string& line);
    void check_setpoint_lines(const dtn_link_output_t& output, const std::string& where) const;
    [[noreturn]] void fail(const std::string& what) const;

    std::unique_ptr<LineTransport> transport_;
    std::string name_;
    std::string source_;
    double timeout_s_;
    int64_t ns_per_instruction_;
    dtn_real_t rudder_limit_;           // the configuration's, as the target's HTC writes it
    LineTransport::Deadline deadline_;  // of the exchange under way (the start-up one, a cycle)
    SampleLines sample_lines_;
    int64_t cycles_ = 0;
    SerialTraffic traffic_;
};

}  // namespace detune::sil::pil
