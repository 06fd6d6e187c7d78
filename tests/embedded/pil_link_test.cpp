// The PIL test (docs/pil.md): the serial-link image on the emulated Cortex-M7 (qemu-system-arm -M
// mps2-an500 -icount shift=0) and the same link on the host take the same byte stream — two
// refused configuration blocks (a wrong version, a bad CRC), the default block, then `cycles`
// cycles of a rolling ship's sensor lines and CYC — and must answer with the same lines: every
// standard and $PDTN sentence character for character, every output record field equal (reals
// within kRealTolerance, below), END's cycle numbers; END's step and cycle times are the target's
// own (its instruction counts: under -icount shift=0 one instruction is 1 ns of its clock).
//
// Usage: pil_link_test QEMU ELF WORK_DIR [CYCLES]
// Writes WORK_DIR/{stream,host,target}.txt; exit status 0 if the target answered as the host.
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "../../firmware/src/link/output_fields.h"
#include "../firmware/link_test_util.hpp"
#include "detune/checkpoint.h"

namespace {

// The largest difference allowed between a real of the target's output record and the host's,
// relative to max(1, |host value|). Measured over the 600 cycles of this stream: 11398 of 11400
// reals bit-identical, status.omega_e_aranovskii one ulp off in 2 records (5.6e-17): newlib's libm
// (the target's, whose sin/cos/exp/log/atan contract to FMA) and glibc's differ in the last bit of
// rare results. 1e-12 leaves room for such ulps in any field (B's replays saw 2.2e-16), while a
// difference in the cycle's own arithmetic (a flag, an FMA) would pass it within a few cycles of
// the bridge's filters.
constexpr double kRealTolerance = 1e-12;
constexpr int kIcountShift = 0;
constexpr double kTimeoutS = 600.0;

std::vector<std::string> split_lines(const std::string& bytes) {
    std::vector<std::string> out;
    size_t at = 0;
    while (at < bytes.size()) {
        const size_t lf = bytes.find('\n', at);
        if (lf == std::string::npos) break;
        out.push_back(bytes.substr(at, lf + 1 - at));
        at = lf + 1;
    }
    return out;
}

std::string block_lines_with(const dtn_link_config_t& config, size_t at, uint8_t value, bool fix_crc) {
    std::vector<uint8_t> b = linktest::encoded(config);
    b[at] = value;
    if (fix_crc) {
        const uint32_t crc = dtn_checkpoint_crc32(b.data(), b.size() - 4);
        for (int i = 0; i < 4; ++i) b[b.size() - 4 + static_cast<size_t>(i)] = static_cast<uint8_t>(crc >> (8 * i));
    }
    return linktest::config_lines(b);
}

// Refused blocks, the good one, then the cycles.
std::string make_stream(uint32_t cycles) {
    const dtn_link_config_t config = linktest::default_config();
    const std::vector<uint8_t> good = linktest::encoded(config);
    std::string s = block_lines_with(config, 4, static_cast<uint8_t>(DTN_LINK_CONFIG_VERSION + 1u), true);  // version
    s += block_lines_with(config, 200, static_cast<uint8_t>(good[200] ^ 0x01u), false);                     // crc
    s += linktest::config_lines(good);
    const linktest::Ship ship;
    const int64_t t0 = 1000000;
    const int64_t dt_us = static_cast<int64_t>(std::lround(static_cast<double>(config.bridge.dt) * 1e6));
    for (uint32_t n = 0; n < cycles; ++n) {
        const int64_t utime = t0 + static_cast<int64_t>(n) * dt_us;
        s += linktest::sensor_lines(ship, 1e-6 * static_cast<double>(utime - t0), utime);
        s += linktest::cycle_line(n, utime);
    }
    return s;
}

// qemu dies with this test: PR_SET_PDEATHSIG in the child (a killed test leaves no qemu), SIGKILL
// at the end (a SIGTERM can be ignored while qemu waits on its socket; the waitpid must not block).
struct Qemu {
    pid_t pid = -1;
    int fd = -1;
    ~Qemu() {
        if (fd >= 0) close(fd);
        if (pid > 0) {
            kill(pid, SIGKILL);
            waitpid(pid, nullptr, 0);
        }
    }
};

bool start_qemu(Qemu& q, const std::string& qemu, const std::string& elf, const std::string& sock) {
    unlink(sock.c_str());
    const std::string chardev = "socket,id=uart,path=" + sock + ",server=on,wait=on";
    const std::string icount = "shift=" + std::to_string(kIcountShift);
    q.pid = fork();
    if (q.pid == 0) {
        if (prctl(PR_SET_PDEATHSIG, SIGKILL) != 0 || getppid() == 1) _exit(126);  // the parent already gone
        execlp(qemu.c_str(), qemu.c_str(), "-M", "mps2-an500", "-nographic", "-monitor", "none", "-semihosting",
               "-icount", icount.c_str(), "-chardev", chardev.c_str(), "-serial", "chardev:uart", "-kernel",
               elf.c_str(), static_cast<char*>(nullptr));
        std::perror("pil_link_test: exec qemu");
        _exit(127);
    }
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::snprintf(addr.sun_path, sizeof addr.sun_path, "%s", sock.c_str());
    for (int attempt = 0; attempt < 200; ++attempt) {  // qemu makes the socket within ~0.1 s
        q.fd = socket(AF_UNIX, SOCK_STREAM, 0);
        if (connect(q.fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0) return true;
        close(q.fd);
        q.fd = -1;
        if (waitpid(q.pid, nullptr, WNOHANG) == q.pid) {
            q.pid = -1;
            return false;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return false;
}

// Writes the stream while reading the answers, until END of the last cycle (or the timeout).
std::string run_target(Qemu& q, const std::string& stream, uint32_t cycles, double& wall_s) {
    const std::string last_end = "$PDTN,END," + std::to_string(cycles - 1) + ",";
    std::string got;
    size_t sent = 0;
    const auto start = std::chrono::steady_clock::now();
    for (;;) {
        wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (wall_s > kTimeoutS) break;
        pollfd p{q.fd, static_cast<short>(POLLIN | (sent < stream.size() ? POLLOUT : 0)), 0};
        if (poll(&p, 1, 1000) < 0) break;
        if ((p.revents & POLLIN) != 0) {
            char buffer[65536];
            const ssize_t n = read(q.fd, buffer, sizeof buffer);
            if (n <= 0) break;
            got.append(buffer, static_cast<size_t>(n));
            const size_t tail = got.size() > 200000 ? got.size() - 200000 : 0;
            if (got.find(last_end, tail) != std::string::npos && got.back() == '\n') break;
        }
        if ((p.revents & POLLOUT) != 0 && sent < stream.size()) {
            const ssize_t n = write(q.fd, stream.data() + sent, std::min<size_t>(4096, stream.size() - sent));
            if (n < 0) break;
            sent += static_cast<size_t>(n);
        }
        if ((p.revents & (POLLHUP | POLLERR)) != 0) break;
    }
    return got;
}

struct Comparison {
    size_t lines = 0, sentences_differing = 0, records = 0, fields_differing = 0;
    size_t reals_compared = 0, reals_not_identical = 0;
    std::map<std::string, size_t> not_identical;  // field -> records where it is not bit-identical
    double worst_real = 0.0;                      // relative to max(1, |host|)
    std::string worst_field;
    std::vector<double> step_ns, cycle_ns;
};

void compare_records(const dtn_link_output_t& h, const dtn_link_output_t& t, Comparison& c) {
#define CMP_REAL(path, count)                                                                    \
    for (int i = 0; i < (count); ++i) {                                                          \
        const double hv = (&h.path)[i], tv = (&t.path)[i];                                       \
        const double d = std::fabs(hv - tv) / std::max(1.0, std::fabs(hv));                      \
        c.reals_compared++;                                                                      \
        if (std::memcmp(&hv, &tv, sizeof hv) != 0) {                                             \
            c.reals_not_identical++;                                                             \
            c.not_identical[#path]++;                                                            \
        }                                                                                        \
        if (d > c.worst_real || (std::isnan(hv) != std::isnan(tv))) {                            \
            c.worst_real = std::isnan(d) ? INFINITY : d;                                         \
            c.worst_field = #path;                                                               \
        }                                                                                        \
        if (!(d <= kRealTolerance) && !(std::isnan(hv) && std::isnan(tv))) c.fields_differing++; \
    }
#define CMP_EXACT(path, count)                                                    \
    for (int i = 0; i < (count); ++i)                                             \
        if ((&h.path)[i] != (&t.path)[i]) {                                       \
            c.fields_differing++;                                                 \
            std::printf("pil_link_test: cycle %u: %s differs\n", h.cycle, #path); \
        }
#define CMP_ENUM(path, count, type, last) CMP_EXACT(path, count)
    DTN_LINK_OUTPUT_FIELDS(CMP_REAL, CMP_ENUM, CMP_EXACT, CMP_EXACT, CMP_EXACT)
}

bool is_out(const std::string& l) {
    return linktest::starts_with(l, "$PDTN,OUT,");
}

Comparison compare(const std::vector<std::string>& host, const std::vector<std::string>& target) {
    Comparison c;
    c.lines = std::min(host.size(), target.size());
    std::vector<std::string> host_out, target_out;
    for (size_t i = 0; i < c.lines; ++i) {
        const std::string& h = host[i];
        const std::string& t = target[i];
        if (is_out(h) && is_out(t)) {
            host_out.push_back(h);
            target_out.push_back(t);
            continue;
        }
        if (linktest::starts_with(h, "$PDTN,END,") && linktest::starts_with(t, "$PDTN,END,")) {
            unsigned long long hn = 0, tn = 0, step = 0, cycle = 0, ignored = 0;  // END's costs are 64-bit
            std::sscanf(h.c_str(), "$PDTN,END,%llu,%llu,%llu", &hn, &ignored, &ignored);
            if (std::sscanf(t.c_str(), "$PDTN,END,%llu,%llu,%llu", &tn, &step, &cycle) != 3 || tn != hn) {
                c.sentences_differing++;
                std::printf("pil_link_test: line %zu: host %s         target %s", i, h.c_str(), t.c_str());
            }
            c.step_ns.push_back(static_cast<double>(step));
            c.cycle_ns.push_back(static_cast<double>(cycle));
            compare_records(linktest::output_of(host_out), linktest::output_of(target_out), c);
            c.records++;
            host_out.clear();
            target_out.clear();
            continue;
        }
        if (h != t) {
            if (c.sentences_differing < 20)
                std::printf("pil_link_test: line %zu: host %s         target %s", i, h.c_str(), t.c_str());
            c.sentences_differing++;
        }
    }
    return c;
}

double percentile(std::vector<double> v, double p) {
    if (v.empty()) return NAN;
    std::sort(v.begin(), v.end());
    return v[static_cast<size_t>(p * static_cast<double>(v.size() - 1) + 0.5)];
}

void save(const std::string& path, const std::string& text) {
    std::ofstream(path, std::ios::binary) << text;
}

// Real time on the target: a REALTIME block, then a CYC (unexpected in real time) and one set of
// sensor lines; the target must run its own cycles (on its clock's schedule), numbered 0, 1, ... by itself.
bool realtime_check(const std::string& qemu, const std::string& elf, const std::string& work) {
    constexpr uint32_t kCycles = 5;
    dtn_link_config_t config = linktest::default_config();
    config.timing = DTN_LINK_REALTIME;
    const std::string stream = linktest::config_lines(linktest::encoded(config)) + linktest::cycle_line(0, 1000000) +
                               linktest::sensor_lines(linktest::Ship{}, 0.0, 1000000);
    Qemu q;
    if (!start_qemu(q, qemu, elf, work + "/uart_rt.sock")) return false;
    double wall_s = 0.0;
    const std::vector<std::string> lines = split_lines(run_target(q, stream, kCycles, wall_s));
    save(work + "/target_realtime.txt", [&] {
        std::string t;
        for (const auto& l : lines) t += l;
        return t;
    }());
    std::vector<std::string> cycle;
    uint32_t next = 0;
    dtn_link_output_t last{};
    bool ok = lines.size() > 1 && lines[1] == linktest::framed("$PDTN,CFA,A");
    for (size_t i = 2; i < lines.size(); ++i) {
        cycle.push_back(lines[i]);
        if (!linktest::starts_with(lines[i], "$PDTN,END,")) continue;
        ok = ok && linktest::starts_with(lines[i], "$PDTN,END," + std::to_string(next) + ",");
        last = linktest::output_of(cycle);
        ok = ok && last.cycle == next;
        cycle.clear();
        ++next;
    }
    ok = ok && next == kCycles && last.counters.unexpected == 1u && last.counters.sensor_accepted == 6u;
    std::printf(
        "pil_link_test: real time: %u cycles run by the target's own schedule in %.1f s wall, CYC counted "
        "unexpected (%u), 6 sensor lines stamped on arrival (%u accepted): %s\n",
        next, wall_s, last.counters.unexpected, last.counters.sensor_accepted, ok ? "ok" : "FAILED");
    return ok;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 4) {
        std::fprintf(stderr, "usage: pil_link_test QEMU ELF WORK_DIR [CYCLES]\n");
        return 2;
    }
    const std::string qemu = argv[1], elf = argv[2], work = argv[3];
    const uint32_t cycles = argc > 4 ? static_cast<uint32_t>(std::stoul(argv[4])) : 600u;
    if (access(elf.c_str(), R_OK) != 0) {
        std::fprintf(stderr, "pil_link_test: %s missing (the firmware-arm build makes it)\n", elf.c_str());
        return 1;
    }
    const std::string stream = make_stream(cycles);
    save(work + "/stream.txt", stream);

    linktest::Host host;
    host.send(stream);
    std::string host_text;
    for (const auto& l : host.lines) host_text += l;
    save(work + "/host.txt", host_text);

    Qemu q;
    if (!start_qemu(q, qemu, elf, work + "/uart.sock")) {
        std::fprintf(stderr, "pil_link_test: qemu (%s) did not start or its serial socket did not open\n",
                     qemu.c_str());
        return 1;
    }
    double wall_s = 0.0;
    const std::string target_text = run_target(q, stream, cycles, wall_s);
    save(work + "/target.txt", target_text);
    const std::vector<std::string> target = split_lines(target_text);

    const Comparison c = compare(host.lines, target);
    std::printf("pil_link_test: %u cycles, %zu bytes in, %zu lines out (host %zu), %.1f s wall\n", cycles,
                stream.size(), target.size(), host.lines.size(), wall_s);
    const std::vector<std::string> refusals = {linktest::framed("$PDTN,CFA,V,version"),
                                               linktest::framed("$PDTN,CFA,V,crc"), linktest::framed("$PDTN,CFA,A")};
    bool ok = target.size() == host.lines.size() && c.sentences_differing == 0 && c.fields_differing == 0 &&
              c.records == cycles;
    for (size_t i = 0; i < refusals.size(); ++i) {
        const bool same = target.size() > i + 1 && target[i + 1] == refusals[i];
        std::printf("pil_link_test: answer %zu to a block: %s", i + 1,
                    target.size() > i + 1 ? target[i + 1].c_str() : "(none)\n");
        ok = ok && same;
    }
    std::printf(
        "pil_link_test: %zu sentences differ, %zu of %zu output records compared, %zu fields beyond "
        "tolerance; largest real difference %.3g (relative to max(1, |host|), in %s; tolerance %.0e)\n",
        c.sentences_differing, c.records, static_cast<size_t>(cycles), c.fields_differing, c.worst_real,
        c.worst_field.empty() ? "-" : c.worst_field.c_str(), kRealTolerance);
    std::printf("pil_link_test: %zu of %zu reals of the records bit-identical\n",
                c.reals_compared - c.reals_not_identical, c.reals_compared);
    for (const auto& [field, records] : c.not_identical)
        std::printf("pil_link_test:   %s not bit-identical in %zu records\n", field.c_str(), records);
    const double per_instruction = std::ldexp(1.0, kIcountShift);
    std::printf(
        "pil_link_test: dtn_bridge_step on the target: median %.0f, max %.0f instructions; whole cycle "
        "(parse, step, write): median %.0f, max %.0f (CMSDK timer, 40 ns = 40 instructions a tick)\n",
        percentile(c.step_ns, 0.5) / per_instruction, percentile(c.step_ns, 1.0) / per_instruction,
        percentile(c.cycle_ns, 0.5) / per_instruction, percentile(c.cycle_ns, 1.0) / per_instruction);
    std::printf("pil_link_test: %s\n", ok ? "the target answered as the host" : "FAILED: the target's lines differ");
    const bool realtime_ok = realtime_check(qemu, elf, work);
    return ok && realtime_ok ? 0 : 1;
}
