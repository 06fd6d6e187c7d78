// STL, binary and ASCII, into a checked Mesh; every refusal names the file and the facet (and
// the line, for ASCII).
#include <Eigen/Core>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>

#include "detune/plant/mesh.hpp"
#include "mesh_soup.hpp"
#include "parse_number.hpp"

namespace detune::plant {

namespace detail {

namespace {

constexpr std::size_t kHeaderBytes = 84;  // 80-byte header + uint32 facet count
constexpr std::size_t kFacetBytes = 50;   // normal, 3 vertices (12 float32), uint16 attribute

std::uint32_t binary_facet_count(const std::string& bytes) {
    std::uint32_t n;
    std::memcpy(&n, bytes.data() + 80, 4);
    return n;
}

bool sized_as_binary(const std::string& bytes) {
    return bytes.size() >= kHeaderBytes &&
           bytes.size() == kHeaderBytes + kFacetBytes * std::size_t{binary_facet_count(bytes)};
}

bool begins_with_solid(const std::string& bytes) {
    if (bytes.size() < 5) return false;
    for (std::size_t i = 0; i < 5; ++i)
        if (std::tolower(static_cast<unsigned char>(bytes[i])) != "solid"[i]) return false;
    return true;
}

// What a file that is neither STL form looks like, for the refusal.
std::string not_stl(const std::string& bytes) {
    if (bytes.empty()) return "empty file";
    if (bytes.size() < kHeaderBytes)
        return std::to_string(bytes.size()) +
               " bytes: too short for a binary STL (84-byte header and facet count) and not ASCII "
               "STL (does not begin with 'solid')";
    const std::uint32_t n = binary_facet_count(bytes);
    return "binary STL header says " + std::to_string(n) + " facets (84 + 50 x " + std::to_string(n) + " = " +
           std::to_string(kHeaderBytes + kFacetBytes * std::size_t{n}) + " bytes) but the file has " +
           std::to_string(bytes.size()) + " bytes (truncated, or not STL: ASCII STL begins with 'solid')";
}

std::string facet_label(const std::string& source, std::size_t facet) {
    return source + ": facet " + std::to_string(facet);
}

}  // namespace

void read_binary_stl(const std::string& bytes, const std::string& source, Soup& s) {
    const std::uint32_t n = binary_facet_count(bytes);
    if (n > kMaxMeshFacets)
        throw std::runtime_error(source + ": " + std::to_string(n) + " facets, more than the " +
                                 std::to_string(kMaxMeshFacets) + " a hull mesh may have");
    s.points.reserve(3 * std::size_t{n});
    for (std::uint32_t f = 0; f < n; ++f) {
        const std::size_t offset = kHeaderBytes + kFacetBytes * std::size_t{f};
        float v[12];
        std::memcpy(v, bytes.data() + offset, sizeof v);
        s.normals.emplace_back(v[0], v[1], v[2]);
        const int first = static_cast<int>(s.points.size());
        for (int i = 0; i < 3; ++i) {
            const Eigen::Vector3d p(v[3 + 3 * i], v[4 + 3 * i], v[5 + 3 * i]);
            if (!p.allFinite())
                throw std::runtime_error(facet_label(source, f) + " (byte " + std::to_string(offset) + "): vertex " +
                                         std::to_string(i) + " has a non-finite coordinate (NaN or Inf)");
            s.points.push_back(p);
        }
        s.facets.push_back({first, first + 1, first + 2, -1});
    }
    s.facet_place = [source](std::size_t f) { return facet_label(source, f); };
    s.point_place = [source](std::size_t p) { return facet_label(source, p / 3); };
}

namespace {

// White-space separated words of a text with the line each is on.
class Words {
  public:
    explicit Words(const std::string& text) : text_(text) {}
    // The next word, or false at the end of the text.
    bool next(std::string& word) {
        while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) {
            if (text_[pos_] == '\n') ++line_;
            ++pos_;
        }
        if (pos_ == text_.size()) return false;
        const std::size_t start = pos_;
        while (pos_ < text_.size() && !std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
        word.assign(text_, start, pos_ - start);
        word_line_ = line_;
        return true;
    }
    void skip_rest_of_line() {  // the free-form name after 'solid' and 'endsolid'
        while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
    }
    int line() const { return word_line_; }  // of the last word returned

  private:
    const std::string& text_;
    std::size_t pos_ = 0;
    int line_ = 1, word_line_ = 1;
};

bool is_keyword(const std::string& word, const char* keyword) {
    if (word.size() != std::strlen(keyword)) return false;
    for (std::size_t i = 0; i < word.size(); ++i)
        if (std::tolower(static_cast<unsigned char>(word[i])) != keyword[i]) return false;
    return true;
}

// Reads one facet ("facet" already read) in the grammar
//   facet normal nx ny nz / outer loop / vertex x y z (3 times) / endloop / endfacet.
class AsciiFacetReader {
  public:
    AsciiFacetReader(Words& words, const std::string& source, Soup& soup)
        : words_(words), source_(source), soup_(soup) {}

    void read(std::size_t facet, std::vector<int>& point_lines) {
        facet_ = facet;
        facet_line_ = words_.line();
        expect("normal");
        Eigen::Vector3d normal;
        for (int i = 0; i < 3; ++i) normal[i] = number("normal");
        // A non-finite stored normal (writers normalise the zero normal of a degenerate facet)
        // tells nothing: taken as "not given", like a zero normal.
        if (!normal.allFinite()) normal.setZero();
        expect("outer");
        expect("loop");
        const int first = static_cast<int>(soup_.points.size());
        for (int k = 0; k < 3; ++k) {
            expect("vertex");
            const int line = words_.line();
            Eigen::Vector3d p;
            for (int i = 0; i < 3; ++i) {
                p[i] = number("vertex");
                if (!std::isfinite(p[i])) fail(line, "vertex coordinate " + quoted(word_) + " is not a finite number");
            }
            soup_.points.push_back(p);
            point_lines.push_back(line);
        }
        expect("endloop");
        expect("endfacet");
        soup_.facets.push_back({first, first + 1, first + 2, -1});
        soup_.normals.push_back(normal);
    }

  private:
    [[noreturn]] void fail(int line, const std::string& what) const {
        throw std::runtime_error(source_ + ":" + std::to_string(line) + ": facet " + std::to_string(facet_) + ": " +
                                 what);
    }
    void expect(const char* keyword) {
        if (!words_.next(word_))
            fail(facet_line_, std::string("the file ends inside the facet (expected '") + keyword + "'): truncated?");
        if (!is_keyword(word_, keyword))
            fail(words_.line(), std::string("expected '") + keyword + "', got " + quoted(word_) +
                                    (is_keyword(word_, "endloop") ? " (STL facets have 3 vertices)" : ""));
    }
    double number(const char* what) {
        if (!words_.next(word_))
            fail(facet_line_,
                 std::string("the file ends inside the facet (expected a ") + what + " coordinate): truncated?");
        const auto v = parse_double(word_);
        if (!v) fail(words_.line(), std::string("bad ") + what + " coordinate " + quoted(word_));
        return *v;
    }

    Words& words_;
    const std::string& source_;
    Soup& soup_;
    std::size_t facet_ = 0;
    int facet_line_ = 0;
    std::string word_;
};

}  // namespace

void read_ascii_stl(const std::string& bytes, const std::string& source, Soup& s) {
    Words words(bytes);
    std::string word;
    words.next(word);  // "solid", checked by the caller
    words.skip_rest_of_line();
    std::vector<int> point_lines, facet_lines;
    AsciiFacetReader facet(words, source, s);
    bool ended = false;  // after 'endsolid': only another 'solid' may follow
    while (words.next(word)) {
        const int line = words.line();
        auto fail = [&](const std::string& what) {
            throw std::runtime_error(source + ":" + std::to_string(line) + ": " + what);
        };
        if (ended) {
            if (!is_keyword(word, "solid")) fail(quoted(word) + " after 'endsolid'");
            words.skip_rest_of_line();
            ended = false;
        } else if (is_keyword(word, "endsolid")) {
            words.skip_rest_of_line();
            ended = true;
        } else if (is_keyword(word, "facet")) {
            if (s.facets.size() == kMaxMeshFacets)
                fail("more than the " + std::to_string(kMaxMeshFacets) + " facets a hull mesh may have");
            facet_lines.push_back(line);
            facet.read(s.facets.size(), point_lines);
        } else {
            fail("expected 'facet' or 'endsolid', got " + quoted(word));
        }
    }
    if (!ended)
        throw std::runtime_error(source + ":" + std::to_string(words.line()) +
                                 ": the file ends without 'endsolid' (truncated?)");
    s.facet_place = [source, facet_lines](std::size_t f) {
        return source + ":" + std::to_string(facet_lines[f]) + ": facet " + std::to_string(f);
    };
    s.point_place = [source, point_lines](std::size_t p) {
        return source + ":" + std::to_string(point_lines[p]) + ": facet " + std::to_string(p / 3);
    };
}

}  // namespace detail

Mesh parse_stl(const std::string& bytes, const std::string& source, const MeshFrame& frame) {
    detail::Soup soup;
    // A binary header may begin with "solid" too (many writers put the name there): the size
    // decides first.
    if (detail::sized_as_binary(bytes)) {
        detail::read_binary_stl(bytes, source, soup);
    } else if (detail::begins_with_solid(bytes)) {
        try {
            detail::read_ascii_stl(bytes, source, soup);
        } catch (const std::runtime_error& e) {
            // A binary file whose header begins with "solid" but whose size is wrong lands here.
            if (bytes.size() >= detail::kHeaderBytes && bytes.find('\0') != std::string::npos)
                throw std::runtime_error(std::string(e.what()) + "; as binary STL: " + detail::not_stl(bytes));
            throw;
        }
    } else {
        throw std::runtime_error(source + ": " + detail::not_stl(bytes));
    }
    if (soup.facets.empty()) throw std::runtime_error(source + ": no facets");
    return detail::mesh_from_soup(soup, frame, source);
}

}  // namespace detune::plant
