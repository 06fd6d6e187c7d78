#pragma once
// What a mesh parser collects before it becomes a Mesh (private to the plant library): the
// points and facets as the file has them and where each came from, so that every refusal
// after welding can still name the file's place (line, facet, OBJ vertex number).
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "detune/plant/mesh.hpp"

namespace detune::plant::detail {

struct Soup {
    std::vector<Eigen::Vector3d> points;     // file frame, finite (the parsers refuse others)
    std::vector<std::array<int, 4>> facets;  // indices into points; [3] = -1 for triangles
    std::vector<Eigen::Vector3d> normals;    // stored STL facet normals, file frame (else empty)
    // The file's place of a point and of a facet, e.g. "hull.obj:5: vertex 5" or
    // "hull.stl:22: facet 3".
    std::function<std::string(std::size_t point)> point_place;
    std::function<std::string(std::size_t facet)> facet_place;
};

// Welds bit-identical points (-0 = +0), maps them with `frame`, merges repeated neighbouring
// corners (a quad with two equal neighbours becomes a triangle), drops facets left without
// area (counted in Mesh::dropped_degenerate) and runs check_mesh() naming the soup's places.
Mesh mesh_from_soup(const Soup& soup, const MeshFrame& frame, const std::string& source);

// A word of the file as a message shows it: quoted, at most 40 characters, bytes that are not
// printable ASCII as \xNN (a binary file read as text must not garble the terminal).
std::string quoted(const std::string& word);

// The STL readers behind parse_stl(), filling `soup` from the whole file.
void read_binary_stl(const std::string& bytes, const std::string& source, Soup& soup);
void read_ascii_stl(const std::string& bytes, const std::string& source, Soup& soup);

}  // namespace detune::plant::detail
