// Calm-water hydrostatics, equilibrium and restoring stiffness of the box barge and the Wigley
// hull against their closed forms.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "detune/plant/angle.hpp"
#include "detune/plant/hydrostatics.hpp"
#include "detune/plant/panel_forces.hpp"

using namespace detune::plant;

namespace {
constexpr double kRho = 1025.0, kG = 9.81;

// 3x3 stiffness d(k3, k4, k5)/d(heave, roll, pitch) of k = k_p - k_g at pose p (central
// differences; k is smooth there, steps 1e-4 m / 1e-5 rad give O(1e-8) truncation).
Eigen::Matrix3d stiffness(const Mesh& m, const MassProperties& mp, const Pose& p) {
    const PanelForceModel model(m, WaveField::calm(kG), PanelForceOptions{});
    auto k = [&](const Pose& q) {
        const Eigen::Matrix3d R = q.rotation();
        const Vector6d& kp = model.evaluate(Eigen::Vector3d(0, 0, q.heave), R, 0.0);
        const Eigen::Vector3d ez = R.transpose().col(2);
        const Eigen::Vector3d f = kp.head<3>() - mp.mass * kG * ez;
        const Eigen::Vector3d mo = kp.tail<3>() - mp.mass * kG * mp.cg.cross(ez);
        return Eigen::Vector3d(f.z(), mo.x(), mo.y());
    };
    Eigen::Matrix3d K;
    const double h[3] = {1e-4, 1e-5, 1e-5};
    for (int j = 0; j < 3; ++j) {
        Pose a = p, b = p;
        double* pa[3] = {&a.heave, &a.roll, &a.pitch};
        double* pb[3] = {&b.heave, &b.roll, &b.pitch};
        *pa[j] += h[j];
        *pb[j] -= h[j];
        K.col(j) = (k(a) - k(b)) / (2 * h[j]);
    }
    return K;
}
}  // namespace

TEST_CASE("hydrostatics: box barge equals the closed forms (exact for a polyhedron)", "[hydrostatics]") {
    const double L = 100, B = 20, D = 12, T = 6;
    const Mesh m = box_barge(L, B, D, 10, 4, 6, MeshFrame::z_up({L / 2, 0, T}));
    const CalmWaterProperties c = calm_water(m, pose_at_draught(m, T));
    // The calm surface cuts flat panels exactly and the integrands are at most quadratic, so
    // only rounding remains: 1e-9 relative.
    CHECK(c.volume == Approx(L * B * T).epsilon(1e-9));
    CHECK(c.cob.x() == Approx(0.0).margin(1e-9));
    CHECK(c.cob.z() == Approx(T / 2).epsilon(1e-9));  // body z down from the waterline
    CHECK(c.waterplane_area == Approx(L * B).epsilon(1e-9));
    CHECK(c.bm_t == Approx(B * B / (12 * T)).epsilon(1e-9));
    CHECK(c.bm_l == Approx(L * L / (12 * T)).epsilon(1e-9));
    CHECK(c.wetted_area == Approx(L * B + 2 * (L + B) * T).epsilon(1e-9));

    // Equilibrium: KG = 5 m (body z = +1), mass of the displaced water.
    const MassProperties mp{kRho * L * B * T, Eigen::Vector3d(0, 0, 1.0)};
    const Equilibrium e = solve_equilibrium(m, mp, kRho, kG);
    CHECK(e.converged);
    CHECK(e.iterations <= 10);
    CHECK(e.pose.heave == Approx(0.0).margin(1e-9));
    CHECK(e.pose.roll == Approx(0.0).margin(1e-12));
    const double gm_t = T / 2 + B * B / (12 * T) - 5.0, gm_l = T / 2 + L * L / (12 * T) - 5.0;
    CHECK(e.gm_t == Approx(gm_t).epsilon(1e-9));
    CHECK(e.gm_l == Approx(gm_l).epsilon(1e-9));

    // Restoring stiffness about the body origin (on the waterplane centroid): diag(rho g A_wp,
    // rho g V GM_T, rho g V GM_L); central differences: 1e-6 relative.
    const Eigen::Matrix3d K = stiffness(m, mp, e.pose);
    const double rg = kRho * kG, V = L * B * T;
    CHECK(K(0, 0) == Approx(rg * L * B).epsilon(1e-6));
    CHECK(K(1, 1) == Approx(rg * V * gm_t).epsilon(1e-6));
    CHECK(K(2, 2) == Approx(rg * V * gm_l).epsilon(1e-6));
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            if (i != j) CHECK(std::abs(K(i, j)) < 1e-6 * std::sqrt(K(i, i) * K(j, j)) * 10);

    // Heeling CG: the wall-sided formula is exact for a box while the deck edge stays dry and
    // the bilge submerged: tan(phi) (GM_T + BM_T tan^2(phi) / 2) = y_G.
    const MassProperties heel{mp.mass, Eigen::Vector3d(0, 0.5, 1.0)};
    const Equilibrium h = solve_equilibrium(m, heel, kRho, kG);
    CHECK(h.converged);
    const double tp = std::tan(h.pose.roll);
    CHECK(tp * (gm_t + 0.5 * B * B / (12 * T) * tp * tp) == Approx(0.5).epsilon(1e-8));
    CHECK(h.pose.roll > 7.5 * kDegToRad);  // ~7.9 deg, starboard down for y_G > 0
}

TEST_CASE("hydrostatics: Wigley hull within 0.5 % of the closed forms", "[hydrostatics]") {
    const double L = 100, B = 10, T = 6.25, D = 10;
    const Mesh m = wigley_hull(L, B, T, D, 48, 16, 4, MeshFrame::z_up({L / 2, 0, T}));
    const CalmWaterProperties c = calm_water(m, pose_at_draught(m, T));
    // Chords of a smooth hull: errors O(h^2); with 48 stations x 16 waterlines they are < 0.5 %.
    const double V = 4.0 / 9.0 * L * B * T;
    CHECK(c.volume == Approx(V).epsilon(5e-3));
    CHECK(c.cob.z() == Approx(3.0 * T / 8.0).epsilon(5e-3));  // KB = 5T/8: depth 3T/8
    CHECK(c.cob.x() == Approx(0.0).margin(1e-9));
    CHECK(c.waterplane_area == Approx(2.0 / 3.0 * L * B).epsilon(5e-3));
    CHECK(c.bm_t == Approx(3 * B * B / (35 * T)).epsilon(5e-3));
    CHECK(c.bm_l == Approx(3 * L * L / (40 * T)).epsilon(5e-3));

    // KG = 4 m: GM_T = 5T/8 + 3B^2/(35T) - 4 = 1.2774 m (closed form), equilibrium and K.
    const MassProperties mp{kRho * c.volume, Eigen::Vector3d(0, 0, T - 4.0)};
    const Equilibrium e = solve_equilibrium(m, mp, kRho, kG);
    REQUIRE(e.converged);
    CHECK(e.pose.heave == Approx(0.0).margin(1e-8));
    const double gm_t = 5 * T / 8 + 3 * B * B / (35 * T) - 4.0;
    const double gm_l = 5 * T / 8 + 3 * L * L / (40 * T) - 4.0;
    CHECK(e.gm_t == Approx(gm_t).epsilon(5e-3));
    const Eigen::Matrix3d K = stiffness(m, mp, e.pose);
    const double rg = kRho * kG;
    CHECK(K(0, 0) == Approx(rg * 2.0 / 3.0 * L * B).epsilon(5e-3));
    CHECK(K(1, 1) == Approx(rg * V * gm_t).epsilon(5e-3));
    CHECK(K(2, 2) == Approx(rg * V * gm_l).epsilon(5e-3));
    CHECK(std::abs(K(0, 2)) < 1e-6 * K(0, 0) * L);  // fore-aft symmetric: no heave-pitch coupling

    // The report (file frame: z up from the keel, x from the stern).
    const HydrostaticReport r = hydrostatics(m, T, std::nullopt);
    CHECK(r.volume_m3 == Approx(c.volume).epsilon(1e-12));
    CHECK(r.cob_m.x() == Approx(L / 2).epsilon(1e-9));
    CHECK(r.cob_m.z() == Approx(5 * T / 8).epsilon(5e-3));
    CHECK_FALSE(r.has_mass);
    const HydrostaticReport rm = hydrostatics(m, std::nullopt, MassProperties{mp.mass, Eigen::Vector3d(L / 2, 0, 4.0)});
    CHECK(rm.draught_m == Approx(T).epsilon(1e-8));
    CHECK(rm.trim_deg == Approx(0.0).margin(1e-8));
    CHECK(rm.gm_t_m == Approx(e.gm_t).epsilon(1e-9));
    const std::string j = rm.to_json();
    CHECK(j.find("\"volume_m3\"") != std::string::npos);
    CHECK(j.find("\"gm_t_m\"") != std::string::npos);
    CHECK(j.find("\"trim_deg\"") != std::string::npos);
    CHECK_THROWS_AS(hydrostatics(m, std::nullopt, std::nullopt), std::invalid_argument);
}

// ------------------------------------------------------------ no nonsense on bad input (issue 12)
namespace {
// The 10 m tetrahedron in the file convention (z up from the keel at z = 0), volume 1000/6 m^3.
Mesh tetrahedron() {
    const std::vector<Eigen::Vector3d> v{{0, 0, 0}, {10, 0, 0}, {0, 10, 0}, {0, 0, 10}};
    const Mesh m =
        make_mesh(v, {{0, 2, 1, -1}, {0, 1, 3, -1}, {0, 3, 2, -1}, {1, 2, 3, -1}}, MeshFrame::z_up(), "tetra");
    check_mesh(m);
    return m;
}
}  // namespace

TEST_CASE("hydrostatics: a draught outside 0 < T <= hull depth is refused with both numbers", "[hydrostatics]") {
    const Mesh m = box_barge(100, 20, 12, 10, 4, 6, MeshFrame::z_up({50, 0, 6}));
    CHECK(hull_depth(m) == Approx(12.0).epsilon(1e-15));
    // At the depth itself the deck is at the surface: the closed volume L B D (1e-9: rounding).
    CHECK(calm_water(m, pose_at_draught(m, 12.0)).volume == Approx(100.0 * 20 * 12).epsilon(1e-9));
    const std::string above =
        " m is above the hull's depth 12 m (keel to its highest point): the hull would be fully "
        "submerged, and the hydrostatics of a floating hull are not defined there";
    // The measured cases: 1e20 gave a negative volume, 1e300 "-nan" in the JSON.
    CHECK_THROWS_WITH(hydrostatics(m, 1e20, std::nullopt), "draught 1e+20" + above);
    CHECK_THROWS_WITH(hydrostatics(m, 1e300, std::nullopt), "draught 1e+300" + above);
    CHECK_THROWS_WITH(pose_at_draught(m, 12.000001), "draught 12.000001" + above);
    CHECK_THROWS_WITH(pose_at_draught(m, 0.0), "draught 0 m: must be finite and > 0 (above the keel)");
    CHECK_THROWS_WITH(pose_at_draught(m, -1.0), "draught -1 m: must be finite and > 0 (above the keel)");
    CHECK_THROWS_WITH(pose_at_draught(m, std::nan("")), "draught nan m: must be finite and > 0 (above the keel)");
    // With a mass the draught is only checked, and the same way.
    CHECK_THROWS_WITH(hydrostatics(m, 30.0, MassProperties{1025.0 * 12000, Eigen::Vector3d(50, 0, 5)}),
                      "draught 30" + above);
}

TEST_CASE("hydrostatics: converged means the residuals are within tolerance, else no result", "[hydrostatics]") {
    const double L = 100, B = 20, T = 6, V = L * B * T;
    const Mesh m = box_barge(L, B, 12, 10, 4, 6, MeshFrame::z_up({L / 2, 0, T}));
    const MassProperties heel{kRho * V, Eigen::Vector3d(0, 0.5, 1.0)};
    // Tolerances: 1e-9 of the displaced volume, and of it times the largest extent (L).
    const Equilibrium done = solve_equilibrium(m, heel, kRho, kG);
    REQUIRE(done.converged);
    CHECK(done.tolerance[0] == Approx(1e-9 * V).epsilon(1e-12));
    CHECK(done.tolerance[1] == Approx(1e-9 * V * L).epsilon(1e-12));
    CHECK(done.tolerance[2] == Approx(1e-9 * V * L).epsilon(1e-12));
    // Newton reaches ~1e-11 m^3 / m^4 here (measured 3e-12, 8e-12, 7e-12): 1e3 below.
    CHECK(done.residual.maxCoeff() < 1e-3 * done.tolerance[0]);
    // One iteration from upright is not there yet: its roll step is limited to 0.05 rad of the
    // 0.138 rad heel, and 3855.885 m^4 of the heeling moment 0.5 m x V = 6000 m^4 (measured;
    // deterministic, 1e-6) is still unbalanced, 3e6 times the tolerance.
    const Equilibrium one = solve_equilibrium(m, heel, kRho, kG, 1);
    CHECK_FALSE(one.converged);
    CHECK(one.residual[1] == Approx(3855.885).epsilon(1e-6));

    // The tetrahedron with its CG 20 m up at a tenth of its displacement: Newton's steps vanish
    // with the hull out of the water (zero Jacobian) and it used to report "converged": true
    // with volume 0; now the unbalanced weight, 0.1 V = 16.7 m^3, is named and nothing returned.
    const Mesh t = tetrahedron();
    const MassProperties light{kRho * 0.1 * 1000.0 / 6.0, Eigen::Vector3d(0, 0, 20)};
    CHECK_FALSE(solve_equilibrium(t, MassProperties{light.mass, t.frame.to_body(light.cg)}, kRho, kG).converged);
    CHECK_THROWS_WITH(hydrostatics(t, std::nullopt, light),
                      Catch::StartsWith("static equilibrium not found: after ") &&
                          Catch::Contains("the residuals are heave force 16.7 m^3, roll moment 0 m^4, "
                                          "pitch moment 0 m^4 (over rho g; tolerances 1.67e-08, "
                                          "1.67e-07, 1.67e-07): no result"));
}

TEST_CASE("hydrostatics: bad mass and CG are refused saying what was given, and the JSON never has a NaN",
          "[hydrostatics]") {
    const Mesh t = tetrahedron();
    CHECK_THROWS_WITH(solve_equilibrium(t, MassProperties{1e5, Eigen::Vector3d(std::nan(""), 0, 12)}, kRho, kG),
                      "cg: must be finite (got nan, 0, 12)");
    CHECK_THROWS_WITH(hydrostatics(t, std::nullopt, MassProperties{1e9, Eigen::Vector3d(0, 0, 5)}),
                      "mass: displaces 975610 m^3 of water, the closed hull only 166.667 m^3: it cannot "
                      "float (the displaced volume must be in (0, closed volume))");
    HydrostaticReport r;
    CHECK(r.to_json() ==
          "{\"volume_m3\": 0, \"cob_m\": [0, 0, 0], \"waterplane_area_m2\": 0, \"bm_t_m\": 0, "
          "\"bm_l_m\": 0, \"wetted_area_m2\": 0, \"displacement_t\": 0, \"km_t_m\": 0, \"lcf_m\": 0, "
          "\"warnings\": []}");
    r.volume_m3 = std::nan("");
    CHECK_THROWS_WITH(r.to_json(), "hydrostatics: volume_m3 is not finite (nan): no result");
    r.volume_m3 = 1.0;
    r.cob_m.y() = INFINITY;
    CHECK_THROWS_WITH(r.to_json(), "hydrostatics: cob_m[1] is not finite (inf): no result");
    r.cob_m.y() = 0.0;
    r.has_mass = true;
    r.gm_t_m = -INFINITY;
    CHECK_THROWS_WITH(r.to_json(), "hydrostatics: gm_t_m is not finite (-inf): no result");
}
