#include "detune/plant/panel_forces.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "detune/plant/angle.hpp"
#include "fast_math.hpp"
#include "require.hpp"

namespace detune::plant {

void PanelForceOptions::validate() const {
    detail::require(quadrature == PanelQuadrature::linear || quadrature == PanelQuadrature::corner_points,
                    "PanelForceOptions.quadrature", "unknown quadrature", static_cast<double>(quadrature));
    detail::require(waterline_refinement >= 0 && waterline_refinement <= 50, "PanelForceOptions.waterline_refinement",
                    "must be in [0, 50]", waterline_refinement);
    detail::require_positive("PanelForceOptions.water_density", water_density);
}

PanelForceModel::PanelForceModel(const Mesh& mesh, const WaveField& waves, const PanelForceOptions& options)
    : waves_(waves), opt_(options), g_(waves.gravity()) {
    opt_.validate();
    if (mesh.vertices.empty() || mesh.faces.empty())
        throw std::invalid_argument(mesh.source + ": PanelForceModel needs a non-empty mesh");
    // Vertices renumbered side by side (port, starboard) and from the keel up, so that a chunk of 8
    // consecutive vertices lies at about one height on one side: the vertex loop skips chunks that
    // are certainly dry. Padded with copies of the last vertex (no panel, zero weights) to a
    // multiple of 8.
    nv_ = static_cast<int>(mesh.vertices.size());
    std::vector<int> order(nv_);
    for (int i = 0; i < nv_; ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
        const Eigen::Vector3d &p = mesh.vertices[a], &q = mesh.vertices[b];
        if ((p.y() > 0.0) != (q.y() > 0.0)) return p.y() <= 0.0;
        if (p.z() != q.z()) return p.z() > q.z();
        return p.x() < q.x();
    });
    std::vector<int> rank(nv_);
    for (int i = 0; i < nv_; ++i) rank[order[i]] = i;
    std::vector<Eigen::Vector3d> verts(nv_);
    for (int i = 0; i < nv_; ++i) verts[i] = mesh.vertices[order[i]];
    tri_ = mesh.triangles();
    for (auto& t : tri_)
        for (int& i : t) i = rank[i];
    const std::size_t nv = static_cast<std::size_t>((nv_ + 7) / 8 * 8);
    xb_.resize(nv);
    yb_.resize(nv);
    zb_.resize(nv);
    for (std::size_t i = 0; i < nv; ++i) {
        const Eigen::Vector3d& v = verts[std::min<std::size_t>(i, nv_ - 1)];
        xb_[i] = v.x();
        yb_[i] = v.y();
        zb_[i] = v.z();
    }
    weights_.assign(8 * nv, 0.0);
    r_max_ = 0.0;
    for (const auto& v : verts) r_max_ = std::max(r_max_, v.norm());
    build_bounds();
    const bool linear = opt_.quadrature == PanelQuadrature::linear;
    tri_area_.reserve(tri_.size());
    for (const auto& t : tri_) {
        const Eigen::Vector3d& a = verts[t[0]];
        const Eigen::Vector3d& b = verts[t[1]];
        const Eigen::Vector3d& c = verts[t[2]];
        const Eigen::Vector3d n = 0.5 * (b - a).cross(c - a);
        tri_area_.push_back(n);
        const Eigen::Vector3d sum = a + b + c;
        for (int k = 0; k < 3; ++k) {
            const Eigen::Vector3d& r = verts[t[k]];
            const Eigen::Vector3d m =
                linear ? Eigen::Vector3d(((r + sum) / 12.0).cross(n)) : Eigen::Vector3d((r / 3.0).cross(n));
            for (int d = 0; d < 3; ++d) {
                weights_[8 * t[k] + d] += n[d] / 3.0;
                weights_[8 * t[k] + 3 + d] += m[d];
            }
        }
    }
    k_max_ = 0.0;
    amplitude_sum_ = 0.0;
    for (const auto& c : waves_.components()) {
        k_max_ = std::max(k_max_, c.k);
        amplitude_sum_ += c.amplitude;
    }
    // The refined waterline can leave the linear band only by rounding: widen it a little.
    amplitude_sum_ = amplitude_sum_ * (1.0 + 1e-9) + 1e-9;
    depth_.assign(nv, 0.0);
    imm_.assign(nv, 0.0);
    head_.assign(nv, 0.0);
    pd_.assign(nv, 0.0);
    wet_.assign(nv, 0);
    lazy_.assign(nv, 0);
    partial_list_.assign(tri_.size(), 0);
}

namespace {

// The vertex loops, as functions with restrict-qualified parameters so that GCC vectorises them
// without run-time alias checks. Each is compiled twice, for AVX2 and for the x86-64 baseline
// (SSE2), and picked at load time: the same IEEE operations in the same order (no FMA: AVX2 does
// not enable it, and ISO C++ mode does not contract), so both give bit-identical results and
// runs stay reproducible across machines; AVX2 only makes the vectors twice as wide.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define DETUNE_VERTEX_LOOP __attribute__((target_clones("avx2", "default")))
#else
#define DETUNE_VERTEX_LOOP
#endif
struct Plane {
    double r20, r21, r22, pz;  // NED depth = r2 . r + pz
};
using Phase = detail::WavePhase;

DETUNE_VERTEX_LOOP void depth_only(int n, const double* __restrict x, const double* __restrict y,
                                   const double* __restrict z, Plane p, double g, double* __restrict dep,
                                   double* __restrict imm, double* __restrict head) {
    for (int v = 0; v < n; ++v) {
        const double d = p.r20 * x[v] + p.r21 * y[v] + p.r22 * z[v] + p.pz;
        dep[v] = d;
        imm[v] = d;
        head[v] = g * d;
    }
}

DETUNE_VERTEX_LOOP void one_component(int n, const double* __restrict x, const double* __restrict y,
                                      const double* __restrict z, Plane p, Phase f, double a, double mk, double g,
                                      double band, double* __restrict dep, double* __restrict imm,
                                      double* __restrict head, std::uint8_t* __restrict lazy) {
    // n is a multiple of 8. A chunk of 8 vertices all deeper than -band (above the highest
    // possible crest) is certainly dry: it gets only its depth and an immersion < 0, and is
    // marked lazy; clip_partial() completes such a vertex (resolve_lazy()) if a cut panel needs it.
    for (int c = 0; c < n; c += 8) {
        double d[8];
        for (int l = 0; l < 8; ++l) d[l] = p.r20 * x[c + l] + p.r21 * y[c + l] + p.r22 * z[c + l] + p.pz;
        bool dry = true;
        for (int l = 0; l < 8; ++l) dry &= d[l] < -band;
        if (dry) {
            for (int l = 0; l < 8; ++l) {
                dep[c + l] = d[l];
                imm[c + l] = d[l] + band;  // < 0
                head[c + l] = 0.0;
                lazy[c + l] = 1;
            }
            continue;
        }
        bool above = true;  // all above the mean surface: the decay factor is exp(0) = 1
        for (int l = 0; l < 8; ++l) above &= d[l] <= 0.0;
        if (above) {
            for (int l = 0; l < 8; ++l) {
                const int v = c + l;
                const double ac = a * detail::fast_cos(f.c0 + f.cx * x[v] + f.cy * y[v] + f.cz * z[v]);
                dep[v] = d[l];
                imm[v] = d[l] + ac;
                head[v] = g * (d[l] + 1.0 * ac);  // exactly what the general branch computes
                lazy[v] = 0;
            }
            continue;
        }
        for (int l = 0; l < 8; ++l) {
            const int v = c + l;
            const double th = f.c0 + f.cx * x[v] + f.cy * y[v] + f.cz * z[v];
            const double ac = a * detail::fast_cos(th);
            const double e = detail::fast_exp_nonpositive(mk * detail::nonnegative_part(d[l]));
            dep[v] = d[l];
            imm[v] = d[l] + ac;             // depth below the instantaneous surface
            head[v] = g * (d[l] + e * ac);  // (3.18)
            lazy[v] = 0;
        }
    }
}

DETUNE_VERTEX_LOOP void add_component(int n, const double* __restrict x, const double* __restrict y,
                                      const double* __restrict z, Phase f, double a, double mk,
                                      const double* __restrict dep, double* __restrict imm, double* __restrict pd) {
    for (int v = 0; v < n; ++v) {
        const double ac = a * detail::fast_cos(f.c0 + f.cx * x[v] + f.cy * y[v] + f.cz * z[v]);
        imm[v] += ac;
        pd[v] += detail::fast_exp_nonpositive(mk * detail::nonnegative_part(dep[v])) * ac;
    }
}

}  // namespace

void PanelForceModel::vertex_pass(const Eigen::Vector3d& pn, const Eigen::Matrix3d& R, double t) const {
    const int n = static_cast<int>(xb_.size());
    const Plane plane{R(2, 0), R(2, 1), R(2, 2), pn.z()};
    const auto& comps = waves_.components();
    auto phase = [&](const WaveComponent& c) {
        const double cb = std::cos(c.direction), sb = std::sin(c.direction);
        // theta = w t + alpha - k (cos b N + sin b E), N/E = rows 0/1 of R r + pn; the large,
        // time-growing part is reduced exactly once, the per-vertex part stays small.
        return Phase{std::fmod(c.omega * t + c.phase - c.k * (cb * pn.x() + sb * pn.y()), 2.0 * kPi),
                     -c.k * (cb * R(0, 0) + sb * R(1, 0)), -c.k * (cb * R(0, 1) + sb * R(1, 1)),
                     -c.k * (cb * R(0, 2) + sb * R(1, 2))};
    };
    // fast_exp_nonpositive needs its argument above -708: -k max(z, 0) >= -k (|pz| + r_max).
    const bool exp_in_range = k_max_ * (std::abs(pn.z()) + r_max_) < 700.0;
    lazy_active_ = false;
    if (comps.empty()) {
        depth_only(n, xb_.data(), yb_.data(), zb_.data(), plane, g_, depth_.data(), imm_.data(), head_.data());
    } else if (comps.size() == 1 && exp_in_range) {
        const WaveComponent& c = comps[0];
        phase1_ = phase(c);
        one_component(n, xb_.data(), yb_.data(), zb_.data(), plane, phase1_, c.amplitude, -c.k, g_, amplitude_sum_,
                      depth_.data(), imm_.data(), head_.data(), lazy_.data());
        lazy_active_ = true;
        return;
    } else {
        depth_only(n, xb_.data(), yb_.data(), zb_.data(), plane, g_, depth_.data(), imm_.data(), head_.data());
        std::fill(pd_.begin(), pd_.end(), 0.0);
        for (const WaveComponent& c : comps) {
            if (exp_in_range) {
                add_component(n, xb_.data(), yb_.data(), zb_.data(), phase(c), c.amplitude, -c.k, depth_.data(),
                              imm_.data(), pd_.data());
            } else {  // a hull hundreds of metres down (or very short waves): the libm path
                const Phase f = phase(c);
                for (int v = 0; v < n; ++v) {
                    const double ac = c.amplitude * std::cos(f.c0 + f.cx * xb_[v] + f.cy * yb_[v] + f.cz * zb_[v]);
                    imm_[v] += ac;
                    pd_[v] += std::exp(-c.k * std::max(depth_[v], 0.0)) * ac;
                }
            }
        }
        for (int v = 0; v < n; ++v) head_[v] = g_ * (depth_[v] + pd_[v]);
    }
}

void PanelForceModel::resolve_lazy(int j) const {
    // A certainly-dry vertex skipped by the vertex loop: the same operations as one_component().
    const WaveComponent& c = waves_.components()[0];
    const Phase& f = phase1_;
    const double d = depth_[j];
    const double th = f.c0 + f.cx * xb_[j] + f.cy * yb_[j] + f.cz * zb_[j];
    const double ac = c.amplitude * detail::fast_cos(th);
    const double e = detail::fast_exp_nonpositive(-c.k * detail::nonnegative_part(d));
    imm_[j] = d + ac;
    head_[j] = g_ * (d + e * ac);
    lazy_[j] = 0;
}

void PanelForceModel::crossing(int i, int j, const Eigen::Vector3d& pn, const Eigen::Matrix3d& R, double t,
                               double& s_out, double& q_out) const {
    const double hi = imm_[i], hj = imm_[j];  // hi > 0 >= hj
    double s = hi / (hi - hj);
    if (opt_.waterline_refinement == 0) {
        s_out = s;
        q_out = head_[i] + s * (head_[j] - head_[i]);
        return;
    }
    // Regula falsi on f(s) = NED depth + elevation along the edge, bracket [lo, hi].
    const Eigen::Vector3d ri(xb_[i], yb_[i], zb_[i]);
    const Eigen::Vector3d rj(xb_[j], yb_[j], zb_[j]);
    double s_lo = 0.0, f_lo = hi, s_hi = 1.0, f_hi = hj;
    for (int it = 0; it < opt_.waterline_refinement; ++it) {
        const Eigen::Vector3d pnx = R * (ri + s * (rj - ri)) + pn;
        const double f = pnx.z() + waves_.elevation(t, pnx.x(), pnx.y());
        if (f > 0.0) {
            s_lo = s;
            f_lo = f;
        } else {
            s_hi = s;
            f_hi = f;
        }
        if (f_lo == f_hi) break;
        s = s_lo + (s_hi - s_lo) * f_lo / (f_lo - f_hi);
    }
    s_out = s;
    const Eigen::Vector3d pnx = R * (ri + s * (rj - ri)) + pn;
    q_out = waves_.pressure_over_rho(t, pnx.x(), pnx.y(), pnx.z());
}

void PanelForceModel::clip_partial(int k, const Eigen::Vector3d& pn, const Eigen::Matrix3d& R, double t,
                                   Vector6d& acc) const {
    const auto& tr = tri_[k];
    const bool linear = opt_.quadrature == PanelQuadrature::linear;
    const int m = wet_[tr[0]] | (wet_[tr[1]] << 1) | (wet_[tr[2]] << 2);  // 1..6
    // Rotation (keeping the orientation) that puts the single wet corner first, or the single
    // dry corner last: m = 1, 3 -> 0; 2, 6 -> 1; 4, 5 -> 2.
    static constexpr int kStart[8] = {0, 0, 1, 0, 2, 2, 1, 0};
    const int r0 = kStart[m];
    const int nwet = (m & 1) + ((m >> 1) & 1) + ((m >> 2) & 1);
    const int v[3] = {tr[r0], tr[(r0 + 1) % 3], tr[(r0 + 2) % 3]};
    if (lazy_active_)
        for (int i = nwet; i < 3; ++i)
            if (lazy_[v[i]]) resolve_lazy(v[i]);
    const Eigen::Vector3d P[3] = {Eigen::Vector3d(xb_[v[0]], yb_[v[0]], zb_[v[0]]),
                                  Eigen::Vector3d(xb_[v[1]], yb_[v[1]], zb_[v[1]]),
                                  Eigen::Vector3d(xb_[v[2]], yb_[v[2]], zb_[v[2]])};
    const double q[3] = {head_[v[0]], head_[v[1]], head_[v[2]]};
    const Eigen::Vector3d S = P[0] + P[1] + P[2];
    // Every wet sub-triangle has its corners on the panel's edges, so its area vector is a
    // multiple alpha of the panel's n: the force is F n and the moment Mv x n, accumulated here.
    double F = 0.0;
    Eigen::Vector3d Mv = Eigen::Vector3d::Zero();
    auto wet_part = [&](const Eigen::Vector3d& p1, const Eigen::Vector3d& p2, const Eigen::Vector3d& p3, double q1,
                        double q2, double q3, double alpha) {
        const double qs = q1 + q2 + q3;
        const Eigen::Vector3d qp = q1 * p1 + q2 * p2 + q3 * p3;
        F += alpha * qs / 3.0;
        Mv += linear ? Eigen::Vector3d(alpha * (qp + qs * (p1 + p2 + p3)) / 12.0) : Eigen::Vector3d(alpha * qp / 3.0);
    };
    // Remove what the per-vertex sums counted for the wet corners as if the panel were wet.
    for (int i = 0; i < nwet; ++i) {
        F -= q[i] / 3.0;
        Mv -= linear ? Eigen::Vector3d(q[i] * (P[i] + S) / 12.0) : Eigen::Vector3d(q[i] * P[i] / 3.0);
    }
    double sa, sb, qa, qb;
    if (nwet == 1) {  // wet triangle v0, X01, X02: alpha = s01 s02
        crossing(v[0], v[1], pn, R, t, sa, qa);
        crossing(v[0], v[2], pn, R, t, sb, qb);
        wet_part(P[0], P[0] + sa * (P[1] - P[0]), P[0] + sb * (P[2] - P[0]), q[0], qa, qb, sa * sb);
    } else {  // wet quad v0, v1, X12, X02: alphas s12 and s02 (1 - s12)
        crossing(v[1], v[2], pn, R, t, sa, qa);
        crossing(v[0], v[2], pn, R, t, sb, qb);
        const Eigen::Vector3d xa = P[1] + sa * (P[2] - P[1]);
        wet_part(P[0], P[1], xa, q[0], q[1], qa, sa);
        wet_part(P[0], xa, P[0] + sb * (P[2] - P[0]), q[0], qa, qb, sb * (1.0 - sa));
    }
    const Eigen::Vector3d& n = tri_area_[k];
    acc.head<3>() += F * n;
    acc.tail<3>() += Mv.cross(n);
}

namespace {

// Sum over wet vertices (h > 0) of Psi/rho times the six per-vertex weights (interleaved), in a
// fixed order; also writes the wet flags.
DETUNE_VERTEX_LOOP void wet_sums(int n, const double* __restrict imm, const double* __restrict head,
                                 const double* __restrict w, std::uint8_t* __restrict wet, double* __restrict out) {
    // Weights padded to 8 per vertex so that the running sums fill whole vectors; two sets (even
    // and odd vertices, n is even) halve the dependency chain; a fixed order, so deterministic.
    // The wet mask is applied with an integer AND (no branch).
    double se[8] = {}, so[8] = {};
    for (int v = 0; v < n; v += 2) {
        const std::uint64_t m0 = std::uint64_t{0} - static_cast<std::uint64_t>(imm[v] > 0.0);
        const std::uint64_t m1 = std::uint64_t{0} - static_cast<std::uint64_t>(imm[v + 1] > 0.0);
        wet[v] = static_cast<std::uint8_t>(m0 & 1u);
        wet[v + 1] = static_cast<std::uint8_t>(m1 & 1u);
        const double q0 = detail::double_of(detail::bits_of(head[v]) & m0);
        const double q1 = detail::double_of(detail::bits_of(head[v + 1]) & m1);
        for (int d = 0; d < 8; ++d) se[d] += q0 * w[8 * v + d];
        for (int d = 0; d < 8; ++d) so[d] += q1 * w[8 * v + 8 + d];
    }
    for (int d = 0; d < 6; ++d) out[d] = se[d] + so[d];
}

}  // namespace

namespace {

// Per triangle: 2 = certainly wet (its bounding sphere lies deeper than the largest elevation),
// 0 = certainly dry, 1 = near the surface (to be tested corner by corner).
DETUNE_VERTEX_LOOP void band_codes(int nt, const float* __restrict cx, const float* __restrict cy,
                                   const float* __restrict cz, const float* __restrict rad, float r20, float r21,
                                   float r22, float pz, float band, std::uint8_t* __restrict code) {
    // Single precision (8 lanes with AVX2, half the memory): only the choice of candidates depends
    // on it, and the radii carry a margin larger than the rounding of s (see build_bounds()).
    for (int k = 0; k < nt; ++k) {
        const float s = r20 * cx[k] + r21 * cy[k] + r22 * cz[k] + pz;
        code[k] = static_cast<std::uint8_t>((s - rad[k] > band) + (s + rad[k] >= -band));
    }
}

}  // namespace

int PanelForceModel::find_partial(const Eigen::Vector3d& pn, const Eigen::Matrix3d& R, int& full) const {
    const int nt = static_cast<int>(tri_.size());
    band_codes(nt, tcx_.data(), tcy_.data(), tcz_.data(), trad_.data(), static_cast<float>(R(2, 0)),
               static_cast<float>(R(2, 1)), static_cast<float>(R(2, 2)), static_cast<float>(pn.z()),
               static_cast<float>(amplitude_sum_), code_.data());
    // Codes are 0, 1 or 2: bit 1 = certainly wet, bit 0 = candidate; scan 8 at a time (code_ is
    // padded to a multiple of 8 with zeros).
    const std::uint8_t* code = code_.data();
    int* cand = partial_list_.data();
    int nc = 0, nf = 0;
    for (int k = 0; k < nt; k += 8) {
        std::uint64_t w;
        std::memcpy(&w, code + k, 8);
        // Number of bytes equal to 2: sum the bytes of (w >> 1) & 0x01.. with a multiply (no POPCNT
        // on the x86-64 baseline).
        nf += static_cast<int>((((w >> 1) & 0x0101010101010101ull) * 0x0101010101010101ull) >> 56);
        std::uint64_t c = w & 0x0101010101010101ull;
        while (c) {
            cand[nc++] = k + (__builtin_ctzll(c) >> 3);
            c &= c - 1;
        }
    }
    // The candidates, corner by corner (the list is rewritten in place: np <= i).
    const std::uint8_t* wet = wet_.data();
    int np = 0;
    for (int i = 0; i < nc; ++i) {
        const int k = cand[i];
        const auto& t = tri_[k];
        const int m = wet[t[0]] | (wet[t[1]] << 1) | (wet[t[2]] << 2);
        nf += m == 7;
        cand[np] = k;
        np += (m != 0) & (m != 7);
    }
    full = nf;
    return np;
}

void PanelForceModel::build_bounds() {
    // Bounding sphere of each triangle: centroid and the largest corner distance (plus a rounding
    // margin), so that |NED depth - depth of the centre| <= radius for any attitude. Needs r_max_.
    const int nt = static_cast<int>(tri_.size());
    tcx_.resize(nt);
    tcy_.resize(nt);
    tcz_.resize(nt);
    trad_.resize(nt);
    code_.assign((nt + 7) / 8 * 8, 0);
    for (int k = 0; k < nt; ++k) {
        Eigen::Vector3d v[3];
        for (int i = 0; i < 3; ++i) v[i] = Eigen::Vector3d(xb_[tri_[k][i]], yb_[tri_[k][i]], zb_[tri_[k][i]]);
        const Eigen::Vector3d c = (v[0] + v[1] + v[2]) / 3.0;
        double r = 0.0;
        for (const auto& q : v) r = std::max(r, (q - c).norm());
        tcx_[k] = static_cast<float>(c.x());
        tcy_[k] = static_cast<float>(c.y());
        tcz_[k] = static_cast<float>(c.z());
        // The float test s = r2 . c + pz is off by at most ~4 ulp(|c| + |pz|) plus the rounding of c
        // and r2: 1e-5 of the hull size covers it with a wide margin.
        trad_[k] = static_cast<float>(r + 1e-5 * (r_max_ + 1.0) + 1e-3);
    }
}

const Vector6d& PanelForceModel::evaluate(const Eigen::Vector3d& pn, const Eigen::Matrix3d& R, double t) const {
    vertex_pass(pn, R, t);
    // Fully wet panels through the per-vertex sums; then the cut panels corrected one by one.
    Vector6d acc;
    wet_sums(static_cast<int>(xb_.size()), imm_.data(), head_.data(), weights_.data(), wet_.data(), acc.data());
    int full = 0;
    const int np = find_partial(pn, R, full);
    for (int i = 0; i < np; ++i) clip_partial(partial_list_[i], pn, R, t, acc);
    wetted_ = full + np;
    partial_ = np;
    k_ = opt_.water_density * acc;
    return k_;
}

}  // namespace detune::plant
