#pragma once
// The righting arm GZ(phi) of a loaded hull: at each heel, the heave and trim at which the
// hull displaces its mass with the buoyancy and the weight in one transverse plane (constant
// displacement, free heave and trim), in calm water or on a regular wave frozen in place.
// The pressure is the 6-DOF model's (panel_forces.hpp: hydrostatic up to the surface, the
// Froude-Krylov part with its exp(-k z) decay), so the GZ on a crest or in a trough is the
// restoring whose variation drives the plant's parametric roll (Section 3.2, Chapter 6).
//
//   GZ = y_B - y_G, the horizontal transverse lever in the earth frame: the buoyancy's moment
//   about G along the earth's longitudinal axis is -m g GZ, so GZ > 0 rights the ship.
#include <optional>
#include <vector>

#include "detune/plant/hydrostatics.hpp"
#include "detune/plant/mesh.hpp"

namespace detune::plant {

// A regular head wave frozen with a crest at body x = crest_x (the wave the ship meets in
// head seas at lambda ~ Lpp, the parametric-roll case).
struct FrozenWave {
    double length = 0.0;    // lambda [m], > 0
    double height = 0.0;    // H = 2 zeta0 [m], >= 0, H / lambda < 1 / 7 (the steepest a wave can be)
    double crest_x = 0.0;   // body x of a crest [m]
    void validate() const;  // throws std::invalid_argument naming the field
};

struct RightingArmPoint {
    double heel = 0.0;  // phi [rad], positive starboard down
    double gz = 0.0;    // [m]
    Pose pose;          // heave and trim that balance it
};

struct RightingArmOptions {
    double water_density = 1025.0;   // [kg/m^3]
    double gravity = 9.81;           // [m/s^2]
    std::optional<FrozenWave> wave;  // none: calm water
};

// GZ at `heel`, starting the heave/trim Newton iteration from `guess` (the upright equilibrium
// when absent). Throws std::runtime_error naming the heel and the residuals if no heave and
// trim balance (e.g. the hull cannot float the mass at that heel).
RightingArmPoint righting_arm(const Mesh& mesh, const MassProperties& body_cg, double heel,
                              const RightingArmOptions& options, const std::optional<Pose>& guess = {});

// GZ at 0, step, 2 step, ... and at heel_max itself (the last interval shorter if the step
// does not divide it), each solution starting from the previous one. heel_step in (0, heel_max], heel_max in (0, 90
// deg).
std::vector<RightingArmPoint> righting_arm_curve(const Mesh& mesh, const MassProperties& body_cg, double heel_max,
                                                 double heel_step, const RightingArmOptions& options);

// GM as the slope of GZ at the upright, (GZ(d) - GZ(-d)) / (2 d) with d = 0.25 deg: on a wave
// the GM the ship has there, in calm water the equilibrium's GM_T plus d^2 (BM/2 - GM/6) for
// a wall-sided hull (2e-5 relative, 0.1 mm for the default hull).
double metacentric_height_from_gz(const Mesh& mesh, const MassProperties& body_cg, const RightingArmOptions& options);

// What `detune hydrostatics --mass --cg` adds to its report: the calm-water GZ curve over
// [0, heel_max] every heel_step, and with `wave` (crest_x in the body frame) the curve on it
// and the GM with a crest and with a trough at mid-length of the hull (the extremes of the
// GM variation that pumps parametric roll).
void add_righting_arms(HydrostaticReport& report, const Mesh& mesh, const MassProperties& body_cg, double heel_max,
                       double heel_step, const RightingArmOptions& calm, const std::optional<FrozenWave>& wave);

}  // namespace detune::plant
