// Wave fields: regular = one component of (3.16)/(3.18); irregular JONSWAP/ITTC seas with the
// discrete variance Hs^2/16, reproducible from the seed; short-crested spreading; waterline
// refinement of the panel model.
#include <catch2/catch.hpp>
#include <cmath>

#include "detune/plant/angle.hpp"
#include "detune/plant/panel_forces.hpp"
#include "detune/plant/wave_field.hpp"

using namespace detune::plant;

TEST_CASE("wave field: a regular wave is one component of the same field", "[waves]") {
    const RegularWave r = RegularWave::make(2.5, 281.0, 2.0, 0.3);
    const WaveField w = WaveField::regular(r);
    REQUIRE(w.components().size() == 1);
    for (double t : {0.0, 3.7, 100.0})
        for (double n : {-50.0, 0.0, 120.0}) {
            CHECK(w.elevation(t, n, 40.0) == Approx(r.elevation(t, n, 40.0)).margin(1e-12));
            // (3.18): rho g z + rho g zeta0 e^{-k max(z,0)} cos(.), over rho.
            const double z = 7.0;
            CHECK(w.pressure_over_rho(t, n, 40.0, z) ==
                  Approx(9.81 * z + 9.81 * std::exp(-r.wave_number() * z) * r.elevation(t, n, 40.0)));
            // Above the mean surface the dynamic part keeps its z = 0 value (Assumption 9), so the
            // pressure vanishes on the instantaneous surface of a crest.
            const double zeta = r.elevation(t, n, 40.0);
            if (zeta > 0.0) CHECK(w.pressure_over_rho(t, n, 40.0, -zeta) == Approx(0.0).margin(1e-12));
        }
    CHECK(WaveField::regular(RegularWave::make(0.0, 100.0, 0.0)).is_calm());
    CHECK(w.dominant().omega == Approx(r.omega0()));
}

TEST_CASE("wave field: JONSWAP and ITTC seas, variance, seed, spreading", "[waves]") {
    IrregularSeaParams p;
    p.significant_height = 4.0;
    p.peak_period = 10.0;
    p.components = 200;
    p.seed = 7;
    for (WaveSpectrum s : {WaveSpectrum::jonswap, WaveSpectrum::ittc}) {
        p.spectrum = s;
        const WaveField a = WaveField::irregular(p), b = WaveField::irregular(p);
        REQUIRE(a.components().size() == 200);
        double m0 = 0.0;
        for (const auto& c : a.components()) {
            m0 += 0.5 * c.amplitude * c.amplitude;
            CHECK(c.k == Approx(c.omega * c.omega / 9.81));  // deep water
            CHECK(c.direction == p.direction);               // long-crested
        }
        CHECK(m0 == Approx(p.significant_height * p.significant_height / 16.0).epsilon(1e-12));
        // Same seed, same sea (bit for bit); another seed, another sea.
        CHECK(a.elevation(12.3, 4.0, 5.0) == b.elevation(12.3, 4.0, 5.0));
        IrregularSeaParams q = p;
        q.seed = 8;
        CHECK(WaveField::irregular(q).elevation(12.3, 4.0, 5.0) != a.elevation(12.3, 4.0, 5.0));
    }
    // The JONSWAP peak is at wp and gamma times the Pierson-Moskowitz value there.
    p.spectrum = WaveSpectrum::jonswap;
    const double wp = 2.0 * kPi / p.peak_period;
    IrregularSeaParams pm = p;
    pm.spectrum = WaveSpectrum::ittc;
    CHECK(WaveField::spectral_density(p, wp) == Approx(3.3 * WaveField::spectral_density(pm, wp)).epsilon(1e-12));
    CHECK(WaveField::spectral_density(p, wp) > WaveField::spectral_density(p, 0.95 * wp));
    CHECK(WaveField::spectral_density(p, wp) > WaveField::spectral_density(p, 1.05 * wp));
    // Short-crested, cos^2 spreading about the mean direction: E[cos^2] of the offsets is 3/4 for
    // D ~ cos^2 on [-pi/2, pi/2] (stratified sampling: close with 200 components).
    p.spreading_exponent = 2.0;
    const WaveField sc = WaveField::irregular(p);
    double c2 = 0.0, maxdev = 0.0;
    for (const auto& c : sc.components()) {
        const double d = c.direction - p.direction;
        c2 += std::cos(d) * std::cos(d) / sc.components().size();
        maxdev = std::max(maxdev, std::abs(d));
    }
    CHECK(c2 == Approx(0.75).margin(0.01));
    CHECK(maxdev <= 0.5 * kPi);
    p.significant_height = -1.0;
    CHECK_THROWS_WITH(WaveField::irregular(p), Catch::Contains("significant_height"));
}

TEST_CASE("panel model: waterline refinement converges on the true surface", "[waves]") {
    // Box barge heeled 10 deg in a steep 40 m oblique wave: the cut panels are on the sides and
    // ends (the bottom stays wet, so heave does not change); the roll moment does. The secant
    // steps converge: 3 more steps change k4 far less than the first one did. (On this coarse
    // mesh the chords between crossing points, not the crossings, dominate the error, so
    // refinement is an option, off by default.)
    const WaveField w = WaveField::regular(RegularWave::make(1.5, 40.0, kPi + 0.4));
    const Eigen::Matrix3d R = Eigen::AngleAxisd(10.0 * kDegToRad, Eigen::Vector3d::UnitX()).toRotationMatrix();
    const Eigen::Vector3d pn(3.0, 1.0, 0.2);
    const Mesh m = box_barge(40, 10, 10, 16, 4, 4, MeshFrame::z_up({20, 0, 5}));
    auto k = [&](int refine) {
        PanelForceOptions o;
        o.waterline_refinement = refine;
        return Vector6d(PanelForceModel(m, w, o).evaluate(pn, R, 1.3));
    };
    const Vector6d k0 = k(0), k1 = k(1), k3 = k(3), k6 = k(6);
    CHECK(k1[2] == k0[2]);
    CHECK(std::abs(k1[3] - k0[3]) > 0.0);
    CHECK(std::abs(k6[3] - k3[3]) < 0.01 * std::abs(k1[3] - k0[3]));
}
