#include "canopy/wind.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "core/unit_words.h"
#include "core/units.h"

namespace dzbrief {

double WindVector::speed() const { return std::hypot(north, east); }

double WindVector::fromRad() const {
  if (speed() == 0.0) return 0.0;  // exactly zero: atan2 would give a sign-dependent angle
  return wrapTwoPi(std::atan2(-east, -north));
}

WindVector WindVector::fromDirection(double from_rad, double speed_ms) {
  return {-speed_ms * std::cos(from_rad), -speed_ms * std::sin(from_rad)};
}

WindOnFinal windOnFinal(double heading_rad, double from_rad, double speed_ms) {
  const double off_wind = wrapPi(heading_rad - from_rad);
  return {speed_ms * std::abs(std::sin(off_wind)), std::cos(off_wind) < 0.0};
}

WindProfile::WindProfile(WindVector constant) : levels_{WindLevel{0.0, constant}} {
  if (!std::isfinite(constant.north) || !std::isfinite(constant.east))
    throw std::invalid_argument("wind components must be finite");
}

WindProfile::WindProfile(std::vector<WindLevel> levels) : levels_(std::move(levels)) {
  if (levels_.empty()) throw std::invalid_argument("a wind profile needs at least one level");
  for (const auto& l : levels_)
    if (!std::isfinite(l.height_m) || !std::isfinite(l.wind.north) || !std::isfinite(l.wind.east))
      throw std::invalid_argument("wind profile values must be finite");
  std::sort(levels_.begin(), levels_.end(),
            [](const WindLevel& a, const WindLevel& b) { return a.height_m < b.height_m; });
  for (size_t i = 1; i < levels_.size(); ++i)
    if (levels_[i].height_m == levels_[i - 1].height_m)
      throw std::invalid_argument("two wind levels at the same height");
}

WindVector WindProfile::at(double h) const {
  if (h <= levels_.front().height_m) return levels_.front().wind;
  if (h >= levels_.back().height_m) return levels_.back().wind;
  auto hi = std::upper_bound(levels_.begin(), levels_.end(), h,
                             [](double v, const WindLevel& l) { return v < l.height_m; });
  auto lo = hi - 1;
  double f = (h - lo->height_m) / (hi->height_m - lo->height_m);
  return {lo->wind.north + f * (hi->wind.north - lo->wind.north),
          lo->wind.east + f * (hi->wind.east - lo->wind.east)};
}

double WindProfile::maxSpeed() const {
  double m = 0.0;
  for (const auto& l : levels_) m = std::max(m, l.wind.speed());
  return m;
}

double WindProfile::maxSpeedBetween(double lo, double hi) const {
  double m = std::max(at(lo).speed(), at(hi).speed());
  for (const auto& l : levels_)
    if (l.height_m > lo && l.height_m < hi) m = std::max(m, l.wind.speed());
  return m;
}

std::vector<WindLevel> WindProfile::levelsBetween(double lo, double hi) const {
  std::vector<WindLevel> out;
  for (const auto& l : levels_)
    if (l.height_m >= lo && l.height_m <= hi) out.push_back(l);
  return out;
}

WindVector WindProfile::driftOverLinearDescent(double h0, double h1, double duration_s) const {
  if (duration_s <= 0.0) return {};
  if (isConstant() || h0 == h1) {
    WindVector w = at(h0);
    return {w.north * duration_s, w.east * duration_s};
  }
  // The wind is piecewise linear in h and h is linear in t, so the trapezoid
  // rule between consecutive breakpoints is exact.
  double lo = std::min(h0, h1), hi = std::max(h0, h1);
  std::vector<double> breaks{lo};
  for (const auto& l : levels_)
    if (l.height_m > lo && l.height_m < hi) breaks.push_back(l.height_m);
  breaks.push_back(hi);
  WindVector sum;
  double seconds_per_metre = duration_s / (hi - lo);
  for (size_t i = 1; i < breaks.size(); ++i) {
    WindVector a = at(breaks[i - 1]), b = at(breaks[i]);
    double dt = (breaks[i] - breaks[i - 1]) * seconds_per_metre;
    sum.north += 0.5 * (a.north + b.north) * dt;
    sum.east += 0.5 * (a.east + b.east) * dt;
  }
  return sum;
}

std::string windWords(const WindVector& w) {
  if (w.isCalm()) return "Calm wind";
  return fmt::format("Wind from {:03.0f}\u00b0 at {}", headingDeg(w.fromRad()), speedWords(w.speed()));
}

}  // namespace dzbrief
