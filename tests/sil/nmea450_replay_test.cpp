// Replay of a sensors.interface = "nmea450" run (docs/nmea.md, "SIL gateway"): the
// log holds every datagram the plant sent (NMEA450_<GROUP>), so a bridge whose
// listener opens no socket and is handed those datagrams reproduces every recorded
// BRIDGE_STATUS and BRIDGE_CMD bit for bit.
#include "nodes/replay.hpp"
#include "sil_test_util.hpp"

#include <fstream>
#include <iterator>
#include <string>

using namespace detune::sil;

namespace {
std::string bytes_of(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}
}  // namespace

TEST_CASE("nmea450 replay: an nmea450 run of ch6-s3 replays bit for bit from its logged datagrams") {
    const std::string log = siltest::out_path("nmea450-replay-ch6-s3");
    const auto summary =
        siltest::run_scenario("ch6-s3", {"sensors.interface=nmea450", "sensors.nmea450.ports=auto", "run.duration=120"},
                              "nmea450-replay-ch6-s3");
    REQUIRE(summary.complete);
    REQUIRE(summary.missed_commands == 0);
    ReplayOptions o;
    o.log_path = log;
    o.compare = true;
    o.out_path = log + ".replayed";
    const ReplayResult r = replay(o);
    INFO(r.first_divergence);
    CHECK(r.identical);
    CHECK(r.first_divergence.empty());
    CHECK(r.note.empty());
    // One status and one command per 10 Hz bridge cycle over 120 s, both ends included.
    CHECK(r.recorded_outputs == 2 * 1201);
    CHECK(r.compared == r.recorded_outputs);
    CHECK(r.unmatched_replayed == 0);
    // The re-written log (recorded inputs, datagrams included, + replayed outputs) is the original.
    CHECK(bytes_of(o.out_path) == bytes_of(log));
}

TEST_CASE("nmea450 replay: a what-if with sensors.interface = lcm replays the logged samples instead") {
    // The plant logs the sample each datagram was made from on SENSOR_*; a bridge reading
    // those directly sees them without the sentences' resolution, so it runs all 1201 cycles
    // and differs from the recording by that resolution, not by a missing input.
    const std::string log = siltest::out_path("nmea450-replay-what-if");
    siltest::run_scenario("ch6-s3", {"sensors.interface=nmea450", "sensors.nmea450.ports=auto", "run.duration=120"},
                          "nmea450-replay-what-if");
    ReplayOptions o;
    o.log_path = log;
    o.compare = true;
    o.overrides = {"sensors.interface=lcm"};
    const ReplayResult r = replay(o);
    CHECK(r.replayed_outputs == 2 * 1201);
    CHECK_FALSE(r.identical);
    // At the first cycle already: the roll amplitude of a roll read to 0.001 deg, and of the sample itself.
    CHECK(r.first_divergence ==
          "first divergence at t = 0.000 s, output #0 BRIDGE_STATUS: field roll_amplitude: recorded "
          "8.3404230012234048e-05, replayed 8.3359127350725559e-05");
}
