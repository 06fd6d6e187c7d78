// libFuzzer target: the hull mesh parsers and the hydrostatics behind `detune hydrostatics`
// (issue 12, "no crash, no nonsense on bad input").
// Input bytes -> parse_stl() and parse_obj() (the code load_mesh() runs on a file's bytes),
// each either refuses (an exception derived from std::exception) or returns a mesh whose
// every vertex is finite, used and within kMaxMeshCoordinate, which spans at least
// kMinMeshExtent, whose every face index names a vertex, and whose enclosed volume is finite
// and positive. For such a mesh, the calm-water hydrostatics at a quarter, half and all of
// its depth, and the static equilibrium for half of its closed volume's displacement with
// the CG at the centre of its bounding box, are each either refused or finite in every field
// (and their JSON has no nan or inf).
// A violated property prints what and aborts; ASan/UBSan findings are fatal.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <optional>
#include <string>
#include <vector>

#include "detune/plant/hydrostatics.hpp"
#include "detune/plant/mesh.hpp"

using namespace detune::plant;

namespace {

[[noreturn]] void violated(const char* parser, const std::string& what) {
    std::fprintf(stderr, "fuzz_mesh_load: %s: property violated: %s\n", parser, what.c_str());
    std::abort();
}

void check_accepted_mesh(const char* parser, const Mesh& m) {
    if (m.faces.empty()) violated(parser, "accepted a mesh without faces");
    std::vector<bool> used(m.vertices.size(), false);
    for (std::size_t f = 0; f < m.faces.size(); ++f)
        for (int i = 0; i < m.face_size(f); ++i) {
            const int v = m.faces[f][i];
            if (v < 0 || static_cast<std::size_t>(v) >= m.vertices.size())
                violated(parser, "face " + std::to_string(f) + " has index " + std::to_string(v));
            used[static_cast<std::size_t>(v)] = true;
        }
    for (std::size_t v = 0; v < m.vertices.size(); ++v) {
        if (!m.vertices[v].allFinite()) violated(parser, "vertex " + std::to_string(v) + " not finite");
        if (!(m.vertices[v].cwiseAbs().maxCoeff() <= kMaxMeshCoordinate))
            violated(parser, "vertex " + std::to_string(v) + " beyond kMaxMeshCoordinate");
        if (!used[v]) violated(parser, "vertex " + std::to_string(v) + " unused");
    }
    if (!((m.max_corner() - m.min_corner()).maxCoeff() >= kMinMeshExtent))
        violated(parser, "accepted a mesh smaller than kMinMeshExtent");
    const double volume = m.signed_volume();
    if (!(std::isfinite(volume) && volume > 0.0))
        violated(parser, "accepted a mesh of volume " + std::to_string(volume));
}

void check_report(const char* parser, const char* what, const HydrostaticReport& r) {
    const double fields[] = {r.volume_m3, r.cob_m.x(), r.cob_m.y(),      r.cob_m.z(), r.waterplane_area_m2,
                             r.bm_t_m,    r.bm_l_m,    r.wetted_area_m2, r.draught_m, r.trim_deg,
                             r.heel_deg,  r.gm_t_m,    r.gm_l_m};
    for (const double x : fields)
        if (!std::isfinite(x)) violated(parser, std::string(what) + ": a non-finite field");
    if (r.has_mass && !r.converged) violated(parser, std::string(what) + ": unconverged result");
    const std::string json = r.to_json();
    if (json.find("nan") != std::string::npos || json.find("inf") != std::string::npos)
        violated(parser, std::string(what) + ": JSON " + json);
}

// Runs `f`; a refusal (any std::exception) is a valid outcome, a result must pass `check`.
template <class F>
void refused_or_finite(const char* parser, const char* what, F f) {
    std::optional<HydrostaticReport> r;
    try {
        r = f();
    } catch (const std::exception&) {
        return;
    }
    check_report(parser, what, *r);
}

void check_hydrostatics(const char* parser, const Mesh& m) {
    const double depth = hull_depth(m);
    for (const double fraction : {0.25, 0.5, 1.0})
        refused_or_finite(parser, "hydrostatics at a draught",
                          [&] { return hydrostatics(m, fraction * depth, std::nullopt); });
    const double rho = 1025.0;
    const Eigen::Vector3d centre = 0.5 * (m.min_corner() + m.max_corner());
    const MassProperties half{0.5 * rho * m.signed_volume(), m.frame.to_file(centre)};
    refused_or_finite(parser, "equilibrium", [&] { return hydrostatics(m, std::nullopt, half, rho); });
}

template <class Parse>
void fuzz_one(const char* parser, const std::string& bytes, Parse parse) {
    std::optional<Mesh> m;
    try {
        m = parse(bytes);
    } catch (const std::exception&) {
        return;  // refused: the message is the loader's business (tests/plant/mesh_test.cpp)
    }
    check_accepted_mesh(parser, *m);
    check_hydrostatics(parser, *m);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string bytes(reinterpret_cast<const char*>(data), size);
    fuzz_one("parse_stl", bytes, [](const std::string& b) { return parse_stl(b, "fuzz.stl"); });
    fuzz_one("parse_obj", bytes, [](const std::string& b) { return parse_obj(b, "fuzz.obj"); });
    return 0;
}
