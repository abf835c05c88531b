#pragma once
// A flown trajectory in a pilot's terms: its turns (where each starts and
// ends, which way, how far, how steep), its straight legs and, where they fit,
// their names in the landing pattern (downwind, base, final).
//
// Turns come from the flown samples themselves: a turn is a stretch of bank
// of one sign that changes the heading by at least kMinTurnDeg. A change of
// sign ends one turn and may start the next (an S-turn is two turns).

#include <string>
#include <vector>

#include "canopy/flight.h"

namespace dzbrief {

/// A stretch of bank of one sign of at least kTurnBankDeg, ending where the
/// bank falls back or changes sign, that turns the canopy kMinTurnDeg or more.
constexpr double kTurnBankDeg = 2.0;
constexpr double kMinTurnDeg = 15.0;

struct Turn {
  double start_t_s = 0, end_t_s = 0;
  double start_h_m = 0, end_h_m = 0;
  double start_north_m = 0, start_east_m = 0;  ///< where the turn starts (for the map)
  bool right = true;
  double heading_change_rad = 0;  ///< how far it turns, positive
  double max_bank_rad = 0;        ///< the largest |bank| in it
  double track_before_rad = 0, track_after_rad = 0;  ///< ground track (compass) before and after
  double crab_after_rad = 0;        ///< heading minus ground track after the turn (positive: nose right of the track)
  double ground_speed_after_ms = 0;
};

/// A straight (or nearly) piece between turns, with its name in the pattern
/// when it has one.
struct Leg {
  std::string name;  ///< "downwind", "base", "final", or "" when it is none of them
  double start_t_s = 0, end_t_s = 0;
  double start_h_m = 0, end_h_m = 0;
  double track_rad = 0;  ///< mean ground track (compass)
};

struct PatternDescription {
  std::vector<Turn> turns;
  std::vector<Leg> legs;
  /// The plan ends in a downwind, a base and a final leg, in that order.
  bool standard = false;
  bool left_hand = false;  ///< for a standard pattern: the turns onto base and final are to the left
  /// The pattern in a pilot's words, e.g. "Left-hand pattern: downwind from
  /// 1000 ft (305 m) on 128°, base from ..., final from ...", or why it is
  /// not one and to fly it by its turns.
  std::string words() const;
};

/// Describes a flown trajectory (a verified plan's samples, at most 0.1 s
/// apart) for a landing on `landing_heading_rad`.
PatternDescription describePattern(const std::vector<FlightSample>& samples, double landing_heading_rad);

/// "600 m W" / "120 m N, 35 m E": a position relative to the site's origin in
/// words, nearest metre; "at the origin" when both round to zero.
std::string offsetInWords(double north_m, double east_m);

}  // namespace dzbrief
