#include "detune/plant/panel_forces.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "detune/plant/angle.hpp"
#include "fast_math.hpp"
#include "require.hpp"

namespace detune::plant {

void PanelForceOptions::validate() const {
  detail::require(quadrature == PanelQuadrature::linear ||
                      quadrature == PanelQuadrature::corner_points,
                  "PanelForceOptions.quadrature", "unknown quadrature",
                  static_cast<double>(quadrature));
  detail::require(waterline_refinement >= 0 && waterline_refinement <= 50,
                  "PanelForceOptions.waterline_refinement", "must be in [0, 50]",
                  waterline_refinement);
  detail::require_positive("PanelForceOptions.water_density", water_density);
}

namespace {

// Contribution of a wet triangle (P1, P2, P3) with Psi/rho values (q1, q2, q3) and outward
// area vector n: force sum(q)/3 n; moment (1/12)(sum q_i P_i + sum(q) sum(P)) x n for the
// linear interpolant (exact for linear Psi), (1/3) sum q_i P_i x n for the corner-point rule.
inline void add_triangle(const Eigen::Vector3d& p1, const Eigen::Vector3d& p2,
                         const Eigen::Vector3d& p3, double q1, double q2, double q3,
                         bool linear, Vector6d& acc) {
  const Eigen::Vector3d n = 0.5 * (p2 - p1).cross(p3 - p1);
  const double qs = q1 + q2 + q3;
  acc.head<3>() += (qs / 3.0) * n;
  const Eigen::Vector3d qp = q1 * p1 + q2 * p2 + q3 * p3;
  if (linear)
    acc.tail<3>() += ((qp + qs * (p1 + p2 + p3)) / 12.0).cross(n);
  else
    acc.tail<3>() += (qp / 3.0).cross(n);
}

}  // namespace

PanelForceModel::PanelForceModel(const Mesh& mesh, const WaveField& waves,
                                 const PanelForceOptions& options)
    : waves_(waves), opt_(options), g_(waves.gravity()) {
  opt_.validate();
  if (mesh.vertices.empty() || mesh.faces.empty())
    throw std::invalid_argument(mesh.source + ": PanelForceModel needs a non-empty mesh");
  const std::size_t nv = mesh.vertices.size();
  tri_ = mesh.triangles();
  xb_.resize(nv);
  yb_.resize(nv);
  zb_.resize(nv);
  for (std::size_t i = 0; i < nv; ++i) {
    xb_[i] = mesh.vertices[i].x();
    yb_[i] = mesh.vertices[i].y();
    zb_[i] = mesh.vertices[i].z();
  }
  for (int k = 0; k < 3; ++k) {
    gf_[k].assign(nv, 0.0);
    gm_[k].assign(nv, 0.0);
  }
  const bool linear = opt_.quadrature == PanelQuadrature::linear;
  tri_area_.reserve(tri_.size());
  for (const auto& t : tri_) {
    const Eigen::Vector3d& a = mesh.vertices[t[0]];
    const Eigen::Vector3d& b = mesh.vertices[t[1]];
    const Eigen::Vector3d& c = mesh.vertices[t[2]];
    const Eigen::Vector3d n = 0.5 * (b - a).cross(c - a);
    tri_area_.push_back(n);
    const Eigen::Vector3d sum = a + b + c;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d& r = mesh.vertices[t[k]];
      const Eigen::Vector3d m = linear ? Eigen::Vector3d(((r + sum) / 12.0).cross(n))
                                       : Eigen::Vector3d((r / 3.0).cross(n));
      for (int d = 0; d < 3; ++d) {
        gf_[d][t[k]] += n[d] / 3.0;
        gm_[d][t[k]] += m[d];
      }
    }
  }
  depth_.assign(nv, 0.0);
  imm_.assign(nv, 0.0);
  head_.assign(nv, 0.0);
  pd_.assign(nv, 0.0);
  partial_list_.assign(tri_.size(), 0);
}

void PanelForceModel::vertex_pass(const Eigen::Vector3d& pn, const Eigen::Matrix3d& R,
                                  double t) const {
  const int n = static_cast<int>(xb_.size());
  const double* __restrict x = xb_.data();
  const double* __restrict y = yb_.data();
  const double* __restrict z = zb_.data();
  double* __restrict dep = depth_.data();
  double* __restrict imm = imm_.data();
  double* __restrict head = head_.data();
  const double g = g_;
  const double r20 = R(2, 0), r21 = R(2, 1), r22 = R(2, 2), pz = pn.z();
  const auto& comps = waves_.components();
  auto phase_coefficients = [&](const WaveComponent& c, double& c0, double& cx, double& cy,
                                double& cz) {
    const double cb = std::cos(c.direction), sb = std::sin(c.direction);
    // theta = w t + alpha - k (cos b N + sin b E), N/E = rows 0/1 of R r + pn.
    cx = -c.k * (cb * R(0, 0) + sb * R(1, 0));
    cy = -c.k * (cb * R(0, 1) + sb * R(1, 1));
    cz = -c.k * (cb * R(0, 2) + sb * R(1, 2));
    // Reduce the large, time-growing part exactly once; the per-vertex part stays small.
    c0 = std::fmod(c.omega * t + c.phase - c.k * (cb * pn.x() + sb * pn.y()), 2.0 * kPi);
  };
  if (comps.empty()) {
    for (int v = 0; v < n; ++v) {
      const double d = r20 * x[v] + r21 * y[v] + r22 * z[v] + pz;
      dep[v] = d;
      imm[v] = d;
      head[v] = g * d;
    }
  } else if (comps.size() == 1) {
    const WaveComponent& c = comps[0];
    double c0, cx, cy, cz;
    phase_coefficients(c, c0, cx, cy, cz);
    const double a = c.amplitude, mk = -c.k;
    for (int v = 0; v < n; ++v) {
      const double d = r20 * x[v] + r21 * y[v] + r22 * z[v] + pz;
      const double th = c0 + cx * x[v] + cy * y[v] + cz * z[v];
      const double ac = a * detail::fast_cos(th);
      const double e = detail::fast_exp_nonpositive(mk * (d > 0.0 ? d : 0.0));
      dep[v] = d;
      imm[v] = d + ac;                // depth below the instantaneous surface
      head[v] = g * (d + e * ac);     // (3.18)
    }
  } else {
    double* __restrict pd = pd_.data();
    for (int v = 0; v < n; ++v) {
      dep[v] = r20 * x[v] + r21 * y[v] + r22 * z[v] + pz;
      imm[v] = dep[v];
      pd[v] = 0.0;
    }
    for (const WaveComponent& c : comps) {
      double c0, cx, cy, cz;
      phase_coefficients(c, c0, cx, cy, cz);
      const double a = c.amplitude, mk = -c.k;
      for (int v = 0; v < n; ++v) {
        const double d = dep[v];
        const double ac = a * detail::fast_cos(c0 + cx * x[v] + cy * y[v] + cz * z[v]);
        imm[v] += ac;
        pd[v] += detail::fast_exp_nonpositive(mk * (d > 0.0 ? d : 0.0)) * ac;
      }
    }
    for (int v = 0; v < n; ++v) head[v] = g * (dep[v] + pd[v]);
  }
}

void PanelForceModel::crossing(int i, int j, const Eigen::Vector3d& pn, const Eigen::Matrix3d& R,
                               double t, Eigen::Vector3d& xout, double& hout) const {
  const Eigen::Vector3d ri(xb_[i], yb_[i], zb_[i]);
  const Eigen::Vector3d rj(xb_[j], yb_[j], zb_[j]);
  const double hi = imm_[i], hj = imm_[j];  // hi > 0 >= hj
  double s = hi / (hi - hj);
  if (opt_.waterline_refinement == 0) {
    xout = ri + s * (rj - ri);
    hout = head_[i] + s * (head_[j] - head_[i]);
    return;
  }
  // Regula falsi on f(s) = NED depth + elevation along the edge, bracket [lo, hi].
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
  xout = ri + s * (rj - ri);
  const Eigen::Vector3d pnx = R * xout + pn;
  hout = waves_.pressure_over_rho(t, pnx.x(), pnx.y(), pnx.z());
}

void PanelForceModel::clip_partial(int k, const Eigen::Vector3d& pn, const Eigen::Matrix3d& R,
                                   double t, Vector6d& acc) const {
  const auto& tr = tri_[k];
  const bool linear = opt_.quadrature == PanelQuadrature::linear;
  int v[3] = {tr[0], tr[1], tr[2]};
  bool w[3] = {imm_[v[0]] > 0.0, imm_[v[1]] > 0.0, imm_[v[2]] > 0.0};
  const int nwet = w[0] + w[1] + w[2];
  // Rotate (keeping the orientation) so that v0 is wet and, for two wet corners, v1 is too.
  for (int r = 0; r < 3; ++r) {
    const bool ok = nwet == 1 ? w[0] : (w[0] && w[1]);
    if (ok) break;
    std::rotate(v, v + 1, v + 3);
    std::rotate(w, w + 1, w + 3);
  }
  auto P = [&](int i) { return Eigen::Vector3d(xb_[i], yb_[i], zb_[i]); };
  // Remove what the per-vertex sums counted for the wet corners as if the panel were wet.
  const Eigen::Vector3d& n = tri_area_[k];
  const Eigen::Vector3d sum = P(tr[0]) + P(tr[1]) + P(tr[2]);
  for (int i = 0; i < nwet; ++i) {
    const double q = head_[v[i]];
    const Eigen::Vector3d r = P(v[i]);
    acc.head<3>() -= (q / 3.0) * n;
    acc.tail<3>() -= linear ? Eigen::Vector3d((q * (r + sum) / 12.0).cross(n))
                            : Eigen::Vector3d((q * r / 3.0).cross(n));
  }
  Eigen::Vector3d xa, xb;
  double qa, qb;
  if (nwet == 1) {  // wet triangle v0, X01, X02
    crossing(v[0], v[1], pn, R, t, xa, qa);
    crossing(v[0], v[2], pn, R, t, xb, qb);
    add_triangle(P(v[0]), xa, xb, head_[v[0]], qa, qb, linear, acc);
  } else {  // wet quad v0, v1, X12, X02 -> two triangles
    crossing(v[1], v[2], pn, R, t, xa, qa);
    crossing(v[0], v[2], pn, R, t, xb, qb);
    add_triangle(P(v[0]), P(v[1]), xa, head_[v[0]], head_[v[1]], qa, linear, acc);
    add_triangle(P(v[0]), xa, xb, head_[v[0]], qa, qb, linear, acc);
  }
}

const Vector6d& PanelForceModel::evaluate(const Eigen::Vector3d& pn, const Eigen::Matrix3d& R,
                                          double t) const {
  vertex_pass(pn, R, t);
  // Fully wet panels: sum over wet vertices of Psi/rho times the precomputed weights (two
  // interleaved partial sums per component, in a fixed order).
  const int nv = static_cast<int>(xb_.size());
  const double* __restrict imm = imm_.data();
  const double* __restrict head = head_.data();
  double s[6][2] = {};
  int v = 0;
  for (; v + 1 < nv; v += 2) {
    const double q0 = imm[v] > 0.0 ? head[v] : 0.0;
    const double q1 = imm[v + 1] > 0.0 ? head[v + 1] : 0.0;
    for (int d = 0; d < 3; ++d) {
      s[d][0] += q0 * gf_[d][v];
      s[d][1] += q1 * gf_[d][v + 1];
      s[3 + d][0] += q0 * gm_[d][v];
      s[3 + d][1] += q1 * gm_[d][v + 1];
    }
  }
  if (v < nv) {
    const double q0 = imm[v] > 0.0 ? head[v] : 0.0;
    for (int d = 0; d < 3; ++d) {
      s[d][0] += q0 * gf_[d][v];
      s[3 + d][0] += q0 * gm_[d][v];
    }
  }
  Vector6d acc;
  for (int d = 0; d < 6; ++d) acc[d] = s[d][0] + s[d][1];
  // Classify the panels; cut the partially wet ones.
  int full = 0, np = 0;
  const int nt = static_cast<int>(tri_.size());
  for (int k = 0; k < nt; ++k) {
    const auto& tr = tri_[k];
    const int m = (imm[tr[0]] > 0.0) | ((imm[tr[1]] > 0.0) << 1) | ((imm[tr[2]] > 0.0) << 2);
    full += m == 7;
    partial_list_[np] = k;
    np += (m != 0) & (m != 7);
  }
  for (int i = 0; i < np; ++i) clip_partial(partial_list_[i], pn, R, t, acc);
  wetted_ = full + np;
  partial_ = np;
  k_ = opt_.water_density * acc;
  return k_;
}

}  // namespace detune::plant
