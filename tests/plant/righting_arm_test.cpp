// The righting arm GZ(phi) at constant displacement with free heave and trim: the box barge's
// wall-sided closed form, GM as the curve's slope, and the default hull on a wave.
#include <catch2/catch.hpp>
#include <cmath>

#include "detune/plant/angle.hpp"
#include "detune/plant/default_hull.hpp"
#include "detune/plant/righting_arm.hpp"
#include "test_helpers.hpp"

using namespace detune::plant;

namespace {
constexpr double kRho = 1025.0;

// Box barge 100 x 20 x 12 m at T = 6 m with KG for GM_T = 1.5 m: KB = T/2 = 3 m,
// BM_T = B^2 / (12 T) = 5.556 m. Its deck edge immerses and its bilge emerges together at
// tan(phi) = (D - T) / (B/2) = T / (B/2) = 0.6, phi = 30.96 deg.
struct Box {
    double L = 100, B = 20, D = 12, T = 6, gm = 1.5;
    Mesh mesh = box_barge(L, B, D, 10, 4, 3, MeshFrame::z_up({L / 2, 0, T}));
    double bm() const { return B * B / (12 * T); }
    MassProperties mass() const {
        const double kg = T / 2 + bm() - gm;
        return {kRho * L * B * T, Eigen::Vector3d(0, 0, T - kg)};  // body z down from the waterline
    }
};
}  // namespace

TEST_CASE("righting arm: box barge equals the wall-sided formula up to deck immersion", "[righting_arm]") {
    const Box box;
    const auto curve = righting_arm_curve(box.mesh, box.mass(), 30 * kDegToRad, 5 * kDegToRad, {});
    REQUIRE(curve.size() == 7);
    for (const RightingArmPoint& p : curve) {
        INFO("heel " << p.heel / kDegToRad << " deg");
        const double t = std::tan(p.heel);
        // GZ = sin(phi) (GM + BM tan^2(phi) / 2), exact for the polyhedron while the sides stay
        // wall-sided at the waterline; the balance is solved to 1e-9 of the volume (a heave of
        // 6e-9 m), so 1e-7 m is two orders above the numerical error.
        CHECK(p.gz == Approx(std::sin(p.heel) * (box.gm + 0.5 * box.bm() * t * t)).margin(1e-7));
        CHECK(p.pose.pitch == Approx(0.0).margin(1e-9));  // fore-aft symmetric: no trim
        // Constant displacement, wall-sided: the waterplane turns about the centreline, the heave
        // stays.
        CHECK(p.pose.heave == Approx(curve.front().pose.heave).margin(1e-7));
    }
    // A step that does not divide the range still ends the curve at heel_max: 0, 7, ..., 28, 30 deg.
    const auto uneven = righting_arm_curve(box.mesh, box.mass(), 30 * kDegToRad, 7 * kDegToRad, {});
    REQUIRE(uneven.size() == 6);
    CHECK(uneven.back().heel == Approx(30 * kDegToRad).epsilon(1e-15));
    CHECK(uneven.back().gz == Approx(curve.back().gz).margin(1e-9));  // the same 30 deg point
    // Past deck immersion the formula overestimates GZ: at 40 deg the deck edge is under.
    const RightingArmPoint deep = righting_arm(box.mesh, box.mass(), 40 * kDegToRad, {});
    const double t40 = std::tan(40 * kDegToRad);
    CHECK(deep.gz < std::sin(40 * kDegToRad) * (box.gm + 0.5 * box.bm() * t40 * t40) - 0.1);
}

TEST_CASE("righting arm: the slope at the upright is the equilibrium's GM_T", "[righting_arm]") {
    const Box box;
    // d = 0.25 deg: the wall-sided GZ(d) / d is GM + d^2 (BM/2 - GM/6) + O(d^4), 4.8e-5 m
    // above GM here; the closed form of the difference quotient itself holds to 1e-7 m.
    const double d = 0.25 * kDegToRad, t = std::tan(d);
    const double quotient = std::sin(d) / d * (box.gm + 0.5 * box.bm() * t * t);
    CHECK(metacentric_height_from_gz(box.mesh, box.mass(), {}) == Approx(quotient).margin(1e-7));
    CHECK(quotient - box.gm == Approx(d * d * (box.bm() / 2 - box.gm / 6)).epsilon(1e-3));
    // A wave of zero height is calm water.
    RightingArmOptions flat;
    flat.wave = FrozenWave{100.0, 0.0, 0.0};
    CHECK(metacentric_height_from_gz(box.mesh, box.mass(), flat) ==
          Approx(metacentric_height_from_gz(box.mesh, box.mass(), {})).epsilon(1e-12));
}

TEST_CASE("righting arm: the default hull has less GM on a crest amidships than in a trough", "[righting_arm]") {
    const std::string path = find_default_hull();
    REQUIRE_FALSE(path.empty());  // tools/setup.sh prepares data/hulls/dtc281.stl
    const Mesh hull = load_dtc281(path);
    const PanelShipParams ship = dtc281_params(hull);
    const MassProperties mp{ship.mass, ship.cg};
    const double gm_calm = metacentric_height_from_gz(hull, mp, {});
    CHECK(gm_calm == Approx(kDefaultHullGmT).margin(0.01));  // placed for 1.84 m (Table 3.1)
    // lambda = Lpp, H = 0.05 lambda (14 m, steep but below breaking at 1/7): the container
    // ship's flared bow and flat stern lose waterplane on the crest and gain it in the trough.
    RightingArmOptions crest, trough;
    crest.wave = FrozenWave{kDefaultHullLpp, 0.05 * kDefaultHullLpp, 0.0};
    trough.wave = FrozenWave{kDefaultHullLpp, 0.05 * kDefaultHullLpp, 0.5 * kDefaultHullLpp};
    const double gm_crest = metacentric_height_from_gz(hull, mp, crest);
    const double gm_trough = metacentric_height_from_gz(hull, mp, trough);
    INFO("GM calm " << gm_calm << ", crest " << gm_crest << ", trough " << gm_trough << " m");
    CHECK(gm_crest < gm_calm - 0.2);
    CHECK(gm_trough > gm_calm + 0.2);
}

TEST_CASE("righting arm: bad input is refused naming the field", "[righting_arm]") {
    const Box box;
    CHECK_THROWS_WITH(righting_arm_curve(box.mesh, box.mass(), 95 * kDegToRad, 5 * kDegToRad, {}),
                      Catch::Contains("heel_max: must be in (0, 90) deg"));
    CHECK_THROWS_WITH(righting_arm_curve(box.mesh, box.mass(), 30 * kDegToRad, 0.0, {}),
                      Catch::Contains("heel_step: must be in (0, heel_max]"));
    RightingArmOptions breaking;
    breaking.wave = FrozenWave{100.0, 20.0, 0.0};
    CHECK_THROWS_WITH(righting_arm(box.mesh, box.mass(), 0.1, breaking),
                      Catch::Contains("wave.height: must be below length / 7"));
}
