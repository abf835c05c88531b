#pragma once
// Horizontal wind as a function of height above the landing area.

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace dzbrief {

/// Below this speed (m/s) a wind has no usable direction and counts as calm.
constexpr double kCalmWindMs = 0.05;

/// A horizontal wind vector: the direction the air moves *to*, in m/s.
struct WindVector {
  double north = 0.0;
  double east = 0.0;

  double speed() const;
  /// At or below kCalmWindMs: no usable direction.
  bool isCalm() const { return speed() <= kCalmWindMs; }
  /// Compass direction the wind blows *from*, radians in [0, 2 pi). Calm gives 0.
  double fromRad() const;
  static WindVector fromDirection(double from_rad, double speed_ms);
};

/// A surface wind seen from a final approach on `heading_rad`.
struct WindOnFinal {
  double crosswind_ms = 0.0;  ///< across the final, either side
  bool tailwind = false;      ///< it blows from behind the canopy
};
/// The speed `speed_ms` from `from_rad` resolved on a final heading.
WindOnFinal windOnFinal(double heading_rad, double from_rad, double speed_ms);

/// "Wind from 180° at 10 kt (5.1 m/s)", or "Calm wind".
std::string windWords(const WindVector& w);

/// One level of a wind profile.
struct WindLevel {
  double height_m;  ///< above the landing area
  WindVector wind;
};

/// Wind that varies with height: linear interpolation of north/east components
/// between levels, constant above the top level and below the bottom one.
class WindProfile {
 public:
  WindProfile() = default;
  explicit WindProfile(WindVector constant);
  /// Levels need not be sorted; throws std::invalid_argument on an empty list,
  /// a non-finite value or two levels at the same height.
  explicit WindProfile(std::vector<WindLevel> levels);

  WindVector at(double height_m) const;
  /// Wind at the ground, which sets the final-approach heading.
  WindVector surface() const { return at(0.0); }
  bool isConstant() const { return levels_.size() <= 1; }
  const std::vector<WindLevel>& levels() const { return levels_; }
  /// Largest wind speed at any level.
  double maxSpeed() const;
  /// Largest wind speed between two heights (exact: the speed of a linearly
  /// interpolated vector peaks at a level or at an end of the range).
  double maxSpeedBetween(double lo_m, double hi_m) const;
  /// The levels from lo_m to hi_m inclusive, lowest first.
  std::vector<WindLevel> levelsBetween(double lo_m, double hi_m) const;

  /// Exact integral of the wind over a descent whose height changes linearly
  /// in time from h0 to h1 over duration_s: the drift it causes, in metres.
  WindVector driftOverLinearDescent(double h0, double h1, double duration_s) const;

 private:
  std::vector<WindLevel> levels_{WindLevel{0.0, {}}};  // sorted by height
};

/// What the surface wind may do beyond its mean vector: gusts and a direction
/// that varies. The penetration and crosswind checks use the worst of them.
struct SurfaceWindSpread {
  double gust_ms = 0.0;  ///< peak gust speed (0: none reported)
  /// The direction is unknown (METAR VRB); the mean vector is then calm and
  /// `variable_speed_ms` is the reported speed.
  bool any_direction = false;
  double variable_speed_ms = 0.0;
  /// The direction varies between these compass bearings (METAR dddVddd), radians, clockwise from first to second.
  std::optional<std::pair<double, double>> from_range_rad;

  bool empty() const { return gust_ms <= 0.0 && !any_direction && !from_range_rad; }
};

}  // namespace dzbrief
