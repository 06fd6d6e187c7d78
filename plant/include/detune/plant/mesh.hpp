#pragma once
// Hull meshes: loading (STL ASCII/binary, Wavefront OBJ), the file-to-body-frame mapping,
// the closed/outward checks and the analytic test hulls. Kept apart from the force models
// that use a mesh (panel_forces.hpp, hydrostatics.hpp), as xdyn and FRyDoM keep their mesh
// handling apart from their hydrostatic and Froude-Krylov models.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace detune::plant {

// How a mesh file's coordinates map into the body frame (Fossen: x forward, y starboard,
// z down): body = axes * scale * (file - origin), origin in file units.
// The usual file convention is x forward, y to port, z up with the keel at z = 0; then
// axes = diag(1, -1, -1) and origin is the file point that becomes the body origin.
struct MeshFrame {
    Eigen::Matrix3d axes = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
    Eigen::Vector3d origin = Eigen::Vector3d::Zero();
    double scale = 1.0;

    // x forward, y port, z up (keel at z = 0) -> body; `origin` is e.g. (Lpp/2, 0, T).
    static MeshFrame z_up(const Eigen::Vector3d& origin = Eigen::Vector3d::Zero());
    // The file is already in the body frame (x forward, y starboard, z down).
    static MeshFrame body();
    // Throws std::invalid_argument unless axes is a rotation or reflection-free
    // permutation/sign matrix with det = +1 or -1 (a reflection flips the facet order, which
    // the loader then reverses so that normals stay outward), and scale > 0.
    void validate() const;

    Eigen::Vector3d to_body(const Eigen::Vector3d& file) const;
    Eigen::Vector3d to_file(const Eigen::Vector3d& body) const;
    // Vectors (no origin shift, no scale): e.g. a normal or an axis.
    Eigen::Vector3d vector_to_file(const Eigen::Vector3d& body) const;
};

// A polyhedral surface in the body frame. Faces are triangles or quadrangles (face[3] < 0 for a
// triangle), ordered counter-clockwise seen from outside (right-hand normal points out).
struct Mesh {
    std::vector<Eigen::Vector3d> vertices;  // body frame [m]
    std::vector<std::array<int, 4>> faces;  // vertex indices; [3] = -1 for triangles
    // Stored STL facet normals in the body frame (empty for OBJ and generated meshes), used by
    // check_mesh() to catch files whose normals disagree with their vertex order.
    std::vector<Eigen::Vector3d> stored_normals;
    std::string source;                  // file name or generator, for messages
    MeshFrame frame;                     // how the source's coordinates were mapped into the body frame
    std::size_t dropped_degenerate = 0;  // facets dropped at load: a vertex repeated

    int face_size(std::size_t f) const { return faces[f][3] < 0 ? 3 : 4; }
    // The faces as triangles, quads split along their shorter diagonal (the panels of the force
    // models), in face order.
    std::vector<std::array<int, 3>> triangles() const;
    std::size_t triangle_count() const;  // quads count as two
    // Area vector 0.5 * sum (v_i x v_{i+1}) of face f (outward, |.| = area for planar faces).
    Eigen::Vector3d area_vector(std::size_t f) const;
    // Signed enclosed volume (divergence theorem) [m^3], > 0 for outward normals.
    double signed_volume() const;
    Eigen::Vector3d min_corner() const;
    Eigen::Vector3d max_corner() const;
};

// The most facets (STL), faces or vertices (OBJ) a mesh file may have: vertex indices are
// int and loading takes ~200 bytes per facet. The default hull has 4,934 facets.
inline constexpr std::size_t kMaxMeshFacets = 10'000'000;
// The largest |coordinate| of a body-frame vertex [m]: the largest ship is under 500 m long,
// and beyond this a file is in other units or corrupt (and cubes of such coordinates in the
// volume integrals head for overflow).
inline constexpr double kMaxMeshCoordinate = 1e5;
// The smallest extent (largest side of the bounding box) of a mesh [m]: a tenth of a
// millimetre. Smaller is not a hull in metres, and its second moments (~extent^4) head for
// underflow: a 1e-100 m tetrahedron floated "converged" at 90 deg of heel with BM = 0.
inline constexpr double kMinMeshExtent = 1e-4;

// How messages name a face or a vertex of a mesh: the loaders name the file's place
// ("<file>:<line>: facet <n>"), the default names the mesh's own index ("<source>: facet <f>").
struct MeshPlaces {
    std::function<std::string(std::size_t face)> face;
    std::function<std::string(std::size_t vertex)> vertex;
    static MeshPlaces by_index(const Mesh& mesh);
};

// Checks, in this order, and throws std::runtime_error "<place>: <what>" at the first failure:
// faces exist; every vertex is finite; every face index names a vertex, none twice in a face;
// every vertex is used by a face (an unused one would still count in the extent: keel,
// depth); every vertex is within kMaxMeshCoordinate and the mesh spans at least
// kMinMeshExtent; the mesh is closed (every edge shared by exactly two faces, traversed once
// in each direction, which is also per-facet consistency of the orientation); stored normals
// agree with the vertex order; the enclosed volume is finite and positive (zero: flat;
// negative: normals inwards). Edges and vertices are named by their file-frame coordinates,
// which a reader can find in the file.
void check_mesh(const Mesh& mesh, const MeshPlaces& places);
void check_mesh(const Mesh& mesh);  // places by index

// Parsers: `bytes` is the whole file, `source` names it in messages. They refuse, naming the
// place (line, facet, OBJ vertex number): anything that is not the format, a number that is
// not one or not finite, a facet count that disagrees with the size (binary STL) or exceeds
// kMaxMeshFacets, an index out of range; then they weld vertices with bit-identical
// coordinates (STL is a triangle soup), map them with `frame`, make a quad with two equal
// neighbouring corners a triangle, drop facets left without area (counted in
// dropped_degenerate) and run check_mesh() with the file's places.
// ASCII or binary STL (binary when the size is 84 + 50 n for the header's n).
Mesh parse_stl(const std::string& bytes, const std::string& source, const MeshFrame& frame = MeshFrame::z_up());
// OBJ: "v x y z [w | r g b]" and "f i j k [l ...]" (also i/t/n forms and negative, relative
// indices); faces with more than four vertices are fan-triangulated. vt, vn, vp, g, o, s, mg,
// usemtl, mtllib, l and p statements are ignored, any other is refused.
Mesh parse_obj(const std::string& text, const std::string& source, const MeshFrame& frame = MeshFrame::z_up());

// Loaders: the file's bytes through the parsers above; "cannot open" naming the file.
Mesh load_stl(const std::string& path, const MeshFrame& frame = MeshFrame::z_up());
Mesh load_obj(const std::string& path, const MeshFrame& frame = MeshFrame::z_up());
// By extension (.stl, .obj, case-insensitive); throws std::invalid_argument otherwise.
Mesh load_mesh(const std::string& path, const MeshFrame& frame = MeshFrame::z_up());

// Writes the mesh as STL in the file frame of mesh.frame (quads split into two triangles).
void write_stl(const Mesh& mesh, const std::string& path, bool binary = true);

// Builds a mesh from file-frame points and faces (as a loader does, without welding).
Mesh make_mesh(const std::vector<Eigen::Vector3d>& file_vertices, const std::vector<std::array<int, 4>>& faces,
               const MeshFrame& frame, const std::string& source);

// --- analytic test hulls, generated in the file convention (x forward from 0 at the stern,
// y port, z up, keel at z = 0) and mapped with `frame` ----------------------------------
// Box barge L x B x D with nx x ny x nz quads on the faces (x in [0, L], |y| <= B/2).
// Closed forms at draught T: volume L B T, KB = T/2, A_wp = L B, BM_T = B^2/(12 T),
// BM_L = L^2/(12 T).
Mesh box_barge(double length, double beam, double depth, int nx, int ny, int nz, const MeshFrame& frame);
// Wigley hull y = +-(B/2)(1 - xi^2)(1 - (s/T)^2), xi = 2x/L - 1, s = T - z the depth below the
// design waterline z = T, wall-sided above it up to the deck at z = depth, closed by a flat
// deck; nx stations, nz_below girth panels below the waterline, nz_above above it.
// Closed forms at draught T: volume (4/9) L B T, KB = 5T/8, A_wp = (2/3) L B,
// BM_T = 3 B^2 / (35 T), BM_L = 3 L^2 / (40 T), LCB = LCF = L/2.
Mesh wigley_hull(double length, double beam, double draught, double depth, int nx, int nz_below, int nz_above,
                 const MeshFrame& frame);

}  // namespace detune::plant
