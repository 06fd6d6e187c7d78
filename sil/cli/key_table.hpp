// `detune keys [PREFIX]`: the scenario keys as a Markdown table, optionally only the
// rows whose key starts with PREFIX.
#pragma once

#include <string>

namespace detune::cli {

// The table of every key (PREFIX empty) or of the keys starting with PREFIX ("plant.",
// "bridge.detuning"); a PREFIX that starts no key is refused (std::invalid_argument) with
// the sections that exist, so a typo is not mistaken for an empty section.
std::string key_table(const std::string& prefix);

}  // namespace detune::cli
