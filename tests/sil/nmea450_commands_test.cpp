// The bridge's commands and alerts over 61162-450 (docs/nmea.md, "SIL gateway"):
// the plant's actuators take the set-points from the bridge's HTC and $PDTN,SSP,
// from the bridge's SFI only, in n: order; everything else on the groups is
// refused and counted, and changes no set-point.
#include "nmea450/command_listener.hpp"
#include "nmea450/datagram.hpp"
#include "nmea450/port_base.hpp"
#include "nmea450/sensor_sentences.hpp"
#include "sil_test_util.hpp"

#include "detune/nmea_encode.h"

#include <lcm/lcm-cpp.hpp>

#include <cmath>
#include <string>

namespace n450 = detune::sil::nmea450;
using detune::sil::Rejection;
using detune::sil::RejectionCounts;

namespace {

constexpr double kDeg = M_PI / 180.0;

std::string htc(double rudder) {
    char b[DTN_NMEA_MAX_LENGTH + 1];
    size_t n = 0;
    REQUIRE(dtn_nmea_write_htc_rudder(b, sizeof b, &n, "II", rudder, 35.0 * kDeg) == DTN_NMEA_OK);
    return std::string(b, n);
}

std::string ssp(double shaft_speed) {
    char b[DTN_NMEA_MAX_LENGTH + 1];
    size_t n = 0;
    REQUIRE(dtn_nmea_write_shaft_setpoint(b, sizeof b, &n, 0, shaft_speed, true) == DTN_NMEA_OK);
    return std::string(b, n);
}

std::string datagram(const std::string& source, uint32_t n, const std::string& sentence) {
    n450::Datagram d;
    d.add_line(source, "", n, 0, sentence);
    return d.bytes();
}

}  // namespace

TEST_CASE("nmea450 commands: only the bridge's SFI, in n: order, sets the actuators; the rest is counted") {
    const auto scenario = detune::sil::Scenario::load(siltest::scenario_path("ch6-s3"), {"sensors.interface=nmea450"});
    const uint16_t base = n450::run_port_base("auto", true);
    RejectionCounts refused;
    n450::CommandListener listener(scenario, base, nullptr, [&](Rejection r) { refused.count(r); });
    n450::MulticastSocket navd(n450::Group::Navd, n450::MulticastSocket::Role::Sender, base);
    n450::MulticastSocket prop(n450::Group::Prop, n450::MulticastSocket::Role::Sender, base);
    n450::MulticastSocket bam1(n450::Group::Bam1, n450::MulticastSocket::Role::Sender, base);
    const std::string tick = n450::tick_sentence(5);

    navd.send(datagram("II0001", 10, htc(0.1)));                                    // the bridge: 5.7 deg to port
    navd.send(datagram("II0002", 1, htc(-0.3)));                                    // another SFI: foreign_source
    navd.send(datagram("II0001", 10, htc(-0.3)));                                   // the bridge's n: again: sequence
    navd.send(datagram("GP0001", 3, "$GPVTG,45.0,T,,M,10.00,N,18.52,K,A*33\r\n"));  // a sensor of this plant: skipped
    std::string bad_tag = datagram("II0001", 11, htc(-0.3));
    bad_tag[6 + 1 + 2] = 'J';  // s:IJ0001 under the old TAG checksum: malformed
    navd.send(bad_tag);
    navd.send("UdPbX" + datagram("II0001", 12, htc(-0.3)).substr(5));  // not UdPbC\0: malformed
    navd.send(datagram("II0001", 13, tick));
    prop.send(datagram("II0001", 14, ssp(1.42)));  // 85.2 rev/min
    prop.send(datagram("XX0001", 1, ssp(-1.0)));   // foreign_source
    prop.send(datagram("II0001", 15, tick));
    bam1.send(datagram("II0001", 16, tick));

    REQUIRE(listener.take_step(5, 0, 2.0));
    REQUIRE(listener.setpoints().rudder_angle.has_value());
    REQUIRE(listener.setpoints().shaft_speed.has_value());
    CHECK(*listener.setpoints().rudder_angle == 5.7 * kDeg);  // HTC's 0.1 deg: 0.1 rad = 5.73 deg written 5.7
    CHECK(*listener.setpoints().shaft_speed == 85.2 / 60.0);
    CHECK(refused[Rejection::ForeignSource] == 2);
    CHECK(refused[Rejection::Sequence] == 1);
    CHECK(refused[Rejection::Malformed] == 2);
    CHECK(refused.total() == 5);
}

TEST_CASE("nmea450 commands: a run's actuators execute the set-points of the bridge's sentences, alerts logged") {
    const auto summary = siltest::run_scenario(
        "ch6-s3", {"sensors.interface=nmea450", "sensors.nmea450.ports=auto", "run.duration=120"}, "nmea450-commands");
    REQUIRE(summary.complete);
    CHECK(summary.missed_commands == 0);
    CHECK(summary.plant_rejections.total() == 0);
    CHECK(summary.bridge_rejections.total() == 0);
    const auto log = siltest::read_log(siltest::out_path("nmea450-commands"));
    // The plant steps at 20 Hz, the bridge at 10 Hz: command k is what the truth of step k + 1 executes,
    // the rudder to HTC's 0.1 deg and the shaft to SSP's 0.1 rev/min (half a digit, rounded half away).
    double worst_rudder = 0, worst_shaft = 0;
    int64_t differing = 0, compared = 0;
    for (const auto& c : log.commands)
        for (const auto& t : log.truth)
            if (t.step == c.step + 1) {
                worst_rudder = std::max(worst_rudder, std::fabs(t.rudder_setpoint - c.rudder_angle_setpoint));
                worst_shaft = std::max(worst_shaft, std::fabs(t.shaft_setpoint - c.shaft_speed_setpoint));
                differing += t.rudder_setpoint != c.rudder_angle_setpoint || t.shaft_setpoint != c.shaft_speed_setpoint;
                ++compared;
            }
    CHECK(compared == 1200);  // every command but the last (step 2400 ends the run: no step 2401)
    CHECK(worst_rudder <= 0.05 * kDeg * (1 + 1e-9));
    CHECK(worst_shaft <= 0.05 / 60.0 * (1 + 1e-9));
    CHECK(differing > 0);  // the sentences' set-points, not BRIDGE_CMD's doubles
    // BAM1 as logged: the bridge's ALF of DETUNING ACTIVE (10002) raised at activation (55 s).
    lcm::LogFile file(siltest::out_path("nmea450-commands"), "r");
    REQUIRE(file.good());
    int64_t bam_datagrams = 0;
    bool detuning_alf = false;
    while (const lcm::LogEvent* e = file.readNextEvent()) {
        if (std::string(e->channel) != "NMEA450_BAM1") continue;
        ++bam_datagrams;
        const std::string bytes(static_cast<const char*>(e->data), static_cast<size_t>(e->datalen));
        // Warning (W), category B, active-unacknowledged (V), revision 2 (its first change), at 55 s.
        if (bytes.find("$IIALF,1,1,6,000055.00,B,W,V,DTN,10002,1,2,0,DETUNING ACTIVE*40\r\n") != std::string::npos)
            detuning_alf = e->timestamp == 55000000;
    }
    CHECK(bam_datagrams == 1201);  // one per cycle, each ending with the bridge's marker
    CHECK(detuning_alf);
}

TEST_CASE("nmea450 commands: generalised forces cannot go over 61162-450 and are refused naming the keys") {
    CHECK_THROWS_WITH(
        siltest::run_scenario("ch4-constant-speed", {"sensors.interface=nmea450", "sensors.nmea450.ports=auto"},
                              "nmea450-generalised"),
        Catch::Contains("sensors.interface = \"nmea450\" commands set-points (HTC, $PDTN,SSP): "
                        "bridge.command = \"generalised_force\" needs sensors.interface = \"lcm\""));
}
