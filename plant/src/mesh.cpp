#include "detune/plant/mesh.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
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
    if (!(std::isfinite(scale) && scale > 0.0)) throw std::invalid_argument("MeshFrame.scale: must be finite and > 0");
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
        } else if ((vertices[f[0]] - vertices[f[2]]).squaredNorm() <= (vertices[f[1]] - vertices[f[3]]).squaredNorm()) {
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
    for (int i = 0; i < n; ++i) a += vertices[faces[f][i]].cross(vertices[faces[f][(i + 1) % n]]);
    return 0.5 * a;
}

double Mesh::signed_volume() const {
    // Sum over the triangles of a fan per face of det(a, b, c) / 6.
    double v = 0.0;
    for (const auto& f : faces) {
        const int n = f[3] < 0 ? 3 : 4;
        for (int i = 1; i + 1 < n; ++i) v += vertices[f[0]].dot(vertices[f[i]].cross(vertices[f[i + 1]]));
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

std::uint64_t edge_key(int a, int b) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b);
}

// A vertex as the file has it, for messages: the welded index means nothing to a reader.
std::string file_point(const Mesh& m, int v) {
    const Eigen::Vector3d p = m.frame.to_file(m.vertices[static_cast<std::size_t>(v)]);
    char b[96];
    std::snprintf(b, sizeof b, "(%.9g, %.9g, %.9g)", p.x(), p.y(), p.z());
    return b;
}

std::string edge_name(const Mesh& m, int a, int b) {
    return file_point(m, a) + "-" + file_point(m, b);
}

void check_finite(const Mesh& m, const MeshPlaces& at) {
    for (std::size_t v = 0; v < m.vertices.size(); ++v)
        if (!m.vertices[v].allFinite()) throw std::runtime_error(at.vertex(v) + ": vertex is not finite");
}

void check_extent(const Mesh& m, const MeshPlaces& at) {
    for (std::size_t v = 0; v < m.vertices.size(); ++v) {
        const Eigen::Vector3d& p = m.vertices[v];
        if (!(p.cwiseAbs().maxCoeff() <= kMaxMeshCoordinate))
            throw std::runtime_error(at.vertex(v) + ": vertex " + file_point(m, static_cast<int>(v)) +
                                     " is more than 1e5 m from the body origin (wrong units, or a "
                                     "corrupt vertex?)");
    }
    const double extent = (m.max_corner() - m.min_corner()).maxCoeff();
    if (!(extent >= kMinMeshExtent)) {
        char b[32];
        std::snprintf(b, sizeof b, "%.3g", extent);
        throw std::runtime_error(m.source + ": the mesh is " + b +
                                 " m across at most, less than 0.1 mm: not a hull in metres "
                                 "(wrong units?)");
    }
}

void check_indices_and_use(const Mesh& m, const MeshPlaces& at) {
    std::vector<bool> used(m.vertices.size(), false);
    for (std::size_t f = 0; f < m.faces.size(); ++f) {
        const int n = m.face_size(f);
        for (int i = 0; i < n; ++i) {
            const int a = m.faces[f][i];
            if (a < 0 || static_cast<std::size_t>(a) >= m.vertices.size())
                throw std::runtime_error(at.face(f) + ": vertex index " + std::to_string(a) + " out of range (" +
                                         std::to_string(m.vertices.size()) + " vertices)");
            used[static_cast<std::size_t>(a)] = true;
        }
        for (int i = 0; i < n; ++i)
            for (int j = i + 1; j < n; ++j)
                if (m.faces[f][i] == m.faces[f][j])
                    throw std::runtime_error(at.face(f) + ": repeated vertex " + file_point(m, m.faces[f][i]));
    }
    for (std::size_t v = 0; v < used.size(); ++v)
        if (!used[v])
            throw std::runtime_error(
                at.vertex(v) + ": vertex " + file_point(m, static_cast<int>(v)) + " is used by no facet" +
                (m.dropped_degenerate > 0 ? " (facets with a repeated vertex are dropped at load: " +
                                                std::to_string(m.dropped_degenerate) + " here)"
                                          : std::string()) +
                "; an unused vertex would still count in the hull's extent (keel, depth)");
}

// A closed, consistently oriented 2-manifold uses every directed edge once and its reverse once.
void check_closed(const Mesh& m, const MeshPlaces& at) {
    std::unordered_map<std::uint64_t, int> directed;
    directed.reserve(m.faces.size() * 8);
    for (std::size_t f = 0; f < m.faces.size(); ++f) {
        const int n = m.face_size(f);
        for (int i = 0; i < n; ++i) ++directed[edge_key(m.faces[f][i], m.faces[f][(i + 1) % n])];
    }
    for (std::size_t f = 0; f < m.faces.size(); ++f) {
        const int n = m.face_size(f);
        for (int i = 0; i < n; ++i) {
            const int a = m.faces[f][i], b = m.faces[f][(i + 1) % n];
            const int same = directed[edge_key(a, b)];
            const auto rev = directed.find(edge_key(b, a));
            const int opposite = rev == directed.end() ? 0 : rev->second;
            if (same + opposite == 1)
                throw std::runtime_error(at.face(f) + ": open edge " + edge_name(m, a, b) +
                                         " (the mesh is not closed)");
            if (same + opposite > 2)
                throw std::runtime_error(at.face(f) + ": edge " + edge_name(m, a, b) + " shared by " +
                                         std::to_string(same + opposite) + " facets (not a 2-manifold)");
            if (same != 1)
                throw std::runtime_error(at.face(f) + ": orientation inconsistent with its neighbour across edge " +
                                         edge_name(m, a, b) + " (normals must all point outwards)");
        }
    }
}

void check_stored_normals(const Mesh& m, const MeshPlaces& at) {
    for (std::size_t f = 0; f < m.faces.size() && f < m.stored_normals.size(); ++f) {
        const Eigen::Vector3d a = m.area_vector(f);
        const Eigen::Vector3d& s = m.stored_normals[f];
        // Zero stored normals are allowed (many writers leave them, and NaN ones of degenerate
        // facets fail the test below); a real unit normal that points against the right-hand
        // rule of the vertex order is not.
        if (s.norm() > 0.5 && a.norm() > 0.0 && s.dot(a) < -0.5 * s.norm() * a.norm())
            throw std::runtime_error(at.face(f) + ": stored normal points against the vertex order");
    }
}

void check_volume(const Mesh& m) {
    const double v = m.signed_volume();
    char b[64];
    std::snprintf(b, sizeof b, "%.9g", v);
    if (!std::isfinite(v)) throw std::runtime_error(m.source + ": the enclosed volume is not finite (" + b + ")");
    if (v == 0.0) throw std::runtime_error(m.source + ": the mesh encloses no volume (flat or degenerate)");
    if (v < 0.0) throw std::runtime_error(m.source + ": normals point inwards (signed volume " + b + " m^3 < 0)");
}

}  // namespace

MeshPlaces MeshPlaces::by_index(const Mesh& m) {
    const std::string source = m.source;
    return {[source](std::size_t f) { return source + ": facet " + std::to_string(f); },
            [source](std::size_t v) { return source + ": vertex " + std::to_string(v); }};
}

void check_mesh(const Mesh& m) {
    check_mesh(m, MeshPlaces::by_index(m));
}

void check_mesh(const Mesh& m, const MeshPlaces& places) {
    if (m.faces.empty()) throw std::runtime_error(m.source + ": no facets");
    check_finite(m, places);
    check_indices_and_use(m, places);  // before the extent: an unused vertex is refused as such
    check_extent(m, places);
    check_closed(m, places);
    if (!m.stored_normals.empty()) check_stored_normals(m, places);
    check_volume(m);
}

Mesh make_mesh(const std::vector<Eigen::Vector3d>& file_vertices, const std::vector<std::array<int, 4>>& faces,
               const MeshFrame& frame, const std::string& source) {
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

std::string read_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error(path + ": cannot open");
    std::ostringstream ss;
    ss << in.rdbuf();
    if (in.bad()) throw std::runtime_error(path + ": read failed");
    return ss.str();
}

std::string lower(std::string s) {
    for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

}  // namespace

Mesh load_stl(const std::string& path, const MeshFrame& frame) {
    return parse_stl(read_file(path), path, frame);
}

Mesh load_obj(const std::string& path, const MeshFrame& frame) {
    return parse_obj(read_file(path), path, frame);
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
            b.face({V(X(i), Y(j), 0), V(X(i), Y(j + 1), 0), V(X(i + 1), Y(j + 1), 0),
                    V(X(i + 1), Y(j), 0)});  // bottom (-z)
            b.face(
                {V(X(i), Y(j), D), V(X(i + 1), Y(j), D), V(X(i + 1), Y(j + 1), D), V(X(i), Y(j + 1), D)});  // deck (+z)
        }
    for (int i = 0; i < nx; ++i)
        for (int k = 0; k < nz; ++k) {
            b.face({V(X(i), -0.5 * B, Z(k)), V(X(i + 1), -0.5 * B, Z(k)), V(X(i + 1), -0.5 * B, Z(k + 1)),
                    V(X(i), -0.5 * B, Z(k + 1))});  // -y
            b.face({V(X(i), 0.5 * B, Z(k)), V(X(i), 0.5 * B, Z(k + 1)), V(X(i + 1), 0.5 * B, Z(k + 1)),
                    V(X(i + 1), 0.5 * B, Z(k))});  // +y
        }
    for (int j = 0; j < ny; ++j)
        for (int k = 0; k < nz; ++k) {
            b.face({V(0, Y(j), Z(k)), V(0, Y(j), Z(k + 1)), V(0, Y(j + 1), Z(k + 1)), V(0, Y(j + 1), Z(k))});  // -x
            b.face({V(L, Y(j), Z(k)), V(L, Y(j + 1), Z(k)), V(L, Y(j + 1), Z(k + 1)), V(L, Y(j), Z(k + 1))});  // +x
        }
    return b.build(frame, "box_barge");
}

Mesh wigley_hull(double L, double B, double T, double D, int nx, int nzb, int nza, const MeshFrame& frame) {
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
