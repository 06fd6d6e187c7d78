#include "detune/plant/default_hull.hpp"

#include <cstdlib>
#include <filesystem>

namespace detune::plant {

MeshFrame dtc281_frame() {
    return MeshFrame::z_up(Eigen::Vector3d(0.5 * kDefaultHullLpp, 0.0, kDefaultHullDesignDraught));
}

PanelShipParams dtc281_params(const Mesh& hull) {
    PanelShipParams p;
    p.cg = place_cg(hull, p.mass, kDefaultHullGmT, p.water_density);
    p.rudder.x = -0.5 * kDefaultHullLpp;
    return p;
}

namespace {
// `relative` in the working directory or its nearest parent that has it; $env overrides.
std::string find_data_file(const char* env_name, const char* relative) {
    namespace fs = std::filesystem;
    if (const char* env = std::getenv(env_name)) return fs::exists(env) ? env : "";
    std::error_code ec;
    for (fs::path d = fs::current_path(ec); !ec && !d.empty(); d = d.parent_path()) {
        const fs::path f = d / relative;
        if (fs::exists(f, ec)) return f.string();
        if (d == d.parent_path()) break;
    }
    return "";
}
}  // namespace

std::string find_default_hull() {
    return find_data_file("DETUNE_HULL", kDefaultHullPath);
}

std::string find_default_ship() {
    return find_data_file("DETUNE_SHIP", kDefaultShipPath);
}

Mesh load_dtc281(const std::string& path) {
    return load_mesh(path, dtc281_frame());
}

}  // namespace detune::plant
