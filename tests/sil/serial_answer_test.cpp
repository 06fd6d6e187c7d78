// The host's checks of a serial target's answer to a cycle (docs/pil.md, "A cycle"): the
// host twin of the PIL image behind a transport that rewrites its lines, each rewrite a
// target misbehaving in one way that the serial target core must refuse, naming the cycle.
#include "sil_test_util.hpp"

#include "nodes/bridge_configuration.hpp"
#include "nodes/bridge_params.hpp"
#include "pil/config_lines.hpp"
#include "pil/host_link_transport.hpp"
#include "pil/serial_line.hpp"
#include "pil/serial_target_core.hpp"

#include <catch2/catch.hpp>

#include <chrono>
#include <deque>
#include <functional>
#include <thread>

using namespace detune::sil;
using siltest::scenario_path;

namespace {

// The host link, each line it writes replaced by what `rewrite` makes of it (none, it, others).
// `chatter`: once the link has nothing more, a target that keeps sending STA lines, 1 ms apart.
class RewritingTarget final : public pil::LineTransport {
  public:
    using Rewrite = std::function<std::vector<std::string>(const std::string&)>;
    RewritingTarget(Rewrite rewrite, bool chatter) : rewrite_(std::move(rewrite)), chatter_(chatter) {}
    void send(const std::string& line) override { link_.send(line); }
    std::string receive(Deadline deadline, const std::string& awaited) override {
        while (queue_.empty()) {
            if (std::chrono::steady_clock::now() > deadline) throw std::runtime_error("timeout awaiting " + awaited);
            if (chatter_ && link_.unread().empty()) {
                std::this_thread::sleep_for(std::chrono::milliseconds(1));
                queue_.push_back(pil::sentence_line("PDTN,STA,0,0.0,0.000,0.000,0.00,0.0,00000000"));
                continue;
            }
            for (const auto& line : rewrite_(link_.receive(deadline, awaited))) queue_.push_back(line);
        }
        std::string line = queue_.front();
        queue_.pop_front();
        return line;
    }
    std::string unread() override {
        std::string text = link_.unread();
        for (const auto& line : queue_) text += line;
        return text;
    }

  private:
    pil::HostLinkTransport link_;
    Rewrite rewrite_;
    bool chatter_;
    std::deque<std::string> queue_;
};

std::string kind_of(const std::string& line) {
    const auto f = pil::line_fields(line);
    if (f.empty()) return "";
    return f[0] == "PDTN" ? (f.size() > 1 ? f[1] : "") : f[0].substr(2);
}

// What two cycles of ch6-s3's core on the rewriting target throw ("" if nothing).
std::string error_of_cycles(const RewritingTarget::Rewrite& rewrite, bool chatter = false,
                            const std::vector<std::string>& overrides = {}) {
    std::vector<std::string> o = overrides;
    o.push_back("bridge.target=host_link");
    const Scenario s = Scenario::load(scenario_path("ch6-s3"), o);
    const dtn_link_config_t config = pil::link_config_of(bridge_params_from(BridgeConfiguration(s)), s);
    try {
        pil::SerialTargetCore core(std::make_unique<RewritingTarget>(rewrite, chatter), "host_link", config, s);
        dtn_bridge_inputs_t inputs{};
        dtn_bridge_command_t command{};
        dtn_bridge_status_t status{};
        for (int n = 0; n < 2; ++n) {
            inputs.utime_us = 100000 * n;
            core.step(inputs, command, status);
        }
    } catch (const std::exception& e) {
        return e.what();
    }
    return "";
}

// In a cycle's answer (after the start-up exchange's CFA), `line` of `kind` becomes `replacement`.
RewritingTarget::Rewrite replacing(const std::string& kind,
                                   std::function<std::vector<std::string>(const std::string&)> by) {
    return [kind, by](const std::string& line) {
        return kind_of(line) == kind ? by(line) : std::vector<std::string>{line};
    };
}

bool contains(const std::string& text, const std::string& part) {
    INFO(text);
    return text.find(part) != std::string::npos;
}

}  // namespace

TEST_CASE("serial answer: the unaltered host link passes two cycles") {
    CHECK(error_of_cycles([](const std::string& line) { return std::vector<std::string>{line}; }).empty());
}

TEST_CASE("serial answer: an HTC or SSP missing, doubled or not the record's fails naming the cycle") {
    CHECK(contains(error_of_cycles(replacing("HTC", [](const std::string&) { return std::vector<std::string>{}; })),
                   "the target's HTC is not what its output record says (cycle 0"));
    CHECK(contains(error_of_cycles(replacing("SSP",
                                             [](const std::string& l) {
                                                 return std::vector<std::string>{l, l};
                                             })),
                   "the target's SSP is not what its output record says (cycle 0"));
    // A valid sentence ordering another shaft speed (the record says 0.0 rev/min at cycle 0).
    CHECK(contains(
        error_of_cycles(replacing(
            "SSP",
            [](const std::string&) { return std::vector<std::string>{pil::sentence_line("PDTN,SSP,0,12.3,A")}; })),
        "sent '$PDTN,SSP,0,12.3,A*"));
}

TEST_CASE("serial answer: a HEL (a reset) or a line of another kind in a cycle fails naming it") {
    const auto before_end = [](std::string extra) {
        return replacing("END", [extra](const std::string& l) { return std::vector<std::string>{extra, l}; });
    };
    CHECK(
        contains(error_of_cycles(before_end(pil::sentence_line("PDTN,HEL,1,00000000"))), "the target reset (cycle 0"));
    CHECK(contains(error_of_cycles(before_end(pil::sentence_line("PDTN,CFA,A"))),
                   "a line a cycle does not hold (cycle 0, t = 0.000000 s): '$PDTN,CFA,A*"));
    CHECK(contains(error_of_cycles(before_end(pil::sentence_line("GPXYZ,1"))), "a line a cycle does not hold"));
}

TEST_CASE("serial answer: lines after END are the next cycle's failure, not its answer") {
    const std::string sta = pil::sentence_line("PDTN,STA,0,0.0,0.000,0.000,0.00,0.0,00000000");
    CHECK(contains(error_of_cycles(replacing("END",
                                             [sta](const std::string& l) {
                                                 return std::vector<std::string>{l, sta};
                                             })),
                   "the target sent lines after the previous cycle's END (cycle 1"));
}

TEST_CASE("serial answer: an END whose costs are not decimal, an OUT record beyond DTN_LINK_OUTPUT_MAX") {
    CHECK(contains(
        error_of_cycles(replacing(
            "END", [](const std::string&) { return std::vector<std::string>{pil::sentence_line("PDTN,END,0,-5,7")}; })),
        "an END whose costs are not decimal ns (cycle 0"));
    CHECK(contains(error_of_cycles(replacing("END",
                                             [](const std::string&) {
                                                 return std::vector<std::string>{
                                                     pil::sentence_line("PDTN,END,0,99999999999999999999,7")};
                                             })),
                   "an END whose costs are not decimal ns"));  // beyond int64: refused, not wrapped
    // 40 lines of 28 bytes from offset 0: 1120 bytes, the 37th (offset 1008) crosses 1024.
    auto flood = [](const std::string&) {
        std::vector<std::string> lines;
        for (int i = 0; i < 40; ++i)
            lines.push_back(pil::sentence_line("PDTN,OUT," + std::to_string(28 * i) + "," + std::string(56, '0')));
        return lines;
    };
    bool flooded = false;
    const std::string error = error_of_cycles([&](const std::string& l) {
        if (kind_of(l) != "OUT") return std::vector<std::string>{l};
        if (flooded) return std::vector<std::string>{};
        flooded = true;
        return flood(l);
    });
    CHECK(contains(error, "beyond 1024 bytes (cycle 0"));
    CHECK(contains(error, "$PDTN,OUT,1008,"));
}

TEST_CASE("serial answer: a target that keeps talking without END times out once per cycle") {
    // run.command_timeout = 0.3 s for the whole cycle; each STA line comes within 1 ms, so a
    // per-line timeout would never fire. Wall time: 0.3 s, below 2 s however loaded the machine.
    const auto t0 = std::chrono::steady_clock::now();
    const std::string error =
        error_of_cycles(replacing("END", [](const std::string&) { return std::vector<std::string>{}; }), true,
                        {"run.command_timeout=0.3"});
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    CHECK(contains(error, "timeout awaiting the target's $PDTN,END (cycle 0"));
    CHECK(wall >= 0.3);
    CHECK(wall < 2.0);
}
