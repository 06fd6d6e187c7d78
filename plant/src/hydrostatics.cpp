#include "detune/plant/hydrostatics.hpp"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "detune/plant/angle.hpp"
#include "detune/plant/panel_forces.hpp"
#include "require.hpp"

namespace detune::plant {

Eigen::Matrix3d Pose::rotation() const {
    const double cf = std::cos(roll), sf = std::sin(roll), ct = std::cos(pitch), st = std::sin(pitch);
    Eigen::Matrix3d R;
    // (3.1) with psi = 0.
    R << ct, sf * st, cf * st, 0.0, cf, -sf, -st, sf * ct, cf * ct;
    return R;
}

namespace {

struct Sums {
    double v = 0, sx = 0, sy = 0, sz = 0, a = 0, ax = 0, ay = 0, axx = 0, ayy = 0, wet = 0;
};

// Edge-midpoint rule (exact for quadratics) over the wet triangle p1 p2 p3 (NED, z down).
void add_wet(const Eigen::Vector3d& p1, const Eigen::Vector3d& p2, const Eigen::Vector3d& p3, Sums& s) {
    const Eigen::Vector3d n = 0.5 * (p2 - p1).cross(p3 - p1);
    const Eigen::Vector3d m[3] = {0.5 * (p1 + p2), 0.5 * (p2 + p3), 0.5 * (p3 + p1)};
    double iz = 0, ixz = 0, iyz = 0, izz = 0, ix = 0, iy = 0, ixx = 0, iyy = 0;
    for (const auto& q : m) {
        iz += q.z();
        ixz += q.x() * q.z();
        iyz += q.y() * q.z();
        izz += 0.5 * q.z() * q.z();
        ix += q.x();
        iy += q.y();
        ixx += q.x() * q.x();
        iyy += q.y() * q.y();
    }
    const double w = n.z() / 3.0;
    s.v += w * iz;    // V = int z n_z dA (the cap at z = 0 adds nothing)
    s.sx += w * ixz;  // int x dV
    s.sy += w * iyz;
    s.sz += w * izz;  // int z dV = int z^2/2 n_z dA
    s.a += n.z();     // waterplane: int_cap f dA = int_wet f n_z dA for f independent of z
    s.ax += w * ix;
    s.ay += w * iy;
    s.axx += w * ixx;
    s.ayy += w * iyy;
    s.wet += n.norm();
}

}  // namespace

CalmWaterProperties calm_water(const Mesh& mesh, const Pose& pose) {
    const Eigen::Matrix3d R = pose.rotation();
    const Eigen::Vector3d pn(0.0, 0.0, pose.heave);
    std::vector<Eigen::Vector3d> p(mesh.vertices.size());
    for (std::size_t i = 0; i < p.size(); ++i) p[i] = R * mesh.vertices[i] + pn;
    Sums s;
    for (const auto& t : mesh.triangles()) {
        int v[3] = {t[0], t[1], t[2]};
        bool w[3] = {p[v[0]].z() > 0.0, p[v[1]].z() > 0.0, p[v[2]].z() > 0.0};
        const int nw = w[0] + w[1] + w[2];
        if (nw == 0) continue;
        if (nw == 3) {
            add_wet(p[v[0]], p[v[1]], p[v[2]], s);
            continue;
        }
        for (int r = 0; r < 3; ++r) {
            if (nw == 1 ? w[0] : (w[0] && w[1])) break;
            std::rotate(v, v + 1, v + 3);
            std::rotate(w, w + 1, w + 3);
        }
        auto cut = [&](int i, int j) {
            const double s_ = p[i].z() / (p[i].z() - p[j].z());
            Eigen::Vector3d x = p[i] + s_ * (p[j] - p[i]);
            x.z() = 0.0;
            return x;
        };
        if (nw == 1) {
            add_wet(p[v[0]], cut(v[0], v[1]), cut(v[0], v[2]), s);
        } else {
            const Eigen::Vector3d a = cut(v[1], v[2]), b = cut(v[0], v[2]);
            add_wet(p[v[0]], p[v[1]], a, s);
            add_wet(p[v[0]], a, b, s);
        }
    }
    CalmWaterProperties c;
    c.volume = s.v;
    c.wetted_area = s.wet;
    c.waterplane_area = s.a;
    if (s.v > 0.0) {
        c.cob_ned = Eigen::Vector3d(s.sx, s.sy, s.sz) / s.v;
        c.cob = R.transpose() * (c.cob_ned - pn);
    }
    if (s.a > 0.0) {
        c.centre_of_flotation = Eigen::Vector2d(s.ax, s.ay) / s.a;
        c.i_t = s.ayy - s.a * c.centre_of_flotation.y() * c.centre_of_flotation.y();
        c.i_l = s.axx - s.a * c.centre_of_flotation.x() * c.centre_of_flotation.x();
    }
    if (s.v > 0.0) {
        c.bm_t = c.i_t / s.v;
        c.bm_l = c.i_l / s.v;
    }
    return c;
}

double hull_depth(const Mesh& mesh) {
    return mesh.max_corner().z() - mesh.min_corner().z();
}

namespace {

// A JSON string of plain text (the warnings: printable ASCII; quotes and backslashes escaped).
std::string json_string(const std::string& text) {
    std::string q = "\"";
    for (char ch : text) {
        if (ch == '"' || ch == '\\') q += '\\';
        q += ch;
    }
    return q + "\"";
}

std::string number_text(double v) {  // %.10g: what the report prints
    char b[32];
    std::snprintf(b, sizeof b, "%.10g", v);
    return b;
}

}  // namespace

Pose pose_at_draught(const Mesh& mesh, double draught) {
    const double depth = hull_depth(mesh);
    const std::string got = "draught " + number_text(draught) + " m";
    if (!(std::isfinite(draught) && draught > 0.0))
        throw std::invalid_argument(got + ": must be finite and > 0 (above the keel)");
    if (draught > depth)
        throw std::invalid_argument(got + " is above the hull's depth " + number_text(depth) +
                                    " m (keel to its highest point): the hull would be fully "
                                    "submerged, and the hydrostatics of a floating hull are not "
                                    "defined there");
    Pose p;
    p.heave = draught - mesh.max_corner().z();
    return p;
}

namespace {

// Upright, even-keel heave at which the displaced volume is `volume` (bisection: V(heave) is
// monotone), 200 halvings at most.
double upright_heave(const Mesh& mesh, double volume) {
    const double zmin = mesh.min_corner().z(), zmax = mesh.max_corner().z();
    double lo = -zmax, hi = -zmin;  // keel at the surface .. fully submerged
    const double vmax = calm_water(mesh, Pose{hi, 0.0, 0.0}).volume;
    if (!(volume > 0.0 && volume < vmax)) {
        char b[256];
        std::snprintf(b, sizeof b,
                      "mass: displaces %.6g m^3 of water, the closed hull only %.6g m^3: it cannot "
                      "float (the displaced volume must be in (0, closed volume))",
                      volume, vmax);
        throw std::invalid_argument(b);
    }
    for (int i = 0; i < 200 && hi - lo > 1e-12 * std::max(1.0, zmax - zmin); ++i) {
        const double mid = 0.5 * (lo + hi);
        (calm_water(mesh, Pose{mid, 0.0, 0.0}).volume < volume ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

}  // namespace

namespace {

// 1e-9 of the displaced volume for the heave force, of the displaced volume times the hull's
// largest extent for the moments (all over rho g): a draught error of 1e-9 V / A_wp, about
// 1e-8 m for the default hull. Newton stops when its step is below 1e-10 m and 1e-12 rad,
// i.e. residuals near A_wp 1e-10 m^3 and V GM 1e-12 m^4 (1e-11 and 1e-14 of these scales).
Eigen::Vector3d residual_tolerance(const Mesh& mesh, double displaced_volume) {
    constexpr double kRelative = 1e-9;
    const double extent = (mesh.max_corner() - mesh.min_corner()).maxCoeff();
    const double force = kRelative * displaced_volume, moment = force * extent;
    return Eigen::Vector3d(force, moment, moment);
}

}  // namespace

Equilibrium solve_equilibrium(const Mesh& mesh, const MassProperties& mp, double rho, double g, int max_iterations) {
    detail::require_positive("mass", mp.mass);
    if (!mp.cg.allFinite()) {
        char b[160];
        std::snprintf(b, sizeof b, "cg: must be finite (got %g, %g, %g)", mp.cg.x(), mp.cg.y(), mp.cg.z());
        throw std::invalid_argument(b);
    }
    detail::require_positive("water_density", rho);
    detail::require_positive("gravity", g);
    PanelForceOptions opt;
    opt.water_density = rho;
    const PanelForceModel model(mesh, WaveField::calm(g), opt);
    // k3, k4, k5 of k = k_p - k_g (3.9), (3.12) over rho g.
    auto residual = [&](const Eigen::Vector3d& x) -> Eigen::Vector3d {
        const Pose p{x[0], x[1], x[2]};
        const Eigen::Matrix3d R = p.rotation();
        const Vector6d& kp = model.evaluate(Eigen::Vector3d(0.0, 0.0, p.heave), R, 0.0);
        const Eigen::Vector3d ez = R.transpose().col(2);  // R^T e_z
        const Eigen::Vector3d f = kp.head<3>() - mp.mass * g * ez;
        const Eigen::Vector3d m = kp.tail<3>() - mp.mass * g * mp.cg.cross(ez);
        return Eigen::Vector3d(f.z(), m.x(), m.y()) / (rho * g);
    };
    Equilibrium e;
    Eigen::Vector3d x(upright_heave(mesh, mp.mass / rho), 0.0, 0.0);
    Eigen::Vector3d r = residual(x);
    const Eigen::Vector3d h(1e-5, 1e-6, 1e-6);
    for (int it = 0; it < max_iterations; ++it) {
        Eigen::Matrix3d J;
        for (int j = 0; j < 3; ++j) {
            Eigen::Vector3d xp = x, xm = x;
            xp[j] += h[j];
            xm[j] -= h[j];
            J.col(j) = (residual(xp) - residual(xm)) / (2.0 * h[j]);
        }
        Eigen::Vector3d dx = -J.fullPivLu().solve(r);
        if (!dx.allFinite()) break;
        dx[0] = std::clamp(dx[0], -1.0, 1.0);
        dx[1] = std::clamp(dx[1], -0.05, 0.05);
        dx[2] = std::clamp(dx[2], -0.05, 0.05);
        x += dx;
        r = residual(x);
        e.iterations = it + 1;
        if (std::abs(dx[0]) < 1e-10 && std::abs(dx[1]) < 1e-12 && std::abs(dx[2]) < 1e-12) break;
    }
    e.pose = Pose{x[0], x[1], x[2]};
    e.residual = r.cwiseAbs();
    e.tolerance = residual_tolerance(mesh, mp.mass / rho);
    // A vanishing step alone is no equilibrium: where the hull is out of the water the
    // Jacobian is zero and so is every step. Converged means the forces balance.
    e.converged = r.allFinite() && (e.residual.array() <= e.tolerance.array()).all();
    e.props = calm_water(mesh, e.pose);
    const Eigen::Matrix3d R = e.pose.rotation();
    const double zg = (R * mp.cg).z() + e.pose.heave;
    e.gm_t = zg - e.props.cob_ned.z() + e.props.bm_t;
    e.gm_l = zg - e.props.cob_ned.z() + e.props.bm_l;
    return e;
}

Eigen::Vector3d place_cg(const Mesh& mesh, double mass, double gm_t, double rho) {
    detail::require_positive("mass", mass);
    detail::require_finite("gm_t", gm_t);
    detail::require_positive("water_density", rho);
    const double heave = upright_heave(mesh, mass / rho);
    const CalmWaterProperties c = calm_water(mesh, Pose{heave, 0.0, 0.0});
    const double zg_ned = gm_t + c.cob_ned.z() - c.bm_t;
    return Eigen::Vector3d(c.cob.x(), c.cob.y(), zg_ned - heave);
}

namespace {

[[noreturn]] void refuse_unconverged(const Equilibrium& e) {
    char b[512];
    std::snprintf(b, sizeof b,
                  "static equilibrium not found: after %d Newton iterations the residuals are "
                  "heave force %.3g m^3, roll moment %.3g m^4, pitch moment %.3g m^4 (over rho g; "
                  "tolerances %.3g, %.3g, %.3g): no result",
                  e.iterations, e.residual[0], e.residual[1], e.residual[2], e.tolerance[0], e.tolerance[1],
                  e.tolerance[2]);
    throw std::runtime_error(b);
}

// The report's fields by name, for the finiteness check and the JSON writer alike.
std::vector<std::pair<const char*, double>> scalar_fields(const HydrostaticReport& r) {
    std::vector<std::pair<const char*, double>> f{{"volume_m3", r.volume_m3},
                                                  {"cob_m[0]", r.cob_m.x()},
                                                  {"cob_m[1]", r.cob_m.y()},
                                                  {"cob_m[2]", r.cob_m.z()},
                                                  {"waterplane_area_m2", r.waterplane_area_m2},
                                                  {"bm_t_m", r.bm_t_m},
                                                  {"bm_l_m", r.bm_l_m},
                                                  {"wetted_area_m2", r.wetted_area_m2}};
    f.insert(f.end(), {{"displacement_t", r.displacement_t}, {"km_t_m", r.km_t_m}, {"lcf_m", r.lcf_m}});
    for (const auto& g : r.gz_curve) f.push_back({"gz_curve.gz_m", g.gz_m});
    for (const auto& g : r.gz_curve_wave) f.push_back({"gz_curve_wave.gz_m", g.gz_m});
    if (r.has_wave)
        f.insert(f.end(), {{"gm_variation_m.crest", r.gm_crest_m}, {"gm_variation_m.trough", r.gm_trough_m}});
    if (r.has_mass) {
        f.insert(f.end(), {{"draught_m", r.draught_m},
                           {"trim_deg", r.trim_deg},
                           {"heel_deg", r.heel_deg},
                           {"gm_t_m", r.gm_t_m},
                           {"gm_l_m", r.gm_l_m}});
    }
    return f;
}

// NaN and Inf are not JSON, and not a hydrostatic figure: refused naming the field.
void require_finite_fields(const HydrostaticReport& r) {
    for (const auto& [name, value] : scalar_fields(r))
        if (!std::isfinite(value)) {
            char b[160];
            std::snprintf(b, sizeof b, "hydrostatics: %s is not finite (%g): no result", name, value);
            throw std::runtime_error(b);
        }
}

// Displacement, KM_T, LCF, and a warning where the deck is awash: the waterplane is then
// the deck's, and GM, BM and the LCF are not those of a ship floating at a waterline.
void add_flotation_figures(const Mesh& mesh, const Pose& pose, const CalmWaterProperties& c, double rho,
                           HydrostaticReport& r) {
    r.displacement_t = rho * c.volume / 1000.0;
    const double keel_z = mesh.max_corner().z();  // body z, down
    r.km_t_m = keel_z - c.cob.z() + c.bm_t;
    const double lcf_body = c.centre_of_flotation.x() / std::cos(pose.pitch);  // along the trimmed keel
    r.lcf_m = mesh.frame.to_file(Eigen::Vector3d(lcf_body, 0.0, 0.0)).x();
    const double depth = hull_depth(mesh);
    if (r.draught_m >= depth - 1e-9 * std::max(1.0, depth)) {
        char b[240];
        std::snprintf(b, sizeof b,
                      "draught %.6g m is at or above the hull's depth %.6g m: the deck is awash, and the "
                      "waterplane figures (BM, GM, LCF) are not those of a floating ship",
                      r.draught_m, depth);
        r.warnings.push_back(b);
    }
}

}  // namespace

HydrostaticReport hydrostatics(const Mesh& mesh, std::optional<double> draught, std::optional<MassProperties> mass,
                               double rho, double g) {
    if (!draught && !mass) throw std::invalid_argument("hydrostatics: give a draught or a mass and CG");
    HydrostaticReport r;
    CalmWaterProperties c;
    Pose pose;
    if (mass) {
        if (draught) pose_at_draught(mesh, *draught);  // range check only
        const MassProperties body{mass->mass, mesh.frame.to_body(mass->cg)};
        const Equilibrium e = solve_equilibrium(mesh, body, rho, g);
        if (!e.converged) refuse_unconverged(e);
        c = e.props;
        pose = e.pose;
        r.has_mass = true;
        r.trim_deg = e.pose.pitch / kDegToRad;
        r.heel_deg = e.pose.roll / kDegToRad;
        r.gm_t_m = e.gm_t;
        r.gm_l_m = e.gm_l;
        r.iterations = e.iterations;
        r.converged = e.converged;
        const Eigen::Vector3d lo = mesh.min_corner(), hi = mesh.max_corner();
        const Eigen::Vector3d keel_mid(0.5 * (lo.x() + hi.x()), 0.0, hi.z());
        r.draught_m = (e.pose.rotation() * keel_mid).z() + e.pose.heave;
    } else {
        pose = pose_at_draught(mesh, *draught);
        c = calm_water(mesh, pose);
        r.draught_m = *draught;
    }
    add_flotation_figures(mesh, pose, c, rho, r);
    r.volume_m3 = c.volume;
    r.cob_m = mesh.frame.to_file(c.cob);
    r.waterplane_area_m2 = c.waterplane_area;
    r.bm_t_m = c.bm_t;
    r.bm_l_m = c.bm_l;
    r.wetted_area_m2 = c.wetted_area;
    require_finite_fields(r);
    return r;
}

std::string HydrostaticReport::to_json() const {
    require_finite_fields(*this);
    const auto n = number_text;
    std::string j = "{\"volume_m3\": " + n(volume_m3) + ", \"cob_m\": [" + n(cob_m.x()) + ", " + n(cob_m.y()) + ", " +
                    n(cob_m.z()) + "], \"waterplane_area_m2\": " + n(waterplane_area_m2) +
                    ", \"bm_t_m\": " + n(bm_t_m) + ", \"bm_l_m\": " + n(bm_l_m) +
                    ", \"wetted_area_m2\": " + n(wetted_area_m2);
    if (has_mass)
        j += ", \"draught_m\": " + n(draught_m) + ", \"trim_deg\": " + n(trim_deg) + ", \"heel_deg\": " + n(heel_deg) +
             ", \"gm_t_m\": " + n(gm_t_m) + ", \"gm_l_m\": " + n(gm_l_m) +
             ", \"iterations\": " + std::to_string(iterations) + ", \"converged\": " + (converged ? "true" : "false");
    j += ", \"displacement_t\": " + n(displacement_t) + ", \"km_t_m\": " + n(km_t_m) + ", \"lcf_m\": " + n(lcf_m);
    auto curve = [&](const std::vector<GzSample>& c) {
        std::string a = "[";
        for (std::size_t i = 0; i < c.size(); ++i)
            a +=
                std::string(i ? ", " : "") + "{\"heel_deg\": " + n(c[i].heel_deg) + ", \"gz_m\": " + n(c[i].gz_m) + "}";
        return a + "]";
    };
    if (!gz_curve.empty()) j += ", \"gz_curve\": " + curve(gz_curve);
    if (has_wave)
        j += ", \"wave\": {\"length_m\": " + n(wave_length_m) + ", \"height_m\": " + n(wave_height_m) +
             ", \"crest_at_m\": " + n(crest_at_m) + "}, \"gz_curve_wave\": " + curve(gz_curve_wave) +
             ", \"gm_variation_m\": {\"crest_amidships\": " + n(gm_crest_m) +
             ", \"trough_amidships\": " + n(gm_trough_m) + "}";
    j += ", \"warnings\": [";
    for (std::size_t i = 0; i < warnings.size(); ++i) j += std::string(i ? ", " : "") + json_string(warnings[i]);
    return j + "]}";
}

}  // namespace detune::plant
