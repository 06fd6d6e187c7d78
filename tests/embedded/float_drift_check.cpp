// Float build drift: runs drift_driver_double and drift_driver_float (the
// same closed loop, Chapter 6 scenarios 1-3, against the same double-precision
// reduced plant), compares their per-cycle outputs and states how far the
// float firmware drifts from the double one.
// Usage: float_drift_check DOUBLE_DRIVER FLOAT_DRIVER WORK_DIR
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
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

}  // namespace

int main(int argc, char** argv) {
    if (argc != 4) {
        std::fprintf(stderr, "usage: %s DOUBLE_DRIVER FLOAT_DRIVER WORK_DIR\n", argv[0]);
        return 2;
    }
    const std::string dir = argv[3];
    for (const auto& [exe, tag] : {std::pair{std::string(argv[1]), "double"}, std::pair{std::string(argv[2]), "float"}}) {
        const std::string cmd = "\"" + exe + "\" \"" + dir + "/drift-" + tag + "\"";
        if (std::system(cmd.c_str()) != 0) {
            std::fprintf(stderr, "failed: %s\n", cmd.c_str());
            return 1;
        }
    }

    // What the float build does differently, and the bounds (each no larger
    // than what the ship's own instruments resolve, so the float build's
    // difference could not be told from one sensor's noise or resolution; the
    // plant and its noise sequence are identical in both runs, so what
    // remains is the firmware's rounding, fed back through the plant):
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
    const double shaft_bound = 0.005, shaft_rms_bound = 0.001, rudder_bound = 0.1 * kDeg, roll_bound = 0.02 * kDeg;

    int failures = 0;
    std::printf("float vs double firmware, Chapter 6 closed loop (reduced plant, 1000 s, 10 Hz):\n");
    std::printf("%-8s %7s %14s %14s %14s %14s %14s %10s\n", "scenario", "cycles", "max|dshaft|", "rms dshaft",
                "max|drudder|", "max|droll|", "max roll", "mode diffs");
    std::printf("%-8s %7s %14s %14s %14s %14s %14s %10s\n", "", "", "rev/s", "rev/s", "deg", "deg", "deg (double)",
                "");
    for (const char* name : {"ch6-s1", "ch6-s2", "ch6-s3"}) {
        const auto d = read_csv(dir + "/drift-double-" + name + ".csv");
        const auto f = read_csv(dir + "/drift-float-" + name + ".csv");
        if (d.empty() || d.size() != f.size()) {
            std::printf("%s: %zu double rows vs %zu float rows\n", name, d.size(), f.size());
            ++failures;
            continue;
        }
        double max_shaft = 0, sum_shaft2 = 0, max_rudder = 0, max_roll = 0, peak_roll = 0;
        double t_shaft = 0, t_rudder = 0, t_roll = 0;
        long mode_diffs = 0;
        bool finite = true;
        for (std::size_t i = 0; i < d.size(); ++i) {
            const double ds = std::fabs(f[i].shaft - d[i].shaft);
            const double dr = std::fabs(f[i].rudder - d[i].rudder);
            const double dp = std::fabs(f[i].roll - d[i].roll);
            finite = finite && std::isfinite(f[i].shaft) && std::isfinite(f[i].rudder) && std::isfinite(f[i].roll);
            if (ds > max_shaft) max_shaft = ds, t_shaft = d[i].t;
            if (dr > max_rudder) max_rudder = dr, t_rudder = d[i].t;
            if (dp > max_roll) max_roll = dp, t_roll = d[i].t;
            sum_shaft2 += ds * ds;
            peak_roll = std::max(peak_roll, std::fabs(d[i].roll));
            if (f[i].mode != d[i].mode) ++mode_diffs;
        }
        const double rms_shaft = std::sqrt(sum_shaft2 / static_cast<double>(d.size()));
        std::printf("%-8s %7zu %14.3e %14.3e %14.3e %14.3e %14.2f %10ld\n", name, d.size(), max_shaft, rms_shaft,
                    max_rudder / kDeg, max_roll / kDeg, peak_roll / kDeg, mode_diffs);
        std::printf("%-8s         (largest at t = %.1f s, %.1f s, %.1f s)\n", "", t_shaft, t_rudder, t_roll);
        const bool ok = finite && max_shaft < shaft_bound && rms_shaft < shaft_rms_bound && max_rudder < rudder_bound && max_roll < roll_bound &&
                        mode_diffs == 0;
        if (!ok) {
            std::printf("%s: FAILED: drift above the bounds (shaft max %.3g rms %.3g rev/s, rudder %.3g deg, "
                        "roll %.3g deg, equal modes)\n", name, shaft_bound, shaft_rms_bound, rudder_bound / kDeg,
                        roll_bound / kDeg);
            ++failures;
        }
    }
    std::printf("bounds: shaft max %.3g rev/s (one rate-limit step = tacho noise), rms %.3g rev/s; rudder %.3g deg "
                "(indicator resolution); roll %.3g deg (MRU noise)\n", shaft_bound, shaft_rms_bound,
                rudder_bound / kDeg, roll_bound / kDeg);
    std::printf("%d passed, %d failed\n", 3 - failures, failures);
    return failures == 0 ? 0 : 1;
}
