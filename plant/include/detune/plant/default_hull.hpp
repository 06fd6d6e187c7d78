#pragma once
// The default hull: the DTC container ship scaled to Lpp 281 m, B 32.3 m, T 11.8 m
// (tools/prepare_hull.py writes data/hulls/dtc281.stl), with the mass, inertia, added mass and
// damping of Section 3.2.1 and the CG placed for GM_T = 1.84 m (Table 3.1). See docs/hull.md.
#include <string>

#include "detune/plant/mesh.hpp"
#include "detune/plant/panel_ship.hpp"

namespace detune::plant {

inline constexpr const char* kDefaultHullPath = "data/hulls/dtc281.stl";
inline constexpr double kDefaultHullLpp = 281.0;           // [m] (Table 3.1)
inline constexpr double kDefaultHullDesignDraught = 11.8;  // [m] (Table 3.1)
inline constexpr double kDefaultHullGmT = 1.84;            // [m] (Table 3.1)

// File convention of dtc281.stl: x forward from the AP, y port, z up, keel at z = 0. The body
// origin is midships (Lpp/2 forward of the AP), on the centreline, at the design waterline.
MeshFrame dtc281_frame();

// Section 3.2.1 parameters for `hull` (loaded with dtc281_frame()): mass m = 7.7358e7 kg kept
// (the draught follows from the mesh), CG placed by place_cg() for GM_T = 1.84 m upright at
// even keel (LCG = LCB).
PanelShipParams dtc281_params(const Mesh& hull);

// The prepared hull: $DETUNE_HULL if set, else kDefaultHullPath in the working directory or the
// nearest parent directory that has it (tests run in build/tests). Empty if none exists.
std::string find_default_hull();

inline constexpr const char* kDefaultShipPath = "data/ships/dtc281.toml";
// The default ship file: $DETUNE_SHIP if set, else kDefaultShipPath searched as the hull is.
std::string find_default_ship();

// Loads `path` (default kDefaultHullPath relative to the working directory) with dtc281_frame().
Mesh load_dtc281(const std::string& path = kDefaultHullPath);

}  // namespace detune::plant
