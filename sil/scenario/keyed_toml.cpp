#include "keyed_toml.hpp"

#include "real_text.hpp"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace detune::sil::keyed_toml {
namespace {

std::string type_name(KeyType t) {
    switch (t) {
        case KeyType::Real:
            return "a number";
        case KeyType::Integer:
            return "an integer";
        case KeyType::Boolean:
            return "true or false";
        case KeyType::String:
            return "a string";
    }
    return "?";
}

}  // namespace

std::string where_of(const std::string& source, const toml::source_region& region) {
    std::ostringstream s;
    s << source;
    if (region.begin.line > 0) s << ":" << region.begin.line << ":" << region.begin.column;
    return s.str();
}

const KeySpec* find_spec(const std::vector<KeySpec>& schema, const std::string& key) {
    for (const auto& spec : schema)
        if (spec.key == key) return &spec;
    return nullptr;
}

std::string known_keys_near(const std::vector<KeySpec>& schema, const std::string& key) {
    const auto dot = key.rfind('.');
    const std::string section = dot == std::string::npos ? "" : key.substr(0, dot + 1);
    std::string list;
    for (const auto& spec : schema)
        if (!section.empty() && spec.key.rfind(section, 0) == 0) list += (list.empty() ? "" : ", ") + spec.key;
    if (list.empty()) {
        std::string sections;
        for (const auto& spec : schema) {
            std::string s = spec.key.substr(0, spec.key.find('.'));
            if (sections.find("[" + s + "]") == std::string::npos)
                sections += (sections.empty() ? "" : " ") + ("[" + s + "]");
        }
        return "known sections: " + sections;
    }
    return "known keys there: " + list;
}

// Convert a TOML value to the schema type, or explain why not.
Value convert(const KeySpec& spec, const toml::node& node, const std::string& where) {
    auto fail = [&](const std::string& got) {
        return ScenarioError(where + ": '" + spec.key + "' must be " + type_name(spec.type) + ", got " + got);
    };
    const std::string got = node.is_string()           ? "a string"
                            : node.is_integer()        ? "an integer"
                            : node.is_floating_point() ? "a number"
                            : node.is_boolean()        ? "a boolean"
                            : node.is_table()          ? "a table"
                            : node.is_array()          ? "an array"
                                                       : "another type";
    switch (spec.type) {
        case KeyType::Real:
            if (node.is_floating_point()) return node.as_floating_point()->get();
            if (node.is_integer()) return static_cast<double>(node.as_integer()->get());
            throw fail(got);
        case KeyType::Integer:
            if (node.is_integer()) return static_cast<int64_t>(node.as_integer()->get());
            throw fail(got);
        case KeyType::Boolean:
            if (node.is_boolean()) return node.as_boolean()->get();
            throw fail(got);
        case KeyType::String:
            if (node.is_string()) return node.as_string()->get();
            throw fail(got);
    }
    throw fail(got);
}

void check_value(const KeySpec& spec, const Value& v, const std::string& where) {
    if (spec.type == KeyType::Real || spec.type == KeyType::Integer) {
        const double x =
            std::holds_alternative<double>(v) ? std::get<double>(v) : static_cast<double>(std::get<int64_t>(v));
        const bool below = spec.min_open ? !(x > spec.min) : !(x >= spec.min);
        if (!std::isfinite(x) || below || !(x <= spec.max)) {
            std::ostringstream s;
            // Integer bounds in full (2147483647, not 2.14748e+09).
            if (spec.type == KeyType::Integer) s << std::setprecision(17);
            s << where << ": '" << spec.key << "' = " << toml_literal(v) << " is out of range "
              << (spec.min_open ? "(" : "[") << spec.min << ", " << spec.max << "]"
              << (spec.unit.empty() || spec.unit == "-" ? "" : " " + spec.unit);
            throw ScenarioError(s.str());
        }
    }
    if (!spec.choices.empty()) {
        const auto& s = std::get<std::string>(v);
        bool ok = false;
        std::string list;
        for (const auto& c : spec.choices) {
            ok = ok || c == s;
            list += (list.empty() ? "" : ", ") + c;
        }
        if (!ok) throw ScenarioError(where + ": '" + spec.key + "' = \"" + s + "\" is not one of: " + list);
    }
}

void flatten(const toml::table& table, const std::string& prefix,
             std::vector<std::pair<std::string, const toml::node*>>& out) {
    for (const auto& [k, node] : table) {
        const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
        if (node.is_table()) {
            flatten(*node.as_table(), key, out);
        } else {
            out.emplace_back(key, &node);
        }
    }
}

std::string read_bounded(const std::string& path, const std::string& what, size_t max_bytes,
                         const std::string& why_bound) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw ScenarioError(path + ": cannot open " + what + " file");
    std::string text(max_bytes + 1, '\0');
    in.read(text.data(), static_cast<std::streamsize>(text.size()));
    if (in.bad()) throw ScenarioError(path + ": cannot read " + what + " file");
    text.resize(static_cast<size_t>(in.gcount()));
    if (text.size() > max_bytes)
        throw ScenarioError(path + ": the " + what + " file is more than " + std::to_string(max_bytes) +
                            " bytes, the most a " + what + " may have" + why_bound);
    return text;
}

std::string toml_literal(const Value& v) {
    if (std::holds_alternative<double>(v)) return real_text(std::get<double>(v));
    if (std::holds_alternative<int64_t>(v)) return std::to_string(std::get<int64_t>(v));
    if (std::holds_alternative<bool>(v)) return std::get<bool>(v) ? "true" : "false";
    std::ostringstream s;
    s << toml::value<std::string>(std::get<std::string>(v));
    return s.str();
}

}  // namespace detune::sil::keyed_toml
