#include "cli/nmea_command.hpp"

#include "nmea450/groups.hpp"
#include "nmea450/multicast_socket.hpp"
#include "nmea450/sentence_report.hpp"

#include "detune/nmea_tag_block.h"

#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>
#include <poll.h>
#include <stdexcept>

namespace detune::cli {
namespace {

namespace n450 = detune::sil::nmea450;
constexpr double kDeg = M_PI / 180.0;

n450::SentenceReport report_of(const NmeaOptions& o) {
    return n450::SentenceReport(o.reference_latitude_deg * kDeg, o.reference_longitude_deg * kDeg);
}

// Each input line is one sentence; its line end (LF or CR LF) stands for the sentence's CR LF.
int decode(const NmeaOptions& o) {
    std::ifstream file;
    if (o.input != "-") {
        file.open(o.input, std::ios::binary);
        if (!file) throw std::runtime_error(o.input + ": cannot be read");
    }
    std::istream& in = o.input == "-" ? std::cin : file;
    auto report = report_of(o);
    std::string line;
    while (std::getline(in, line)) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        std::cout << report.json(line + "\r\n") << "\n";
    }
    if (in.bad()) throw std::runtime_error(o.input + ": read failed");
    return 0;
}

n450::Group group_named(const std::string& name) {
    for (const auto& g : n450::kGroupTable)
        if (name == g.name) return g.group;
    std::string known;
    for (const auto& g : n450::kGroupTable) known += std::string(known.empty() ? "" : ", ") + g.name;
    throw CLI::ValidationError("--group", "'" + name + "' is not a 61162-450 group here (" + known + ")");
}

// One datagram heard on `group`: each line reported with the group's name, or the header refused.
int64_t report_datagram(n450::Group group, const std::string& datagram, n450::SentenceReport& report) {
    const std::string where = std::string("{\"group\":\"") + n450::spec(group).name + "\",";
    if (dtn_nmea450_check_header(datagram.data(), datagram.size()) != DTN_NMEA_OK) {
        std::cout << where << "\"valid\":false,\"error\":\"no_header\"}\n";
        return 1;
    }
    int64_t lines = 0;
    size_t start = DTN_NMEA450_HEADER_LENGTH;
    while (start < datagram.size()) {
        size_t end = datagram.find("\r\n", start);
        end = end == std::string::npos ? datagram.size() : end + 2;
        std::cout << where << report.json(std::string_view(datagram).substr(start, end - start)).substr(1) << "\n";
        ++lines;
        start = end;
    }
    return lines;
}

int listen(const NmeaOptions& o) {
    std::vector<std::unique_ptr<n450::MulticastSocket>> sockets;
    if (o.groups.empty())
        for (const auto& g : n450::kGroupTable)
            sockets.push_back(std::make_unique<n450::MulticastSocket>(g.group, n450::MulticastSocket::Role::Listener,
                                                                      static_cast<uint16_t>(o.port_base)));
    for (const auto& name : o.groups)
        sockets.push_back(std::make_unique<n450::MulticastSocket>(
            group_named(name), n450::MulticastSocket::Role::Listener, static_cast<uint16_t>(o.port_base)));
    auto report = report_of(o);
    std::vector<pollfd> fds;
    for (const auto& s : sockets) fds.push_back(pollfd{s->fd(), POLLIN, 0});
    const int timeout_ms = o.timeout_s > 0.0 ? static_cast<int>(std::ceil(o.timeout_s * 1000.0)) : -1;
    int64_t lines = 0;
    while (o.count == 0 || lines < o.count) {
        const int ready = ::poll(fds.data(), fds.size(), timeout_ms);
        if (ready == 0) break;    // --timeout without a datagram
        if (ready < 0) continue;  // EINTR
        std::string datagram;
        for (size_t i = 0; i < sockets.size() && (o.count == 0 || lines < o.count); ++i)
            if ((fds[i].revents & POLLIN) && sockets[i]->receive(datagram, 0))
                lines += report_datagram(sockets[i]->group(), datagram, report);
        std::cout.flush();
    }
    return 0;
}

void add_reference_options(CLI::App* cmd, NmeaOptions& o) {
    cmd->add_option("--reference-latitude", o.reference_latitude_deg,
                    "deg: the north/east origin GGA/RMC positions are given around (default 60)")
        ->check(CLI::Range(-85.0, 85.0));
    cmd->add_option("--reference-longitude", o.reference_longitude_deg, "deg (default 5)")
        ->check(CLI::Range(-180.0, 180.0));
}

}  // namespace

std::unique_ptr<NmeaCommands> add_nmea_commands(CLI::App& app) {
    auto c = std::make_unique<NmeaCommands>();
    auto* nmea = app.add_subcommand("nmea", "NMEA 0183 / IEC 61162-450 sentences through the firmware's parser");
    nmea->require_subcommand(1);
    c->decode = nmea->add_subcommand("decode",
                                     "one JSON object per input line: talker, formatter, valid, error, "
                                     "the decoded values in SI units");
    c->decode->add_option("FILE", c->options.input, "sentences, one a line (- : standard input)")->required();
    add_reference_options(c->decode, c->options);
    c->listen = nmea->add_subcommand("listen", "print the sentences heard on 61162-450 groups of this host, checked");
    c->listen->add_option("--group", c->options.groups, "MISC, SATD, NAVD, PROP, USR1, BAM1 (repeatable; default all)");
    c->listen->add_option("--port-base", c->options.port_base, "group port = base + last octet (default 60000)")
        ->check(CLI::Range(0, 65535 - int{n450::kGroupTable[n450::kGroups - 1].last_octet}));
    c->listen->add_option("--count", c->options.count, "stop after this many lines")->check(CLI::NonNegativeNumber);
    c->listen->add_option("--timeout", c->options.timeout_s, "stop after this many seconds without a datagram")
        ->check(CLI::NonNegativeNumber);
    add_reference_options(c->listen, c->options);
    return c;
}

int run_nmea_commands(const NmeaCommands& c) {
    if (*c.decode) return decode(c.options);
    if (*c.listen) return listen(c.options);
    return -1;
}

}  // namespace detune::cli
