#pragma once
// The pressure-induced generalised force k_p (3.14)/(3.25) on a hull mesh in a wave field:
// per-vertex pressure, waterline clipping of every panel against the instantaneous surface
// (3.20)-(3.22), integration over the wetted polygons. Nothing is allocated in evaluate().
//
// Method (see docs/hull.md, "Choices"):
//  - quads are split into two triangles along the shorter diagonal at construction;
//  - per vertex, once per evaluation: NED position, elevation zeta, immersion h = z + zeta
//    (> 0 wet) and Psi / rho (3.18) generalised to every wave component (wave_field.hpp);
//  - a triangle with all three corners wet is integrated with Psi interpolated linearly
//    between its corners; the hydrostatic part rho g z is linear on a flat panel, so it is
//    integrated exactly (force = centroid pressure x area, moment through the exact centre of
//    pressure); the dynamic part converges as O(h^2) with the panel size h. The sums over
//    fully wet triangles are precomputed per vertex, so the bulk of the hull costs one
//    multiply-add per vertex and component of k_p;
//  - a triangle with mixed corners is cut where the linear interpolant of h vanishes
//    (optionally refined on the true surface), leaving a wet triangle or a wet quad (two
//    triangles), integrated with the same rule;
//  - PanelQuadrature::corner_points keeps the thesis' rule instead (corner values, Section
//    3.2.2), whose moment is not exact for the hydrostatic part.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "detune/plant/mesh.hpp"
#include "detune/plant/wave_field.hpp"

namespace detune::plant {

using Vector6d = Eigen::Matrix<double, 6, 1>;

namespace detail {
struct WavePhase {  // theta = c0 + c . r for body-frame r (private to PanelForceModel)
    double c0, cx, cy, cz;
};
}  // namespace detail

enum class PanelQuadrature { linear, corner_points };

struct PanelForceOptions {
    PanelQuadrature quadrature = PanelQuadrature::linear;
    // Secant (regula falsi) steps refining each waterline crossing on the true surface; the
    // pressure at a refined crossing is then evaluated from the field. 0 = linear interpolation of
    // the corner immersions, as (3.20)-(3.22).
    int waterline_refinement = 0;
    double water_density = 1025.0;  // rho [kg/m^3]
    void validate() const;
};

class PanelForceModel {
  public:
    // Copies what it needs of the mesh and the wave field; sizes every work array.
    PanelForceModel(const Mesh& mesh, const WaveField& waves, const PanelForceOptions& options = {});

    // k_p = [integral Psi n dA; integral Psi r x n dA] over the wetted hull, n outward, body frame,
    // moment about the body origin (3.25): the LHS term of (3.9), i.e. MINUS the pressure force.
    // pn: NED position of the body origin; R: body-to-NED rotation. Not thread-safe (shared work
    // arrays); the returned reference is valid until the next call.
    const Vector6d& evaluate(const Eigen::Vector3d& pn, const Eigen::Matrix3d& R, double t) const;

    // Statistics of the last evaluate(): panels (triangles) with a wetted part, of which cut.
    int wetted_panels() const { return wetted_; }
    int partial_panels() const { return partial_; }
    int triangle_count() const { return static_cast<int>(tri_.size()); }
    int vertex_count() const { return nv_; }
    const WaveField& waves() const { return waves_; }
    const PanelForceOptions& options() const { return opt_; }

  private:
    void vertex_pass(const Eigen::Vector3d& pn, const Eigen::Matrix3d& R, double t) const;
    void clip_partial(int tri, const Eigen::Vector3d& pn, const Eigen::Matrix3d& R, double t, Vector6d& acc) const;
    // Crossing of edge (wet i, dry j): parameter s along it (point r_i + s (r_j - r_i)) and
    // Psi/rho there.
    void crossing(int i, int j, const Eigen::Vector3d& pn, const Eigen::Matrix3d& R, double t, double& s,
                  double& head) const;
    void resolve_lazy(int j) const;

    WaveField waves_;
    PanelForceOptions opt_;
    double g_;
    int nv_ = 0;                        // vertices (the arrays are padded to a multiple of 8)
    double r_max_ = 0.0, k_max_ = 0.0;  // largest |vertex| [m] and wave number [rad/m]
    double amplitude_sum_ = 0.0;        // bound on |zeta| [m]
    // Bounding sphere of each triangle (body frame), to find the panels near the surface without
    // looking at the corners of the others.
    std::vector<float> tcx_, tcy_, tcz_, trad_;
    mutable std::vector<std::uint8_t> code_;
    void build_bounds();
    int find_partial(const Eigen::Vector3d& pn, const Eigen::Matrix3d& R, int& full) const;
    std::vector<std::array<int, 3>> tri_;
    std::vector<Eigen::Vector3d> tri_area_;  // area vector of each triangle (body frame)
    // Body-frame vertex coordinates and per-vertex weights of the fully-wet sums (structure of
    // arrays for the vectorised vertex loop).
    std::vector<double> xb_, yb_, zb_;
    std::vector<double> weights_;  // 8 per vertex: force, moment weights of the fully wet sums, 2 zeros
    // Work arrays (sized at construction, reused by every evaluate()).
    mutable std::vector<double> depth_, imm_, head_, pd_;  // NED z, immersion h, Psi/rho, dynamic sum
    mutable std::vector<std::uint8_t> wet_;                // h > 0
    mutable std::vector<std::uint8_t> lazy_;               // skipped by the vertex loop (dry)
    mutable bool lazy_active_ = false;
    mutable detail::WavePhase phase1_{};  // phase coefficients of the single component, last evaluation
    mutable std::vector<int> partial_list_;
    mutable Vector6d k_ = Vector6d::Zero();
    mutable int wetted_ = 0, partial_ = 0;
};

}  // namespace detune::plant
