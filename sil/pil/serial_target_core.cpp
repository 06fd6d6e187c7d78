#include "pil/serial_target_core.hpp"

#include "pil/config_lines.hpp"
#include "pil/serial_line.hpp"

#include "detune/nmea_encode.h"
#include "detune/nmea_hex.h"

#include <charconv>
#include <cstring>
#include <stdexcept>

namespace detune::sil::pil {
namespace {

bool is(const std::vector<std::string>& fields, const char* kind) {
    return fields.size() >= 2 && fields[0] == "PDTN" && fields[1] == kind;
}

// A line's kind: a proprietary sentence's ($PDTN,<kind>), else the formatter after the
// two-letter talker ($IIHTC: HTC); "" if neither.
std::string kind_of(const std::vector<std::string>& fields) {
    if (fields.empty()) return "";
    if (fields[0] == "PDTN") return fields.size() >= 2 ? fields[1] : "";
    return fields[0].size() == 5 ? fields[0].substr(2) : "";
}

// The lines a cycle's answer may hold (docs/pil.md, "A cycle"), END last.
bool cycle_kind(const std::string& kind) {
    for (const char* k : {"HTC", "SSP", "STA", "ALF", "ALC", "HBT", "OUT", "END"})
        if (kind == k) return true;
    return false;
}

// A decimal field (digits only, within int64), or -1 if it is not one.
int64_t decimal(const std::string& text) {
    if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos) return -1;
    int64_t value = -1;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
    return error == std::errc() && end == text.data() + text.size() ? value : -1;
}

// What a firmware writer makes ("" if it refuses: then the target sends nothing either).
template <class Write>
std::string written_line(Write write) {
    char buffer[DTN_NMEA_MAX_LENGTH + 1];
    size_t length = 0;
    return write(buffer, sizeof buffer, &length) == DTN_NMEA_OK ? std::string(buffer, length) : std::string();
}

// Appends the bytes of an even-length upper-case hex field (the firmware's decoder); false if
// it is not one.
bool append_hex(const std::string& text, std::vector<uint8_t>& bytes) {
    std::vector<uint8_t> decoded(text.size() / 2);
    size_t count = 0;
    if (!dtn_hex_decode(text.data(), text.size(), decoded.data(), decoded.size(), &count)) return false;
    bytes.insert(bytes.end(), decoded.begin(), decoded.begin() + static_cast<std::ptrdiff_t>(count));
    return true;
}

// A 32-bit value as the HEL writes it: 8 digits, most significant first (the firmware's encoder).
std::string hex8(uint32_t value) {
    const uint8_t big_endian[4] = {static_cast<uint8_t>(value >> 24), static_cast<uint8_t>(value >> 16),
                                   static_cast<uint8_t>(value >> 8), static_cast<uint8_t>(value)};
    char text[9];
    dtn_hex_encode(big_endian, sizeof big_endian, text, sizeof text);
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
      rudder_limit_(config.rudder_limit),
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
    std::string line = transport_->receive(deadline_, awaited);
    traffic_.from_target.push_back(line);
    return line;
}

// HEL (this build's block version and layout), the block, CFA.
void SerialTargetCore::handshake(const dtn_link_config_t& config,
                                 const std::function<void(std::vector<uint8_t>&)>& tamper) {
    deadline_ = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                       std::chrono::duration<double>(timeout_s_));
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
    const std::string where =
        " (cycle " + std::to_string(n) + ", t = " + std::to_string(static_cast<double>(inputs.utime_us) * 1e-6) + " s)";
    const std::string left_over = transport_->unread();
    if (!left_over.empty())
        fail("the target sent lines after the previous cycle's END" + where + ": '" + printable(left_over) + "'");
    traffic_ = SerialTraffic{};
    traffic_.cycle = n;
    // One deadline for the whole cycle: a target that keeps talking without its END times out too.
    deadline_ = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                       std::chrono::duration<double>(timeout_s_));
    for (const auto& line : sample_lines_.of(inputs)) send(line);
    send(sentence_line("PDTN,CYC," + std::to_string(n) + "," + std::to_string(inputs.utime_us)));
    const dtn_link_output_t output = read_answer(n, where);
    check_setpoint_lines(output, where);
    command = output.command;
    status = output.status;
    return output.step_status;
}

// The target's lines up to its END n: the output record decoded, END's costs kept.
dtn_link_output_t SerialTargetCore::read_answer(int64_t n, const std::string& where) {
    std::vector<uint8_t> record;
    for (;;) {
        const std::string line = receive("the target's $PDTN,END" + where);
        const std::string problem = line_problem(line);
        if (!problem.empty())
            fail("a bad line from the target" + where + ": " + problem + ": '" + printable(line) + "'");
        const auto fields = line_fields(line);
        const std::string kind = kind_of(fields);
        if (kind == "HEL") fail("the target reset" + where + ": '" + printable(line) + "'");
        if (!cycle_kind(kind)) fail("a line a cycle does not hold" + where + ": '" + printable(line) + "'");
        if (kind == "OUT") {
            if (fields.size() != 4 || decimal(fields[2]) != static_cast<int64_t>(record.size()) ||
                fields[3].size() / 2 > DTN_LINK_OUTPUT_MAX - record.size() || !append_hex(fields[3], record))
                fail("an $PDTN,OUT out of order, malformed or beyond " + std::to_string(DTN_LINK_OUTPUT_MAX) +
                     " bytes" + where + ": '" + printable(line) + "'");
        } else if (kind == "END") {
            read_end(fields, n, where, line);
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
    return output;
}

// $PDTN,END,<n>,<step ns>,<cycle ns>: this cycle's, its costs decimal.
void SerialTargetCore::read_end(const std::vector<std::string>& fields, int64_t n, const std::string& where,
                                const std::string& line) {
    if (fields.size() != 5 || decimal(fields[2]) != n)
        fail("the target ended another cycle than " + std::to_string(n) + where + ": '" + printable(line) + "'");
    const int64_t step_ns = decimal(fields[3]), cycle_ns = decimal(fields[4]);
    if (step_ns < 0 || cycle_ns < 0)
        fail("an END whose costs are not decimal ns" + where + ": '" + printable(line) + "'");
    // END says the target clock's ns (its timer's 40 ns ticks); under -icount an instruction is
    // 2^shift ns of it.
    traffic_.step_instructions = step_ns / ns_per_instruction_;
    traffic_.cycle_instructions = cycle_ns / ns_per_instruction_;
}

// The target's HTC and $PDTN,SSP must be what the firmware's writers make of the record it
// sent (the same writers and arguments as the target's cycle): else an actuator would be
// ordered something the record, which the node uses, does not say.
void SerialTargetCore::check_setpoint_lines(const dtn_link_output_t& output, const std::string& where) const {
    const std::string htc = written_line([&](char* b, size_t c, size_t* l) {
        return dtn_nmea_write_htc_rudder(b, c, l, "II", output.command.rudder_angle_setpoint, rudder_limit_);
    });
    const std::string ssp = written_line([&](char* b, size_t c, size_t* l) {
        return dtn_nmea_write_shaft_setpoint(b, c, l, 0u, output.command.shaft_speed_setpoint, true);
    });
    for (const auto& [kind, expected] : {std::pair<std::string, std::string>{"HTC", htc}, {"SSP", ssp}}) {
        std::string seen;
        for (const auto& line : traffic_.from_target)
            if (kind_of(line_fields(line)) == kind) seen += line;
        if (seen != expected)
            fail("the target's " + kind + " is not what its output record says" + where + ": sent '" + printable(seen) +
                 "', the record gives '" + printable(expected) + "'");
    }
}

}  // namespace detune::sil::pil
