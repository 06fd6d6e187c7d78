// The closed loops of closed_loop.hpp (reduced ship, no LCM): every scenario of
// all_scenarios() -- Chapter 6 scenarios 1-3 with the ramp, the Chapter 7
// seekers (and the NMPC where the bridge has it) -- with whichever firmware
// build this executable links: built twice, as drift_driver_double
// (detune_firmware) and drift_driver_float (detune_firmware_float,
// -DDTN_REAL_IS_FLOAT), so the two builds' identical symbol names never meet
// in one link. Writes <prefix>-scenarios.txt (one "name law" line per
// scenario) and one CSV per scenario, <prefix>-<scenario>.csv, one row per
// bridge cycle; the double build also writes the Chapter 7 runs with other
// sensor-noise seeds (the reference spread); float_drift_check.cpp compares.
#include <cstdio>
#include <string>

#include "closed_loop.hpp"

namespace {
using namespace detune::embedded_test;

// One run of a scenario into one CSV; false on failure.
bool write_run(const Scenario& sc, std::uint64_t seed, const std::string& path) {
    std::FILE* f = std::fopen(path.c_str(), "w");
    if (f == nullptr) {
        std::perror(path.c_str());
        return false;
    }
    std::fprintf(f, "t,shaft_setpoint,rudder_setpoint,roll,mode,rc,speed_setpoint,omega_e_estimate\n");
    bool ok = true;
    try {
        ClosedLoop loop(sc, seed);
        loop.run([&](const Cycle& c) {
            std::fprintf(f, "%.17g,%.17g,%.17g,%.17g,%d,%d,%.17g,%.17g\n", c.t,
                         static_cast<double>(c.command->shaft_speed_setpoint),
                         static_cast<double>(c.command->rudder_angle_setpoint), c.truth->roll,
                         static_cast<int>(c.command->mode), static_cast<int>(c.rc),
                         static_cast<double>(c.status->speed_setpoint),
                         static_cast<double>(c.status->omega_e_estimate));
        });
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s: %s\n", sc.name, e.what());
        ok = false;
    }
    std::fclose(f);
    return ok;
}
}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: %s OUT_PREFIX\n", argv[0]);
        return 2;
    }
    using namespace detune::embedded_test;
    std::printf("%s: sizeof(dtn_real_t) = %zu\n", argv[0], sizeof(dtn_real_t));
    const std::string list_path = std::string(argv[1]) + "-scenarios.txt";
    std::FILE* list = std::fopen(list_path.c_str(), "w");
    if (list == nullptr) {
        std::perror(list_path.c_str());
        return 1;
    }
    // The reference spread (double build only): the Chapter 7 scenarios again with other sensor-
    // noise seeds, <prefix>-<scenario>-seed<k>.csv, k = 2 .. 1 + kNoiseSeeds.
    const bool reference = sizeof(dtn_real_t) == sizeof(double);
    constexpr std::uint64_t kNoiseSeeds = 4;
    for (const auto& sc : all_scenarios()) {
        std::fprintf(list, "%s %s\n", sc.name, law_name(sc.law));
        const std::string prefix = std::string(argv[1]) + "-" + sc.name;
        bool ok = write_run(sc, ClosedLoop::kSeed, prefix + ".csv");
        for (std::uint64_t k = 2; ok && reference && sc.law != DTN_DETUNING_RAMP && k <= 1 + kNoiseSeeds; ++k)
            ok = write_run(sc, k, prefix + "-seed" + std::to_string(k) + ".csv");
        if (!ok) {
            std::fclose(list);
            return 1;
        }
    }
    std::fclose(list);
    return 0;
}
