// From a parser's triangle soup to a checked Mesh: welding, degenerate facets, file places.
#include "mesh_soup.hpp"

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <unordered_map>

namespace detune::plant::detail {

namespace {

// Exact coordinates as a hash key (-0 and +0 made equal before).
struct PointKey {
    double x, y, z;
    bool operator==(const PointKey& o) const { return std::memcmp(this, &o, sizeof o) == 0; }
};
struct PointKeyHash {
    std::size_t operator()(const PointKey& k) const {
        std::uint64_t h[3];
        std::memcpy(h, &k, sizeof h);
        const std::uint64_t x = h[0] * 0x9E3779B97F4A7C15ull ^ (h[1] + 0x632BE59BD9B4E019ull) * 0xBF58476D1CE4E5B9ull ^
                                (h[2] + 0x94D049BB133111EBull);
        return static_cast<std::size_t>(x ^ (x >> 31));
    }
};

struct Welded {
    std::vector<Eigen::Vector3d> vertices;  // file frame
    std::vector<int> vertex_of_point;       // soup point -> welded vertex
    std::vector<std::size_t> first_point;   // welded vertex -> first soup point at its position
};

Welded weld_points(const std::vector<Eigen::Vector3d>& points) {
    Welded w;
    std::unordered_map<PointKey, int, PointKeyHash> index;
    index.reserve(points.size());
    w.vertex_of_point.resize(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
        const PointKey k{points[i].x() + 0.0, points[i].y() + 0.0, points[i].z() + 0.0};
        auto it = index.find(k);
        if (it == index.end()) {
            it = index.emplace(k, static_cast<int>(w.vertices.size())).first;
            w.vertices.push_back(points[i]);
            w.first_point.push_back(i);
        }
        w.vertex_of_point[i] = it->second;
    }
    return w;
}

// The facet with cyclically repeated corners merged (a quad with two welded neighbours, as at
// a stem, is the triangle of the other three), or nullopt when it has no area left: fewer
// than three distinct corners, or a corner that comes back non-adjacently (a b a c).
std::optional<std::array<int, 4>> without_repeats(const std::array<int, 4>& g) {
    const int n = g[3] < 0 ? 3 : 4;
    std::array<int, 4> out{-1, -1, -1, -1};
    int k = 0;
    for (int i = 0; i < n; ++i)
        if (g[i] != g[(i + 1) % n]) out[k++] = g[i];
    if (k < 3) return std::nullopt;
    for (int i = 0; i < k; ++i)
        for (int j = i + 1; j < k; ++j)
            if (out[i] == out[j]) return std::nullopt;
    return out;
}

}  // namespace

std::string quoted(const std::string& word) {
    constexpr std::size_t kShown = 40;
    std::string q = "'";
    for (std::size_t i = 0; i < word.size() && i < kShown; ++i) {
        const auto c = static_cast<unsigned char>(word[i]);
        if (c >= 0x20 && c < 0x7f) {
            q += static_cast<char>(c);
        } else {
            char hex[5];
            std::snprintf(hex, sizeof hex, "\\x%02x", c);
            q += hex;
        }
    }
    return q + (word.size() > kShown ? "...'" : "'");
}

Mesh mesh_from_soup(const Soup& s, const MeshFrame& frame, const std::string& source) {
    const Welded w = weld_points(s.points);
    std::vector<std::array<int, 4>> faces;
    std::vector<std::size_t> facet_of_face;  // mesh face -> soup facet, for messages
    std::vector<Eigen::Vector3d> normals;
    faces.reserve(s.facets.size());
    std::size_t dropped = 0;
    for (std::size_t f = 0; f < s.facets.size(); ++f) {
        std::array<int, 4> g{-1, -1, -1, -1};
        const int n = s.facets[f][3] < 0 ? 3 : 4;
        for (int i = 0; i < n; ++i) g[i] = w.vertex_of_point[static_cast<std::size_t>(s.facets[f][i])];
        const auto kept = without_repeats(g);
        if (!kept) {
            ++dropped;
            continue;
        }
        faces.push_back(*kept);
        facet_of_face.push_back(f);
        if (!s.normals.empty()) normals.push_back(s.normals[f]);
    }
    if (faces.empty() && dropped > 0)
        throw std::runtime_error(source + ": no facets (all " + std::to_string(dropped) + " have a repeated vertex)");
    Mesh m = make_mesh(w.vertices, faces, frame, source);
    m.dropped_degenerate = dropped;
    for (const auto& n : normals) m.stored_normals.push_back(frame.axes * n);
    MeshPlaces places;
    places.face = [&](std::size_t f) { return s.facet_place(facet_of_face[f]); };
    places.vertex = [&](std::size_t v) { return s.point_place(w.first_point[v]); };
    check_mesh(m, places);
    return m;
}

}  // namespace detune::plant::detail
