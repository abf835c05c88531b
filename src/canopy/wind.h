#pragma once
// Horizontal wind as a function of height above the landing area.

#include <vector>

namespace dzbrief {

/// A horizontal wind vector: the direction the air moves *to*, in m/s.
struct WindVector {
  double north = 0.0;
  double east = 0.0;

  double speed() const;
  /// Compass direction the wind blows *from*, radians in [0, 2 pi). Calm gives 0.
  double fromRad() const;
  static WindVector fromDirection(double from_rad, double speed_ms);
};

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

  /// Exact integral of the wind over a descent whose height changes linearly
  /// in time from h0 to h1 over duration_s: the drift it causes, in metres.
  WindVector driftOverLinearDescent(double h0, double h1, double duration_s) const;

 private:
  std::vector<WindLevel> levels_{WindLevel{0.0, {}}};  // sorted by height
};

}  // namespace dzbrief
