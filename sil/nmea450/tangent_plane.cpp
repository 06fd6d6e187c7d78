#include "nmea450/tangent_plane.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace detune::sil::nmea450 {
namespace {

constexpr double kA = 6378137.0;            // WGS-84 semi-major axis, m
constexpr double kF = 1.0 / 298.257223563;  // flattening
constexpr double kE2 = kF * (2.0 - kF);     // first eccentricity squared

void ecef(double lat, double lon, double& x, double& y, double& z) {
    const double n = kA / std::sqrt(1.0 - kE2 * std::sin(lat) * std::sin(lat));  // prime-vertical radius
    x = n * std::cos(lat) * std::cos(lon);
    y = n * std::cos(lat) * std::sin(lon);
    z = n * (1.0 - kE2) * std::sin(lat);
}

double wrap_pi(double a) {
    a = std::remainder(a, 2.0 * M_PI);
    return a <= -M_PI ? a + 2.0 * M_PI : a;
}

}  // namespace

TangentPlane::TangentPlane(double reference_latitude, double reference_longitude)
    : lat0_(reference_latitude), lon0_(reference_longitude) {
    if (!(std::fabs(lat0_) < M_PI / 2) || !(std::fabs(lon0_) <= M_PI))
        throw std::invalid_argument("tangent plane: reference (" + std::to_string(lat0_) + ", " +
                                    std::to_string(lon0_) +
                                    ") rad is not a latitude in (-pi/2, pi/2) and a "
                                    "longitude in [-pi, pi]");
    ecef(lat0_, lon0_, x0_, y0_, z0_);
}

void TangentPlane::project(const Geodetic& p, double& north, double& east) const {
    double x, y, z;
    ecef(p.latitude, p.longitude, x, y, z);
    const double dx = x - x0_, dy = y - y0_, dz = z - z0_;
    east = -std::sin(lon0_) * dx + std::cos(lon0_) * dy;
    north = -std::sin(lat0_) * std::cos(lon0_) * dx - std::sin(lat0_) * std::sin(lon0_) * dy + std::cos(lat0_) * dz;
}

Geodetic TangentPlane::unproject(double north, double east) const {
    // Start from the spherical guess; Newton with a central-difference Jacobian
    // (the map is smooth and nearly diagonal: d north/d lat ~ M, d east/d lon ~ N cos lat).
    Geodetic p{lat0_ + north / kA, lon0_ + east / (kA * std::cos(lat0_))};
    constexpr double h = 1e-7;  // rad, ~0.6 m: central differences exact to ~1e-9 relative
    for (int iteration = 0; iteration < 20; ++iteration) {
        double n, e;
        project(p, n, e);
        const double rn = north - n, re = east - e;
        if (std::hypot(rn, re) < 1e-4) {
            p.longitude = wrap_pi(p.longitude);
            return p;
        }
        double n1, e1, n2, e2, n3, e3, n4, e4;
        project({p.latitude + h, p.longitude}, n1, e1);
        project({p.latitude - h, p.longitude}, n2, e2);
        project({p.latitude, p.longitude + h}, n3, e3);
        project({p.latitude, p.longitude - h}, n4, e4);
        const double a = (n1 - n2) / (2 * h), b = (n3 - n4) / (2 * h);  // d north / d (lat, lon)
        const double c = (e1 - e2) / (2 * h), d = (e3 - e4) / (2 * h);  // d east / d (lat, lon)
        const double det = a * d - b * c;
        p.latitude += (d * rn - b * re) / det;
        p.longitude += (a * re - c * rn) / det;
    }
    throw std::runtime_error("tangent plane: no latitude/longitude projects onto north " + std::to_string(north) +
                             " m, east " + std::to_string(east) + " m (20 Newton steps)");
}

}  // namespace detune::sil::nmea450
