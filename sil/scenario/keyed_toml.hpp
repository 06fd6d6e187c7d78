// TOML files checked against a schema of keys (KeySpec: type, range, choices,
// unit): what a scenario and a ship file share. Every message names the file,
// the line and column, the key and what is allowed.
#pragma once

#include "scenario.hpp"

#include <toml++/toml.h>

#include <string>
#include <utility>
#include <vector>

namespace detune::sil::keyed_toml {

// "file:line:col" (or just "file" where toml++ knows no position).
std::string where_of(const std::string& source, const toml::source_region& region);

const KeySpec* find_spec(const std::vector<KeySpec>& schema, const std::string& key);
// "known keys there: ..." for the key's section, else "known sections: [a] [b]".
std::string known_keys_near(const std::vector<KeySpec>& schema, const std::string& key);

// The TOML value as the key's type, or a ScenarioError naming what it got.
Value convert(const KeySpec& spec, const toml::node& node, const std::string& where);
// Within the key's range and choices, or a ScenarioError naming them.
void check_value(const KeySpec& spec, const Value& v, const std::string& where);

// Every leaf of the table as ("section.key", node), tables walked depth first.
void flatten(const toml::table& table, const std::string& prefix,
             std::vector<std::pair<std::string, const toml::node*>>& out);

// The text of a `what` file ("scenario", "ship") of at most max_bytes (one more byte tells a
// longer file), or a ScenarioError: cannot open, cannot read, too long (with `why_bound`).
std::string read_bounded(const std::string& path, const std::string& what, size_t max_bytes,
                         const std::string& why_bound);

// The TOML text of a value: shortest round-trip reals, quoted strings.
std::string toml_literal(const Value& v);

}  // namespace detune::sil::keyed_toml
