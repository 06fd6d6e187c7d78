// Logs that prove their integrity (issue 12): `detune replay` refuses a
// truncated or altered log with exit status 5 and says where it breaks (event
// number, byte offset, simulation time), unless --allow-truncated; the log's
// own integrity records catch what the bridge never reads (PLANT_TRUTH).
// The test logs come from a 30 s memq run of ch6-s3 (3,400 messages, three
// checkpoints), damaged here byte by byte.
#include "log/event_log.hpp"
#include "log/log_format.hpp"
#include "log/log_reader.hpp"
#include "log/log_verifier.hpp"
#include "log/output_file.hpp"
#include "sil_test_util.hpp"

#include <detune/run_config_t.hpp>

#include <signal.h>
#include <spawn.h>
#include <sys/mount.h>
#include <sys/wait.h>

#include <array>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <thread>

using namespace detune::sil;
namespace fs = std::filesystem;

extern char** environ;

namespace {

const std::string kWithoutFinal =
    ": the log ends without its final integrity record (cut short, or its writer was killed or never closed it)";
const std::string kHashDiffers =
    ": the integrity record there does not match the log (the hash of the bytes before it differs from the recorded "
    "one)";

std::string path_of(const std::string& name) {
    return siltest::out_path("integrity-" + name);
}

std::string bytes_of(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

void write_bytes(const std::string& path, const std::string& bytes) {
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

// One event of a log, copied out of it.
struct Event {
    int64_t number, utime;
    std::string channel;
    uint64_t offset, end, data_offset;
    int32_t size;
};

std::vector<Event> events_of(const std::string& bytes) {
    std::vector<Event> out;
    LogReader reader(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
    while (const auto f = reader.next())
        out.push_back({f->number, f->utime, std::string(f->channel), f->offset, f->end,
                       static_cast<uint64_t>(f->data - reinterpret_cast<const uint8_t*>(bytes.data())), f->size});
    return out;
}

bool is_record(const Event& e) {
    return e.channel == log_format::kIntegrityChannel;
}

// Simulation time of the last message before event k, as the reports print it.
std::string time_before(const std::vector<Event>& ev, size_t k) {
    int64_t utime = 0;
    for (size_t i = 0; i < k; ++i)
        if (!is_record(ev[i])) utime = ev[i].utime;
    char s[48];
    std::snprintf(s, sizeof s, "t = %.3f s", static_cast<double>(utime) * 1e-6);
    return s;
}

std::string place(const std::vector<Event>& ev, size_t k, uint64_t offset) {
    return "event #" + std::to_string(k) + ", byte offset " + std::to_string(offset) + ", " + time_before(ev, k);
}

// The run every test damages: made once per test process. Its name carries the pid:
// ctest runs each test case in a process of its own, in parallel, and two of them
// writing one `.partial` file would damage the log before the test does.
const std::string& base_log() {
    static const std::string path = [] {
        const std::string p = path_of("base-" + std::to_string(::getpid()));
        run_in_process(Scenario::load(siltest::scenario_path("ch6-s3"), {"run.transport=memq", "run.duration=30"}), p);
        return p;
    }();
    return path;
}

// The first event at or after t of a channel (a message, not just after a checkpoint).
size_t first_at(const std::vector<Event>& ev, const std::string& channel, double t) {
    for (size_t i = 1; i < ev.size(); ++i)
        if (ev[i].channel == channel && ev[i].utime >= std::llround(t * 1e6) && !is_record(ev[i - 1])) return i;
    FAIL("no " << channel << " event at or after t = " << t << " s");
    return 0;
}

size_t record_before(const std::vector<Event>& ev, size_t k) {
    for (size_t i = k; i-- > 0;)
        if (is_record(ev[i])) return i;
    FAIL("no integrity record before event #" << k);
    return 0;
}

size_t record_after(const std::vector<Event>& ev, size_t k) {
    for (size_t i = k; i < ev.size(); ++i)
        if (is_record(ev[i])) return i;
    FAIL("no integrity record after event #" << k);
    return 0;
}

struct CliResult {
    int status;
    std::string output;  // stdout and stderr
};

CliResult detune_cli(const std::string& args) {
    const std::string command = std::string("\"") + DETUNE_CLI + "\" " + args + " 2>&1";
    std::FILE* p = ::popen(command.c_str(), "r");
    REQUIRE(p != nullptr);
    std::string output;
    std::array<char, 4096> chunk{};
    size_t n = 0;
    while ((n = std::fread(chunk.data(), 1, chunk.size(), p)) > 0) output.append(chunk.data(), n);
    const int status = ::pclose(p);
    return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), output};
}

// `detune replay LOG --compare` on a damaged log: exit 5 and exactly this report.
void require_refused(const std::string& log, const std::string& problem) {
    const CliResult r = detune_cli("replay " + log + " --compare");
    INFO(r.output);
    CHECK(r.status == 5);
    CHECK(r.output == "detune replay: " + log + ": " + problem +
                          "\n  refused: the log does not prove its integrity; --allow-truncated replays its verified "
                          "part\n");
}

std::string damaged_copy(const std::string& name, const std::function<void(std::string&)>& damage) {
    std::string bytes = bytes_of(base_log());
    damage(bytes);
    const std::string path = path_of(name);
    write_bytes(path, bytes);
    return path;
}

}  // namespace

TEST_CASE("a complete log verifies: every checkpoint, the final record, nothing after it") {
    const std::string bytes = bytes_of(base_log());
    const auto ev = events_of(bytes);
    const LogVerification v = verify_log(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
    CHECK(v.complete);
    CHECK(v.problem == "");
    const int64_t messages = v.messages;
    // One checkpoint per 1000 messages, and the final record.
    CHECK(v.verified_records == messages / 1000 + 1);
    CHECK(v.events == messages + v.verified_records);
    CHECK(static_cast<int64_t>(ev.size()) == v.events);
    CHECK(v.sound_end.offset == bytes.size());
    CHECK(ev.back().channel == log_format::kIntegrityChannel);
    // 30 s at 20 Hz plant steps: 601 steps, ~113 messages per simulated second.
    CHECK(messages > 3000);
    const CliResult r = detune_cli("replay " + base_log() + " --compare");
    INFO(r.output);
    CHECK(r.status == 0);
    CHECK(r.output.find("identical: 602 BRIDGE_STATUS/BRIDGE_CMD messages equal bit for bit") != std::string::npos);
}

TEST_CASE("a log truncated at an event boundary is refused with where it ends") {
    const auto ev = events_of(bytes_of(base_log()));
    const size_t k = first_at(ev, "SENSOR_MRU", 10.0);
    const std::string log = damaged_copy("cut-boundary", [&](std::string& b) { b.resize(ev[k].offset); });
    require_refused(log, "truncated at " + place(ev, k, ev[k].offset) + kWithoutFinal);
}

TEST_CASE("a log truncated inside an event is refused with the event and its offset") {
    const auto ev = events_of(bytes_of(base_log()));
    const size_t k = first_at(ev, "PLANT_TRUTH", 10.0);
    SECTION("inside the header") {
        const std::string log = damaged_copy("cut-header", [&](std::string& b) { b.resize(ev[k].offset + 10); });
        require_refused(log, "damaged at " + place(ev, k, ev[k].offset) +
                                 ": not a well-formed event: the log ends inside an event header (10 of 28 bytes)");
    }
    SECTION("inside the payload") {
        const std::string log = damaged_copy("cut-payload", [&](std::string& b) { b.resize(ev[k].end - 3); });
        const uint64_t frame = ev[k].end - ev[k].offset;
        require_refused(log, "damaged at " + place(ev, k, ev[k].offset) +
                                 ": not a well-formed event: the log ends inside the event (" +
                                 std::to_string(frame - 3) + " of its " + std::to_string(frame) + " bytes)");
    }
}

TEST_CASE("a flipped byte in an event header is refused at that event") {
    const auto ev = events_of(bytes_of(base_log()));
    const size_t k = first_at(ev, "SENSOR_GYRO", 10.0);
    SECTION("in the event number") {
        // Byte 11 of the frame is the event number's lowest byte.
        const std::string log = damaged_copy("flip-number", [&](std::string& b) { b[ev[k].offset + 11] ^= 0x01; });
        require_refused(log, "damaged at " + place(ev, k, ev[k].offset) + ": not a well-formed event: event number " +
                                 std::to_string(k ^ 1u) + ", expected " + std::to_string(k));
    }
    SECTION("in the sync word") {
        const std::string log = damaged_copy("flip-sync", [&](std::string& b) { b[ev[k].offset + 3] ^= 0x01; });
        require_refused(log, "damaged at " + place(ev, k, ev[k].offset) +
                                 ": not a well-formed event: sync word 0xeda1da00, expected 0xeda1da01");
    }
    SECTION("in the data length") {
        // Byte 24 is the data length's highest byte: 2^24 more than the log holds.
        const std::string log = damaged_copy("flip-length", [&](std::string& b) { b[ev[k].offset + 24] ^= 0x01; });
        require_refused(log, "damaged at " + place(ev, k, ev[k].offset) + ": not a well-formed event: data length " +
                                 std::to_string((1 << 24) + ev[k].size) + " outside [0, 1048576]");
    }
    SECTION("in the timestamp (well formed, caught by the next checkpoint)") {
        const std::string log = damaged_copy("flip-time", [&](std::string& b) { b[ev[k].offset + 19] ^= 0x01; });
        const size_t p = record_before(ev, k), q = record_after(ev, k);
        require_refused(log, "altered between " + place(ev, p + 1, ev[p].end) + " and " + place(ev, q, ev[q].offset) +
                                 kHashDiffers);
    }
}

TEST_CASE("a flipped byte in a payload is caught by the next checkpoint, which says between which events") {
    const auto ev = events_of(bytes_of(base_log()));
    // SENSOR_MRU is read by the bridge; PLANT_TRUTH is not: only the integrity record can catch it.
    for (const char* channel : {"SENSOR_MRU", "PLANT_TRUTH"}) {
        INFO(channel);
        const size_t k = first_at(ev, channel, 10.0);
        const std::string log = damaged_copy(std::string("flip-") + channel, [&](std::string& b) {
            b[ev[k].data_offset + 40] ^= 0x10;  // inside a double of the body, past fingerprint, utime and seq
        });
        const size_t p = record_before(ev, k), q = record_after(ev, k);
        require_refused(log, "altered between " + place(ev, p + 1, ev[p].end) + " and " + place(ev, q, ev[q].offset) +
                                 kHashDiffers);
    }
}

TEST_CASE("a log without its final record (its writer killed) is refused") {
    SECTION("cut just before the final record") {
        const auto ev = events_of(bytes_of(base_log()));
        const size_t last = ev.size() - 1;
        const std::string log = damaged_copy("no-final", [&](std::string& b) { b.resize(ev[last].offset); });
        require_refused(log, "truncated at " + place(ev, last, ev[last].offset) + kWithoutFinal);
    }
    SECTION("a real kill -9 of detune sim") {
        const std::string log = path_of("killed");
        fs::remove(log);
        fs::remove(OutputFile::partial_path(log));
        // 3000 s of the reduced plant take ~7 s of wall time here: killed after 0.5 s, in the middle.
        std::vector<std::string> args{DETUNE_CLI,
                                      "sim",
                                      siltest::scenario_path("ch6-s3"),
                                      "--set",
                                      "run.transport=memq",
                                      "--set",
                                      "run.duration=3000",
                                      "--log",
                                      log,
                                      "--summary",
                                      log + ".json"};
        std::vector<char*> argv;
        for (auto& a : args) argv.push_back(a.data());
        argv.push_back(nullptr);
        pid_t pid = 0;
        REQUIRE(::posix_spawn(&pid, DETUNE_CLI, nullptr, nullptr, argv.data(), environ) == 0);
        std::this_thread::sleep_for(std::chrono::milliseconds(500));
        REQUIRE(::kill(pid, SIGKILL) == 0);
        int status = 0;
        ::waitpid(pid, &status, 0);
        REQUIRE(WIFSIGNALED(status));
        CHECK_FALSE(fs::exists(log));  // never under its real name
        const std::string partial = OutputFile::partial_path(log);
        REQUIRE(fs::exists(partial));
        const std::string bytes = bytes_of(partial);
        const auto ev = events_of(bytes);
        REQUIRE(ev.size() > 1000);
        const size_t n = ev.size();
        // Killed between two 64 KiB writes: the file ends at a buffer's edge, usually inside an event.
        if (ev.back().end == bytes.size()) {
            require_refused(partial, "truncated at " + place(ev, n, bytes.size()) + kWithoutFinal);
        } else {
            const uint64_t left = bytes.size() - ev.back().end;
            const std::string what =
                left < log_format::kHeaderSize
                    ? "the log ends inside an event header (" + std::to_string(left) + " of 28 bytes)"
                    : "the log ends inside the event (" + std::to_string(left) + " of its ";
            const CliResult r = detune_cli("replay " + partial + " --compare");
            INFO(r.output);
            CHECK(r.status == 5);
            CHECK(r.output.rfind("detune replay: " + partial + ": damaged at " + place(ev, n, ev.back().end) +
                                     ": not a well-formed event: " + what,
                                 0) == 0);
        }
    }
}

TEST_CASE("a RUN_CONFIG whose hash does not match its text is refused, even with its integrity records intact") {
    // Re-written through EventLog so that every checkpoint verifies: only the RUN_CONFIG check can catch it.
    const std::string bytes = bytes_of(base_log());
    const auto ev = events_of(bytes);
    const std::string log = path_of("run-config");
    size_t k = 0;
    bool changed = false;
    uint64_t recorded = 0, computed = 0;
    {
        EventLog out(log);
        for (size_t i = 0; i < ev.size(); ++i) {
            const Event& e = ev[i];
            if (is_record(e)) continue;
            std::string data = bytes.substr(e.data_offset, static_cast<size_t>(e.size));
            auto m = std::make_unique<detune::run_config_t>();
            if (e.channel == "RUN_CONFIG" && !changed && m->decode(data.data(), 0, e.size) == e.size) {
                k = i;
                changed = true;
                m->text[1] ^= 0x20;  // "[run]" -> "[Run]": the hash is the original text's
                recorded = static_cast<uint64_t>(m->scenario_hash);
                computed =
                    fnv1a64(std::string(reinterpret_cast<const char*>(m->text), static_cast<size_t>(m->text_length)));
                REQUIRE(m->encode(data.data(), 0, e.size) == e.size);
            }
            out.write(e.channel, e.utime, data.data(), e.size);
        }
        out.close();
    }
    REQUIRE(changed);
    REQUIRE(recorded != computed);
    char hashes[128];
    std::snprintf(hashes, sizeof hashes, "0x%016llx is not the FNV-1a 64 of its text (0x%016llx)",
                  static_cast<unsigned long long>(recorded), static_cast<unsigned long long>(computed));
    // Integrity records precede no RUN_CONFIG (both come before the 1000th message): offsets are unchanged.
    require_refused(log, "damaged at " + place(ev, k, ev[k].offset) + ": RUN_CONFIG's scenario_hash " + hashes);
}

TEST_CASE("replay with --allow-truncated replays the verified part of a truncated log and says so") {
    const auto ev = events_of(bytes_of(base_log()));
    const size_t k = first_at(ev, "SENSOR_MRU", 10.0);
    const std::string log = damaged_copy("allow-truncated", [&](std::string& b) { b.resize(ev[k].offset); });
    const size_t p = record_before(ev, k);
    int64_t outputs = 0, messages = 0, sound = 0;
    for (size_t i = 0; i < ev.size() && i < k; ++i) {
        if (is_record(ev[i])) continue;
        ++messages;
        if (i < p) {
            ++sound;
            outputs += ev[i].channel == "BRIDGE_STATUS" || ev[i].channel == "BRIDGE_CMD";
        }
    }
    const CliResult r = detune_cli("replay " + log + " --compare --allow-truncated");
    INFO(r.output);
    CHECK(r.status == 0);
    CHECK(r.output.find("  DAMAGED LOG: " + log + ": truncated at " + place(ev, k, ev[k].offset) + kWithoutFinal +
                        "\n  only the verified part was replayed: " + std::to_string(sound) + " of " +
                        std::to_string(messages) + " messages read, up to " + place(ev, p + 1, ev[p].end) + "\n") !=
          std::string::npos);
    CHECK(r.output.find("identical: " + std::to_string(outputs) +
                        " BRIDGE_STATUS/BRIDGE_CMD messages equal bit for bit") != std::string::npos);
}

TEST_CASE("replay --out refuses the log being replayed and the --config file, by file identity") {
    const std::string log = path_of("out-collision");
    fs::copy_file(base_log(), log, fs::copy_options::overwrite_existing);
    const std::string before = bytes_of(log);
    SECTION("the same path") {
        const CliResult r = detune_cli("replay " + log + " --out " + log);
        CHECK(r.status == 1);
        CHECK(r.output == "detune: error: the output log (--out) (" + log +
                              ") is the same file as the log being replayed (" + log +
                              "): it would overwrite it; choose another path\n");
    }
    SECTION("a hard link to it") {
        const std::string link = log + ".link";
        fs::remove(link);
        fs::create_hard_link(log, link);
        const CliResult r = detune_cli("replay " + log + " --out " + link);
        CHECK(r.status == 1);
        CHECK(r.output == "detune: error: the output log (--out) (" + link +
                              ") is the same file as the log being replayed (" + log +
                              "): it would overwrite it; choose another path\n");
    }
    SECTION("the what-if scenario") {
        const std::string config = path_of("out-collision-config") + ".toml";
        fs::copy_file(siltest::scenario_path("ch6-s3"), config, fs::copy_options::overwrite_existing);
        const std::string config_before = bytes_of(config);
        const CliResult r = detune_cli("replay " + log + " --config " + config + " --out " + config);
        CHECK(r.status == 1);
        CHECK(r.output == "detune: error: the output log (--out) (" + config +
                              ") is the same file as the what-if scenario (--config) (" + config +
                              "): it would overwrite it; choose another path\n");
        CHECK(bytes_of(config) == config_before);
    }
    CHECK(bytes_of(log) == before);
}

TEST_CASE("an event log never closed stays .partial, its checkpoints verify") {
    const std::string path = path_of("unclosed");
    fs::remove(path);
    const std::string payload = "0123456789";
    {
        EventLog log(path);
        for (int i = 0; i < 2500; ++i) log.write("SENSOR_MRU", i * 50000, payload.data(), 10);
        CHECK(log.events() == 2500);
    }
    CHECK_FALSE(fs::exists(path));
    const std::string bytes = bytes_of(OutputFile::partial_path(path));
    const LogVerification v = verify_log(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
    // 2500 messages and checkpoints after the 1000th and 2000th: 2502 events, the last message at 124.95 s.
    CHECK(v.events == 2502);
    CHECK(v.verified_records == 2);
    const uint64_t frame = log_format::kHeaderSize + 10 + 10;
    const uint64_t record = log_format::kHeaderSize + 13 + 73;  // LOG_INTEGRITY + log_integrity_t
    CHECK(bytes.size() == 2500 * frame + 2 * record);
    CHECK(v.problem ==
          "truncated at event #2502, byte offset " + std::to_string(bytes.size()) + ", t = 124.950 s" + kWithoutFinal);
    CHECK(v.sound_end.event == 2002);
    CHECK(v.sound_messages == 2000);
}

TEST_CASE("an event log on a full file system fails naming the file, never under its real name") {
    const std::string dir = std::string(DETUNE_TEST_OUT) + "/integrity-tmpfs";
    fs::create_directories(dir);
    ::umount2(dir.c_str(), MNT_DETACH);  // a mount left by an aborted earlier run
    INFO("mount -t tmpfs -o size=64k tmpfs " << dir);
    REQUIRE(::mount("tmpfs", dir.c_str(), "tmpfs", 0, "size=64k") == 0);
    const std::string path = dir + "/run.lcmlog";
    std::string message;
    int64_t written = 0;
    try {
        EventLog log(path);
        const std::string payload(100, 'x');
        for (; written < 2000; ++written) log.write("PLANT_TRUTH", written, payload.data(), 100);  // ~280 KB
        log.close();
    } catch (const std::runtime_error& e) {
        message = e.what();
    }
    const bool real_name_exists = fs::exists(path);
    ::umount2(dir.c_str(), MNT_DETACH);
    CHECK(message.rfind(path + ": write failed after ", 0) == 0);
    CHECK(message.find("(No space left on device)") != std::string::npos);
    CHECK(written < 2000);
    CHECK_FALSE(real_name_exists);
}
