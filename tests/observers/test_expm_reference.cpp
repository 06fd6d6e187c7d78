// The firmware's matrix exponential (scaling and squaring [6/6] Pade, small_matrix.c)
// against Eigen's MatrixFunctions (scaling and squaring with [13/13] Pade, Higham 2005)
// on the EKF's own F = expm(J dt): Jacobians of the Chapter 8 model at states along a
// parametric roll, with the thesis' explicit-time entry growing with t, and on random
// matrices of every size the firmware allows.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include <Eigen/Core>
#include <unsupported/Eigen/MatrixFunctions>

extern "C" {
#include "../../firmware/src/math/small_matrix.h"
}

namespace {

using MatX = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

MatX firmware_expm(const MatX& a, int* squarings = nullptr) {
    MatX out(a.rows(), a.cols());
    REQUIRE(dtn_mat_expm(a.data(), out.data(), static_cast<int>(a.rows()), squarings) == DTN_OK);
    return out;
}

// J of the Chapter 8 model (8.5) at x, t (thesis phase form, head seas), times dt.
MatX jacobian_dt(const double x[5], double t, double dt) {
    const double m44 = 1.6184e10, d44 = 3.2e8, g2 = 1.4687e9, g1 = 0.4398, k3 = 2.974e9;
    const double m11 = 8.44e7, d11 = 5.73e4, g = 9.81, tau = 3.3e5;
    const double ph = x[4] * t, udot = (tau - d11 * x[2]) / m11;
    MatX j = MatX::Zero(5, 5);
    j(0, 1) = 1.0;
    j(1, 0) = -(g2 * (1.0 + g1 * std::cos(ph)) + 3.0 * k3 * x[0] * x[0]) / m44;
    j(1, 1) = -d44 / m44;
    j(1, 4) = g2 * g1 * t * std::sin(ph) * x[0] / m44;
    j(2, 2) = -d11 / m11;
    j(4, 2) = -x[3] * x[3] / g * d11 / m11;
    j(4, 3) = 2.0 * x[3] / g * udot;
    return j * dt;
}

}  // namespace

TEST_CASE("expm: firmware Pade agrees with Eigen's MatrixFunctions on the EKF's J dt") {
    // Along a 0.5 rad parametric roll, t up to 4000 s: ||J dt||_1 grows to ~8 through
    // the t sin(x5 t) x1 entry, i.e. up to 4 squarings.
    int max_sq = 0;
    for (double t : {0.0, 10.0, 100.0, 500.0, 1000.0, 4000.0}) {
        for (double phi : {-0.5, 0.01, 0.5}) {
            const double x[5] = {phi, 0.1, 5.66, 0.4684, 0.595};
            const MatX a = jacobian_dt(x, t, 0.1);
            int s = 0;
            const MatX f = firmware_expm(a, &s);
            const MatX ref = a.exp();
            max_sq = std::max(max_sq, s);
            // Relative to the largest entry: [6/6] truncation 3.4e-16 plus s squarings of a
            // well-conditioned (near-orthogonal roll block) product: 1e-13.
            CHECK((f - ref).cwiseAbs().maxCoeff() <= 1e-13 * ref.cwiseAbs().maxCoeff());
        }
    }
    CHECK(max_sq >= 4);  // the scaling path is exercised (||J dt||_1 up to ~8)
}

TEST_CASE("expm: firmware Pade agrees with Eigen on random matrices, n = 1 ... DTN_MAT_MAX") {
    std::mt19937_64 rng(42);
    std::normal_distribution<double> n01(0.0, 1.0);
    for (int n = 1; n <= DTN_MAT_MAX; ++n) {
        for (double scale : {1e-3, 0.3, 1.0, 4.0}) {
            MatX a(n, n);
            for (int i = 0; i < n * n; ++i) {
                a.data()[i] = scale * n01(rng);
            }
            const MatX f = firmware_expm(a);
            const MatX ref = a.exp();
            // Random matrices are non-normal; e^A's conditioning grows with ||A||: the
            // tolerance follows Higham's forward-error estimate, ~ ||A|| eps cond, here
            // bounded by 1e-12 relative for ||A|| <= 4 n.
            INFO("n = " << n << ", scale = " << scale);
            CHECK((f - ref).cwiseAbs().maxCoeff() <= 1e-12 * ref.cwiseAbs().maxCoeff());
        }
    }
}
