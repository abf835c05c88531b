#pragma once
// Unit conversions and angle helpers. Internally everything is SI (metres,
// seconds, radians); headings are compass angles, clockwise from true north.

#include <cmath>

namespace dzbrief {

constexpr double kPi = 3.14159265358979323846;
constexpr double kGravity = 9.80665;  // m/s^2
constexpr double kMetresPerFoot = 0.3048;
constexpr double kMsPerKnot = 1852.0 / 3600.0;
constexpr double kMsPerMph = 0.44704;
constexpr double kMsPerKmh = 1.0 / 3.6;

constexpr double degToRad(double deg) { return deg * kPi / 180.0; }
constexpr double radToDeg(double rad) { return rad * 180.0 / kPi; }
constexpr double feetToMetres(double ft) { return ft * kMetresPerFoot; }
constexpr double metresToFeet(double m) { return m / kMetresPerFoot; }
constexpr double knotsToMs(double kt) { return kt * kMsPerKnot; }
constexpr double msToKnots(double ms) { return ms / kMsPerKnot; }

/// Wraps an angle to (-pi, pi].
inline double wrapPi(double a) {
  if (a > -kPi && a <= kPi) return a;  // most angles already are: the same result, without the division
  a = std::remainder(a, 2.0 * kPi);
  return a <= -kPi ? a + 2.0 * kPi : a;
}

/// Wraps an angle to [0, 2 pi).
inline double wrapTwoPi(double a) {
  a = std::fmod(a, 2.0 * kPi);
  return a < 0.0 ? a + 2.0 * kPi : a;
}

/// Compass degrees in [0, 360) from a heading in radians.
inline double headingDeg(double heading_rad) {
  double d = radToDeg(wrapTwoPi(heading_rad));
  return d >= 360.0 ? d - 360.0 : d;
}

}  // namespace dzbrief
