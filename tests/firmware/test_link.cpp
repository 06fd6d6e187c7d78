// The serial link on the host (link.h, docs/pil.md): the configuration on the line (accepted,
// each refusal), the cycle's lines and its output record against dtn_bridge_step run in
// process, framing, the counters, the real-time mode.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "detune/link.h"
#include "detune/nmea_alert.h"
#include "detune/nmea_decode.h"
#include "detune/nmea_encode.h"
#include "link_test_util.hpp"

using linktest::framed;
using linktest::starts_with;

namespace {

std::string hello() {
    char id[9];
    std::snprintf(id, sizeof id, "%08X", dtn_link_config_layout_id());
    return framed("$PDTN,HEL," + std::to_string(DTN_LINK_CONFIG_VERSION) + "," + id);
}

// The answer to a configuration block sent whole.
std::vector<std::string> answer(linktest::Host& host, const std::vector<uint8_t>& block) {
    host.send(linktest::config_lines(block));
    return host.take();
}

void put32(std::vector<uint8_t>& b, size_t at, uint32_t v) {
    for (int i = 0; i < 4; ++i) b[at + static_cast<size_t>(i)] = static_cast<uint8_t>(v >> (8 * i));
}

// The same bridge in process: the same sentences through dtn_nmea_read_sentence, the same step.
struct InProcess {
    dtn_link_config_t config = linktest::default_config();
    dtn_bridge_state_t bridge{};
    dtn_bridge_inputs_t inputs{};
    dtn_nmea_decode_state_t decode{};
    dtn_nmea_counters_t counters{};
    InProcess() {
        REQUIRE(dtn_bridge_init(&bridge, &config.bridge) == DTN_OK);
        REQUIRE(dtn_nmea_decode_init(&decode, &config.decode) == DTN_OK);
    }
    // Each line of `lines` is TAG block + sentence: the sentence read at the TAG's time.
    void read(const std::string& lines, int64_t utime_us) {
        size_t at = 0;
        while (at < lines.size()) {
            const size_t end = lines.find('\n', at) + 1;
            const size_t sentence = lines.find('\\', at + 1) + 1;
            REQUIRE(dtn_nmea_read_sentence(&decode, &config.decode, &lines[sentence], end - sentence, utime_us, &inputs,
                                           &counters) == DTN_NMEA_OK);
            at = end;
        }
    }
    dtn_status_t step(int64_t utime_us, dtn_bridge_command_t& command, dtn_bridge_status_t& status) {
        inputs.utime_us = utime_us;
        const dtn_status_t rc = dtn_bridge_step(&bridge, &config.bridge, &inputs, &command, &status);
        for (dtn_sample_header_t* h :
             {&inputs.mru.h, &inputs.gyro.h, &inputs.speedlog.h, &inputs.gnss.h, &inputs.shaft.h, &inputs.rudder.h})
            h->fresh = false;
        return rc;
    }
};

template <class Writer>
std::string written(Writer&& writer) {
    char buffer[DTN_NMEA_MAX_LENGTH + 1];
    size_t length = 0;
    REQUIRE(writer(buffer, sizeof buffer, &length) == DTN_NMEA_OK);
    return std::string(buffer, length);
}

constexpr int64_t kT0 = 1000000;  // us, the first cycle's time
constexpr int64_t kDtUs = 100000;

}  // namespace

TEST_CASE("link: says HEL with its block version and layout id, then takes a block and answers CFA,A") {
    linktest::Host host;
    REQUIRE(host.take() == std::vector<std::string>{hello()});
    CHECK(host.link.phase == DTN_LINK_AWAITING_CONFIG);
    const auto lines = answer(host, linktest::encoded(linktest::default_config()));
    CHECK(lines == std::vector<std::string>{framed("$PDTN,CFA,A")});
    CHECK(host.link.phase == DTN_LINK_RUNNING);
    CHECK(host.link.counters.unexpected == 0u);
    CHECK(host.link.counters.framing == 0u);
}

TEST_CASE("link: each refusal of the block is answered CFA,V with its reason, and a good block is still taken") {
    linktest::Host host;
    host.take();
    const auto good = linktest::encoded(linktest::default_config());
    SECTION("offset: a CFG out of order voids the block, answered once at its CFE (not a CFA a CFG)") {
        host.send(framed("$PDTN,CFG,28," + linktest::hex(good.data(), 28)));
        CHECK(host.take().empty());
        host.send(linktest::config_lines(good));  // the block's 128 CFG lines are ignored until its CFE
        CHECK(host.take() == std::vector<std::string>{framed("$PDTN,CFA,V,offset")});
    }
    SECTION("hex: lower case, odd length, more than 28 bytes, each answered at its block's CFE") {
        for (const std::string& data :
             {std::string("4c4e5444"), std::string("4C4E544"), linktest::hex(good.data(), 29)}) {
            host.send(framed("$PDTN,CFG,0," + data));
            host.send(framed("$PDTN,CFG,0," + linktest::hex(good.data(), 28)));  // ignored: the block is void
            CHECK(host.take().empty());
            host.send(framed("$PDTN,CFE,0"));
            CHECK(host.take() == std::vector<std::string>{framed("$PDTN,CFA,V,hex")});
        }
    }
    SECTION("length: CFE not the bytes received") {
        std::string lines = linktest::config_lines(good);
        lines = lines.substr(0, lines.rfind("$PDTN,CFE")) + framed("$PDTN,CFE," + std::to_string(good.size() + 1));
        host.send(lines);
        CHECK(host.take() == std::vector<std::string>{framed("$PDTN,CFA,V,length")});
    }
    SECTION("version, crc, magic, layout, value") {
        auto b = good;
        put32(b, 4, DTN_LINK_CONFIG_VERSION + 1u);
        // (the CRC now differs too: the header is checked first, so the reason is the version)
        CHECK(answer(host, b) == std::vector<std::string>{framed("$PDTN,CFA,V,version")});
        b = good;
        b[100] ^= 0x04u;
        CHECK(answer(host, b) == std::vector<std::string>{framed("$PDTN,CFA,V,crc")});
        b = good;
        b[3] = 'X';
        CHECK(answer(host, b) == std::vector<std::string>{framed("$PDTN,CFA,V,magic")});
        b = good;
        b[8] ^= 0xFFu;
        CHECK(answer(host, b) == std::vector<std::string>{framed("$PDTN,CFA,V,layout")});
        dtn_link_config_t c = linktest::default_config();
        std::memset(&c.bridge.ekf_always, 3, 1);  // a bool no host writes
        CHECK(answer(host, linktest::encoded(c)) ==
              std::vector<std::string>{framed("$PDTN,CFA,V,value,bridge.ekf_always")});
    }
    SECTION("init: the bridge's refusal with the parameter's name") {
        dtn_link_config_t c = linktest::default_config();
        c.bridge.dt = -0.1;
        CHECK(answer(host, linktest::encoded(c)) == std::vector<std::string>{framed("$PDTN,CFA,V,init,dt")});
        c = linktest::default_config();
        c.bridge.mission_change_duration = -1.0;  // "mission_speed_change/...": its first name fits
        CHECK(answer(host, linktest::encoded(c)) ==
              std::vector<std::string>{framed("$PDTN,CFA,V,init,mission_speed_change")});
        c = linktest::default_config();
        c.heartbeat_cycles = 0u;
        CHECK(answer(host, linktest::encoded(c)) ==
              std::vector<std::string>{framed("$PDTN,CFA,V,init,heartbeat_cycles")});
    }
    SECTION("a rudder limit the HTC cannot say: NaN (any real's check), not finite, not above 0 (init)") {
        dtn_link_config_t nan_limit = linktest::default_config();
        nan_limit.rudder_limit = std::nan("");
        CHECK(answer(host, linktest::encoded(nan_limit)) ==
              std::vector<std::string>{framed("$PDTN,CFA,V,value,rudder_limit")});
        for (const double limit : {HUGE_VAL, -HUGE_VAL, 0.0, -0.1}) {
            dtn_link_config_t c = linktest::default_config();
            c.rudder_limit = limit;
            CHECK(answer(host, linktest::encoded(c)) ==
                  std::vector<std::string>{framed("$PDTN,CFA,V,init,rudder_limit")});
        }
    }
    CHECK(host.link.phase == DTN_LINK_AWAITING_CONFIG);
    CHECK(answer(host, good) == std::vector<std::string>{framed("$PDTN,CFA,A")});
    CHECK(host.link.phase == DTN_LINK_RUNNING);
}

TEST_CASE("link: before its configuration a CYC and a sensor line are unexpected; once running, a CFG is") {
    linktest::Host host;
    host.take();
    host.send(linktest::cycle_line(0, kT0));
    host.send(linktest::sensor_lines(linktest::Ship{}, 0.0, kT0));
    CHECK(host.take().empty());
    CHECK(host.link.counters.unexpected == 1u + 6u);
    host.send(linktest::config_lines(linktest::encoded(linktest::default_config())));
    host.take();
    host.send(linktest::config_lines(linktest::encoded(linktest::default_config())));
    CHECK(host.take().empty());                         // no second CFA: the block is not taken again
    CHECK(host.link.counters.unexpected == 7u + 129u);  // 128 CFG lines of 28 bytes (3578 bytes) and a CFE
}

TEST_CASE("link: a cycle's lines, in the gateway's order, and its record is dtn_bridge_step's, bit for bit") {
    auto host = linktest::configured_host();
    host->take();
    InProcess ref;
    const linktest::Ship ship;
    for (uint32_t n = 0; n < 120; ++n) {
        const int64_t utime = kT0 + static_cast<int64_t>(n) * kDtUs;
        const std::string sensors = linktest::sensor_lines(ship, 1e-6 * static_cast<double>(utime), utime);
        host->send(sensors);
        host->send(linktest::cycle_line(n, utime));
        const auto lines = host->take();
        ref.read(sensors, utime);
        dtn_bridge_command_t command{};
        dtn_bridge_status_t status{};
        const dtn_status_t rc = ref.step(utime, command, status);

        const dtn_link_output_t out = linktest::output_of(lines);
        CHECK(out.cycle == n);
        CHECK(out.step_status == rc);
        CHECK(std::memcmp(&out.command, &command, sizeof command) == 0);
        CHECK(std::memcmp(&out.status, &status, sizeof status) == 0);
        CHECK(out.counters.sensor_accepted == 6u * (n + 1u));
        CHECK(out.counters.sensor_refused == 0u);

        REQUIRE(lines.size() >= 4u);
        CHECK(lines[0] == written([&](char* b, size_t c, size_t* l) {
                  return dtn_nmea_write_htc_rudder(b, c, l, "II", command.rudder_angle_setpoint,
                                                   ref.config.rudder_limit);
              }));
        CHECK(lines[1] == written([&](char* b, size_t c, size_t* l) {
                  return dtn_nmea_write_shaft_setpoint(b, c, l, 0, command.shaft_speed_setpoint, true);
              }));
        CHECK(lines[2] ==
              written([&](char* b, size_t c, size_t* l) { return dtn_nmea_write_status(b, c, l, &status); }));
        CHECK(starts_with(lines.back(), "$PDTN,END," + std::to_string(n) + ","));
        // every OUT line carries 28 bytes but the last (265 bytes: 9 x 28 + 13): 10 lines before END
        CHECK(starts_with(lines[lines.size() - 11], "$PDTN,OUT,0,"));
        const bool heartbeat = n % 100u == 0u;
        size_t alc = 0, hbt = 0;
        for (const auto& l : lines) {
            alc += starts_with(l, "$IIALC,") ? 1u : 0u;
            hbt += starts_with(l, "$IIHBT,10,A,") ? 1u : 0u;  // 100 cycles x 0.1 s
            CHECK(l.size() <= 82u);
        }
        CHECK(alc == (heartbeat ? 1u : 0u));
        CHECK(hbt == (heartbeat ? 1u : 0u));
    }
}

TEST_CASE("link: END's step time is the clock's around the step, its cycle time the lines' handling since END") {
    auto host = linktest::configured_host();
    host->take();
    host->send(linktest::sensor_lines(linktest::Ship{}, 0.0, kT0));  // 6 lines, each timed LF to end
    const uint64_t before = host->now_ns;
    host->send(linktest::cycle_line(0, kT0));
    const auto lines = host->take();
    unsigned long long n = 0, step = 0, cycle = 0;
    REQUIRE(std::sscanf(lines.back().c_str(), "$PDTN,END,%llu,%llu,%llu", &n, &step, &cycle) == 3);
    // the host clock advances 1000 ns a reading; the CYC line reads it 4 times: at its LF, around
    // the step, before END
    CHECK(host->now_ns - before == 4000u);
    CHECK(step == 1000u);
    CHECK(cycle == 6u * 1000u + 3000u);  // each sensor line 1000 ns, the CYC line 3000 ns up to END
}

TEST_CASE("link: framing refusals and the counters") {
    auto host = linktest::configured_host();
    host->take();
    // a line longer than DTN_LINK_LINE_MAX is dropped whole, counted once, and the next one is read
    host->send(std::string(DTN_LINK_LINE_MAX + 50u, 'A') + "\r\n");
    CHECK(host->link.counters.framing == 1u);
    host->send(linktest::tagged("HE0001", kT0, "$HEHDT,10.0,T"));
    CHECK(host->link.counters.sensor_accepted == 1u);
    // a TAG block with a bad checksum, one without c: (lockstep cannot place it), no CR
    std::string bad_tag = linktest::tagged("HE0001", kT0, "$HEHDT,10.0,T");
    bad_tag[bad_tag.find('*') + 1] = bad_tag[bad_tag.find('*') + 1] == '0' ? '1' : '0';
    host->send(bad_tag);
    host->send(linktest::with_tag("s:HE0001", "$HEHDT,10.0,T"));
    std::string no_cr = linktest::cycle_line(0, kT0);
    no_cr.erase(no_cr.size() - 2, 1);
    host->send(no_cr);
    CHECK(host->link.counters.framing == 4u);
    // a refused sensor sentence (reference letter not T) and an unknown $PDTN sentence
    host->send(linktest::tagged("HE0001", kT0, "$HEHDT,10.0,M"));
    CHECK(host->link.counters.sensor_refused == 1u);
    host->send(framed("$PDTN,XYZ,1"));
    CHECK(host->link.counters.unexpected == 1u);
    CHECK(host->take().empty());
    host->send(linktest::cycle_line(0, kT0));
    const auto out = linktest::output_of(host->take());
    CHECK(out.counters.framing == 4u);
    CHECK(out.counters.sensor_accepted == 1u);
    CHECK(out.counters.sensor_refused == 1u);
    CHECK(out.counters.unexpected == 1u);
}

TEST_CASE("link: in real time the tick runs the cycles, numbered by the link, and CYC is unexpected") {
    dtn_link_config_t c = linktest::default_config();
    c.timing = DTN_LINK_REALTIME;
    auto host = linktest::configured_host(c);
    REQUIRE(host->take() == std::vector<std::string>{hello(), framed("$PDTN,CFA,A")});
    host->send(linktest::cycle_line(0, kT0));
    CHECK(host->take().empty());
    CHECK(host->link.counters.unexpected == 1u);
    for (uint32_t n = 0; n < 3; ++n) {
        // a line without c: is taken in real time: stamped with the target's clock on arrival
        host->send(linktest::with_tag("s:HE0001", "$HEHDT,10.0,T"));
        const int64_t now_us = static_cast<int64_t>(host->now_ns / 1000u);
        dtn_link_tick(&host->link, &host->io, now_us);
        const auto lines = host->take();
        REQUIRE(!lines.empty());
        CHECK(starts_with(lines.back(), "$PDTN,END," + std::to_string(n) + ","));
        CHECK(linktest::output_of(lines).cycle == n);
    }
    CHECK(host->link.inputs.gyro.h.utime_us > 0);
    CHECK(host->link.counters.sensor_accepted == 3u);
}

TEST_CASE("link: END's costs are the full 64-bit count, not cut at 2^32 ns") {
    auto host = linktest::configured_host();
    host->take();
    host->now_ns = 0x1'0000'0000u;  // after 4.3 s
    host->send(linktest::cycle_line(0, kT0));
    // the clock jumps 2^33 ns (8.6 s) on the next reading: the step's span
    struct Jump {
        static uint64_t clock(void* self) {
            auto* h = static_cast<linktest::Host*>(self);
            return h->now_ns += 0x2'0000'0000u;
        }
    };
    host->io.clock_ns = &Jump::clock;
    host->take();
    host->send(linktest::cycle_line(1, kT0 + kDtUs));
    const auto lines = host->take();
    unsigned long long n = 0, step = 0, cycle = 0;
    REQUIRE(std::sscanf(lines.back().c_str(), "$PDTN,END,%llu,%llu,%llu", &n, &step, &cycle) == 3);
    CHECK(n == 1u);
    CHECK(step == 0x2'0000'0000u);        // one reading's jump, exactly
    CHECK(cycle == 3u * 0x2'0000'0000u);  // the CYC line: LF, around the step, before END
    CHECK(lines.back().size() <= 82u);
}

TEST_CASE("link: a CYC whose n is not the link's count is unexpected and runs no cycle") {
    auto host = linktest::configured_host();
    host->take();
    host->send(linktest::cycle_line(1, kT0));  // the first cycle is 0
    CHECK(host->take().empty());
    CHECK(host->link.counters.unexpected == 1u);
    host->send(linktest::cycle_line(0, kT0));
    CHECK(linktest::output_of(host->take()).cycle == 0u);
    host->send(linktest::cycle_line(0, kT0 + kDtUs));  // repeated
    CHECK(host->take().empty());
    host->send(linktest::cycle_line(2, kT0 + kDtUs));  // skipped
    CHECK(host->take().empty());
    CHECK(host->link.counters.unexpected == 3u);
    CHECK(host->link.cycles == 1u);
}

TEST_CASE("link: a sentence its writer refuses is not sent but counted, and the record carries the count") {
    dtn_link_config_t c = linktest::default_config();
    c.rudder_limit = 1e20;  // finite and above 0 (taken), but beyond what HTC's field can write
    auto host = linktest::configured_host(c);
    REQUIRE(host->take().size() == 2u);  // HEL, CFA,A
    for (uint32_t n = 0; n < 3; ++n) {
        host->send(linktest::cycle_line(n, kT0 + static_cast<int64_t>(n) * kDtUs));
        const auto lines = host->take();
        for (const auto& l : lines) CHECK(!starts_with(l, "$IIHTC,"));
        CHECK(linktest::output_of(lines).counters.write_failed == n + 1u);  // one HTC a cycle
    }
}

TEST_CASE("link: END's costs are on the board's busy clock when it gives one, the stamps on its clock") {
    dtn_link_config_t c = linktest::default_config();
    c.timing = DTN_LINK_REALTIME;
    auto host = linktest::configured_host(c);
    host->take();
    // the busy clock advances 10 ns a reading (the board waited the other 990 of the clock's 1000)
    struct Busy {
        static uint64_t ns(void* self) {
            static_cast<linktest::Host*>(self)->busy += 10u;
            return static_cast<linktest::Host*>(self)->busy;
        }
    };
    host->io.busy_ns = &Busy::ns;
    const uint64_t clock_before = host->now_ns;
    host->send(linktest::with_tag("s:HE0001", "$HEHDT,10.0,T"));  // stamped with the clock on arrival
    CHECK(host->link.inputs.gyro.h.utime_us == static_cast<int64_t>((clock_before + 1000u) / 1000u));
    dtn_link_tick(&host->link, &host->io, static_cast<int64_t>(host->now_ns / 1000u));
    const auto lines = host->take();
    unsigned long long n = 0, step = 0, cycle = 0;
    REQUIRE(std::sscanf(lines.back().c_str(), "$PDTN,END,%llu,%llu,%llu", &n, &step, &cycle) == 3);
    CHECK(step == 10u);                           // one busy reading around the step
    CHECK(cycle == 10u + 3u * 10u);               // the sensor line (LF to done), the tick's three readings
    CHECK(host->now_ns == clock_before + 1000u);  // the clock read once: the arrival stamp
}
