// `detune nmea decode FILE|-` and `detune nmea listen [--group NAVD ...]`: a ship's
// NMEA 0183 sentences checked by the firmware's own parser (docs/nmea.md, "detune
// nmea"). decode: one JSON object per input line (nmea450/sentence_report.hpp);
// listen: the live 61162-450 groups on this host, one JSON object per line heard,
// with its group.
#pragma once

#include <CLI/CLI.hpp>

#include <memory>
#include <string>
#include <vector>

namespace detune::cli {

struct NmeaOptions {
    std::string input = "-";               // decode: a file, or - for standard input
    std::vector<std::string> groups;       // listen: group names (default: every group)
    int port_base = 60000;                 // listen: 61162-450's standard ports
    int count = 0;                         // listen: stop after this many lines (0: never)
    double timeout_s = 0.0;                // listen: stop after this long without a datagram (0: never)
    double reference_latitude_deg = 60.0;  // the north/east origin positions are projected around
    double reference_longitude_deg = 5.0;
};

struct NmeaCommands {
    CLI::App* decode = nullptr;
    CLI::App* listen = nullptr;
    NmeaOptions options;
};

// Adds `detune nmea decode|listen` to app.
std::unique_ptr<NmeaCommands> add_nmea_commands(CLI::App& app);
// The exit status of the nmea command that was given (0; 1 an input that cannot be
// read, named), or -1 if none was.
int run_nmea_commands(const NmeaCommands& commands);

}  // namespace detune::cli
