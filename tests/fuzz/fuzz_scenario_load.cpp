// libFuzzer target: the scenario loader (sil/scenario) on any bytes, as a file
// or a log's RUN_CONFIG would hand them to Scenario::parse. Property: parse
// either refuses with a ScenarioError (any other exception, a crash or a
// sanitizer report is a failure), or it gives a scenario whose effective TOML
// parses again to exactly the same effective TOML and hash: what RUN_CONFIG
// carries is the scenario that ran, and the bridge that parses it runs the same.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>

#include "scenario/scenario.hpp"

using detune::sil::Scenario;
using detune::sil::ScenarioError;

namespace {

[[noreturn]] void violated(const char* what, const std::string& effective) {
    std::fprintf(stderr, "fuzz_scenario_load: %s\n--- effective TOML ---\n%s\n", what, effective.c_str());
    std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    std::optional<Scenario> scenario;
    try {
        scenario = Scenario::parse(text, "fuzz.toml");
    } catch (const ScenarioError&) {
        return 0;  // refused, with a message: what bad input must give
    }
    const std::string effective = scenario->effective_toml();
    std::optional<Scenario> again;
    try {
        again = Scenario::parse(effective, "effective.toml");
    } catch (const ScenarioError& e) {
        violated((std::string("the effective TOML is refused: ") + e.what()).c_str(), effective);
    }
    if (again->effective_toml() != effective) violated("the effective TOML re-parses to a different one", effective);
    if (again->hash() != scenario->hash()) violated("the effective TOML re-parses to a different hash", effective);
    return 0;
}
