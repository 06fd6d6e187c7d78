// Wavefront OBJ into a checked Mesh; every refusal names the file, the line and the face or
// the vertex (as the file numbers it, from 1).
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "detune/plant/mesh.hpp"
#include "mesh_soup.hpp"
#include "parse_number.hpp"

namespace detune::plant {

namespace {

// Statements that carry nothing the hull's surface needs; any other unknown one (free-form
// geometry: cstype, curv, surf, ...) would be geometry this reader cannot see, so it is refused.
const std::set<std::string>& ignored_statements() {
    static const std::set<std::string> s{"vt", "vn", "vp", "g", "o", "s", "mg", "usemtl", "mtllib", "l", "p"};
    return s;
}

std::vector<std::string> split_words(const std::string& line) {
    std::istringstream in(line);
    std::vector<std::string> w;
    for (std::string t; in >> t;) w.push_back(t);
    return w;
}

class ObjReader {
  public:
    explicit ObjReader(const std::string& source) : source_(source) {}

    void read_line(const std::string& raw, int line) {
        line_ = line;
        const std::vector<std::string> w = split_words(raw.substr(0, raw.find('#')));
        if (w.empty()) return;
        if (w[0] == "v") {
            vertex(w);
        } else if (w[0] == "f") {
            face(w);
        } else if (ignored_statements().count(w[0]) == 0) {
            fail("unsupported OBJ statement " + detail::quoted(w[0]));
        }
    }

    detail::Soup finish() {
        if (soup_.facets.empty()) throw std::runtime_error(source_ + ": no faces");
        const std::string src = source_;
        soup_.point_place = [src, lines = vertex_lines_](std::size_t p) {
            return src + ":" + std::to_string(lines[p]) + ": vertex " + std::to_string(p + 1);
        };
        soup_.facet_place = [src, lines = facet_lines_, faces = facet_faces_](std::size_t f) {
            return src + ":" + std::to_string(lines[f]) + ": facet " + std::to_string(faces[f]);
        };
        return std::move(soup_);
    }

  private:
    [[noreturn]] void fail(const std::string& what) const {
        throw std::runtime_error(source_ + ":" + std::to_string(line_) + ": " + what);
    }

    // "v x y z", "v x y z w" (w = 1 only: rational vertices are not a hull) or "v x y z r g b"
    // (vertex colours, ignored).
    void vertex(const std::vector<std::string>& w) {
        const std::string label = "vertex " + std::to_string(soup_.points.size() + 1);
        const std::size_t n = w.size() - 1;
        if (n != 3 && n != 4 && n != 6)
            fail(label + ": " + std::to_string(n) + " numbers, expected x y z (optionally w, or r g b)");
        double v[6];
        for (std::size_t i = 0; i < n; ++i) {
            const auto x = detail::parse_double(w[i + 1]);
            if (!x) fail(label + ": " + detail::quoted(w[i + 1]) + " is not a number");
            if (!std::isfinite(*x))
                fail(label + ": coordinate " + detail::quoted(w[i + 1]) + " is not a finite number");
            v[i] = *x;
        }
        if (n == 4 && v[3] != 1.0) fail(label + ": w = " + w[4] + " (only w = 1 is supported)");
        if (soup_.points.size() == kMaxMeshFacets)
            fail("more than the " + std::to_string(kMaxMeshFacets) + " vertices a hull mesh may have");
        soup_.points.emplace_back(v[0], v[1], v[2]);
        vertex_lines_.push_back(line_);
    }

    // One "i", "i/t", "i//n" or "i/t/n" reference of a face: the 0-based vertex it names.
    int vertex_index(const std::string& ref, const std::string& label) const {
        const std::size_t slash = ref.find('/');
        const auto i = detail::parse_int(ref.substr(0, slash));
        bool tail_ok = true;  // texture and normal indices are ignored, but must be indices
        for (std::size_t at = slash; tail_ok && at != std::string::npos;) {
            const std::size_t next = ref.find('/', at + 1);
            const std::string part = ref.substr(at + 1, next == std::string::npos ? next : next - at - 1);
            tail_ok = part.empty() || detail::parse_int(part).has_value();
            at = next;
        }
        if (!i || !tail_ok) fail(label + ": bad vertex index " + detail::quoted(ref));
        const long count = static_cast<long>(soup_.points.size());
        if (*i == 0) fail(label + ": vertex index 0 (OBJ numbers vertices from 1)");
        const long k = *i < 0 ? count + *i : long{*i} - 1;  // negative: relative to the last vertex
        if (k < 0 || k >= count)
            fail(label + ": vertex index " + std::to_string(*i) + " refers to no vertex defined so far (" +
                 std::to_string(count) + ")");
        return static_cast<int>(k);
    }

    void face(const std::vector<std::string>& w) {
        const std::string label = "facet " + std::to_string(faces_);
        std::vector<int> idx;
        for (std::size_t i = 1; i < w.size(); ++i) idx.push_back(vertex_index(w[i], label));
        if (idx.size() < 3) fail(label + ": " + std::to_string(idx.size()) + " vertices, a face needs at least 3");
        if (soup_.facets.size() + idx.size() > kMaxMeshFacets)
            fail("more than the " + std::to_string(kMaxMeshFacets) + " faces a hull mesh may have");
        if (idx.size() <= 4) {
            add_facet({idx[0], idx[1], idx[2], idx.size() == 4 ? idx[3] : -1});
        } else {  // fan from the first vertex
            for (std::size_t i = 1; i + 1 < idx.size(); ++i) add_facet({idx[0], idx[i], idx[i + 1], -1});
        }
        ++faces_;
    }

    void add_facet(const std::array<int, 4>& f) {
        soup_.facets.push_back(f);
        facet_lines_.push_back(line_);
        facet_faces_.push_back(faces_);
    }

    std::string source_;
    detail::Soup soup_;
    std::vector<int> vertex_lines_, facet_lines_;
    std::vector<std::size_t> facet_faces_;  // soup facet -> the file's face number (fans share it)
    std::size_t faces_ = 0;
    int line_ = 0;
};

}  // namespace

Mesh parse_obj(const std::string& text, const std::string& source, const MeshFrame& frame) {
    ObjReader reader(source);
    std::size_t start = 0;
    for (int line = 1; start <= text.size(); ++line) {
        const std::size_t end = std::min(text.find('\n', start), text.size());
        reader.read_line(text.substr(start, end - start), line);
        start = end + 1;
    }
    return detail::mesh_from_soup(reader.finish(), frame, source);
}

}  // namespace detune::plant
