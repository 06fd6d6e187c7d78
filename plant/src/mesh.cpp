#include "detune/plant/mesh.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

namespace detune::plant {

// ---------------------------------------------------------------------------------- frame
MeshFrame MeshFrame::z_up(const Eigen::Vector3d& origin) {
  MeshFrame f;
  f.origin = origin;
  return f;
}

MeshFrame MeshFrame::body() {
  MeshFrame f;
  f.axes.setIdentity();
  return f;
}

void MeshFrame::validate() const {
  const Eigen::Matrix3d d = axes * axes.transpose() - Eigen::Matrix3d::Identity();
  if (!(d.cwiseAbs().maxCoeff() < 1e-12) || !axes.allFinite())
    throw std::invalid_argument("MeshFrame.axes: must be orthonormal");
  if (!(std::isfinite(scale) && scale > 0.0))
    throw std::invalid_argument("MeshFrame.scale: must be finite and > 0");
  if (!origin.allFinite()) throw std::invalid_argument("MeshFrame.origin: must be finite");
}

Eigen::Vector3d MeshFrame::to_body(const Eigen::Vector3d& file) const {
  return axes * (scale * (file - origin));
}
Eigen::Vector3d MeshFrame::to_file(const Eigen::Vector3d& body) const {
  return axes.transpose() * body / scale + origin;
}
Eigen::Vector3d MeshFrame::vector_to_file(const Eigen::Vector3d& body) const {
  return axes.transpose() * body;
}

// ----------------------------------------------------------------------------------- mesh
std::size_t Mesh::triangle_count() const {
  std::size_t n = 0;
  for (const auto& f : faces) n += f[3] < 0 ? 1 : 2;
  return n;
}

std::vector<std::array<int, 3>> Mesh::triangles() const {
  std::vector<std::array<int, 3>> t;
  t.reserve(triangle_count());
  for (const auto& f : faces) {
    if (f[3] < 0) {
      t.push_back({f[0], f[1], f[2]});
    } else if ((vertices[f[0]] - vertices[f[2]]).squaredNorm() <=
               (vertices[f[1]] - vertices[f[3]]).squaredNorm()) {
      t.push_back({f[0], f[1], f[2]});
      t.push_back({f[0], f[2], f[3]});
    } else {
      t.push_back({f[0], f[1], f[3]});
      t.push_back({f[1], f[2], f[3]});
    }
  }
  return t;
}

Eigen::Vector3d Mesh::area_vector(std::size_t f) const {
  const int n = face_size(f);
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i)
    a += vertices[faces[f][i]].cross(vertices[faces[f][(i + 1) % n]]);
  return 0.5 * a;
}

double Mesh::signed_volume() const {
  // Sum over the triangles of a fan per face of det(a, b, c) / 6.
  double v = 0.0;
  for (const auto& f : faces) {
    const int n = f[3] < 0 ? 3 : 4;
    for (int i = 1; i + 1 < n; ++i)
      v += vertices[f[0]].dot(vertices[f[i]].cross(vertices[f[i + 1]]));
  }
  return v / 6.0;
}

Eigen::Vector3d Mesh::min_corner() const {
  Eigen::Vector3d m = Eigen::Vector3d::Constant(INFINITY);
  for (const auto& v : vertices) m = m.cwiseMin(v);
  return m;
}
Eigen::Vector3d Mesh::max_corner() const {
  Eigen::Vector3d m = Eigen::Vector3d::Constant(-INFINITY);
  for (const auto& v : vertices) m = m.cwiseMax(v);
  return m;
}

namespace {

[[noreturn]] void fail_facet(const Mesh& m, std::size_t f, const std::string& what) {
  throw std::runtime_error(m.source + ": facet " + std::to_string(f) + ": " + what);
}

std::uint64_t edge_key(int a, int b) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
         static_cast<std::uint32_t>(b);
}

}  // namespace

void check_mesh(const Mesh& m) {
  if (m.faces.empty()) throw std::runtime_error(m.source + ": no facets");
  // Directed edge -> number of uses; a closed, consistently oriented 2-manifold uses every
  // directed edge once and its reverse once.
  std::unordered_map<std::uint64_t, int> directed;
  directed.reserve(m.faces.size() * 8);
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    const int n = m.face_size(f);
    for (int i = 0; i < n; ++i) {
      const int a = m.faces[f][i], b = m.faces[f][(i + 1) % n];
      if (a < 0 || b < 0 || a >= static_cast<int>(m.vertices.size()) ||
          b >= static_cast<int>(m.vertices.size()))
        fail_facet(m, f, "vertex index out of range");
      if (a == b) fail_facet(m, f, "repeated vertex");
      ++directed[edge_key(a, b)];
    }
  }
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    const int n = m.face_size(f);
    for (int i = 0; i < n; ++i) {
      const int a = m.faces[f][i], b = m.faces[f][(i + 1) % n];
      const int same = directed[edge_key(a, b)];
      const auto rev = directed.find(edge_key(b, a));
      const int opposite = rev == directed.end() ? 0 : rev->second;
      if (same + opposite == 1)
        fail_facet(m, f, "open edge " + std::to_string(a) + "-" + std::to_string(b) +
                             " (the mesh is not closed)");
      if (same + opposite > 2)
        fail_facet(m, f, "edge " + std::to_string(a) + "-" + std::to_string(b) + " shared by " +
                             std::to_string(same + opposite) + " facets (not a 2-manifold)");
      if (same != 1)
        fail_facet(m, f, "orientation inconsistent with its neighbour across edge " +
                             std::to_string(a) + "-" + std::to_string(b) +
                             " (normals must all point outwards)");
    }
  }
  if (!m.stored_normals.empty()) {
    for (std::size_t f = 0; f < m.faces.size() && f < m.stored_normals.size(); ++f) {
      const Eigen::Vector3d a = m.area_vector(f);
      const Eigen::Vector3d& s = m.stored_normals[f];
      // Zero stored normals are allowed (many writers leave them); a real unit normal that
      // points against the right-hand rule of the vertex order is not.
      if (s.norm() > 0.5 && a.norm() > 0.0 && s.dot(a) < -0.5 * s.norm() * a.norm())
        fail_facet(m, f, "stored normal points against the vertex order");
    }
  }
  const double v = m.signed_volume();
  if (!(v > 0.0))
    fail_facet(m, 0, "normals point inwards (signed volume " + std::to_string(v) +
                         " m^3 <= 0)");
}

Mesh make_mesh(const std::vector<Eigen::Vector3d>& file_vertices,
               const std::vector<std::array<int, 4>>& faces, const MeshFrame& frame,
               const std::string& source) {
  frame.validate();
  Mesh m;
  m.source = source;
  m.frame = frame;
  m.vertices.reserve(file_vertices.size());
  for (const auto& v : file_vertices) m.vertices.push_back(frame.to_body(v));
  const bool reflect = frame.axes.determinant() < 0.0;
  m.faces.reserve(faces.size());
  for (auto f : faces) {
    if (reflect) std::reverse(f.begin(), f.begin() + (f[3] < 0 ? 3 : 4));
    m.faces.push_back(f);
  }
  return m;
}

namespace {

struct Soup {  // what a loader collects before welding
  std::vector<Eigen::Vector3d> points;           // file frame, 3 or 4 per facet
  std::vector<std::array<int, 4>> facets;        // indices into points
  std::vector<Eigen::Vector3d> normals;          // file frame (STL only)
};

// Welds bit-identical points, maps to the body frame, drops facets with a repeated vertex.
Mesh weld(const Soup& s, const MeshFrame& frame, const std::string& source, bool has_normals) {
  struct Key {
    double x, y, z;
    bool operator==(const Key& o) const {
      return std::memcmp(this, &o, sizeof(Key)) == 0;
    }
  };
  struct Hash {
    std::size_t operator()(const Key& k) const {
      std::uint64_t h[3];
      std::memcpy(h, &k, sizeof h);
      std::uint64_t x = h[0] * 0x9E3779B97F4A7C15ull ^ (h[1] + 0x632BE59BD9B4E019ull) *
                        0xBF58476D1CE4E5B9ull ^ (h[2] + 0x94D049BB133111EBull);
      return static_cast<std::size_t>(x ^ (x >> 31));
    }
  };
  std::unordered_map<Key, int, Hash> index;
  index.reserve(s.points.size());
  std::vector<Eigen::Vector3d> verts;
  std::vector<int> map(s.points.size());
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    Key k{s.points[i].x() + 0.0, s.points[i].y() + 0.0, s.points[i].z() + 0.0};  // -0 -> +0
    auto it = index.find(k);
    if (it == index.end()) {
      it = index.emplace(k, static_cast<int>(verts.size())).first;
      verts.push_back(s.points[i]);
    }
    map[i] = it->second;
  }
  std::vector<std::array<int, 4>> faces;
  std::vector<Eigen::Vector3d> normals;
  faces.reserve(s.facets.size());
  std::size_t dropped = 0;
  for (std::size_t f = 0; f < s.facets.size(); ++f) {
    std::array<int, 4> g{-1, -1, -1, -1};
    const int n = s.facets[f][3] < 0 ? 3 : 4;
    for (int i = 0; i < n; ++i) g[i] = map[s.facets[f][i]];
    bool repeated = false;
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) repeated |= g[i] == g[j];
    if (repeated) {
      ++dropped;
      continue;
    }
    faces.push_back(g);
    if (has_normals) normals.push_back(s.normals[f]);
  }
  Mesh m = make_mesh(verts, faces, frame, source);
  m.dropped_degenerate = dropped;
  for (const auto& n : normals) m.stored_normals.push_back(frame.axes * n);
  return m;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

Mesh load_stl(const std::string& path, const MeshFrame& frame) {
  const std::string data = read_file(path);
  Soup s;
  bool binary = false;
  if (data.size() >= 84) {
    std::uint32_t n;
    std::memcpy(&n, data.data() + 80, 4);
    binary = data.size() == 84 + 50 * static_cast<std::size_t>(n);
  }
  if (binary) {
    std::uint32_t n;
    std::memcpy(&n, data.data() + 80, 4);
    s.points.reserve(3 * n);
    for (std::uint32_t f = 0; f < n; ++f) {
      float v[12];
      std::memcpy(v, data.data() + 84 + 50 * static_cast<std::size_t>(f), sizeof v);
      s.normals.emplace_back(v[0], v[1], v[2]);
      const int b = static_cast<int>(s.points.size());
      for (int i = 0; i < 3; ++i) s.points.emplace_back(v[3 + 3 * i], v[4 + 3 * i], v[5 + 3 * i]);
      s.facets.push_back({b, b + 1, b + 2, -1});
    }
  } else {
    if (lower(data.substr(0, std::min<std::size_t>(data.size(), 5))) != "solid")
      throw std::runtime_error(path + ": neither ASCII STL ('solid ...') nor binary STL "
                                      "(size != 84 + 50 n)");
    std::istringstream in(data);
    std::string tok;
    int line_vertices = 0;
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();
    while (in >> tok) {
      if (tok == "facet") {
        std::string w;
        in >> w;  // "normal"
        if (!(in >> normal.x() >> normal.y() >> normal.z()))
          throw std::runtime_error(path + ": facet " + std::to_string(s.facets.size()) +
                                   ": bad normal");
        line_vertices = 0;
      } else if (tok == "vertex") {
        Eigen::Vector3d p;
        if (!(in >> p.x() >> p.y() >> p.z()))
          throw std::runtime_error(path + ": facet " + std::to_string(s.facets.size()) +
                                   ": bad vertex");
        s.points.push_back(p);
        ++line_vertices;
      } else if (tok == "endfacet") {
        if (line_vertices != 3)
          throw std::runtime_error(path + ": facet " + std::to_string(s.facets.size()) +
                                   ": has " + std::to_string(line_vertices) +
                                   " vertices, STL needs 3");
        const int b = static_cast<int>(s.points.size()) - 3;
        s.facets.push_back({b, b + 1, b + 2, -1});
        s.normals.push_back(normal);
      }
    }
  }
  if (s.facets.empty()) throw std::runtime_error(path + ": no facets");
  Mesh m = weld(s, frame, path, true);
  check_mesh(m);
  return m;
}

Mesh load_obj(const std::string& path, const MeshFrame& frame) {
  const std::string data = read_file(path);
  std::istringstream in(data);
  std::string line;
  std::vector<Eigen::Vector3d> verts;
  std::vector<std::array<int, 4>> facets;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    std::istringstream ls(line);
    std::string tok;
    if (!(ls >> tok)) continue;
    if (tok == "v") {
      Eigen::Vector3d p;
      if (!(ls >> p.x() >> p.y() >> p.z()))
        throw std::runtime_error(path + ":" + std::to_string(lineno) + ": bad vertex");
      verts.push_back(p);
    } else if (tok == "f") {
      std::vector<int> idx;
      std::string w;
      while (ls >> w) {
        int i = 0;
        try {
          i = std::stoi(w.substr(0, w.find('/')));
        } catch (const std::exception&) {
          throw std::runtime_error(path + ":" + std::to_string(lineno) + ": facet " +
                                   std::to_string(facets.size()) + ": bad vertex index '" + w + "'");
        }
        const int k = i < 0 ? static_cast<int>(verts.size()) + i : i - 1;
        if (k < 0 || k >= static_cast<int>(verts.size()))
          throw std::runtime_error(path + ":" + std::to_string(lineno) + ": facet " +
                                   std::to_string(facets.size()) +
                                   ": vertex index out of range");
        idx.push_back(k);
      }
      if (idx.size() < 3)
        throw std::runtime_error(path + ":" + std::to_string(lineno) + ": facet " +
                                 std::to_string(facets.size()) + ": fewer than 3 vertices");
      if (idx.size() <= 4) {
        facets.push_back({idx[0], idx[1], idx[2], idx.size() == 4 ? idx[3] : -1});
      } else {
        for (std::size_t i = 1; i + 1 < idx.size(); ++i)
          facets.push_back({idx[0], idx[i], idx[i + 1], -1});
      }
    }
  }
  if (facets.empty()) throw std::runtime_error(path + ": no facets");
  Soup s;
  s.points = verts;
  s.facets = facets;
  Mesh m = weld(s, frame, path, false);
  check_mesh(m);
  return m;
}

Mesh load_mesh(const std::string& path, const MeshFrame& frame) {
  const std::string l = lower(path);
  auto ends = [&](const char* e) {
    const std::size_t n = std::strlen(e);
    return l.size() >= n && l.compare(l.size() - n, n, e) == 0;
  };
  if (ends(".stl")) return load_stl(path, frame);
  if (ends(".obj")) return load_obj(path, frame);
  throw std::invalid_argument(path + ": unknown mesh format (need .stl or .obj)");
}

void write_stl(const Mesh& m, const std::string& path, bool binary) {
  std::vector<std::array<Eigen::Vector3d, 3>> tris;
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    const auto& g = m.faces[f];
    auto P = [&](int i) { return m.frame.to_file(m.vertices[g[i]]); };
    const bool reflect = m.frame.axes.determinant() < 0.0;
    auto add = [&](int a, int b, int c) {
      if (reflect) std::swap(b, c);
      tris.push_back({P(a), P(b), P(c)});
    };
    add(0, 1, 2);
    if (g[3] >= 0) add(0, 2, 3);
  }
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error(path + ": cannot write");
  auto normal = [](const std::array<Eigen::Vector3d, 3>& t) {
    const Eigen::Vector3d n = (t[1] - t[0]).cross(t[2] - t[0]);
    return n.norm() > 0.0 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d::Zero();
  };
  if (binary) {
    char header[80] = {};
    std::snprintf(header, sizeof header, "detune %s", m.source.c_str());
    out.write(header, 80);
    const auto n = static_cast<std::uint32_t>(tris.size());
    out.write(reinterpret_cast<const char*>(&n), 4);
    for (const auto& t : tris) {
      float v[12];
      const Eigen::Vector3d nn = normal(t);
      for (int i = 0; i < 3; ++i) v[i] = static_cast<float>(nn[i]);
      for (int k = 0; k < 3; ++k)
        for (int i = 0; i < 3; ++i) v[3 + 3 * k + i] = static_cast<float>(t[k][i]);
      out.write(reinterpret_cast<const char*>(v), sizeof v);
      const char attr[2] = {0, 0};
      out.write(attr, 2);
    }
  } else {
    out.precision(17);
    out << "solid detune\n";
    for (const auto& t : tris) {
      const Eigen::Vector3d nn = normal(t);
      out << " facet normal " << nn.x() << ' ' << nn.y() << ' ' << nn.z() << "\n  outer loop\n";
      for (const auto& p : t) out << "   vertex " << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
      out << "  endloop\n endfacet\n";
    }
    out << "endsolid detune\n";
  }
  if (!out) throw std::runtime_error(path + ": write failed");
}

// -------------------------------------------------------------------------- test hulls
namespace {

// Vertex store keyed by exact coordinates, so faces of a generated hull share vertices.
class Builder {
 public:
  int vertex(const Eigen::Vector3d& p) {
    const std::array<double, 3> k{p.x() + 0.0, p.y() + 0.0, p.z() + 0.0};
    const auto it = index_.find(k);
    if (it != index_.end()) return it->second;
    const int i = static_cast<int>(points_.size());
    index_.emplace(k, i);
    points_.push_back(p);
    return i;
  }
  // Adds a polygon (3 or 4 corners, counter-clockwise seen from outside), dropping repeated
  // corners (a quad that collapses at a stem or keel line becomes a triangle).
  void face(std::initializer_list<Eigen::Vector3d> corners) {
    std::vector<int> idx;
    for (const auto& c : corners) {
      const int i = vertex(c);
      if (std::find(idx.begin(), idx.end(), i) == idx.end()) idx.push_back(i);
    }
    if (idx.size() == 3) faces_.push_back({idx[0], idx[1], idx[2], -1});
    if (idx.size() == 4) faces_.push_back({idx[0], idx[1], idx[2], idx[3]});
  }
  Mesh build(const MeshFrame& frame, const std::string& source) const {
    return make_mesh(points_, faces_, frame, source);
  }

 private:
  std::map<std::array<double, 3>, int> index_;
  std::vector<Eigen::Vector3d> points_;
  std::vector<std::array<int, 4>> faces_;
};

void require_hull(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(what);
}

}  // namespace

Mesh box_barge(double L, double B, double D, int nx, int ny, int nz, const MeshFrame& frame) {
  require_hull(L > 0 && B > 0 && D > 0 && std::isfinite(L * B * D), "box_barge: L, B, D must be > 0");
  require_hull(nx >= 1 && ny >= 1 && nz >= 1, "box_barge: nx, ny, nz must be >= 1");
  Builder b;
  auto X = [&](int i) { return L * i / nx; };
  auto Y = [&](int j) { return -0.5 * B + B * j / ny; };
  auto Z = [&](int k) { return D * k / nz; };
  using V = Eigen::Vector3d;
  // File frame: z up, outward normals by the right-hand rule.
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) {
      b.face({V(X(i), Y(j), 0), V(X(i), Y(j + 1), 0), V(X(i + 1), Y(j + 1), 0), V(X(i + 1), Y(j), 0)});  // bottom (-z)
      b.face({V(X(i), Y(j), D), V(X(i + 1), Y(j), D), V(X(i + 1), Y(j + 1), D), V(X(i), Y(j + 1), D)});  // deck (+z)
    }
  for (int i = 0; i < nx; ++i)
    for (int k = 0; k < nz; ++k) {
      b.face({V(X(i), -0.5 * B, Z(k)), V(X(i + 1), -0.5 * B, Z(k)), V(X(i + 1), -0.5 * B, Z(k + 1)), V(X(i), -0.5 * B, Z(k + 1))});  // -y
      b.face({V(X(i), 0.5 * B, Z(k)), V(X(i), 0.5 * B, Z(k + 1)), V(X(i + 1), 0.5 * B, Z(k + 1)), V(X(i + 1), 0.5 * B, Z(k))});  // +y
    }
  for (int j = 0; j < ny; ++j)
    for (int k = 0; k < nz; ++k) {
      b.face({V(0, Y(j), Z(k)), V(0, Y(j), Z(k + 1)), V(0, Y(j + 1), Z(k + 1)), V(0, Y(j + 1), Z(k))});  // -x
      b.face({V(L, Y(j), Z(k)), V(L, Y(j + 1), Z(k)), V(L, Y(j + 1), Z(k + 1)), V(L, Y(j), Z(k + 1))});  // +x
    }
  return b.build(frame, "box_barge");
}

Mesh wigley_hull(double L, double B, double T, double D, int nx, int nzb, int nza,
                 const MeshFrame& frame) {
  require_hull(L > 0 && B > 0 && T > 0 && D > T && std::isfinite(L * B * D),
               "wigley_hull: need L, B, T > 0 and depth > draught");
  require_hull(nx >= 2 && nzb >= 1 && nza >= 1, "wigley_hull: need nx >= 2, nz_below >= 1, nz_above >= 1");
  using V = Eigen::Vector3d;
  auto z_of = [&](int k) {  // k = 0 keel ... nzb waterline ... nzb + nza deck
    return k <= nzb ? T * k / nzb : T + (D - T) * (k - nzb) / nza;
  };
  auto y_of = [&](int i, int k) {  // starboard-positive half breadth in the file's port axis
    const double xi = 2.0 * i / nx - 1.0;
    const double s = std::max(T - z_of(k), 0.0) / T;
    const double y = 0.5 * B * (1.0 - xi * xi) * (1.0 - s * s);
    return (i == 0 || i == nx || k == 0) ? 0.0 : y;  // exact zeros on stems and keel
  };
  auto P = [&](int i, int k, double side) { return V(L * i / nx, side * y_of(i, k), z_of(k)); };
  Builder b;
  const int nz = nzb + nza;
  for (int i = 0; i < nx; ++i)
    for (int k = 0; k < nz; ++k) {
      // Port side (+y in the file frame): outward is +y.
      b.face({P(i, k, 1), P(i, k + 1, 1), P(i + 1, k + 1, 1), P(i + 1, k, 1)});
      // Starboard side (-y).
      b.face({P(i, k, -1), P(i + 1, k, -1), P(i + 1, k + 1, -1), P(i, k + 1, -1)});
    }
  for (int i = 0; i < nx; ++i)  // flat deck at z = D, outward +z
    b.face({P(i, nz, -1), P(i + 1, nz, -1), P(i + 1, nz, 1), P(i, nz, 1)});
  return b.build(frame, "wigley_hull");
}

}  // namespace detune::plant
