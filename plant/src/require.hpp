#pragma once
// Parameter validation helper (private to the plant library).
#include <cmath>
#include <stdexcept>
#include <string>

namespace detune::plant::detail {

// Throws std::invalid_argument("<field>: <reason> (got <value>)") unless ok.
inline void require(bool ok, const char* field, const char* reason, double value) {
    if (!ok) {
        throw std::invalid_argument(std::string(field) + ": " + reason + " (got " + std::to_string(value) + ")");
    }
}
inline void require_finite(const char* field, double v) {
    require(std::isfinite(v), field, "must be finite", v);
}
inline void require_positive(const char* field, double v) {
    require(std::isfinite(v) && v > 0.0, field, "must be finite and > 0", v);
}
inline void require_nonnegative(const char* field, double v) {
    require(std::isfinite(v) && v >= 0.0, field, "must be finite and >= 0", v);
}
inline void require_nonpositive(const char* field, double v) {
    require(std::isfinite(v) && v <= 0.0, field, "must be finite and <= 0", v);
}

}  // namespace detune::plant::detail
