#pragma once
// Calm-water hydrostatics of a hull mesh: volume, centre of buoyancy, waterplane, metacentric
// radii (exact for the polyhedral mesh: the calm surface cuts each flat panel exactly and every
// integrand is at most quadratic, integrated with the edge-midpoint rule), static equilibrium
// (heave, roll, pitch for a mass and CG) with a bounded Newton iteration on the same
// panel force as the 6-DOF model, and the report behind `detune hydrostatics`.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "detune/plant/mesh.hpp"

namespace detune::plant {

// Body attitude in calm water: NED depth of the body origin and Euler angles (yaw 0).
struct Pose {
    double heave = 0.0;                // z_n of the body origin [m], positive down
    double roll = 0.0;                 // phi [rad]
    double pitch = 0.0;                // theta [rad], positive bow up
    Eigen::Matrix3d rotation() const;  // R(phi, theta, 0) of (3.1)
};

struct CalmWaterProperties {
    double volume = 0.0;                                            // [m^3]
    Eigen::Vector3d cob = Eigen::Vector3d::Zero();                  // centre of buoyancy, body frame [m]
    Eigen::Vector3d cob_ned = Eigen::Vector3d::Zero();              // the same in NED (origin above/below body origin)
    double waterplane_area = 0.0;                                   // [m^2]
    Eigen::Vector2d centre_of_flotation = Eigen::Vector2d::Zero();  // NED north, east [m]
    double i_t = 0.0;          // second moment of the waterplane about the longitudinal axis through F [m^4]
    double i_l = 0.0;          // ... about the transverse axis through F [m^4]
    double bm_t = 0.0;         // i_t / volume [m]
    double bm_l = 0.0;         // i_l / volume [m]
    double wetted_area = 0.0;  // [m^2]
};

// Hydrostatics of `mesh` (body frame) in calm water at `pose`.
CalmWaterProperties calm_water(const Mesh& mesh, const Pose& pose);

// Keel (largest body z) to the highest point (smallest body z) [m].
double hull_depth(const Mesh& mesh);

// Upright, even keel, with the mesh's deepest point (largest body z) `draught` below the surface.
// Throws std::invalid_argument, with the number and the depth, unless 0 < draught <= depth.
Pose pose_at_draught(const Mesh& mesh, double draught);

struct MassProperties {
    double mass;         // [kg]
    Eigen::Vector3d cg;  // centre of gravity [m], in the frame the function states
};

struct Equilibrium {
    Pose pose;
    CalmWaterProperties props;
    double gm_t = 0.0;  // z_G - z_B + BM_T (NED, z down) [m]
    double gm_l = 0.0;  // z_G - z_B + BM_L [m]
    int iterations = 0;
    bool converged = false;  // every residual within its tolerance (not just a small step)
    // |k3|, |k4|, |k5| / (rho g) at the pose [m^3, m^4, m^4], and what converged allows:
    // 1e-9 of the displaced volume, and of it times the hull's largest extent.
    Eigen::Vector3d residual = Eigen::Vector3d::Zero();
    Eigen::Vector3d tolerance = Eigen::Vector3d::Zero();
};

// Heave, roll and pitch where the calm-water k = k_p - k_g of (3.9) vanishes for the mass and
// CG (body frame), by Newton's method with a finite-difference Jacobian, steps limited to 1 m
// and 0.05 rad, until a step is below 1e-10 m and 1e-12 rad or after max_iterations; converged
// says whether the residuals are then within tolerance (a vanishing step alone is not enough:
// out of the water the Jacobian, hence every step, is zero).
// Throws std::invalid_argument for mass <= 0, a non-finite CG or a mass the closed hull cannot
// float.
Equilibrium solve_equilibrium(const Mesh& mesh, const MassProperties& body_cg, double water_density, double gravity,
                              int max_iterations = 50);

// The CG (body frame) that makes the hull float upright at even keel with GM_T = gm_t for
// `mass`: LCG = LCB, TCG = TCB and VCG from z_G = z_B - BM_T + GM_T at that draught.
Eigen::Vector3d place_cg(const Mesh& mesh, double mass, double gm_t, double water_density);

// What `detune hydrostatics MESH [--draught T] [--mass KG --cg X,Y,Z]` prints; positions in the
// mesh FILE frame (mesh.frame), draught above the mesh's lowest point.
struct HydrostaticReport {
    double volume_m3 = 0.0;
    Eigen::Vector3d cob_m = Eigen::Vector3d::Zero();  // file frame
    double waterplane_area_m2 = 0.0;
    double bm_t_m = 0.0;
    double bm_l_m = 0.0;
    double wetted_area_m2 = 0.0;
    bool has_mass = false;   // the fields below only with mass and CG
    double draught_m = 0.0;  // keel (lowest point) below the surface at mid-length of the mesh
    double trim_deg = 0.0;   // pitch, positive bow up (by the stern)
    double heel_deg = 0.0;   // roll, positive starboard down
    double gm_t_m = 0.0;
    double gm_l_m = 0.0;
    int iterations = 0;
    bool converged = true;        // always, in a returned report: hydrostatics() refuses otherwise
    double displacement_t = 0.0;  // rho V / 1000 [t]
    double km_t_m = 0.0;          // keel (the deepest point) to the transverse metacentre, KB + BM_T [m]
    double lcf_m = 0.0;           // x of the centre of flotation, mesh file frame [m]
    // Figures a naval architect must not take at face value, e.g. a deck awash.
    std::vector<std::string> warnings;
    // Righting arm curves (righting_arm.hpp; filled by add_righting_arms): heel [deg], GZ [m].
    struct GzSample {
        double heel_deg, gz_m;
    };
    std::vector<GzSample> gz_curve, gz_curve_wave;
    bool has_wave = false;  // gz_curve_wave and the GM on a crest and in a trough amidships
    double wave_length_m = 0.0, wave_height_m = 0.0, crest_at_m = 0.0;
    double gm_crest_m = 0.0, gm_trough_m = 0.0;
    std::string to_json() const;
};

// With mass (CG in the mesh file frame): the static equilibrium (draught, if also given, is
// ignored except as the same range check). Without: upright at `draught`.
// Throws std::invalid_argument if neither is given or a value is out of range (a draught
// outside (0, hull depth]), and std::runtime_error, naming the residuals, for an equilibrium
// that did not converge, or naming the field, for a figure that is not finite: a report
// that is returned is a result.
HydrostaticReport hydrostatics(const Mesh& mesh, std::optional<double> draught, std::optional<MassProperties> mass,
                               double water_density = 1025.0, double gravity = 9.81);

}  // namespace detune::plant
