#pragma once
// The independent check of a load's separation: every pair of canopies,
// every 0.1 s on the load's clock, from their plan.csv rows. Like
// verify/independent_check.h it shares no code with the search (which keeps
// clear of earlier jumpers through site/traffic.h): its own sampling, its
// own interpolation and its own reading of the rule.

#include <limits>
#include <string>
#include <vector>

#include "site/traffic.h"
#include "verify/independent_check.h"

namespace dzbrief {

/// One canopy's track, rows timed from its own opening.
struct LoadTrackRows {
  std::string name;
  double opening_clock_s = 0.0;  ///< its opening on the load's clock
  std::vector<TrackRow> rows;    ///< the last row is its touchdown
};

/// What the check found for one pair (indices into the tracks).
struct PairSeparation {
  size_t a = 0, b = 0;
  bool separated = true;
  /// The smallest horizontal distance at an instant when both fly less than
  /// the rule's vertical distance apart: the figure the rule bounds. Infinite
  /// when they never are that close in height.
  double min_horizontal_m = std::numeric_limits<double>::infinity();
  double min_horizontal_t_s = 0.0, min_horizontal_north_m = 0.0, min_horizontal_east_m = 0.0, min_horizontal_h_m = 0.0;
  /// The smallest straight-line distance at any instant both fly.
  double min_distance_m = std::numeric_limits<double>::infinity();
  double min_distance_t_s = 0.0;
  /// The first instant of lost separation, in words (empty when separated).
  std::string failure;
};

struct SeparationVerdict {
  bool separated = true;
  double step_s = 0.1;
  size_t instants = 0;  ///< instants of the load's clock checked
  std::vector<PairSeparation> pairs;
  /// The pair with the smallest min_horizontal_m (or, when none is ever
  /// within the vertical distance, the smallest min_distance_m); none for a
  /// load of one.
  const PairSeparation* closest() const;
};

/// Checks every pair of `tracks` every `step_s` seconds of the load's clock
/// against `rule`.
SeparationVerdict checkSeparationIndependently(const std::vector<LoadTrackRows>& tracks, const SeparationRule& rule,
                                               double step_s = 0.1);

}  // namespace dzbrief
