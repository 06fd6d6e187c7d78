// Outputs that would destroy an input or each other are refused before anything runs.
#pragma once

#include "scenario/scenario.hpp"

#include <string>
#include <vector>

namespace detune::cli {

// Throws std::invalid_argument naming both paths when the log and the summary
// are one file, or either is the scenario file or a file the scenario reads
// (plant.hull, plant.heading_file). Files are compared by identity where they
// exist (a hard link or a symlink is the same file), else by their normalised paths.
void refuse_colliding_paths(const std::string& log_path, const std::string& summary_path, const sil::Scenario& scenario,
                            const std::string& scenario_path);

// The same rule for any set of named outputs against named inputs.
struct NamedPath {
    std::string role, path;
};
void refuse_colliding_paths(const std::vector<NamedPath>& outputs, const std::vector<NamedPath>& inputs);

// The files a run reads: the scenario file and the files it names (plant.ship,
// plant.hull, with the 6-DOF defaults when empty, plant.heading_file); empty paths are none.
std::vector<NamedPath> scenario_inputs(const sil::Scenario& scenario, const std::string& scenario_path);

}  // namespace detune::cli
