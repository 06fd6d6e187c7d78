// The sentences each simulated sensor sample becomes (docs/nmea.md, "SIL
// gateway"): the inverse of the firmware's CONVERSIONS table, one function per
// sensor, each writing through the firmware's own bounded writer
// (dtn_nmea_write_*), at the resolution a real instrument of that kind sends.
#pragma once

#include "nmea450/tangent_plane.hpp"

#include <detune/gnss_t.hpp>
#include <detune/gyro_t.hpp>
#include <detune/mru_t.hpp>
#include <detune/rudder_t.hpp>
#include <detune/shaft_t.hpp>
#include <detune/speedlog_t.hpp>

#include <string>
#include <vector>

namespace detune::sil::nmea450 {

// Decimals written per field, and so the resolution of what the bridge reads.
struct Resolution {
    static constexpr int kAttitudeDeg = 3;  // PSXN,23 roll, pitch: 0.001 deg
    static constexpr int kHeaveM = 3;       // 1 mm
    static constexpr int kRateDegS = 3;     // PSXN,24: 0.001 deg/s
    static constexpr int kHeadingDeg = 1;   // HDT, VTG COG: 0.1 deg
    static constexpr int kSpeedKn = 2;      // VBW, VTG SOG: 0.01 kn
    static constexpr int kMinutes = 5;      // GGA latitude/longitude: 0.00001' (1.9 cm of latitude)
    static constexpr int kRpm = 1;          // RPM: 0.1 rev/min
    static constexpr int kRudderDeg = 1;    // RSA: 0.1 deg
};

class SensorSentences {
  public:
    explicit SensorSentences(const TangentPlane& plane) : plane_(plane) {}

    // Each returns whole sentences (`$` ... `*hh` CR LF). A value a sentence
    // cannot carry (not finite, beyond its field) throws std::invalid_argument
    // naming the sentence and the writer's reason.
    std::vector<std::string> mru(const detune::mru_t& m) const;             // $PSXN,23 + $PSXN,24
    std::vector<std::string> gyro(const detune::gyro_t& m) const;           // HEHDT
    std::vector<std::string> speed_log(const detune::speedlog_t& m) const;  // VWVBW
    std::vector<std::string> gnss(const detune::gnss_t& m) const;           // GPGGA + GPVTG
    std::vector<std::string> shaft(const detune::shaft_t& m) const;         // ERRPM
    std::vector<std::string> rudder(const detune::rudder_t& m) const;       // RIRSA

  private:
    const TangentPlane& plane_;
};

// The lockstep marker the plant ends a bridge-cycle step with on every sensor
// group: $PDTN,TCK,<step>.
std::string tick_sentence(int64_t step);
// The step of a $PDTN,TCK sentence, or -1 if `sentence` is not one.
int64_t tick_step(const std::string& sentence);

}  // namespace detune::sil::nmea450
