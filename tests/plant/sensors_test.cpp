// SensorSuite: decimation, determinism, noise statistics, quantisation, validation.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "detune/plant/angle.hpp"
#include "detune/plant/sensors.hpp"

using namespace detune::plant;

namespace {

ShipKinematics truth() {
    ShipKinematics k{};
    k.time = 0.0;
    k.north = 100.0;
    k.east = -50.0;
    k.roll = 0.05;
    k.heading = 0.3;
    k.surge = 7.4449;  // not a tie for the 0.01 m/s quantum
    k.roll_rate = 0.01;
    k.yaw_rate = 0.001;
    k.sog = 7.4449;
    k.cog = 0.3;
    k.shaft_speed = 2.0279;
    k.rudder_angle = 10.04 * kDegToRad;
    return k;
}

struct Sd {
    double mean, sd;
};
Sd stats(const std::vector<double>& v) {
    double m = 0;
    for (double x : v) m += x;
    m /= v.size();
    double s = 0;
    for (double x : v) s += (x - m) * (x - m);
    return {m, std::sqrt(s / (v.size() - 1))};
}

}  // namespace

TEST_CASE("sensors: decimation from the plant rate is exact", "[sensors]") {
    const SensorSuite s(SensorSuiteConfig{}, 0.05, 1);  // 20 Hz plant
    CHECK(s.mru_decimation() == 1);
    CHECK(s.gyro_decimation() == 2);
    CHECK(s.speed_log_decimation() == 10);
    CHECK(s.gnss_decimation() == 20);
    CHECK(s.shaft_decimation() == 2);
    CHECK(s.rudder_decimation() == 2);
    int mru = 0, gyro = 0, log = 0, gnss = 0;
    for (std::int64_t k = 0; k < 200; ++k) {  // 10 s
        mru += s.mru_due(k);
        gyro += s.gyro_due(k);
        log += s.speed_log_due(k);
        gnss += s.gnss_due(k);
    }
    CHECK(mru == 200);
    CHECK(gyro == 100);
    CHECK(log == 20);
    CHECK(gnss == 10);
    CHECK(s.gnss_due(0));
    CHECK(s.gnss_due(20));
    CHECK_FALSE(s.gnss_due(19));
    // 100 Hz plant: 1/(20 * 0.01) = 5 up to round-off (accepted within 1e-9).
    const SensorSuite f(SensorSuiteConfig{}, 0.01, 1);
    CHECK(f.mru_decimation() == 5);
    CHECK(f.gnss_decimation() == 100);
    // rate 0 disables a sensor.
    SensorSuiteConfig c;
    c.gnss.rate_hz = 0.0;
    CHECK_FALSE(SensorSuite(c, 0.05, 1).gnss_due(0));
}

TEST_CASE("sensors: rates that do not divide the plant rate are rejected", "[sensors]") {
    SensorSuiteConfig c;
    c.speed_log.rate_hz = 3.0;  // 20 / 3 steps
    CHECK_THROWS_WITH(SensorSuite(c, 0.05, 1), Catch::Contains("SpeedLogConfig.rate_hz"));
    c = SensorSuiteConfig{};
    c.mru.rate_hz = 40.0;  // faster than the 20 Hz plant
    CHECK_THROWS_WITH(SensorSuite(c, 0.05, 1), Catch::Contains("MruConfig.rate_hz"));
    c = SensorSuiteConfig{};
    c.gyro.rate_hz = -1.0;
    CHECK_THROWS_WITH(SensorSuite(c, 0.05, 1), Catch::Contains("GyroConfig.rate_hz"));
    CHECK_THROWS_WITH(SensorSuite(SensorSuiteConfig{}, 0.0, 1), Catch::Contains("plant_dt"));
    c = SensorSuiteConfig{};
    c.gnss.position_noise = -1.0;
    CHECK_THROWS_WITH(SensorSuite(c, 0.05, 1), Catch::Contains("GnssConfig.position_noise"));
    // 1/(rate dt) = 3.0000001: off by 1e-7 > 1e-9.
    c = SensorSuiteConfig{};
    c.gnss.rate_hz = 1.0 / (3.0000001 * 0.05);
    CHECK_THROWS_AS(SensorSuite(c, 0.05, 1), std::invalid_argument);
}

TEST_CASE("sensors: same seed repeats exactly, another seed differs", "[sensors]") {
    SensorSuite a(SensorSuiteConfig{}, 0.05, 42), b(SensorSuiteConfig{}, 0.05, 42), c(SensorSuiteConfig{}, 0.05, 43);
    const ShipKinematics k = truth();
    int differ = 0;
    for (int i = 0; i < 1000; ++i) {
        const MruReading ra = a.read_mru(k), rb = b.read_mru(k), rc = c.read_mru(k);
        CHECK(ra.roll == rb.roll);  // bit-identical
        CHECK(ra.yaw_rate == rb.yaw_rate);
        differ += ra.roll != rc.roll;
        const GnssReading ga = a.read_gnss(k), gb = b.read_gnss(k);
        CHECK(ga.north == gb.north);
        CHECK(ga.cog == gb.cog);
    }
    CHECK(differ == 1000);  // continuous noise: equal doubles from two streams ~ never
}

TEST_CASE("sensors: noise standard deviations match the configuration", "[sensors]") {
    SensorSuite s(SensorSuiteConfig{}, 0.05, 7);
    const ShipKinematics k = truth();
    const int n = 20000;
    std::vector<double> roll, rate, heave, north, heading, shaft;
    for (int i = 0; i < n; ++i) {
        const MruReading m = s.read_mru(k);
        roll.push_back(m.roll);
        rate.push_back(m.roll_rate);
        heave.push_back(m.heave);
        north.push_back(s.read_gnss(k).north);
        heading.push_back(s.read_gyro(k).heading);
        shaft.push_back(s.read_shaft(k).shaft_speed);
    }
    // Sample sd of N = 20000 Gaussians has relative std error 1/sqrt(2N) = 0.5 %: 3 % is 6 sigma.
    // Sample mean has std error sd/sqrt(N) = 0.7 % of sd: 5 % of sd is 7 sigma.
    auto check = [&](const std::vector<double>& v, double mean, double sd) {
        const Sd st = stats(v);
        CHECK(st.sd == Approx(sd).epsilon(0.03));
        CHECK(st.mean == Approx(mean).margin(0.05 * sd));
    };
    check(roll, 0.05, 0.02 * kDegToRad);
    check(rate, 0.01, 0.01 * kDegToRad);
    check(heave, 0.0, 0.05);
    check(north, 100.0, 1.5);
    check(heading, 0.3, 0.1 * kDegToRad);
    check(shaft, 2.0279, 0.005);
}

TEST_CASE("sensors: quantisation is exact", "[sensors]") {
    SensorSuiteConfig c;
    c.speed_log.speed_noise = 0.0;
    SensorSuite s(c, 0.05, 3);
    const ShipKinematics k = truth();
    CHECK(s.read_speed_log(k).speed == Approx(7.44).epsilon(1e-15));           // 7.4449 -> 7.44
    CHECK(s.read_rudder(k).angle == Approx(10.0 * kDegToRad).epsilon(1e-14));  // 10.04 -> 10.0 deg
    // With noise, every reading still sits on the grid (to round-off of q * round(x / q)).
    SensorSuite n(SensorSuiteConfig{}, 0.05, 3);
    double max_off = 0.0, max_err = 0.0;
    for (int i = 0; i < 2000; ++i) {
        const double v = n.read_speed_log(k).speed;
        max_off = std::max(max_off, std::abs(v / 0.01 - std::round(v / 0.01)));
        max_err = std::max(max_err, std::abs(v - k.surge));
    }
    CHECK(max_off < 1e-9);
    CHECK(max_err < 6.0 * 0.05 + 0.005);   // 6 sigma noise + half a quantum
    CHECK(quantise(0.123, 0.0) == 0.123);  // quantum 0 = none
    CHECK(quantise(-0.126, 0.01) == Approx(-0.13).epsilon(1e-15));
}

TEST_CASE("sensors: headings and courses wrapped to -pi < a <= pi", "[sensors]") {
    SensorSuite s(SensorSuiteConfig{}, 0.05, 11);
    ShipKinematics k = truth();
    k.heading = kPi - 1e-4;  // noise (0.1 deg = 1.7e-3 rad) pushes half the samples across
    k.cog = -kPi + 1e-4;
    int crossed = 0;
    for (int i = 0; i < 1000; ++i) {
        const double h = s.read_gyro(k).heading;
        const double c = s.read_gnss(k).cog;
        CHECK((h > -kPi && h <= kPi));
        CHECK((c > -kPi && c <= kPi));
        crossed += h < 0.0;
    }
    CHECK(crossed > 300);  // P(cross) = P(z > 0.057) = 0.48, so ~480 of 1000
}

TEST_CASE("sensors: sample_due calls the sink in the fixed order", "[sensors]") {
    SensorSuite s(SensorSuiteConfig{}, 0.05, 5);
    std::vector<std::string> got;
    struct Sink {
        std::vector<std::string>* out;
        void operator()(const MruReading&) { out->push_back("mru"); }
        void operator()(const GyroReading&) { out->push_back("gyro"); }
        void operator()(const SpeedLogReading&) { out->push_back("log"); }
        void operator()(const GnssReading&) { out->push_back("gnss"); }
        void operator()(const ShaftReading&) { out->push_back("shaft"); }
        void operator()(const RudderReading&) { out->push_back("rudder"); }
    };
    s.sample_due(0, truth(), Sink{&got});
    CHECK(got == std::vector<std::string>{"mru", "gyro", "log", "gnss", "shaft", "rudder"});
    got.clear();
    s.sample_due(1, truth(), Sink{&got});
    CHECK(got == std::vector<std::string>{"mru"});
    got.clear();
    s.sample_due(2, truth(), Sink{&got});
    CHECK(got == std::vector<std::string>{"mru", "gyro", "shaft", "rudder"});
}

TEST_CASE("sensors: switching one noise off does not shift the other channels", "[sensors]") {
    SensorSuiteConfig quiet;
    quiet.mru.heave_noise = 0.0;
    SensorSuite a(SensorSuiteConfig{}, 0.05, 9), b(quiet, 0.05, 9);
    const ShipKinematics k = truth();
    for (int i = 0; i < 100; ++i) {
        const MruReading ra = a.read_mru(k), rb = b.read_mru(k);
        CHECK(ra.roll_rate == rb.roll_rate);  // drawn after heave in the fixed order
        CHECK(rb.heave == 0.0);
    }
}
