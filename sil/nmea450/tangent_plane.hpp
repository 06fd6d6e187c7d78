// The inverse of the bridge's position frame (docs/nmea.md, "Positions"): the
// firmware reads a GGA/RMC position as the east/north coordinates, in the plane
// tangent to the WGS-84 ellipsoid at a reference point, of the point at height 0.
// The plant's GNSS has north/east; its sentences need the latitude and longitude
// that the bridge will project back onto them.
#pragma once

namespace detune::sil::nmea450 {

struct Geodetic {
    double latitude, longitude;  // rad
};

class TangentPlane {
  public:
    // Reference latitude in (-pi/2, pi/2), longitude in [-pi, pi]; throws std::invalid_argument otherwise.
    TangentPlane(double reference_latitude, double reference_longitude);

    // East/north (m) of the point (latitude, longitude, height 0): the firmware's projection.
    void project(const Geodetic& p, double& north, double& east) const;
    // The point whose projection is (north, east), to 0.1 mm (Newton's method on project()),
    // longitude wrapped to (-pi, pi]. Throws std::runtime_error if it does not converge.
    Geodetic unproject(double north, double east) const;

  private:
    double lat0_, lon0_;
    double x0_, y0_, z0_;  // ECEF of the reference, m
};

}  // namespace detune::sil::nmea450
