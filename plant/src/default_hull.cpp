#include "detune/plant/default_hull.hpp"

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

Mesh load_dtc281(const std::string& path) { return load_mesh(path, dtc281_frame()); }

}  // namespace detune::plant
