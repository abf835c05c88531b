#pragma once
// A second, independent safety check of a flown trajectory. It shares no code
// with the search or the planner's verifier: its own RK4 integration of the
// paper's eq. 2-3 (no closed form, nothing from canopy/flight), its own
// geometry (GEOS through OGR, not the CGAL-based ConstraintSet), and every
// limit read from the site and the canopy. A plan is shown as safe only if
// both checks pass; when they disagree the plan is not written.
//
// The input is a track in the plan.csv contract: time, position, heading and
// bank. bank_deg is the bank from that instant on. Between two rows the bank
// ramps when the change is part of a ramp (no faster than kStepRateDegS, and
// a neighbouring interval changes at nearly the same rate, or the two
// neighbours change at rates either side of it); any other change is a step
// at the later row.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "canopy/canopy_model.h"
#include "canopy/wind.h"
#include "site/site.h"

namespace dzbrief {

/// A row of a trajectory (plan.csv): seconds, metres north/east of the site
/// origin, metres above the landing area, compass heading and bank (radians,
/// positive right).
struct TrackRow {
  double t = 0, north = 0, east = 0, h = 0, heading = 0, bank = 0;
};

/// The rules the check can find broken, as values (not English to compare).
enum class SafetyRule {
  kModel,         ///< the track does not follow the canopy model with its own bank
  kBankLimit,     ///< |bank| above the canopy's limit
  kLowBank,       ///< |bank| above the site's limit below its low-turn height
  kHandoverHeading,  ///< off the final heading by more than the site allows when the law takes over
  kWorkspace,     ///< outside the site's box or ceiling
  kVolume,        ///< inside a no-fly volume
  kFinalHeading,  ///< below the final height, off the final heading by more than the tolerance
  kFinalBank,     ///< below the final height, banked more than the tolerance
  kNoTouchdown,   ///< the track ends above the goal height
  kTouchdown,     ///< touches down outside the landing area or its margin
  kCrosswind,     ///< the surface wind crosses the final by more than the site's limit, or is a tailwind
  kMalformed,     ///< too few rows, time not increasing, non-finite values
};
/// "model", "bank_limit", "low_bank", "handover_heading", "workspace", "volume", "final_heading", "final_bank",
/// "no_touchdown", "touchdown", "crosswind", "malformed".
const char* safetyRuleName(SafetyRule rule);

struct SafetyViolation {
  SafetyRule rule;
  double t_s = 0, north_m = 0, east_m = 0, h_m = 0;
  std::string detail;  ///< e.g. the volume's name, or by how much
  /// "touchdown at 123.4 s, 12 m N 340 m E, 0 ft: outside the landing area".
  std::string describe() const;
};

/// A volume's key in IndependentVerdict::min_clearance_m (and summary.json): "<index> <name>".
std::string clearanceKey(const SiteFeature& volume);

struct IndependentVerdict {
  bool verified = false;
  double step_s = 0;            ///< RK4 step of the re-flight
  std::optional<SafetyViolation> failure;  ///< the first broken rule, in time
  /// Smallest horizontal distance from the flight, while within each volume's
  /// band, to the volume (0 if it enters); keyed by clearanceKey.
  std::map<std::string, double> min_clearance_m;
  /// How far the touchdown lies inside the drawn edge of its landing area;
  /// none when it lies in none.
  std::optional<double> touchdown_inside_edge_m;
  double max_track_deviation_m = 0;  ///< between the track and its RK4 re-flight
  double chord_bound_m = 0;          ///< how far a chord between checked points may stray from the arc
};

/// Checks `track` against the site and the canopy under `wind`: the rules on
/// the track as given and on its re-flight by RK4 from the first row with the
/// track's own bank, and that the two agree. Needs GDAL built with GEOS.
IndependentVerdict checkTrackIndependently(const Site& site, const CanopyParams& canopy, const WindProfile& wind,
                                           const std::vector<TrackRow>& track);

/// A change of bank faster than this between two rows is always a step.
constexpr double kStepRateDegS = 20.0;

}  // namespace dzbrief
