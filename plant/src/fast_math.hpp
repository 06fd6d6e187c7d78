#pragma once
// Branch-free cos and exp for the per-vertex pressure loop (private to the plant library).
// Written so that the compiler vectorises the loop that calls them (no libm call, no table,
// no branch), and so that results do not depend on the libm version. Accuracy: cos within
// 2e-16 absolute for |x| < 1e5 rad (Cody-Waite reduction by pi/2 in three parts, fdlibm
// kernels on [-pi/4, pi/4]); exp within 3e-16 relative for x in [-700, 0] (reduction by ln 2,
// degree-12 Taylor polynomial on [-ln2/2, ln2/2]); checked against std:: in the tests.
#include <cstdint>
#include <algorithm>
#include <cstring>

namespace detune::plant::detail {

inline std::uint64_t bits_of(double x) {
    std::uint64_t u;
    std::memcpy(&u, &x, sizeof u);
    return u;
}
inline double double_of(std::uint64_t u) {
    double x;
    std::memcpy(&x, &u, sizeof x);
    return x;
}

inline constexpr double kRoundMagic = 6755399441055744.0;  // 1.5 * 2^52

inline double fast_cos(double x) {
    const double t = x * 6.36619772367581382433e-01 + kRoundMagic;  // x * 2/pi, rounded
    const double n = t - kRoundMagic;
    const std::uint64_t q = bits_of(t);  // low bits hold n (two's complement)
    double r = x - n * 1.57079632673412561417e+00;
    r = r - n * 6.07710050630396597660e-11;
    r = r - n * 2.02226624871116645580e-21;
    const double z = r * r;
    const double s = r + r * z *
                             (-1.66666666666666324348e-01 +
                              z * (8.33333333332248946124e-03 +
                                   z * (-1.98412698298579493134e-04 +
                                        z * (2.75573137070700676789e-06 +
                                             z * (-2.50507602534068634195e-08 + z * 1.58969099521155010221e-10)))));
    const double c = 1.0 - 0.5 * z +
                     z * z *
                         (4.16666666666666019037e-02 +
                          z * (-1.38888888888741095749e-03 +
                               z * (2.48015872894767294178e-05 +
                                    z * (-2.75573143513906633035e-07 +
                                         z * (2.08757232129817482790e-09 + z * -1.13596475577881948265e-11)))));
    // cos(r + q pi/2): q = 0: cos r, 1: -sin r, 2: -cos r, 3: sin r.
    // Integer blend and sign flip (no branch, so the calling loop vectorises).
    const std::uint64_t odd = std::uint64_t{0} - (q & 1u);
    const std::uint64_t v = (bits_of(s) & odd) | (bits_of(c) & ~odd);
    const std::uint64_t sign = ((q + 1u) & 2u) << 62;
    return double_of(v ^ sign);
}

// max(d, 0) by clearing negative values with an integer mask (a ?: select or std::max in front of
// fast_exp_nonpositive stops GCC from vectorising the loop); -0 and negatives give +0.
inline double nonnegative_part(double d) {
    const std::uint64_t b = bits_of(d);
    return double_of(b & ((b >> 63) - 1u));
}

// exp(x) for -708 < x <= 0: no clamp (the caller guarantees the range, see PanelForceModel).
inline double fast_exp_nonpositive(double x) {
    const double t = x * 1.44269504088896338700e+00 + kRoundMagic;  // x / ln2, rounded
    const double n = t - kRoundMagic;
    const double r = (x - n * 6.93147180369123816490e-01) - n * 1.90821492927058770002e-10;
    double p = 1.0 / 479001600.0;
    p = p * r + 1.0 / 39916800.0;
    p = p * r + 1.0 / 3628800.0;
    p = p * r + 1.0 / 362880.0;
    p = p * r + 1.0 / 40320.0;
    p = p * r + 1.0 / 5040.0;
    p = p * r + 1.0 / 720.0;
    p = p * r + 1.0 / 120.0;
    p = p * r + 1.0 / 24.0;
    p = p * r + 1.0 / 6.0;
    p = p * r + 0.5;
    p = p * r + 1.0;
    p = p * r + 1.0;
    // 2^n from the low bits of t: (n + 1023) << 52, n in [-1010, 0].
    const double scale = double_of((bits_of(t) << 52) + (std::uint64_t{1023} << 52));
    return p * scale;
}

}  // namespace detune::plant::detail
