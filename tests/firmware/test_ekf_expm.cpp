// Small-matrix helpers of the EKF (firmware/src/math/small_matrix.c): the matrix
// exponential by scaling and squaring [6/6] Pade against closed forms, the LU solve and
// the Cholesky test. (The comparison against Eigen's MatrixFunctions on the EKF's own
// Jacobians is in tests/observers/, which may link Eigen.)
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

extern "C" {
#include "../../firmware/src/math/small_matrix.h"
}

namespace {

using Mat = std::vector<double>;

double max_abs_diff(const Mat& a, const Mat& b) {
    double m = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        m = std::fmax(m, std::fabs(a[i] - b[i]));
    }
    return m;
}

double max_abs(const Mat& a) {
    double m = 0.0;
    for (double v : a) {
        m = std::fmax(m, std::fabs(v));
    }
    return m;
}

Mat expm(const Mat& a, int n, int* squarings = nullptr, dtn_status_t* st = nullptr) {
    Mat out(static_cast<std::size_t>(n * n), -7.0);
    const dtn_status_t s = dtn_mat_expm(a.data(), out.data(), n, squarings);
    if (st != nullptr) {
        *st = s;
    }
    return out;
}

Mat mul(const Mat& a, const Mat& b, int n) {
    Mat out(static_cast<std::size_t>(n * n));
    dtn_mat_mul(a.data(), b.data(), out.data(), n);
    return out;
}

Mat identity(int n) {
    Mat out(static_cast<std::size_t>(n * n));
    dtn_mat_identity(out.data(), n);
    return out;
}

}  // namespace

// The relative truncation error of [6/6] after scaling is 3.4e-16 (header); each of the s
// squarings can grow a relative error by about the condition of the product, so for the
// well-conditioned cases below a few 1e-15 relative (1e-14 absolute at norm ~ 1) is the
// honest tolerance, 1e-13 where 5+ squarings compound.

TEST_CASE("expm: zero matrix gives the identity without squaring") {
    int s = -1;
    const Mat z(25, 0.0);
    CHECK(max_abs_diff(expm(z, 5, &s), identity(5)) == 0.0);
    CHECK(s == 0);
}

TEST_CASE("expm: diagonal matrices, small and large norms") {
    const double d[5] = {-20.0, -0.3, 0.0, 0.7, 6.0};
    Mat a(25, 0.0);
    for (int i = 0; i < 5; ++i) {
        a[i * 5 + i] = d[i];
    }
    int s = 0;
    const Mat e = expm(a, 5, &s);
    CHECK(s == 6);  // ||a||_1 = 20 -> 20 / 2^6 = 0.31 <= 0.5 < 0.625
    for (int i = 0; i < 5; ++i) {
        // 6 squarings of a scalar e^(d/64): relative error ~ 64 x 1e-16.
        CHECK(e[i * 5 + i] == Approx(std::exp(d[i])).epsilon(1e-13));
        for (int j = 0; j < 5; ++j) {
            if (j != i) {
                CHECK(e[i * 5 + j] == 0.0);
            }
        }
    }
}

TEST_CASE("expm: rotation generator gives the rotation matrix") {
    for (double wt : {0.1, 1.0, 3.0, 50.0}) {
        const Mat a = {0.0, wt, -wt, 0.0};
        int s = 0;
        const Mat e = expm(a, 2, &s);
        const Mat ref = {std::cos(wt), std::sin(wt), -std::sin(wt), std::cos(wt)};
        // Orthogonal squarings do not amplify errors; s = 7 for wt = 50 gives ~ 1e-14.
        CHECK(max_abs_diff(e, ref) < 4e-14);
    }
}

TEST_CASE("expm: nilpotent and Jordan blocks match their finite series") {
    // Strictly upper triangular N (5 x 5): e^N = I + N + N^2/2 + N^3/6 + N^4/24 exactly.
    Mat n(25, 0.0);
    for (int i = 0; i < 5; ++i) {
        for (int j = i + 1; j < 5; ++j) {
            n[i * 5 + j] = 0.3 * (i + 1) - 0.2 * j;
        }
    }
    const Mat n2 = mul(n, n, 5), n3 = mul(n2, n, 5), n4 = mul(n3, n, 5);
    Mat ref = identity(5);
    for (int i = 0; i < 25; ++i) {
        ref[i] += n[i] + n2[i] / 2.0 + n3[i] / 6.0 + n4[i] / 24.0;
    }
    CHECK(max_abs_diff(expm(n, 5), ref) < 1e-14 * max_abs(ref));

    // Jordan block lambda I + N (they commute): e^lambda times the series above.
    const double lambda = -1.7;
    Mat j = n;
    for (int i = 0; i < 5; ++i) {
        j[i * 5 + i] = lambda;
    }
    Mat refj = ref;
    for (double& v : refj) {
        v *= std::exp(lambda);
    }
    CHECK(max_abs_diff(expm(j, 5), refj) < 1e-14 * max_abs(refj));
}

TEST_CASE("expm: similarity V D V^-1 and the inverse e^A e^-A = I") {
    // V unit upper triangular (inverse exact in a few operations), D diagonal.
    const int k = 4;
    Mat v = identity(k), vinv(16), d(16, 0.0);
    v[0 * 4 + 1] = 0.5;
    v[0 * 4 + 3] = -1.0;
    v[1 * 4 + 2] = 2.0;
    v[2 * 4 + 3] = 0.25;
    REQUIRE(dtn_mat_solve(v.data(), identity(k).data(), vinv.data(), k) == DTN_OK);
    CHECK(max_abs_diff(mul(v, vinv, k), identity(k)) < 1e-15);
    const double dd[4] = {-2.0, -0.5, 0.1, 1.3};
    for (int i = 0; i < k; ++i) {
        d[i * 4 + i] = dd[i];
    }
    const Mat a = mul(mul(v, d, k), vinv, k);
    Mat ed(16, 0.0);
    for (int i = 0; i < k; ++i) {
        ed[i * 4 + i] = std::exp(dd[i]);
    }
    const Mat ref = mul(mul(v, ed, k), vinv, k);
    CHECK(max_abs_diff(expm(a, k), ref) < 1e-13 * max_abs(ref));

    Mat minus = a;
    for (double& x : minus) {
        x = -x;
    }
    CHECK(max_abs_diff(mul(expm(a, k), expm(minus, k), k), identity(k)) < 1e-13);
}

TEST_CASE("expm: refuses non-finite and absurdly large matrices with the identity") {
    dtn_status_t st = DTN_OK;
    Mat a(9, 0.1);
    a[4] = NAN;
    CHECK(max_abs_diff(expm(a, 3, nullptr, &st), identity(3)) == 0.0);
    CHECK(st == DTN_ERR_INPUT);
    a[4] = INFINITY;
    expm(a, 3, nullptr, &st);
    CHECK(st == DTN_ERR_INPUT);
    // ||a||_1 = 1e20 would need 68 squarings (> DTN_EXPM_MAX_SQUARINGS = 64).
    Mat big(9, 0.0);
    big[1] = 1e20;
    int s = -1;
    CHECK(max_abs_diff(expm(big, 3, &s, &st), identity(3)) == 0.0);
    CHECK(st == DTN_ERR_RANGE);
    CHECK(s == 0);
    // Dimension outside [1, DTN_MAT_MAX].
    Mat out(1, 3.0);
    const double one = 1.0;
    CHECK(dtn_mat_expm(&one, out.data(), 0, nullptr) == DTN_ERR_RANGE);
    CHECK(dtn_mat_expm(&one, out.data(), DTN_MAT_MAX + 1, nullptr) == DTN_ERR_RANGE);
    CHECK(dtn_mat_expm(&one, out.data(), 1, nullptr) == DTN_OK);
    CHECK(out[0] == Approx(std::exp(1.0)).epsilon(1e-15));
}

TEST_CASE("small matrix: LU solve with pivoting, singular refusal, Cholesky") {
    // A needs a row swap (zero leading pivot).
    const Mat a = {0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 3.0, 0.0, 1.0};
    Mat x(9);
    REQUIRE(dtn_mat_solve(a.data(), identity(3).data(), x.data(), 3) == DTN_OK);
    CHECK(max_abs_diff(mul(a, x, 3), identity(3)) < 1e-15);
    const Mat sing = {1.0, 2.0, 2.0, 4.0};
    Mat y(4, 5.0);
    CHECK(dtn_mat_solve(sing.data(), identity(2).data(), y.data(), 2) == DTN_ERR_RANGE);
    CHECK(y[0] == 5.0);  // untouched

    const Mat spd = {4.0, 2.0, 0.6, 2.0, 5.0, 1.0, 0.6, 1.0, 3.0};
    Mat l(9);
    REQUIRE(dtn_mat_cholesky(spd.data(), l.data(), 3));
    Mat llt(9);
    dtn_mat_mul_bt(l.data(), l.data(), llt.data(), 3);
    CHECK(max_abs_diff(llt, spd) < 1e-15);
    const Mat indef = {1.0, 2.0, 2.0, 1.0};  // eigenvalues 3, -1
    CHECK_FALSE(dtn_mat_cholesky(indef.data(), l.data(), 2));
    const Mat nanm = {1.0, 0.0, 0.0, NAN};
    CHECK_FALSE(dtn_mat_cholesky(nanm.data(), l.data(), 2));

    Mat s = {1.0, 2.0, 4.0, 3.0};
    dtn_mat_symmetrize(s.data(), 2);
    CHECK(s[1] == 3.0);
    CHECK(s[2] == 3.0);
    CHECK(dtn_mat_norm1(a.data(), 3) == 4.0);
}
