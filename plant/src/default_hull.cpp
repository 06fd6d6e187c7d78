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

std::string find_default_hull() {
  namespace fs = std::filesystem;
  if (const char* env = std::getenv("DETUNE_HULL")) return fs::exists(env) ? env : "";
  std::error_code ec;
  for (fs::path d = fs::current_path(ec); !ec && !d.empty(); d = d.parent_path()) {
    const fs::path f = d / kDefaultHullPath;
    if (fs::exists(f, ec)) return f.string();
    if (d == d.parent_path()) break;
  }
  return "";
}

Mesh load_dtc281(const std::string& path) { return load_mesh(path, dtc281_frame()); }

}  // namespace detune::plant
