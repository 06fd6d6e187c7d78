#include "detune/plant/righting_arm.hpp"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "detune/plant/angle.hpp"
#include "detune/plant/panel_forces.hpp"
#include "detune/plant/regular_wave.hpp"
#include "detune/plant/wave_field.hpp"
#include "require.hpp"

namespace detune::plant {

void FrozenWave::validate() const {
    detail::require_positive("wave.length", length);
    detail::require_nonnegative("wave.height", height);
    detail::require(height / length < 1.0 / 7.0, "wave.height", "must be below length / 7, the steepest wave there is",
                    height);
    detail::require_finite("wave.crest_x", crest_x);
}

namespace {

// Head seas (travelling towards -x): zeta = a cos(k x + alpha) at t = 0, a crest at crest_x.
WaveField frozen_field(const RightingArmOptions& o) {
    if (!o.wave || o.wave->height == 0.0) return WaveField::calm(o.gravity);
    o.wave->validate();
    const double k = 2.0 * kPi / o.wave->length;
    return WaveField::regular(
        RegularWave::make(0.5 * o.wave->height, o.wave->length, kPi, -k * o.wave->crest_x, o.gravity));
}

// The buoyancy's force and moment about G in the earth frame (NED), at pose p.
struct EarthLoads {
    Eigen::Vector3d force, moment_about_g;
};

class Balance {
  public:
    Balance(const Mesh& mesh, const MassProperties& mp, const RightingArmOptions& o)
        : model_(mesh, frozen_field(o), panel_options(o)),
          mp_(mp),
          rho_g_(o.water_density * o.gravity),
          weight_(mp.mass * o.gravity) {
        const double extent = (mesh.max_corner() - mesh.min_corner()).maxCoeff();
        const double volume = mp.mass / o.water_density;
        tolerance_ = Eigen::Vector2d(1e-9 * volume, 1e-9 * volume * extent);  // as solve_equilibrium's
    }

    EarthLoads loads(const Pose& p) const {
        const Eigen::Matrix3d R = p.rotation();
        const Vector6d& kp = model_.evaluate(Eigen::Vector3d(0.0, 0.0, p.heave), R, 0.0);
        const Eigen::Vector3d f = -kp.head<3>(), m = -kp.tail<3>();  // the pressure's, body frame
        return {R * f, R * (m - mp_.cg.cross(f))};
    }
    // Net vertical force and pitch moment about G (earth frame) over rho g [m^3, m^4].
    Eigen::Vector2d residual(double heave, double pitch, double heel) const {
        const EarthLoads l = loads(Pose{heave, heel, pitch});
        return Eigen::Vector2d(l.force.z() + weight_, l.moment_about_g.y()) / rho_g_;
    }
    double gz(const Pose& p) const { return -loads(p).moment_about_g.x() / weight_; }
    const Eigen::Vector2d& tolerance() const { return tolerance_; }

  private:
    static PanelForceOptions panel_options(const RightingArmOptions& o) {
        PanelForceOptions po;
        po.water_density = o.water_density;
        return po;
    }
    PanelForceModel model_;
    MassProperties mp_;
    double rho_g_, weight_;
    Eigen::Vector2d tolerance_;
};

// Newton on (heave, pitch) with a central-difference Jacobian, steps limited to 1 m and
// 0.05 rad, as solve_equilibrium.
Pose balance_at(const Balance& b, double heel, Pose x) {
    x.roll = heel;
    Eigen::Vector2d r = b.residual(x.heave, x.pitch, heel);
    const double dh = 1e-5, dp = 1e-6;
    for (int it = 0; it < 60 && !(r.cwiseAbs().array() <= b.tolerance().array()).all(); ++it) {
        Eigen::Matrix2d J;
        J.col(0) = (b.residual(x.heave + dh, x.pitch, heel) - b.residual(x.heave - dh, x.pitch, heel)) / (2 * dh);
        J.col(1) = (b.residual(x.heave, x.pitch + dp, heel) - b.residual(x.heave, x.pitch - dp, heel)) / (2 * dp);
        const Eigen::Vector2d step = -J.fullPivLu().solve(r);
        if (!step.allFinite()) break;
        x.heave += std::clamp(step[0], -1.0, 1.0);
        x.pitch += std::clamp(step[1], -0.05, 0.05);
        r = b.residual(x.heave, x.pitch, heel);
    }
    if (!(r.cwiseAbs().array() <= b.tolerance().array()).all()) {
        char text[320];
        std::snprintf(text, sizeof text,
                      "righting arm at heel %.3g deg: no heave and trim balance the mass (residuals: "
                      "heave force %.3g m^3, pitch moment %.3g m^4 over rho g; tolerances %.3g, %.3g)",
                      heel / kDegToRad, std::abs(r[0]), std::abs(r[1]), b.tolerance()[0], b.tolerance()[1]);
        throw std::runtime_error(text);
    }
    return x;
}

Pose upright_start(const Mesh& mesh, const MassProperties& mp, const RightingArmOptions& o) {
    return solve_equilibrium(mesh, mp, o.water_density, o.gravity).pose;
}

}  // namespace

RightingArmPoint righting_arm(const Mesh& mesh, const MassProperties& body_cg, double heel,
                              const RightingArmOptions& options, const std::optional<Pose>& guess) {
    detail::require(std::isfinite(heel) && std::abs(heel) < 0.5 * kPi, "heel", "must be within (-90, 90) deg",
                    heel / kDegToRad);
    const Balance b(mesh, body_cg, options);
    const Pose p = balance_at(b, heel, guess ? *guess : upright_start(mesh, body_cg, options));
    return {heel, b.gz(p), p};
}

std::vector<RightingArmPoint> righting_arm_curve(const Mesh& mesh, const MassProperties& body_cg, double heel_max,
                                                 double heel_step, const RightingArmOptions& options) {
    detail::require(std::isfinite(heel_max) && heel_max > 0.0 && heel_max < 0.5 * kPi, "heel_max",
                    "must be in (0, 90) deg", heel_max / kDegToRad);
    detail::require(std::isfinite(heel_step) && heel_step > 0.0 && heel_step <= heel_max, "heel_step",
                    "must be in (0, heel_max]", heel_step / kDegToRad);
    const Balance b(mesh, body_cg, options);
    std::vector<RightingArmPoint> curve;
    Pose pose = upright_start(mesh, body_cg, options);
    const int n = static_cast<int>(std::floor(heel_max / heel_step + 1e-9));
    std::vector<double> heels;
    for (int i = 0; i <= n; ++i) heels.push_back(i * heel_step);
    if (heel_max - heels.back() > 1e-9 * heel_max) heels.push_back(heel_max);  // the curve ends where asked
    for (const double heel : heels) {
        pose = balance_at(b, heel, pose);
        curve.push_back({heel, b.gz(pose), pose});
    }
    return curve;
}

double metacentric_height_from_gz(const Mesh& mesh, const MassProperties& body_cg, const RightingArmOptions& options) {
    const double d = 0.25 * kDegToRad;
    const Balance b(mesh, body_cg, options);
    const Pose start = upright_start(mesh, body_cg, options);
    const double up = b.gz(balance_at(b, d, start)), down = b.gz(balance_at(b, -d, start));
    return (up - down) / (2.0 * d);
}

void add_righting_arms(HydrostaticReport& report, const Mesh& mesh, const MassProperties& body_cg, double heel_max,
                       double heel_step, const RightingArmOptions& calm, const std::optional<FrozenWave>& wave) {
    auto samples = [&](const RightingArmOptions& o) {
        std::vector<HydrostaticReport::GzSample> out;
        for (const RightingArmPoint& p : righting_arm_curve(mesh, body_cg, heel_max, heel_step, o))
            out.push_back({p.heel / kDegToRad, p.gz});
        return out;
    };
    report.gz_curve = samples(calm);
    if (!wave) return;
    wave->validate();
    RightingArmOptions on_wave = calm;
    on_wave.wave = wave;
    report.gz_curve_wave = samples(on_wave);
    const double amidships = 0.5 * (mesh.min_corner().x() + mesh.max_corner().x());
    on_wave.wave->crest_x = amidships;
    report.gm_crest_m = metacentric_height_from_gz(mesh, body_cg, on_wave);
    on_wave.wave->crest_x = amidships + 0.5 * wave->length;
    report.gm_trough_m = metacentric_height_from_gz(mesh, body_cg, on_wave);
    report.has_wave = true;
    report.wave_length_m = wave->length;
    report.wave_height_m = wave->height;
    report.crest_at_m = mesh.frame.to_file(Eigen::Vector3d(wave->crest_x, 0.0, 0.0)).x();
}

}  // namespace detune::plant
