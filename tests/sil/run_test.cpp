// End-to-end runs of the Chapter 6 scenarios, plant and bridge in one process
// over memq (the two-process udpm run is tests/sil/two_process_determinism.sh).
#include "log/log_format.hpp"
#include "sil_test_util.hpp"

#include <detune/run_config_t.hpp>

#include <cmath>
#include <fstream>
#include <iterator>
#include <map>
#include <string>

using detune::sil::RunSummary;
using detune::sil::Scenario;
namespace channel = detune::sil::channel;
using namespace siltest;

namespace {

RunSummary run(const std::string& name, std::vector<std::string> overrides, const std::string& log_name) {
    return run_scenario(name, std::move(overrides), log_name);
}

std::string file_bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

struct ScenarioCase {
    const char* name;
    double t1;        // turn-on time, Tables 6.2-6.4
    double omega_e0;  // omega_e at the initial speed, (7.16) head seas
    double eps, duration;
};

}  // namespace

TEST_CASE("Chapter 6 scenarios: the ramp takes the ship out of parametric roll, uncontrolled it stays in") {
    const double omega0 = std::sqrt(9.81 * 2.0 * M_PI / 281.0), kw = 2.0 * M_PI / 281.0;
    const double omega_phi = std::sqrt(1.7533e9 / 1.63e10);  // plant's timevarying law, m44 = J11 + MA44
    const ScenarioCase cases[] = {
        {"ch6-s1", 300.0, omega0 + kw * 7.44, -1.7889e-4, 288.0},
        {"ch6-s2", 93.0, omega0 + kw * 7.44, -1.7889e-4, 288.0},
        {"ch6-s3", 55.0, omega0 + kw * 6.67, -3.5778e-4, 144.0},
    };
    for (const auto& c : cases) {
        INFO(c.name);
        const RunSummary on = run(c.name, {}, std::string(c.name) + "-controlled");
        const RunSummary off = run(c.name, {"bridge.detuning=none"}, std::string(c.name) + "-uncontrolled");
        CHECK(on.missed_commands == 0);
        CHECK(off.missed_commands == 0);
        CHECK(on.plant_rejections.total() == 0);
        CHECK(on.bridge_rejections.total() == 0);
        CHECK(on.steps == 20000);  // 1000 s / 0.05 s
        // The criterion: no roll left over the last 100 s.
        CHECK(on.final_roll_amplitude_deg < 1.0);
        // Uncontrolled the roll settles on the large limit cycle of Region II (Theorem 6.1);
        // anything above 10 deg is far outside the controlled bound.
        CHECK(off.final_roll_amplitude_deg > 10.0);
        CHECK_FALSE(off.activation_time_s.has_value());
        // Activation exactly at t1 (the bridge runs at 10 Hz on the plant's 0.05 s grid).
        REQUIRE(on.activation_time_s.has_value());
        CHECK(*on.activation_time_s == Approx(c.t1).margin(1e-9));
        // Initial and final frequency ratios (6.11): omega_e,1 = omega_e,0 + eps (t2 - t1). The
        // speed loop has no integrator but is feedback-linearised on the same model, so the
        // steady speed error is only the speed-log noise filtered by the loop: 0.2 % covers it.
        CHECK(on.initial_freq_ratio == Approx(c.omega_e0 / omega_phi).epsilon(1e-3));
        CHECK(on.final_freq_ratio == Approx((c.omega_e0 + c.eps * c.duration) / omega_phi).epsilon(2e-3));
        CHECK(off.final_freq_ratio == Approx(c.omega_e0 / omega_phi).epsilon(2e-3));
        // Reducing the speed never makes the roll larger than without control.
        CHECK(on.max_abs_roll_deg <= off.max_abs_roll_deg + 1e-9);
    }
}

TEST_CASE("two identical runs give byte-identical logs") {
    const RunSummary a = run("ch6-s2", {}, "determinism-a");
    const RunSummary b = run("ch6-s2", {}, "determinism-b");
    const std::string la = file_bytes(out_path("determinism-a")), lb = file_bytes(out_path("determinism-b"));
    CHECK(la.size() > 1000000);  // ~113k events: a real log, not two empty files
    CHECK(la == lb);
    CHECK(a.messages_logged == b.messages_logged);
    // A different seed changes the sensor noise and so the log.
    run("ch6-s2", {"run.seed=2"}, "determinism-c");
    CHECK(file_bytes(out_path("determinism-c")) != la);
}

TEST_CASE("the log holds every message of the run and both nodes' configuration") {
    const Scenario s = Scenario::load(scenario_path("ch6-s3"), {"run.transport=memq", "run.duration=100"});
    const RunSummary summary = detune::sil::run_in_process(s, out_path("log-content"));
    lcm::LogFile log(out_path("log-content"), "r");
    REQUIRE(log.good());
    std::map<std::string, int64_t> count;
    std::map<int32_t, std::string> config_text;
    int64_t events = 0;
    while (const lcm::LogEvent* e = log.readNextEvent()) {
        ++count[e->channel];
        if (e->channel == detune::sil::log_format::kIntegrityChannel) continue;  // the log's own records, not messages
        ++events;
        if (e->channel == channel::kRunConfig) {
            detune::run_config_t m{};
            REQUIRE(m.decode(e->data, 0, e->datalen) == e->datalen);
            config_text[m.source_id] = std::string(reinterpret_cast<const char*>(m.text), m.text_length);
        }
    }
    CHECK(events == summary.messages_logged);
    CHECK(count[detune::sil::log_format::kIntegrityChannel] ==
          events / detune::sil::log_format::kCheckpointInterval + 1);  // + the final one
    const int64_t steps = 2001;                                        // 100 s / 0.05 s + the step at t = 100 s
    CHECK(count[channel::kTruth] == steps);
    CHECK(count[channel::kTick] == steps);
    CHECK(count[channel::kMru] == steps);             // 20 Hz = every step
    CHECK(count[channel::kGyro] == (steps + 1) / 2);  // 10 Hz
    CHECK(count[channel::kSpeedLog] == 201);          // 2 Hz over 100 s, both ends included
    CHECK(count[channel::kGnss] == 101);
    CHECK(count[channel::kCommand] == 1001);  // one answer per 10 Hz bridge cycle
    CHECK(count[channel::kStatus] == 1001);
    CHECK(count[channel::kRunConfig] == 2);  // the plant's and the bridge's, once each
    CHECK(config_text[detune::sil::kPlantSourceId] == s.effective_toml());
    CHECK(config_text[static_cast<int32_t>(s.integer("bridge.source_id"))] == s.effective_toml());
}

TEST_CASE("Chapter 6 scenarios with the estimated frequencies (EKF, Aranovskii, fused) still end without roll") {
    for (const char* source : {"ekf", "aranovskii", "fused"}) {
        for (const char* name : {"ch6-s1", "ch6-s2", "ch6-s3"}) {
            INFO(name << " with bridge.estimate_source = " << source);
            const RunSummary on =
                run(name, {std::string("bridge.estimate_source=") + source}, std::string(name) + "-" + source);
            CHECK(on.missed_commands == 0);
            CHECK(on.final_roll_amplitude_deg < 1.0);  // the criterion, as with known frequencies
            // Out of the band on the safe side of Theorem 6.1: below the resonant region's
            // lower boundary (6.14), ratio 1.775 for these coefficients (docs/choices.md),
            // with the margin of the 1.778 the known-frequency ramp ends at.
            CHECK(on.final_freq_ratio < 1.785);
        }
    }
}
