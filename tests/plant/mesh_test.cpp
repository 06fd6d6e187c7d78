// Mesh loading (STL ASCII/binary, OBJ), frame mapping, closed/outward checks, test hulls.
#include <catch2/catch.hpp>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <fstream>
#include <string>

#include "detune/plant/mesh.hpp"

using namespace detune::plant;

namespace {
std::string tmp(const std::string& name) {
    return "/tmp/detune_mesh_test_" + name;
}

// A unit tetrahedron in the file frame, outward by the right-hand rule.
const char* kTetraObj =
    "# tetra\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
    "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";

void write(const std::string& path, const std::string& text) {
    std::ofstream(path) << text;
}
}  // namespace

TEST_CASE("mesh: box barge and Wigley are closed with outward normals", "[mesh]") {
    const Mesh box = box_barge(100, 20, 12, 10, 4, 3, MeshFrame::z_up({50, 0, 6}));
    CHECK_NOTHROW(check_mesh(box));
    // Exact for a polyhedron: L B D.
    CHECK(box.signed_volume() == Approx(100.0 * 20.0 * 12.0).epsilon(1e-12));
    // z_up maps the keel (file z = 0) to body z = +6 (down) and file port (+y) to body -y.
    CHECK(box.max_corner().z() == Approx(6.0));
    CHECK(box.min_corner().z() == Approx(-6.0));
    const Mesh w = wigley_hull(100, 10, 6.25, 10, 20, 6, 3, MeshFrame::z_up({50, 0, 6.25}));
    CHECK_NOTHROW(check_mesh(w));
    CHECK(w.signed_volume() > 0.0);
}

TEST_CASE("mesh: STL binary and ASCII round trip, OBJ with quads", "[mesh]") {
    const Mesh box = box_barge(10, 4, 3, 3, 2, 2, MeshFrame::z_up({5, 0, 1.5}));
    write_stl(box, tmp("box.stl"), true);
    write_stl(box, tmp("box_ascii.stl"), false);
    const Mesh b1 = load_stl(tmp("box.stl"), MeshFrame::z_up({5, 0, 1.5}));
    const Mesh b2 = load_mesh(tmp("box_ascii.stl"), MeshFrame::z_up({5, 0, 1.5}));
    // Welded back to the shared vertices; float32 coordinates of small integers are exact.
    CHECK(b1.vertices.size() == box.vertices.size());
    CHECK(b2.vertices.size() == box.vertices.size());
    CHECK(b1.triangle_count() == box.triangle_count());
    CHECK(b1.signed_volume() == Approx(120.0).epsilon(1e-12));
    CHECK(b2.signed_volume() == Approx(120.0).epsilon(1e-12));
    CHECK(b1.stored_normals.size() == b1.faces.size());
    // OBJ with quads (1-based, v/vt/vn forms).
    write(tmp("cube.obj"),
          "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
          "f 1/1 4/1 3/1 2/1\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n");
    const Mesh cube = load_obj(tmp("cube.obj"), MeshFrame::body());
    CHECK(cube.faces.size() == 6);
    CHECK(cube.signed_volume() == Approx(1.0).epsilon(1e-14));
    write(tmp("tetra.obj"), kTetraObj);
    CHECK(load_mesh(tmp("tetra.obj"), MeshFrame::body()).signed_volume() == Approx(1.0 / 6.0).epsilon(1e-14));
    // Another convention: a file already in the body frame, scaled from mm.
    MeshFrame mm = MeshFrame::body();
    mm.scale = 1e-3;
    CHECK(load_obj(tmp("cube.obj"), mm).signed_volume() == Approx(1e-9).epsilon(1e-12));
}

TEST_CASE("mesh: a bad mesh is refused naming the file and the first offending facet", "[mesh]") {
    // Open: drop the last face of the tetrahedron.
    write(tmp("open.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\n");
    CHECK_THROWS_WITH(load_obj(tmp("open.obj"), MeshFrame::body()),
                      Catch::Contains("open.obj:5: facet 0: open edge (0, 1, 0)-(1, 0, 0)"));
    // One facet flipped: facet 2 disagrees with its neighbours.
    write(tmp("flip.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 3 4\nf 2 3 4\n");
    CHECK_THROWS_WITH(load_obj(tmp("flip.obj"), MeshFrame::body()),
                      Catch::Contains("flip.obj:5: facet 0: orientation inconsistent"));
    // All facets inward: consistent, but negative volume.
    write(tmp("inward.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 4 2\nf 1 3 4\nf 2 4 3\n");
    CHECK_THROWS_WITH(load_obj(tmp("inward.obj"), MeshFrame::body()),
                      Catch::Contains("inward.obj: normals point inwards (signed volume -0.166666667 m^3 < 0)"));
    CHECK_THROWS_AS(load_obj(tmp("inward.obj"), MeshFrame::body()), std::runtime_error);
    // STL whose stored normal contradicts its vertex order (facet 1).
    write(tmp("badnormal.stl"),
          "solid t\n"
          "facet normal 0 0 -1\nouter loop\nvertex 0 0 0\nvertex 0 1 0\nvertex 1 0 0\nendloop\nendfacet\n"
          "facet normal 0 1 0\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 0 1\nendloop\nendfacet\n"
          "facet normal -1 0 0\nouter loop\nvertex 0 0 0\nvertex 0 0 1\nvertex 0 1 0\nendloop\nendfacet\n"
          "facet normal 1 1 1\nouter loop\nvertex 1 0 0\nvertex 0 1 0\nvertex 0 0 1\nendloop\nendfacet\n"
          "endsolid t\n");
    // Facet 1 (line 9) has vertex order (0,0,0),(1,0,0),(0,0,1): right-hand normal -y, stored +y.
    CHECK_THROWS_WITH(load_stl(tmp("badnormal.stl"), MeshFrame::body()),
                      Catch::Contains("badnormal.stl:9: facet 1: stored normal"));
    CHECK_THROWS_WITH(load_mesh(tmp("x.ply")), Catch::Contains("unknown mesh format"));
    write(tmp("junk.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n");
    CHECK_THROWS_WITH(load_obj(tmp("junk.obj")), Catch::Contains("junk.obj:4: facet 0: bad vertex index 'x'"));
    CHECK_THROWS_WITH(load_stl(tmp("does-not-exist.stl")), Catch::Contains("cannot open"));
}

// ----------------------------------------------------------------- hostile files (issue 12)
namespace {
// The tetrahedron of kTetraObj with its vertices 10 m apart, as ASCII STL facets.
std::string ascii_facet(const char* normal, const char* a, const char* b, const char* c) {
    return std::string(" facet normal ") + normal + "\n  outer loop\n   vertex " + a + "\n   vertex " + b +
           "\n   vertex " + c + "\n  endloop\n endfacet\n";
}
std::string ascii_tetra() {
    return "solid t\n" + ascii_facet("0 0 -1", "0 0 0", "0 10 0", "10 0 0") +
           ascii_facet("0 -1 0", "0 0 0", "10 0 0", "0 0 10") + ascii_facet("-1 0 0", "0 0 0", "0 0 10", "0 10 0") +
           ascii_facet("1 1 1", "10 0 0", "0 10 0", "0 0 10") + "endsolid t\n";
}
// The same as binary STL (float32: the integers are exact).
std::string binary_tetra() {
    const float facets[4][12] = {{0, 0, -1, 0, 0, 0, 0, 10, 0, 10, 0, 0},
                                 {0, -1, 0, 0, 0, 0, 10, 0, 0, 0, 0, 10},
                                 {-1, 0, 0, 0, 0, 0, 0, 0, 10, 0, 10, 0},
                                 {1, 1, 1, 10, 0, 0, 0, 10, 0, 0, 0, 10}};
    std::string b(80, ' ');
    const std::uint32_t n = 4;
    b.append(reinterpret_cast<const char*>(&n), 4);
    for (const auto& f : facets) {
        b.append(reinterpret_cast<const char*>(f), sizeof f);
        b.append(2, '\0');
    }
    return b;
}
const std::string kTetraVertices = "v 0 0 0\nv 10 0 0\nv 0 10 0\nv 0 0 10\n";
const std::string kTetraFaces = "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
}  // namespace

TEST_CASE("mesh: the parsers read from memory what the loaders read from files", "[mesh]") {
    // 1000/6 m^3 exactly up to rounding: 1e-14 relative.
    const double v = 1000.0 / 6.0;
    CHECK(parse_stl(ascii_tetra(), "a.stl", MeshFrame::body()).signed_volume() == Approx(v).epsilon(1e-14));
    CHECK(parse_stl(binary_tetra(), "b.stl", MeshFrame::body()).signed_volume() == Approx(v).epsilon(1e-14));
    // A binary header that begins with "solid" is binary when the size says so.
    std::string solid_header = binary_tetra();
    solid_header.replace(0, 5, "solid");
    CHECK(parse_stl(solid_header, "s.stl", MeshFrame::body()).faces.size() == 4);
    CHECK(parse_obj(kTetraVertices + kTetraFaces, "t.obj", MeshFrame::body()).signed_volume() ==
          Approx(v).epsilon(1e-14));
    // Relative indices, texture/normal references, w = 1, vertex colours, CRLF, comments.
    const std::string forms =
        "# hull\r\nv 0 0 0 1\r\nv 10 0 0 0.5 0.5 0.5\r\nv 0 10 0\r\nv 0 0 10\r\nvn 0 0 1\r\n"
        "g hull\r\nf -4/1/1 -2//1 -3\r\nf 1/1 2/1 4/1\r\nf 1 4 3 # side\r\nf 2 3 4\r\n";
    CHECK(parse_obj(forms, "forms.obj", MeshFrame::body()).signed_volume() == Approx(v).epsilon(1e-14));
    // A quad with two equal neighbouring corners is the triangle of the other three (exporters
    // write apex and stem panels so); it used to be dropped, leaving the mesh open. Pyramid on
    // the unit square, 1 m high: 1/3 m^3.
    const Mesh pyramid = parse_obj(
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 0.5 1\n"
        "f 1 4 3 2\nf 1 2 5 5\nf 2 3 5 5\nf 3 4 5 5\nf 4 1 5 5\n",
        "pyramid.obj", MeshFrame::body());
    CHECK(pyramid.faces.size() == 5);
    CHECK(pyramid.dropped_degenerate == 0);
    CHECK(pyramid.signed_volume() == Approx(1.0 / 3.0).epsilon(1e-14));
}

TEST_CASE("mesh: unused and non-finite vertices are refused as such, naming them", "[mesh]") {
    const MeshFrame body = MeshFrame::body();
    // The measured case: one unused vertex at z = -1e30 made the keel, volume 0, GM -4.5e17 m.
    CHECK_THROWS_WITH(parse_obj(kTetraVertices + "v 0 0 -1e30\n" + kTetraFaces, "u.obj", body),
                      "u.obj:5: vertex 5: vertex (0, 0, -1e+30) is used by no facet; an unused "
                      "vertex would still count in the hull's extent (keel, depth)");
    CHECK_THROWS_WITH(parse_obj("v 0 0 0\nv 10 0 0\nv 5 5 5\nv 0 10 0\nv 0 0 10\n"
                                "f 1 4 2\nf 1 2 5\nf 1 5 4\nf 2 4 5\n",
                                "mid.obj", body),
                      Catch::StartsWith("mid.obj:3: vertex 3: vertex (5, 5, 5) is used by no facet"));
    // STL: a facet with a repeated vertex is dropped; a vertex only it used is then unused.
    std::string spike = ascii_tetra();
    spike.insert(spike.find("endsolid"), ascii_facet("0 0 0", "0 0 0", "0 0 0", "0 0 -1e30"));
    CHECK_THROWS_WITH(parse_stl(spike, "spike.stl", body),
                      Catch::StartsWith("spike.stl:34: facet 4: vertex (0, 0, -1e+30) is used by no "
                                        "facet (facets with a repeated vertex are dropped at load: 1 here)"));
    // NaN and Inf: named as not finite, not as "normals point inwards".
    CHECK_THROWS_WITH(parse_obj("v 0 0 0\nv 10 0 0\nv 0 10 0\nv 0 0 nan\n" + kTetraFaces, "n.obj", body),
                      "n.obj:4: vertex 4: coordinate 'nan' is not a finite number");
    CHECK_THROWS_WITH(parse_obj("v 0 0 0\nv 10 0 0\nv 0 10 0\nv 0 0 1e400\n" + kTetraFaces, "i.obj", body),
                      "i.obj:4: vertex 4: coordinate '1e400' is not a finite number");
    std::string nan_ascii = ascii_tetra();
    nan_ascii.replace(nan_ascii.find("0 10 0"), 6, "0 nan 0");
    CHECK_THROWS_WITH(parse_stl(nan_ascii, "n.stl", body),
                      "n.stl:5: facet 0: vertex coordinate 'nan' is not a finite number");
    std::string nan_binary = binary_tetra();
    const float nan = std::numeric_limits<float>::quiet_NaN();
    std::memcpy(&nan_binary[84 + 50 + 12 + 12 + 8], &nan, 4);  // facet 1, vertex 1, z
    CHECK_THROWS_WITH(parse_stl(nan_binary, "n.stl", body),
                      "n.stl: facet 1 (byte 134): vertex 1 has a non-finite coordinate (NaN or Inf)");
    // Finite but absurd: beyond 1e5 m (here a file in mm read as metres would be).
    CHECK_THROWS_WITH(parse_obj("v 0 0 0\nv 2e5 0 0\nv 0 10 0\nv 0 0 10\n" + kTetraFaces, "mm.obj", body),
                      Catch::StartsWith("mm.obj:2: vertex 2: vertex (200000, 0, 0) is more than 1e5 m"));
    // ... or absurdly small: a 1e-100 m tetrahedron used to float "converged" at 90 deg heel.
    CHECK_THROWS_WITH(parse_obj("v 0 0 0\nv 1e-100 0 0\nv 0 1e-100 0\nv 0 0 1e-100\n" + kTetraFaces, "tiny.obj", body),
                      "tiny.obj: the mesh is 1e-100 m across at most, less than 0.1 mm: not a hull in "
                      "metres (wrong units?)");
}

TEST_CASE("mesh: malformed STL is refused naming the file and the place", "[mesh]") {
    const MeshFrame body = MeshFrame::body();
    CHECK_THROWS_WITH(parse_stl("", "e.stl", body), "e.stl: empty file");
    CHECK_THROWS_WITH(parse_stl("abc", "s.stl", body), Catch::StartsWith("s.stl: 3 bytes: too short for a binary STL"));
    // Binary: the header's count against the size (one more facet than there is; 2^32 - 1).
    std::string more = binary_tetra();
    const std::uint32_t five = 5, huge = 0xFFFFFFFFu;
    std::memcpy(&more[80], &five, 4);
    CHECK_THROWS_WITH(parse_stl(more, "c.stl", body),
                      Catch::StartsWith("c.stl: binary STL header says 5 facets (84 + 50 x 5 = 334 "
                                        "bytes) but the file has 284 bytes"));
    std::memcpy(&more[80], &huge, 4);
    CHECK_THROWS_WITH(parse_stl(more, "h.stl", body),
                      Catch::StartsWith("h.stl: binary STL header says 4294967295 facets"));
    CHECK_THROWS_WITH(parse_stl(binary_tetra().substr(0, 274), "t.stl", body),
                      Catch::Contains("says 4 facets (84 + 50 x 4 = 284 bytes) but the file has 274"));
    // ASCII: truncated inside a facet, a facet with 2 vertices, junk, no endsolid.
    const std::string a = ascii_tetra();
    CHECK_THROWS_WITH(parse_stl(a.substr(0, a.rfind("vertex") - 3), "tr.stl", body),
                      "tr.stl:23: facet 3: the file ends inside the facet (expected 'vertex'): truncated?");
    std::string two = a;
    two.erase(two.find("   vertex 10 0 0\n  endloop"), 17);
    CHECK_THROWS_WITH(parse_stl(two, "two.stl", body),
                      "two.stl:6: facet 0: expected 'vertex', got 'endloop' (STL facets have 3 vertices)");
    CHECK_THROWS_WITH(parse_stl("solid x\nfacet normal 0 0 1 outer loop vertex 0 0 zz\n", "z.stl", body),
                      "z.stl:2: facet 0: bad vertex coordinate 'zz'");
    CHECK_THROWS_WITH(parse_stl("solid x\nfoo\n", "f.stl", body), "f.stl:2: expected 'facet' or 'endsolid', got 'foo'");
    CHECK_THROWS_WITH(parse_stl(a.substr(0, a.find("endsolid")), "ne.stl", body),
                      "ne.stl:29: the file ends without 'endsolid' (truncated?)");
    CHECK_THROWS_WITH(parse_stl("solid x\nendsolid x\n", "o.stl", body), "o.stl: no facets");
    // A single triangle is not a closed hull.
    CHECK_THROWS_WITH(
        parse_stl("solid x\n" + ascii_facet("0 0 -1", "0 0 0", "0 10 0", "10 0 0") + "endsolid x\n", "one.stl", body),
        "one.stl:2: facet 0: open edge (0, 0, 0)-(0, 10, 0) (the mesh is not closed)");
    // A binary file whose header begins with "solid" but whose size is wrong: both readings told.
    std::string solid_short = binary_tetra().substr(0, 274);
    solid_short.replace(0, 5, "solid");
    CHECK_THROWS_WITH(parse_stl(solid_short, "ss.stl", body),
                      Catch::Contains("; as binary STL: binary STL header says 4 facets"));
}

TEST_CASE("mesh: malformed OBJ is refused naming the file, the line and the face", "[mesh]") {
    const MeshFrame body = MeshFrame::body();
    const std::string v = kTetraVertices;
    CHECK_THROWS_WITH(parse_obj("", "e.obj", body), "e.obj: no faces");
    CHECK_THROWS_WITH(parse_obj(v + "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 9\n", "o.obj", body),
                      "o.obj:8: facet 3: vertex index 9 refers to no vertex defined so far (4)");
    CHECK_THROWS_WITH(parse_obj(v + "f 1 3 0\n", "z.obj", body),
                      "z.obj:5: facet 0: vertex index 0 (OBJ numbers vertices from 1)");
    CHECK_THROWS_WITH(parse_obj(v + "f 1 3 -5\n", "n.obj", body),
                      "n.obj:5: facet 0: vertex index -5 refers to no vertex defined so far (4)");
    CHECK_THROWS_WITH(parse_obj(v + "f 1 3\n", "t.obj", body), "t.obj:5: facet 0: 2 vertices, a face needs at least 3");
    CHECK_THROWS_WITH(parse_obj(v + "f 1 3 99999999999999999999\n", "h.obj", body),
                      "h.obj:5: facet 0: bad vertex index '99999999999999999999'");
    CHECK_THROWS_WITH(parse_obj(v + "f 1 3 2147483647\n", "m.obj", body),
                      "m.obj:5: facet 0: vertex index 2147483647 refers to no vertex defined so far (4)");
    CHECK_THROWS_WITH(parse_obj(v + "f 1 3 2x\n", "x.obj", body), "x.obj:5: facet 0: bad vertex index '2x'");
    CHECK_THROWS_WITH(parse_obj(v + "f 1 3/a 2\n", "y.obj", body), "y.obj:5: facet 0: bad vertex index '3/a'");
    CHECK_THROWS_WITH(parse_obj("v 0 0 0 junk\n", "j.obj", body), "j.obj:1: vertex 1: 'junk' is not a number");
    CHECK_THROWS_WITH(parse_obj("v 0 0\n", "s.obj", body),
                      "s.obj:1: vertex 1: 2 numbers, expected x y z (optionally w, or r g b)");
    CHECK_THROWS_WITH(parse_obj("v 0 0 0 2\n", "w.obj", body), "w.obj:1: vertex 1: w = 2 (only w = 1 is supported)");
    CHECK_THROWS_WITH(parse_obj(v + "curv 0 1 1 2\n", "c.obj", body), "c.obj:5: unsupported OBJ statement 'curv'");
    // One triangle: vertex 4 is unused (and the triangle is not closed).
    CHECK_THROWS_WITH(parse_obj(v + "f 1 3 2\n", "one.obj", body),
                      Catch::StartsWith("one.obj:4: vertex 4: vertex (0, 0, 10) is used by no facet"));
    // Binary bytes read as OBJ: quoted printable, not raw.
    CHECK_THROWS_WITH(parse_obj(std::string("\x01\xff junk\n", 8), "b.obj", body),
                      "b.obj:1: unsupported OBJ statement '\\x01\\xff'");
}
