// Processor in the loop, the host side (docs/pil.md): the serial target core on
// the host twin of the PIL image (bridge.target = "host_link"), its refusals,
// its log. The runs on qemu are tests/sil/pil_run.sh (they need the arm build).
#include "sil_test_util.hpp"

#include "nodes/bridge_params.hpp"
#include "nodes/bridge_configuration.hpp"
#include "nodes/replay.hpp"
#include "nodes/tolerance_compare.hpp"
#include "pil/config_lines.hpp"
#include "pil/host_link_transport.hpp"
#include "pil/serial_line.hpp"
#include "pil/serial_target_core.hpp"
#include "pil/serial_traffic.hpp"
#include "pil/target_core.hpp"

#include <detune/pil_serial_t.hpp>

using namespace detune::sil;
using siltest::out_path;
using siltest::scenario_path;

namespace {

template <class M>
std::vector<uint8_t> bytes_of(const M& m) {
    std::vector<uint8_t> b(static_cast<size_t>(m.getEncodedSize()));
    m.encode(b.data(), 0, static_cast<int>(b.size()));
    return b;
}

// The log's PIL_SERIAL records, their lines split.
std::vector<pil::SerialTraffic> serial_traffic_of(const std::string& path) {
    std::vector<pil::SerialTraffic> out;
    lcm::LogFile log(path, "r");
    REQUIRE(log.good());
    while (const lcm::LogEvent* e = log.readNextEvent()) {
        if (std::string(e->channel) != channel::kPilSerial) continue;
        auto m = std::make_unique<detune::pil_serial_t>();
        REQUIRE(m->decode(e->data, 0, e->datalen) == e->datalen);
        pil::SerialTraffic t{m->cycle, {}, {}, m->step_instructions, m->cycle_instructions};
        REQUIRE(pil::get_lines(m->to_target, sizeof m->to_target, m->to_target_length, t.to_target));
        REQUIRE(pil::get_lines(m->from_target, sizeof m->from_target, m->from_target_length, t.from_target));
        out.push_back(std::move(t));
    }
    return out;
}

// The message of `f` (what it threw), or "" if it did not throw.
template <class F>
std::string error_of(F&& f) {
    try {
        f();
    } catch (const std::exception& e) {
        return e.what();
    }
    return {};
}

}  // namespace

// The host twin reads the sensors through the same sentences as a host bridge on 61162-450
// (the node re-composes them from the decoded samples at the sensors' resolution), so its
// every command and status is the host's, bit for bit: the serial link adds nothing.
TEST_CASE("host_link: commands and statuses equal a host run on nmea450's sentences, bit for bit") {
    const std::vector<std::string> common = {"run.duration=100", "sensors.interface=nmea450",
                                             "sensors.nmea450.ports=auto"};
    auto with = [&](const char* target) {
        auto o = common;
        o.push_back(std::string("bridge.target=") + target);
        return o;
    };
    siltest::run_scenario("ch6-s3", with("host"), "pil-host-nmea450");
    siltest::run_scenario("ch6-s3", with("host_link"), "pil-host-link-nmea450");
    const auto host = siltest::read_log(out_path("pil-host-nmea450"));
    const auto link = siltest::read_log(out_path("pil-host-link-nmea450"));
    REQUIRE(host.commands.size() == 1001);  // 10 Hz over 100 s, both ends
    REQUIRE(link.commands.size() == host.commands.size());
    REQUIRE(link.status.size() == host.status.size());
    for (size_t i = 0; i < host.commands.size(); ++i) REQUIRE(bytes_of(link.commands[i]) == bytes_of(host.commands[i]));
    for (size_t i = 0; i < host.status.size(); ++i) REQUIRE(bytes_of(link.status[i]) == bytes_of(host.status[i]));
}

TEST_CASE("host_link: the log holds every cycle's lines both ways and replays bit for bit") {
    siltest::run_scenario("ch6-s3", {"run.duration=30", "bridge.target=host_link"}, "pil-host-link");
    const auto traffic = serial_traffic_of(out_path("pil-host-link"));
    REQUIRE(traffic.size() == 1 + 301);  // the start-up exchange, then 10 Hz over 30 s, both ends
    CHECK(traffic[0].cycle == -1);
    CHECK(traffic[0].from_target.front().rfind("$PDTN,HEL,1,", 0) == 0);
    CHECK(traffic[0].from_target.back() == pil::sentence_line("PDTN,CFA,A"));
    for (size_t i = 1; i < traffic.size(); ++i) {
        CHECK(traffic[i].cycle == static_cast<int64_t>(i - 1));
        CHECK(traffic[i].to_target.back().rfind("$PDTN,CYC," + std::to_string(i - 1) + ",", 0) == 0);
        CHECK(traffic[i].from_target.back().rfind("$PDTN,END," + std::to_string(i - 1) + ",0,0*", 0) == 0);
    }
    ReplayOptions o;
    o.log_path = out_path("pil-host-link");
    o.compare = true;
    const ReplayResult r = replay(o);
    CHECK(r.identical);
    CHECK(r.first_divergence.empty());
    CHECK_FALSE(r.tolerance_mode);
    CHECK(r.compared == 2 * 301);
    CHECK(r.serial_exchanges_compared == 302);
}

// A block the target refuses is a ScenarioError quoting the target's reason.
TEST_CASE("host_link: a corrupted configuration block is refused with the target's reason") {
    const Scenario s = Scenario::load(scenario_path("ch6-s3"), {"bridge.target=host_link"});
    const dtn_bridge_params_t params = bridge_params_from(BridgeConfiguration(s));
    const dtn_link_config_t config = pil::link_config_of(params, s);
    auto corrupt = [](std::vector<uint8_t>& block) { block[20] ^= 0x01; };  // a payload byte: the CRC fails
    const std::string error = error_of([&] {
        pil::SerialTargetCore core(std::make_unique<pil::HostLinkTransport>(), "host_link", config, s, corrupt);
    });
    CHECK(error.find("the target refused the configuration block: crc") != std::string::npos);
    auto bad_magic = [](std::vector<uint8_t>& block) { block[0] = 'X'; };
    CHECK(error_of([&] {
              pil::SerialTargetCore core(std::make_unique<pil::HostLinkTransport>(), "host_link", config, s, bad_magic);
          }).find("refused the configuration block: magic") != std::string::npos);
}

TEST_CASE("bridge.target = qemu: a missing image is an error naming its path and make pil") {
    const Scenario s = Scenario::load(scenario_path("ch6-s3"), {"run.transport=memq", "bridge.target=qemu",
                                                                "bridge.qemu.image=/nonexistent/pil.elf"});
    const std::string error = error_of([&] { run_in_process(s, out_path("pil-missing-image")); });
    CHECK(error.find("the PIL image /nonexistent/pil.elf is missing") != std::string::npos);
    CHECK(error.find("make pil") != std::string::npos);
}

TEST_CASE("a serial target refuses what it cannot run, naming the keys") {
    auto refusal = [](std::vector<std::string> overrides) {
        const Scenario s = Scenario::load(scenario_path("ch6-s3"), overrides);
        return error_of([&] { pil::refuse_unsupported(s); });
    };
    CHECK(refusal({"bridge.target=qemu", "run.mode=realtime"}).find("runs in lockstep only") != std::string::npos);
    CHECK(refusal({"bridge.target=host_link", "bridge.command=generalised_force", "plant.model=6dof"})
              .find("bridge.command = \"generalised_force\" needs bridge.target = \"host\"") != std::string::npos);
    CHECK(refusal({"bridge.target=host", "bridge.command=generalised_force", "plant.model=6dof"}).empty());
}

// The lines to the target are compared byte for byte: a what-if that moves the reference
// point changes the configuration block (the decoder's reference is in it) before any
// sentence, and the report names that first differing line.
TEST_CASE("replay of a serial target's log names the first line to the target that differs") {
    siltest::run_scenario("ch6-s3", {"run.duration=10", "bridge.target=host_link"}, "pil-lines-what-if");
    ReplayOptions o;
    o.log_path = out_path("pil-lines-what-if");
    o.compare = true;
    o.overrides = {"sensors.nmea450.reference_latitude_deg=61"};
    const ReplayResult r = replay(o);
    CHECK_FALSE(r.identical);
    CHECK(r.serial_difference.find("exchange #0, to the target, line ") != std::string::npos);  // start-up
    CHECK(r.serial_difference.find("recorded '$PDTN,CFG,") != std::string::npos);
}

// A what-if naming the emulated processor still replays on the host twin: a replay never
// launches qemu (here the lines both ways then equal the host_link recording's, END included).
TEST_CASE("replay: a what-if with bridge.target = qemu runs the host twin") {
    siltest::run_scenario("ch6-s3", {"run.duration=5", "bridge.target=host_link"}, "pil-what-if-qemu");
    ReplayOptions o;
    o.log_path = out_path("pil-what-if-qemu");
    o.compare = true;
    o.overrides = {"bridge.target=qemu", "bridge.qemu.image=/nonexistent/image.elf"};
    const ReplayResult r = replay(o);
    CHECK(r.serial_difference.empty());
    CHECK(r.serial_exchanges_compared == 1 + 51);  // the start-up exchange, 10 Hz over 5 s, both ends
    CHECK(r.identical);
}

TEST_CASE("tolerance mode: discrete fields exact, reals within their tolerance, the largest kept") {
    detune::status_t a{};
    a.utime = 1000000;
    a.mode = 1;
    a.speed_setpoint = 5.0;
    detune::status_t b = a;
    b.speed_setpoint = 5.0 + 4e-4;  // within speed_setpoint's 5e-4 m/s
    ToleranceComparison within;
    CHECK(within.compare(channel::kStatus, bytes_of(a), bytes_of(b)));
    CHECK(within.passed());
    CHECK(within.largest().at("BRIDGE_STATUS.speed_setpoint") == Approx(4e-4).margin(1e-12));
    b.speed_setpoint = 5.0 + 6e-4;
    ToleranceComparison beyond;
    CHECK_FALSE(beyond.compare(channel::kStatus, bytes_of(a), bytes_of(b)));
    CHECK(beyond.first_failure().find("BRIDGE_STATUS.speed_setpoint") != std::string::npos);
    b = a;
    b.mode = 2;  // a mode is never "near"
    ToleranceComparison discrete;
    CHECK_FALSE(discrete.compare(channel::kStatus, bytes_of(a), bytes_of(b)));
    CHECK(discrete.first_failure().find("BRIDGE_STATUS.mode: recorded 1, replayed 2 (exact)") != std::string::npos);
}
