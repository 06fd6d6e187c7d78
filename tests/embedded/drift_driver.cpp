// Chapter 6 scenarios 1-3 closed loop (closed_loop.hpp: reduced ship, no LCM)
// with whichever firmware build this executable links: built twice, as
// drift_driver_double (detune_firmware) and drift_driver_float
// (detune_firmware_float, -DDTN_REAL_IS_FLOAT), so the two builds' identical
// symbol names never meet in one link. Writes one CSV per scenario,
// <prefix>-<scenario>.csv, one row per bridge cycle; float_drift_check.cpp
// compares the two.
#include <cstdio>
#include <string>

#include "closed_loop.hpp"

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: %s OUT_PREFIX\n", argv[0]);
        return 2;
    }
    using namespace detune::embedded_test;
    std::printf("%s: sizeof(dtn_real_t) = %zu\n", argv[0], sizeof(dtn_real_t));
    for (const auto& sc : kCh6) {
        const std::string path = std::string(argv[1]) + "-" + sc.name + ".csv";
        std::FILE* f = std::fopen(path.c_str(), "w");
        if (f == nullptr) {
            std::perror(path.c_str());
            return 1;
        }
        std::fprintf(f, "t,shaft_setpoint,rudder_setpoint,roll,mode,rc,speed_setpoint,omega_e_estimate\n");
        try {
            ClosedLoop loop(sc);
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
            std::fclose(f);
            return 1;
        }
        std::fclose(f);
    }
    return 0;
}
