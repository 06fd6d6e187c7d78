// The lines a cycle's fresh samples become on the serial line: for each sensor
// whose sample is fresh, the sentences a sensor of that kind sends
// (nmea450::SensorSentences, the plant's composer, at its resolution), each
// behind a TAG block with the sensor's SFI and the sample's time in µs, in the
// firmware's channel order (MRU, gyro, speed log, GNSS, shaft, rudder).
#pragma once

#include "detune/samples.h"
#include "nmea450/sensor_sentences.hpp"
#include "nmea450/sources.hpp"
#include "nmea450/tangent_plane.hpp"
#include "scenario/scenario.hpp"

#include <string>
#include <vector>

namespace detune::sil::pil {

class SampleLines {
  public:
    // The reference point (sensors.nmea450.reference_*) and the SFIs (sensors.nmea450.sfi.*).
    explicit SampleLines(const Scenario& scenario);
    // Throws std::invalid_argument naming the sentence if a value cannot be said.
    std::vector<std::string> of(const dtn_bridge_inputs_t& inputs) const;

  private:
    nmea450::Sources sources_;
    nmea450::TangentPlane plane_;
    nmea450::SensorSentences sentences_;
};

}  // namespace detune::sil::pil
