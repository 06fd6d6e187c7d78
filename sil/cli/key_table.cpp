// Filters the schema's own Markdown table instead of formatting rows a second time,
// so `detune keys plant.` prints exactly the rows of `detune keys`.
#include "cli/key_table.hpp"

#include "scenario/scenario.hpp"

#include <set>
#include <sstream>
#include <stdexcept>

namespace detune::cli {
namespace {

// A key row starts "| `key` |"; the two header lines do not.
bool row_key_starts_with(const std::string& row, const std::string& prefix) {
    const std::string opening = "| `";
    return row.compare(0, opening.size(), opening) == 0 && row.compare(opening.size(), prefix.size(), prefix) == 0;
}

std::string known_sections() {
    std::set<std::string> sections;
    for (const auto& spec : detune::sil::scenario_schema()) sections.insert(spec.key.substr(0, spec.key.find('.')));
    std::string list;
    for (const auto& s : sections) list += (list.empty() ? "" : ", ") + s;
    return list;
}

}  // namespace

std::string key_table(const std::string& prefix) {
    const std::string table = detune::sil::schema_markdown();
    if (prefix.empty()) return table;
    std::istringstream in(table);
    std::string line, out;
    int header_lines = 2, rows = 0;
    while (std::getline(in, line)) {
        if (header_lines > 0) {
            --header_lines;
            out += line + "\n";
        } else if (row_key_starts_with(line, prefix)) {
            ++rows;
            out += line + "\n";
        }
    }
    if (rows == 0)
        throw std::invalid_argument("keys '" + prefix +
                                    "': no scenario key starts with it (sections: " + known_sections() + ")");
    return out;
}

}  // namespace detune::cli
