// Two-step sequential least squares (7.39)-(7.40), active-set method
// (firmware/src/math/sequential_lsq.c), against brute-force minimisation.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "detune/sequential_lsq.h"

namespace {

// Brute force for n = 2: step 1 from the exact range of b^T x over the box
// (its corners); step 2 over the segment {b^T x = v*} inside the box: the
// segment is parametrised by one variable, its end points are computed
// exactly, and the convex cost is sampled densely and then refined by golden
// section between the neighbours of the best sample (end points included).
struct Brute {
    double x[2];
    double v_star;
    double cost2;
};

double cost2(const dtn_sls_problem_t& p, const double* x) {
    double c = 0.0;
    for (int i = 0; i < p.n; ++i) c += p.w[i] * p.w[i] * (x[i] - p.x_d[i]) * (x[i] - p.x_d[i]);
    return c;
}

Brute brute2(const dtn_sls_problem_t& p) {
    double vmin = 0.0, vmax = 0.0;
    for (int i = 0; i < 2; ++i) {
        vmin += std::min(p.b[i] * p.lo[i], p.b[i] * p.hi[i]);
        vmax += std::max(p.b[i] * p.lo[i], p.b[i] * p.hi[i]);
    }
    Brute r{};
    r.v_star = std::clamp(p.v, vmin, vmax);
    const int j = std::fabs(p.b[1]) >= std::fabs(p.b[0]) ? 1 : 0;  // solved-for variable
    const int i = 1 - j;
    double a = p.lo[i], b = p.hi[i];
    if (p.b[j] != 0.0) {  // x_j = (v* - b_i x_i) / b_j must lie in [lo_j, hi_j]
        if (p.b[i] != 0.0) {
            const double e1 = (r.v_star - p.b[j] * p.lo[j]) / p.b[i];
            const double e2 = (r.v_star - p.b[j] * p.hi[j]) / p.b[i];
            a = std::max(a, std::min(e1, e2));
            b = std::min(b, std::max(e1, e2));
        }
        b = std::max(a, b);  // rounding at a corner
    }
    auto point = [&](double xi, double* x) {
        x[i] = xi;
        x[j] = (p.b[j] == 0.0) ? std::clamp(p.x_d[j], p.lo[j], p.hi[j])
                               : std::clamp((r.v_star - p.b[i] * xi) / p.b[j], p.lo[j], p.hi[j]);
    };
    auto f = [&](double xi) {
        double x[2];
        point(xi, x);
        return cost2(p, x);
    };
    const int N = 2001;
    int kb = 0;
    for (int k = 1; k < N; ++k) {
        if (f(a + (b - a) * k / (N - 1.0)) < f(a + (b - a) * kb / (N - 1.0))) kb = k;
    }
    double lo = a + (b - a) * std::max(0, kb - 1) / (N - 1.0);
    double hi = a + (b - a) * std::min(N - 1, kb + 1) / (N - 1.0);
    for (int it = 0; it < 200; ++it) {
        const double c = hi - 0.618033988749895 * (hi - lo), d = lo + 0.618033988749895 * (hi - lo);
        if (f(c) < f(d))
            hi = d;
        else
            lo = c;
    }
    double best = 0.5 * (lo + hi);
    for (double e : {a, b}) {
        if (f(e) < f(best)) best = e;
    }
    point(best, r.x);
    r.cost2 = cost2(p, r.x);
    return r;
}

dtn_sls_problem_t random_problem(std::mt19937_64& rng, bool feasible) {
    std::uniform_real_distribution<double> U(-1.0, 1.0);
    dtn_sls_problem_t p{};
    p.n = 2;
    for (;;) {
        for (int i = 0; i < 2; ++i) {
            p.b[i] = U(rng) * 2.0;
            p.w[i] = 0.1 + 2.0 * (U(rng) + 1.0);
            const double a = U(rng) * 2.0, c = U(rng) * 2.0;
            p.lo[i] = std::min(a, c);
            p.hi[i] = std::max(a, c);
            p.x_d[i] = U(rng) * 3.0;  // often outside the box
        }
        double vmin = 0.0, vmax = 0.0;
        for (int i = 0; i < 2; ++i) {
            vmin += std::min(p.b[i] * p.lo[i], p.b[i] * p.hi[i]);
            vmax += std::max(p.b[i] * p.lo[i], p.b[i] * p.hi[i]);
        }
        if (feasible) {
            p.v = vmin + (vmax - vmin) * 0.5 * (U(rng) + 1.0);
        } else {
            p.v = (U(rng) > 0.0) ? vmax + 0.1 + std::fabs(U(rng)) * 3.0 : vmin - 0.1 - std::fabs(U(rng)) * 3.0;
        }
        if (vmax - vmin > 1e-3) return p;
    }
}

}  // namespace

TEST_CASE("sequential LS: argument checks") {
    dtn_sls_problem_t p{};
    p.n = 2;
    p.b[0] = 1.0;
    p.w[0] = p.w[1] = 1.0;
    p.lo[0] = p.lo[1] = -1.0;
    p.hi[0] = p.hi[1] = 1.0;
    dtn_sls_result_t r;
    CHECK(dtn_sls_solve(&p, 10, &r) == DTN_OK);
    CHECK(dtn_sls_solve(nullptr, 10, &r) == DTN_ERR_NULL);
    CHECK(dtn_sls_solve(&p, 0, &r) == DTN_ERR_RANGE);
    dtn_sls_problem_t q = p;
    q.n = 5;
    CHECK(dtn_sls_solve(&q, 10, &r) == DTN_ERR_RANGE);
    q = p;
    q.w[1] = 0.0;
    CHECK(dtn_sls_solve(&q, 10, &r) == DTN_ERR_RANGE);
    q = p;
    q.lo[1] = 2.0;
    CHECK(dtn_sls_solve(&q, 10, &r) == DTN_ERR_ORDER);
    q = p;
    q.v = NAN;
    q.x_d[0] = 3.0;
    CHECK(dtn_sls_solve(&q, 10, &r) == DTN_ERR_INPUT);
    CHECK(r.x[0] == 1.0);  // projection of x_d on the box
    CHECK(std::isfinite(r.x[1]));
}

TEST_CASE("sequential LS: hand-checked cases") {
    dtn_sls_problem_t p{};
    p.n = 2;
    p.b[0] = -1.0;  // head seas: B_e = [-1, 0]
    p.b[1] = 0.0;
    p.w[0] = p.w[1] = 1.0;
    p.lo[0] = -0.5;
    p.hi[0] = 0.5;
    p.lo[1] = -0.2;
    p.hi[1] = 0.2;
    p.v = 0.3;  // du = -0.3 exactly
    dtn_sls_result_t r;
    REQUIRE(dtn_sls_solve(&p, 10, &r) == DTN_OK);
    CHECK(r.x[0] == Approx(-0.3).margin(1e-15));
    CHECK(r.x[1] == 0.0);
    CHECK_FALSE(r.max_iter_hit);
    p.v = 0.8;  // out of reach: du at -0.5, dpsi at its preferred 0
    REQUIRE(dtn_sls_solve(&p, 10, &r) == DTN_OK);
    CHECK(r.x[0] == -0.5);
    CHECK(r.x[1] == 0.0);
    CHECK(r.v_achieved == Approx(0.5).margin(1e-15));
    // Equal weights, b = [1, 1], v = 1: the min-norm split is (0.5, 0.5);
    // with hi[0] = 0.2 the rest goes to x1 = 0.8.
    p.b[0] = 1.0;
    p.b[1] = 1.0;
    p.lo[0] = p.lo[1] = -1.0;
    p.hi[0] = p.hi[1] = 1.0;
    p.v = 1.0;
    REQUIRE(dtn_sls_solve(&p, 10, &r) == DTN_OK);
    CHECK(r.x[0] == Approx(0.5).margin(1e-15));
    CHECK(r.x[1] == Approx(0.5).margin(1e-15));
    p.hi[0] = 0.2;
    REQUIRE(dtn_sls_solve(&p, 10, &r) == DTN_OK);
    CHECK(r.x[0] == Approx(0.2).margin(1e-15));
    CHECK(r.x[1] == Approx(0.8).margin(1e-15));
    CHECK(r.active[0] == 1);
    // Weights: w = (1, 2) -> split du : dpsi = 1/w0^2 : 1/w1^2 = 4 : 1.
    p.hi[0] = 1.0;
    p.w[1] = 2.0;
    REQUIRE(dtn_sls_solve(&p, 10, &r) == DTN_OK);
    CHECK(r.x[0] == Approx(0.8).margin(1e-15));
    CHECK(r.x[1] == Approx(0.2).margin(1e-15));
    // max_iter = 1 cannot finish the second case: flagged, result still in the box.
    p.w[1] = 1.0;
    p.hi[0] = 0.2;
    REQUIRE(dtn_sls_solve(&p, 1, &r) == DTN_OK);
    CHECK(r.max_iter_hit);
    CHECK(r.x[0] <= 0.2);
    CHECK(r.x[0] >= -1.0);
    CHECK(r.x[1] <= 1.0);
    CHECK(r.x[1] >= -1.0);
}

TEST_CASE("sequential LS: random feasible and infeasible problems match brute force") {
    std::mt19937_64 rng(20130101);
    int max_iters = 0;
    for (int k = 0; k < 400; ++k) {
        const bool feasible = (k % 2) == 0;
        const dtn_sls_problem_t p = random_problem(rng, feasible);
        dtn_sls_result_t r;
        REQUIRE(dtn_sls_solve(&p, 10, &r) == DTN_OK);
        REQUIRE_FALSE(r.max_iter_hit);
        max_iters = std::max(max_iters, r.iterations);
        const Brute b = brute2(p);
        INFO("case " << k << " b=(" << p.b[0] << "," << p.b[1] << ") v=" << p.v);
        for (int i = 0; i < 2; ++i) {
            REQUIRE(r.x[i] >= p.lo[i]);
            REQUIRE(r.x[i] <= p.hi[i]);
        }
        // Step 1: the achieved virtual control is the closest attainable one
        // (exact range from the corners; rounding only).
        CHECK(r.v_achieved == Approx(b.v_star).margin(1e-12));
        if (feasible) {
            CHECK(r.v_achieved == Approx(p.v).margin(1e-12));
        }
        // Step 2: no point of the brute force is better. The brute force is
        // exact to its golden-section tolerance (~1e-8 in x, the square root
        // of the double precision of a flat minimum); the costs are O(10).
        CHECK(cost2(p, r.x) <= b.cost2 + 1e-9);
        // The minimiser is unique (strictly convex cost on a convex set).
        CHECK(r.x[0] == Approx(b.x[0]).margin(1e-6));
        CHECK(r.x[1] == Approx(b.x[1]).margin(1e-6));
    }
    // Each iteration adds or drops one of the 4 bounds, and each of the two
    // steps ends with one iteration that only checks the multipliers.
    CHECK(max_iters <= 10);
}

TEST_CASE("sequential LS: n = 4, random, against the KKT conditions") {
    // For n > 2, check optimality by the KKT conditions of step 2 instead of
    // a grid: stationarity on the free variables with one multiplier mu, the
    // right sign of the bound multipliers, and b^T x = clamp(v, range).
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> U(-1.0, 1.0);
    for (int k = 0; k < 300; ++k) {
        dtn_sls_problem_t p{};
        p.n = 4;
        double vmin = 0.0, vmax = 0.0;
        for (int i = 0; i < 4; ++i) {
            p.b[i] = U(rng);
            p.w[i] = 0.2 + (U(rng) + 1.0);
            const double a = U(rng), c = U(rng);
            p.lo[i] = std::min(a, c);
            p.hi[i] = std::max(a, c) + 1e-3;
            p.x_d[i] = 2.0 * U(rng);
            vmin += std::min(p.b[i] * p.lo[i], p.b[i] * p.hi[i]);
            vmax += std::max(p.b[i] * p.lo[i], p.b[i] * p.hi[i]);
        }
        p.v = 3.0 * U(rng);
        dtn_sls_result_t r;
        REQUIRE(dtn_sls_solve(&p, 20, &r) == DTN_OK);
        REQUIRE_FALSE(r.max_iter_hit);
        CHECK(r.v_achieved == Approx(std::clamp(p.v, vmin, vmax)).margin(1e-12));
        // mu from the free variables (strictly inside the box).
        double num = 0.0, den = 0.0;
        for (int i = 0; i < 4; ++i) {
            const bool free = r.x[i] > p.lo[i] && r.x[i] < p.hi[i];
            if (free) {
                num += p.b[i] * p.w[i] * p.w[i] * (r.x[i] - p.x_d[i]);
                den += p.b[i] * p.b[i];
            }
        }
        const double mu = den > 0.0 ? -num / den : 0.0;
        for (int i = 0; i < 4; ++i) {
            const double g = p.w[i] * p.w[i] * (r.x[i] - p.x_d[i]) + mu * p.b[i];
            if (r.x[i] > p.lo[i] && r.x[i] < p.hi[i]) {
                CHECK(g == Approx(0.0).margin(1e-9));
            } else if (den > 0.0 && std::fabs(r.v_achieved - p.v) < 1e-12) {
                // At a bound: moving inwards must not decrease the Lagrangian.
                if (r.x[i] == p.lo[i] && p.lo[i] < p.hi[i]) CHECK(g >= -1e-9);
                if (r.x[i] == p.hi[i] && p.lo[i] < p.hi[i]) CHECK(g <= 1e-9);
            }
        }
    }
}
