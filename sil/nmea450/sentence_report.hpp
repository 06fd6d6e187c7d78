// One NMEA 0183 line as `detune nmea decode|listen` reports it (docs/nmea.md,
// "detune nmea"): a JSON object with the talker and formatter, whether the
// firmware's input path takes it (valid) or why not (error, the firmware's
// reason name), the channel, and the decoded values by name in SI units
// (roll_rad, speed_mps, north_m, ...), from the firmware's own parser and
// decoder (dtn_nmea_parse, dtn_nmea_decode), never a second one. A line that
// starts with a 61162-450 TAG block (`\s:...*hh\`) is read through the
// firmware's TAG reader first, and its source, destination, line count and
// time are reported too.
#pragma once

#include "detune/nmea_decode.h"

#include <string>
#include <string_view>

namespace detune::sil::nmea450 {

class SentenceReport {
  public:
    // Positions are projected around this reference point (rad), as the bridge does.
    // Throws std::invalid_argument if the firmware refuses it.
    SentenceReport(double reference_latitude, double reference_longitude);

    // `sentence`: one line, CR LF included (a TAG block before it allowed). The decoder
    // keeps its state from line to line, as the bridge does (PSXN,20 quality).
    std::string json(std::string_view sentence);

  private:
    dtn_nmea_decode_params_t params_{};
    dtn_nmea_decode_state_t state_{};
};

// The name of value `index` of `channel`'s reading with its SI unit ("roll_rad").
const char* value_name(dtn_input_channel_t channel, int index);

}  // namespace detune::sil::nmea450
