// Float build drift: runs drift_driver_double and drift_driver_float (the
// same closed loops -- Chapter 6 scenarios 1-3 with the ramp, the Chapter 7
// seekers es and es_lcm, and the NMPC where the bridge has it -- against the
// same double-precision reduced plant), compares their per-cycle outputs and
// states how far the float firmware drifts from the double one.
// Usage: float_drift_check DOUBLE_DRIVER FLOAT_DRIVER WORK_DIR
//
// The plant and its sensor-noise sequence are identical in both runs, so what
// differs is the firmware's rounding, fed back through the plant. Two kinds of
// bound, one per kind of law:
//
// Chapter 6, the ramp (a law of time): the two builds follow the same path,
// cycle by cycle, to within what the ship's own instruments resolve, so the
// float build's difference could not be told from one sensor's noise or
// resolution:
//   shaft set-point, max < 0.005 rev/s: one step of the shaft set-point's
//     rate limiter (n_dot_max dt = 0.05 rev/s^2 x 0.1 s), which is also the
//     tacho's noise (1 sigma). Where the demand sits at a rate-limit or a
//     speed-log quantum (0.01 m/s) boundary, the float build may take a
//     limited step one cycle earlier or later than the double build; the
//     two then rejoin (seen: short episodes of up to ~4e-3 rev/s);
//   shaft set-point, rms < 0.001 rev/s: during the ramp the speed
//     controller's feed-forward u_d' is the difference of the rate-limited
//     set-point (~7 m/s) over one step, which in float carries a relative
//     error of about eps_f u / (u_dot dt) = 6e-8 x 7 / (0.008 x 0.1) = 5e-4
//     -- a thrust error of ~400 N, some 1e-4 rev/s of shaft speed; 10x that;
//   rudder set-point, max < 0.1 deg: the rudder indicator's resolution;
//   roll (plant truth), max < 0.02 deg: the MRU's roll noise (1 sigma);
//   the same mode (MONITOR/ACTIVE) on every cycle, the same cycle count.
//
// Chapter 7, the seekers (es, es_lcm, mpc: feedback searches): the paths part.
// A seeker moves its estimate by the gradient it demodulates from a dither,
// the limit-cycle seeker's L1 speed loop works against the shaft rate limiter
// (its set-point moves in 0.005 rev/s steps even before activation) and the
// NMPC picks among active sets, so a rounding difference of 1e-7 changes
// which step is taken, and the two builds take different paths to the same
// end. No instrument-sized per-cycle bound holds (seen when this was written:
// set-points up to 0.5 rev/s and 2.4 deg, roll up to 2.6 deg apart mid-search
// for es; noise seeds part them by 1.1 rev/s, 5.4 deg and 10 deg). The
// reference is what the same double build does under another realisation of
// the sensor noise (run.seed 2..5), a perturbation the bridge must tolerate
// anyway: for every figure below, the float build's difference from the
// double build must be no larger than the largest difference between the
// double build's runs with seeds 2..5 and seed 1 -- the float build's drift
// cannot be told from a different noise sequence -- or than what the
// instruments resolve, whichever is larger (a figure at its floor, such as a
// final roll of 0.001 deg, differs between seeds by 1e-5 deg, which no sensor
// could see; the resolutions are the Chapter 6 ones):
//   max and rms |d shaft set-point| (resolution 0.005 rev/s), |d rudder
//   set-point| (0.1 deg), |d roll| (0.02 deg) over the run;
//   |d peak roll|, |d final roll amplitude| (max |roll| over the last 100 s)
//   (0.02 deg);
//   |d settled omega_e estimate| (mean over the last 200 s) (2e-4 rad/s: the
//   speed log's 0.01 m/s quantum through (7.16), k_w du = omega_0^2 / g du
//   = 0.0193 x 0.01);
//   |d activation cycle| (1 cycle: the detected amplitude crosses 3 deg a
//   cycle earlier or later).
// And the float build must itself meet the Chapter 7 SIL test's end
// criterion (tests/sil/chapter7_test.cpp): final roll amplitude < 0.05 deg.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace {

struct Row {
    double t, shaft, rudder, roll;
    int mode, rc;
    double speed_sp, omega_e;
};

std::vector<Row> read_csv(const std::string& path) {
    std::ifstream in(path);
    std::vector<Row> rows;
    std::string line;
    std::getline(in, line);  // header
    while (std::getline(in, line)) {
        std::replace(line.begin(), line.end(), ',', ' ');
        std::istringstream s(line);
        Row r{};
        s >> r.t >> r.shaft >> r.rudder >> r.roll >> r.mode >> r.rc >> r.speed_sp >> r.omega_e;
        rows.push_back(r);
    }
    return rows;
}

constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr std::size_t kFinalCycles = 1000;       // the last 100 s at 10 Hz (chapter7_test's final window)
constexpr std::size_t kSettledCycles = 2000;     // the last 200 s
constexpr double kFinalRollBound = 0.05 * kDeg;  // chapter7_test: final roll amplitude < 0.05 deg

// How far run b is from run a (same cycles). Angles in rad.
struct Drift {
    double max_shaft = 0, rms_shaft = 0, max_rudder = 0, rms_rudder = 0, max_roll = 0, rms_roll = 0;
    double peak_roll = 0, final_roll = 0, settled_omega_e = 0, activation = 0;
    double t_shaft = 0, t_rudder = 0, t_roll = 0;
    long mode_diffs = 0;
    bool finite = true;
    static constexpr int kFigures = 10;
    double figure(int i) const {
        const double v[kFigures] = {max_shaft, rms_shaft, max_rudder, rms_rudder,      max_roll,
                                    rms_roll,  peak_roll, final_roll, settled_omega_e, activation};
        return v[i];
    }
};
const char* const kFigureNames[Drift::kFigures] = {
    "max|dshaft| rev/s", "rms dshaft rev/s", "max|drudder| deg",  "rms drudder deg",      "max|droll| deg",
    "rms droll deg",     "|dpeak roll| deg", "|dfinal roll| deg", "|dsettled w_e| rad/s", "|dactivation| cycles"};
const double kFigureScale[Drift::kFigures] = {1, 1, 1 / kDeg, 1 / kDeg, 1 / kDeg, 1 / kDeg, 1 / kDeg, 1 / kDeg, 1, 1};
// What the instruments resolve, per figure (in the printed units; see the top).
const double kFigureResolution[Drift::kFigures] = {0.005, 0.005, 0.1, 0.1, 0.02, 0.02, 0.02, 0.02, 2e-4, 1};

double final_amplitude(const std::vector<Row>& r) {
    double m = 0;
    for (std::size_t i = r.size() > kFinalCycles ? r.size() - kFinalCycles : 0; i < r.size(); ++i)
        m = std::max(m, std::fabs(r[i].roll));
    return m;
}
double settled_omega_e(const std::vector<Row>& r) {
    const std::size_t n = std::min(kSettledCycles, r.size());
    double s = 0;
    for (std::size_t i = r.size() - n; i < r.size(); ++i) s += r[i].omega_e;
    return n ? s / static_cast<double>(n) : 0.0;
}
long activation_cycle(const std::vector<Row>& r) {
    for (std::size_t i = 0; i < r.size(); ++i)
        if (r[i].mode == 1) return static_cast<long>(i);
    return -1;
}

Drift drift(const std::vector<Row>& a, const std::vector<Row>& b) {
    Drift d;
    double s2 = 0, r2 = 0, p2 = 0, peak_a = 0, peak_b = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        const double ds = std::fabs(b[i].shaft - a[i].shaft);
        const double dr = std::fabs(b[i].rudder - a[i].rudder);
        const double dp = std::fabs(b[i].roll - a[i].roll);
        d.finite = d.finite && std::isfinite(b[i].shaft) && std::isfinite(b[i].rudder) && std::isfinite(b[i].roll);
        if (ds > d.max_shaft) d.max_shaft = ds, d.t_shaft = a[i].t;
        if (dr > d.max_rudder) d.max_rudder = dr, d.t_rudder = a[i].t;
        if (dp > d.max_roll) d.max_roll = dp, d.t_roll = a[i].t;
        s2 += ds * ds;
        r2 += dr * dr;
        p2 += dp * dp;
        peak_a = std::max(peak_a, std::fabs(a[i].roll));
        peak_b = std::max(peak_b, std::fabs(b[i].roll));
        if (b[i].mode != a[i].mode) ++d.mode_diffs;
    }
    const double n = static_cast<double>(a.size());
    d.rms_shaft = std::sqrt(s2 / n);
    d.rms_rudder = std::sqrt(r2 / n);
    d.rms_roll = std::sqrt(p2 / n);
    d.peak_roll = std::fabs(peak_b - peak_a);
    d.final_roll = std::fabs(final_amplitude(b) - final_amplitude(a));
    d.settled_omega_e = std::fabs(settled_omega_e(b) - settled_omega_e(a));
    d.activation = std::fabs(static_cast<double>(activation_cycle(b) - activation_cycle(a)));
    return d;
}

double peak_roll(const std::vector<Row>& r) {
    double m = 0;
    for (const Row& x : r) m = std::max(m, std::fabs(x.roll));
    return m;
}

constexpr int kNoiseSeeds = 4;  // drift_driver.cpp: seeds 2 .. 5 for the Chapter 7 runs

}  // namespace

int main(int argc, char** argv) {
    if (argc != 4) {
        std::fprintf(stderr, "usage: %s DOUBLE_DRIVER FLOAT_DRIVER WORK_DIR\n", argv[0]);
        return 2;
    }
    const std::string dir = argv[3];
    for (const auto& [exe, tag] :
         {std::pair{std::string(argv[1]), "double"}, std::pair{std::string(argv[2]), "float"}}) {
        const std::string cmd = "\"" + exe + "\" \"" + dir + "/drift-" + tag + "\"";
        if (std::system(cmd.c_str()) != 0) {
            std::fprintf(stderr, "failed: %s\n", cmd.c_str());
            return 1;
        }
    }
    std::vector<std::pair<std::string, std::string>> scenarios;  // name, law
    {
        std::ifstream in(dir + "/drift-double-scenarios.txt");
        std::string name, law;
        while (in >> name >> law) scenarios.emplace_back(name, law);
    }
    if (scenarios.empty()) {
        std::printf("no scenarios in %s/drift-double-scenarios.txt\n", dir.c_str());
        return 1;
    }

    const double shaft_bound = kFigureResolution[0], shaft_rms_bound = 0.001,
                 rudder_bound = kFigureResolution[2] * kDeg, roll_bound = kFigureResolution[4] * kDeg;
    int failures = 0;
    std::printf("float vs double firmware, closed loop (reduced plant, 10 Hz bridge):\n");
    for (const auto& [name, law] : scenarios) {
        const auto d = read_csv(dir + "/drift-double-" + name + ".csv");
        const auto f = read_csv(dir + "/drift-float-" + name + ".csv");
        if (d.empty() || d.size() != f.size()) {
            std::printf("%s: FAILED: %zu double rows vs %zu float rows\n", name.c_str(), d.size(), f.size());
            ++failures;
            continue;
        }
        const Drift fd = drift(d, f);
        bool ok = fd.finite;
        if (law == "ramp") {
            ok = ok && fd.max_shaft < shaft_bound && fd.rms_shaft < shaft_rms_bound && fd.max_rudder < rudder_bound &&
                 fd.max_roll < roll_bound && fd.mode_diffs == 0;
            std::printf(
                "%-11s %-6s %6zu cycles, peak roll %.2f deg (double): max|dshaft| %.3e rev/s (< %.3g), rms "
                "%.3e (< %.3g); max|drudder| %.3e deg (< %.3g); max|droll| %.3e deg (< %.3g); mode diffs %ld "
                "(= 0)\n",
                name.c_str(), law.c_str(), d.size(), peak_roll(d) / kDeg, fd.max_shaft, shaft_bound, fd.rms_shaft,
                shaft_rms_bound, fd.max_rudder / kDeg, rudder_bound / kDeg, fd.max_roll / kDeg, roll_bound / kDeg,
                fd.mode_diffs);
            std::printf("%-11s        largest at t = %.1f s, %.1f s, %.1f s\n", "", fd.t_shaft, fd.t_rudder, fd.t_roll);
        } else {
            Drift bound;
            bool have_reference = true;
            for (int k = 2; k <= 1 + kNoiseSeeds; ++k) {
                const auto s = read_csv(dir + "/drift-double-" + name + "-seed" + std::to_string(k) + ".csv");
                if (s.size() != d.size()) {
                    have_reference = false;
                    break;
                }
                const Drift sd = drift(d, s);
                Drift m = bound;
                bound = Drift{};
                bound.max_shaft = std::max(m.max_shaft, sd.max_shaft);
                bound.rms_shaft = std::max(m.rms_shaft, sd.rms_shaft);
                bound.max_rudder = std::max(m.max_rudder, sd.max_rudder);
                bound.rms_rudder = std::max(m.rms_rudder, sd.rms_rudder);
                bound.max_roll = std::max(m.max_roll, sd.max_roll);
                bound.rms_roll = std::max(m.rms_roll, sd.rms_roll);
                bound.peak_roll = std::max(m.peak_roll, sd.peak_roll);
                bound.final_roll = std::max(m.final_roll, sd.final_roll);
                bound.settled_omega_e = std::max(m.settled_omega_e, sd.settled_omega_e);
                bound.activation = std::max(m.activation, sd.activation);
            }
            const double final_float = final_amplitude(f);
            ok = ok && have_reference && final_float < kFinalRollBound;
            std::printf(
                "%-11s %-6s %6zu cycles, peak roll %.2f deg, final roll amplitude %.4f deg double / %.4f deg "
                "float (< %.2f)\n",
                name.c_str(), law.c_str(), d.size(), peak_roll(d) / kDeg, final_amplitude(d) / kDeg, final_float / kDeg,
                kFinalRollBound / kDeg);
            std::printf("%-11s        %-22s %12s %12s %12s\n", "", "figure", "float", "noise seeds", "resolution");
            for (int i = 0; i < Drift::kFigures; ++i) {
                const double v = fd.figure(i) * kFigureScale[i], b = bound.figure(i) * kFigureScale[i];
                const bool fig_ok = have_reference && v <= std::max(b, kFigureResolution[i]);
                ok = ok && fig_ok;
                std::printf("%-11s        %-22s %12.4g %12.4g %12.4g%s\n", "", kFigureNames[i], v, b,
                            kFigureResolution[i], fig_ok ? "" : "  FAILED");
            }
        }
        if (!ok) {
            std::printf("%s: FAILED: float drift beyond its bounds (see above)\n", name.c_str());
            ++failures;
        }
    }
    std::printf("%zu scenarios: %zu passed, %d failed\n", scenarios.size(), scenarios.size() - failures, failures);
    return failures == 0 ? 0 : 1;
}
