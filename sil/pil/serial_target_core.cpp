#include "pil/serial_target_core.hpp"

#include "pil/config_lines.hpp"
#include "pil/serial_line.hpp"

#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace detune::sil::pil {
namespace {

bool is(const std::vector<std::string>& fields, const char* kind) {
    return fields.size() >= 2 && fields[0] == "PDTN" && fields[1] == kind;
}

// A decimal field, or -1 if it is not one.
int64_t decimal(const std::string& text) {
    if (text.empty() || text.size() > 18 || text.find_first_not_of("0123456789") != std::string::npos) return -1;
    return std::strtoll(text.c_str(), nullptr, 10);
}

// Appends the bytes of an even-length upper-case hex field; false if it is not one.
bool append_hex(const std::string& text, std::vector<uint8_t>& bytes) {
    auto nibble = [](char c) { return c >= '0' && c <= '9' ? c - '0' : c >= 'A' && c <= 'F' ? c - 'A' + 10 : -1; };
    if (text.size() % 2 != 0) return false;
    for (size_t i = 0; i < text.size(); i += 2) {
        const int hi = nibble(text[i]), lo = nibble(text[i + 1]);
        if (hi < 0 || lo < 0) return false;
        bytes.push_back(static_cast<uint8_t>(hi * 16 + lo));
    }
    return true;
}

std::string hex8(uint32_t value) {
    static const char digits[] = "0123456789ABCDEF";
    std::string text(8, '0');
    for (int i = 7; i >= 0; --i, value >>= 4) text[static_cast<size_t>(i)] = digits[value & 0xF];
    return text;
}

}  // namespace

SerialTargetCore::SerialTargetCore(std::unique_ptr<LineTransport> transport, std::string target_name,
                                   const dtn_link_config_t& config, const Scenario& scenario,
                                   const std::function<void(std::vector<uint8_t>&)>& tamper, int64_t ns_per_instruction)
    : transport_(std::move(transport)),
      name_(std::move(target_name)),
      source_(scenario.source()),
      timeout_s_(scenario.real("run.command_timeout")),
      ns_per_instruction_(ns_per_instruction),
      sample_lines_(scenario) {
    handshake(config, tamper);
}

void SerialTargetCore::fail(const std::string& what) const {
    throw std::runtime_error("bridge.target = \"" + name_ + "\": " + what);
}

void SerialTargetCore::send(const std::string& line) {
    transport_->send(line);
    traffic_.to_target.push_back(line);
}

std::string SerialTargetCore::receive(const std::string& awaited) {
    std::string line = transport_->receive(timeout_s_, awaited);
    traffic_.from_target.push_back(line);
    return line;
}

// HEL (this build's block version and layout), the block, CFA.
void SerialTargetCore::handshake(const dtn_link_config_t& config,
                                 const std::function<void(std::vector<uint8_t>&)>& tamper) {
    const std::string hello = receive("the target's $PDTN,HEL");
    const auto fields = line_fields(hello);
    if (!line_problem(hello).empty() || !is(fields, "HEL") || fields.size() != 4)
        fail("not a Detune PIL image: its first line was '" + printable(hello) + "', not $PDTN,HEL");
    const std::string expected_layout = hex8(dtn_link_config_layout_id());
    if (decimal(fields[2]) != DTN_LINK_CONFIG_VERSION || fields[3] != expected_layout)
        fail("the target takes block version " + fields[2] + ", layout " + fields[3] + "; this detune writes " +
             std::to_string(DTN_LINK_CONFIG_VERSION) + ", " + expected_layout + " (rebuild the image: make pil)");
    std::vector<uint8_t> block = encode_block(config);
    if (tamper) tamper(block);
    for (const auto& line : configuration_lines(block)) send(line);
    const std::string answer = receive("the target's $PDTN,CFA");
    const auto reply = line_fields(answer);
    if (!line_problem(answer).empty() || !is(reply, "CFA") || reply.size() < 3)
        fail("the target answered the configuration with '" + printable(answer) + "', not $PDTN,CFA");
    if (reply[2] == "A") return;
    std::string reason = reply.size() > 3 ? reply[3] : std::string("(none given)");
    if (reply.size() > 4) reason += " (" + reply[4] + ")";
    throw ScenarioError(source_ + ": bridge.target = \"" + name_ +
                        "\": the target refused the configuration block: " + reason);
}

dtn_status_t SerialTargetCore::step(const dtn_bridge_inputs_t& inputs, dtn_bridge_command_t& command,
                                    dtn_bridge_status_t& status) {
    const int64_t n = cycles_++;
    traffic_ = SerialTraffic{};
    traffic_.cycle = n;
    const std::string where =
        " (cycle " + std::to_string(n) + ", t = " + std::to_string(static_cast<double>(inputs.utime_us) * 1e-6) + " s)";
    for (const auto& line : sample_lines_.of(inputs)) send(line);
    send(sentence_line("PDTN,CYC," + std::to_string(n) + "," + std::to_string(inputs.utime_us)));
    std::vector<uint8_t> record;
    for (;;) {
        const std::string line = receive("the target's $PDTN,END" + where);
        const std::string problem = line_problem(line);
        if (!problem.empty())
            fail("a bad line from the target" + where + ": " + problem + ": '" + printable(line) + "'");
        const auto fields = line_fields(line);
        if (is(fields, "OUT")) {
            if (fields.size() != 4 || decimal(fields[2]) != static_cast<int64_t>(record.size()) ||
                !append_hex(fields[3], record))
                fail("an $PDTN,OUT out of order or malformed" + where + ": '" + printable(line) + "'");
        } else if (is(fields, "END")) {
            if (fields.size() != 5 || decimal(fields[2]) != n)
                fail("the target ended another cycle than " + std::to_string(n) + where + ": '" + printable(line) +
                     "'");
            // END says the target clock's ns (its timer's 40 ns ticks); under -icount an instruction is
            // 2^shift ns of it.
            traffic_.step_instructions = decimal(fields[3]) / ns_per_instruction_;
            traffic_.cycle_instructions = decimal(fields[4]) / ns_per_instruction_;
            break;
        }
    }
    dtn_link_output_t output;
    std::memset(&output, 0, sizeof output);
    const auto outcome = dtn_link_output_decode(record.data(), record.size(), &output);
    if (outcome != DTN_LINK_CONFIG_OK)
        fail(std::string("the cycle's output record does not decode") + where + ": " +
             dtn_link_config_outcome_name(outcome));
    if (static_cast<int64_t>(output.cycle) != n)
        fail("the output record answers cycle " + std::to_string(output.cycle) + where);
    command = output.command;
    status = output.status;
    return output.step_status;
}

}  // namespace detune::sil::pil
