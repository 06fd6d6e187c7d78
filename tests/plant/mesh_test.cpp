// Mesh loading (STL ASCII/binary, OBJ), frame mapping, closed/outward checks, test hulls.
#include <catch2/catch.hpp>
#include <cstdio>
#include <fstream>
#include <string>

#include "detune/plant/mesh.hpp"

using namespace detune::plant;

namespace {
std::string tmp(const std::string& name) { return "/tmp/detune_mesh_test_" + name; }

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
  CHECK(load_mesh(tmp("tetra.obj"), MeshFrame::body()).signed_volume() ==
        Approx(1.0 / 6.0).epsilon(1e-14));
  // Another convention: a file already in the body frame, scaled from mm.
  MeshFrame mm = MeshFrame::body();
  mm.scale = 1e-3;
  CHECK(load_obj(tmp("cube.obj"), mm).signed_volume() == Approx(1e-9).epsilon(1e-12));
}

TEST_CASE("mesh: a bad mesh is refused naming the file and the first offending facet", "[mesh]") {
  // Open: drop the last face of the tetrahedron.
  write(tmp("open.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\n");
  CHECK_THROWS_WITH(load_obj(tmp("open.obj"), MeshFrame::body()),
                    Catch::Contains("open.obj: facet 0: open edge"));
  // One facet flipped: facet 2 disagrees with its neighbours.
  write(tmp("flip.obj"),
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 3 4\nf 2 3 4\n");
  CHECK_THROWS_WITH(load_obj(tmp("flip.obj"), MeshFrame::body()),
                    Catch::Contains("flip.obj: facet 0: orientation inconsistent"));
  // All facets inward: consistent, but negative volume.
  write(tmp("inward.obj"),
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 4 2\nf 1 3 4\nf 2 4 3\n");
  CHECK_THROWS_WITH(load_obj(tmp("inward.obj"), MeshFrame::body()),
                    Catch::Contains("inward.obj: facet 0: normals point inwards"));
  CHECK_THROWS_AS(load_obj(tmp("inward.obj"), MeshFrame::body()), std::runtime_error);
  // STL whose stored normal contradicts its vertex order (facet 1).
  write(tmp("badnormal.stl"),
        "solid t\n"
        "facet normal 0 0 -1\nouter loop\nvertex 0 0 0\nvertex 0 1 0\nvertex 1 0 0\nendloop\nendfacet\n"
        "facet normal 0 1 0\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 0 1\nendloop\nendfacet\n"
        "facet normal -1 0 0\nouter loop\nvertex 0 0 0\nvertex 0 0 1\nvertex 0 1 0\nendloop\nendfacet\n"
        "facet normal 1 1 1\nouter loop\nvertex 1 0 0\nvertex 0 1 0\nvertex 0 0 1\nendloop\nendfacet\n"
        "endsolid t\n");
  // Facet 1 has vertex order (0,0,0),(1,0,0),(0,0,1): right-hand normal -y, stored +y.
  CHECK_THROWS_WITH(load_stl(tmp("badnormal.stl"), MeshFrame::body()),
                    Catch::Contains("badnormal.stl: facet 1: stored normal"));
  CHECK_THROWS_WITH(load_mesh(tmp("x.ply")), Catch::Contains("unknown mesh format"));
  write(tmp("junk.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n");
  CHECK_THROWS_WITH(load_obj(tmp("junk.obj")), Catch::Contains("junk.obj:4: facet 0: bad vertex index 'x'"));
  CHECK_THROWS_WITH(load_stl(tmp("does-not-exist.stl")), Catch::Contains("cannot open"));
}
