// Replay of a PIL log (docs/pil.md, "Replay"): the bridge replayed on the host
// (bridge.target = "host_link") against what the emulated target computed. The
// same C on another processor and another libm is not bit for bit the same, so
// the outputs are compared field by field: discrete fields (mode, alarms,
// estimate source, counters, firmware status, times and sequence numbers)
// exactly, reals within the stated tolerance of each (kRealTolerances), and the
// largest difference of every compared field is kept for the report.
#pragma once

#include <detune/command_t.hpp>
#include <detune/status_t.hpp>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace detune::sil {

struct RealTolerance {
    const char* channel;  // BRIDGE_STATUS or BRIDGE_CMD
    const char* field;
    double absolute;  // SI units of the field
};
const std::vector<RealTolerance>& real_tolerances();

class ToleranceComparison {
  public:
    // One recorded/replayed pair of `channel`; false if it decodes badly or is out of tolerance.
    bool compare(const std::string& channel, const std::vector<uint8_t>& recorded,
                 const std::vector<uint8_t>& replayed);
    bool passed() const { return first_failure_.empty(); }
    const std::string& first_failure() const { return first_failure_; }
    // Per "CHANNEL.field", the largest |recorded - replayed| (discrete fields: 0 if always equal).
    const std::map<std::string, double>& largest() const { return largest_; }

  private:
    void real(const std::string& channel, const char* field, double recorded, double replayed, int64_t utime);
    void discrete(const std::string& channel, const char* field, int64_t recorded, int64_t replayed, int64_t utime);
    void fail(const std::string& what, int64_t utime);
    void compare_status(const detune::status_t& a, const detune::status_t& b);
    void compare_command(const detune::command_t& a, const detune::command_t& b);

    std::map<std::string, double> largest_;
    std::map<std::string, double> tolerance_;
    std::string first_failure_;
};

}  // namespace detune::sil
