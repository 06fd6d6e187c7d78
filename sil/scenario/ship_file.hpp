// Ship files: one ship in one loading condition (`plant.ship = "PATH"`), read the way a
// scenario is (keyed_toml.hpp): every key known, typed and in range, errors naming the file,
// line, column and key. The mesh path is relative to the ship file.
#pragma once

#include "detune/plant/ship_description.hpp"
#include "scenario.hpp"

#include <string>
#include <vector>

namespace detune::sil {

// The keys a ship file may hold (the [hydrodynamics] matrices besides), for docs and errors.
const std::vector<KeySpec>& ship_file_schema();

// Throws ScenarioError for a bad file: unknown key, wrong type, out of range, a matrix that is
// not 6 x 6 finite numbers.
plant::ShipDescription load_ship_file(const std::string& path);

}  // namespace detune::sil
