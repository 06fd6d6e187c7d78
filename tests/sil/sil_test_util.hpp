// Helpers shared by the SIL tests (header only: tests/sil/CMakeLists.txt globs
// *.cpp, so this file is not a test of its own): the shipped scenarios' paths,
// the test logs' paths, a run in this process, a run log decoded, the base
// scenario of the fault tests, and the skip of the 6-DOF tests without a hull.
#pragma once

#include "detune/plant/default_hull.hpp"
#include "nodes/bridge_node.hpp"
#include "nodes/bus.hpp"
#include "nodes/transport.hpp"
#include "nodes/channels.hpp"
#include "nodes/runner.hpp"
#include "scenario/scenario.hpp"

#include <lcm/lcm-cpp.hpp>
#include <detune/command_t.hpp>
#include <detune/status_t.hpp>
#include <detune/truth_t.hpp>

#include <catch2/catch.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

namespace siltest {

// A shipped scenario, sil/scenarios/NAME.toml.
inline std::string scenario_path(const std::string& name) {
    return std::string(DETUNE_SCENARIO_DIR) + "/" + name + ".toml";
}

// A test log, test-out/NAME.lcmlog.
inline std::string out_path(const std::string& name) {
    return std::string(DETUNE_TEST_OUT) + "/" + name + ".lcmlog";
}

// A shipped scenario run in this process (memq), logged to out_path(log_name).
inline detune::sil::RunSummary run_scenario(const std::string& name, std::vector<std::string> overrides,
                                            const std::string& log_name) {
    overrides.push_back("run.transport=memq");
    return detune::sil::run_in_process(detune::sil::Scenario::load(scenario_path(name), overrides), out_path(log_name));
}

// The truth, status and command messages of a run log, decoded. A message on
// one of these channels that does not decode exactly is not kept but counted
// (the plant logs the malformed messages it refuses).
struct Log {
    std::vector<detune::truth_t> truth;
    std::vector<detune::status_t> status;
    std::vector<detune::command_t> commands;
    int64_t undecodable = 0;
};
inline Log read_log(const std::string& path) {
    namespace channel = detune::sil::channel;
    Log out;
    lcm::LogFile log(path, "r");
    REQUIRE(log.good());
    auto take = [&](const lcm::LogEvent* e, auto& into) {
        typename std::decay_t<decltype(into)>::value_type m{};
        if (m.decode(e->data, 0, e->datalen) == e->datalen)
            into.push_back(m);
        else
            ++out.undecodable;
    };
    while (const lcm::LogEvent* e = log.readNextEvent()) {
        const std::string c = e->channel;
        if (c == channel::kTruth)
            take(e, out.truth);
        else if (c == channel::kStatus)
            take(e, out.status);
        else if (c == channel::kCommand)
            take(e, out.commands);
    }
    return out;
}

inline double seconds(int64_t utime) {
    return static_cast<double>(utime) * 1e-6;
}

// A bridge node alone on an in-process bus, the test in the plant's place with the run's key.
struct LoneBridge {
    explicit LoneBridge(const detune::sil::Scenario& scenario)
        : lcm(detune::sil::open_lcm("memq://")),
          key(detune::sil::generate_run_key()),
          bus(*lcm, nullptr, key),
          bridge(scenario, bus),
          plant(*lcm, nullptr, key) {}
    void drain() {
        while (lcm->handleTimeout(0) > 0) {
        }
    }
    std::unique_ptr<lcm::LCM> lcm;
    detune::sil::RunKey key;
    detune::sil::Bus bus;
    detune::sil::BridgeNode bridge;
    detune::sil::Bus plant;  // what the test publishes as the plant
};

// A test's scripted partner subscribes through a Bus as the nodes do: `on` gets
// every authenticated message on `channel` that decodes exactly as a Message.
template <class Message, class Handler>
lcm::Subscription* listen(detune::sil::Bus& bus, const std::string& channel, Handler on) {
    return bus.subscribe(channel, [on](const lcm::ReceiveBuffer* rbuf, const std::string&) {
        Message m{};
        if (detune::sil::decode_exact(rbuf, m)) on(m);
    });
}

// The fault tests' ship: Chapter 6 head seas at 7.44 m/s, the ramp activated by the roll.
inline const std::string kFaultBase = R"(
[run]
duration = 300.0
transport = "memq"
[ship]
speed = 7.44
initial_roll_deg = 0.5
[bridge]
detuning = "ramp"
activation = "roll"
)";

}  // namespace siltest

// The 6-DOF tests need the DTC hull mesh: without it they fail, saying what is missing
// (`what` is a string literal naming the test).
#define SIL_REQUIRE_HULL(what)                                                                       \
    do {                                                                                             \
        if (detune::plant::find_default_hull().empty())                                              \
            FAIL("data/hulls/dtc281.stl missing (tools/setup.sh prepares it): " what " cannot run"); \
    } while (0)
