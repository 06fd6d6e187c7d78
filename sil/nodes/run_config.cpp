#include "nodes/run_config.hpp"

#include <cstring>
#include <stdexcept>

namespace detune::sil {

detune::run_config_t make_run_config(const Scenario& scenario, int32_t source_id, int64_t utime, int64_t seq) {
    detune::run_config_t m{};
    m.utime = utime;
    m.seq = seq;
    m.source_id = source_id;
    const std::string text = scenario.effective_toml();
    if (text.size() > sizeof(m.text))
        throw std::runtime_error("effective scenario is " + std::to_string(text.size()) + " bytes, RUN_CONFIG holds " +
                                 std::to_string(sizeof(m.text)));
    m.scenario_hash = static_cast<int64_t>(scenario.hash());
    m.text_length = static_cast<int32_t>(text.size());
    std::memcpy(m.text, text.data(), text.size());
    return m;
}

std::string run_config_text(const detune::run_config_t& m) {
    if (m.text_length < 0 || static_cast<size_t>(m.text_length) > sizeof(m.text)) return "";
    return std::string(reinterpret_cast<const char*>(m.text), static_cast<size_t>(m.text_length));
}

}  // namespace detune::sil
