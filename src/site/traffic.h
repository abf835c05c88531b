#pragma once
// Other canopies in the sky, as moving volumes: the tracks of a load's
// jumpers planned earlier, on one clock for the whole load (seconds from its
// first opening). A later jumper's planner keeps clear of them with the
// site's separation rule (SeparationRule); see studies/load_planning.h.

#include <string>
#include <vector>

namespace dzbrief {

/// How far apart two canopies of a load must stay. A pair is separated at an
/// instant when it is at least horizontal_m apart over the ground OR at
/// least vertical_m apart in height. A canopy that has touched down stays on
/// its spot, at height 0, for ground_s seconds (the whole load when
/// touchdowns are "spread"); there, another canopy keeps touchdown_spacing_m
/// from it horizontally while below vertical_m.
///
/// The defaults are dzbrief's, not a published standard: 50 m is about 4 s
/// of flight at a sport canopy's 12-15 m/s, time to see a canopy and turn
/// away; 30 m (about 100 ft) is about 6 s of descent at 5 m/s. A site sets
/// its own in its "load" section.
struct SeparationRule {
  double horizontal_m = 50.0;
  double vertical_m = 30.0;
  enum class Touchdown { kSpread, kSequence };
  Touchdown touchdown = Touchdown::kSpread;
  double touchdown_spacing_m = 20.0;
  /// kSequence: seconds a landed canopy holds its spot (the interval between
  /// two touchdowns on the same spot). kSpread: the whole load.
  double touchdown_interval_s = 30.0;
  /// How long a landed canopy holds its spot, seconds.
  double groundSeconds() const;
};
/// "spread" or "sequence".
const char* touchdownModeName(SeparationRule::Touchdown mode);

/// One canopy's flown track on the load clock, sorted by time; the last
/// point is its touchdown.
struct TrafficTrack {
  std::string name;
  struct Point {
    double t, north, east, h;
  };
  std::vector<Point> points;
};

/// Earlier jumpers' tracks, queried for a separation conflict.
class Traffic {
 public:
  Traffic(SeparationRule rule, std::vector<TrafficTrack> tracks);

  /// The track that a canopy at (north, east, h) at load time t is not
  /// separated from, with `margin_m` added to every distance of the rule (a
  /// search's margin, so that a check of the same flight at other instants
  /// finds no loss of separation); nullptr when it is clear of all.
  const TrafficTrack* conflict(double t, double north, double east, double h, double margin_m) const;
  /// The track that comes too close to a canopy which touches down at
  /// (north, east) at load time t_down and then holds that spot (for the
  /// rule's ground time): one still flying then, which passes within
  /// touchdown_spacing_m of the spot while below vertical_m, or lands within
  /// it. `conflict` asks only about instants the asking canopy flies, so a
  /// canopy planned earlier that comes down later needs this question too.
  const TrafficTrack* landingConflict(double t_down, double north, double east, double margin_m) const;
  /// Whether a canopy at (north, east), h metres up, is within the rule's
  /// touchdown spacing (plus margin_m) of a spot where one of these canopies
  /// comes down, while below vertical_m (plus margin_m). With touchdowns
  /// spread a spot is held for the rest of the load, so a final that passes
  /// that low over it can only be flown before that canopy lands; with
  /// sequenced touchdowns the spot is freed later, and this is always false.
  bool nearATouchdownSpot(double north, double east, double h, double margin_m) const;

  const SeparationRule& rule() const { return rule_; }
  const std::vector<TrafficTrack>& tracks() const { return tracks_; }
  bool empty() const { return tracks_.empty(); }

 private:
  SeparationRule rule_;
  std::vector<TrafficTrack> tracks_;
  std::vector<double> first_t_, last_t_;  // per track: its opening and touchdown time
  std::vector<size_t> first_low_;  // per track: its first point less than vertical_m + 20 m up
};

}  // namespace dzbrief
