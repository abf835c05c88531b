#pragma once
// The wind envelope of a plan: the pilot model (pilot/pilot_model.h) flies
// the plan's track under a grid of winds off the forecast, and the
// independent check (verify/) judges every flight by the site's rules. The
// envelope is the largest box of that grid that holds the forecast and
// inside which every flight is safe; its speeds and directions each reach
// as far as they can on either side (a plan may take 6 kt more wind but not
// 10 degrees of turn). Beyond the box, which turns and offsets the
// whole profile alike, four flights try winds that change with height: a
// shear each way between the opening and the ground, and a gust and a lull
// below the hand-over (for air calm at every level, a wind from every 30
// degrees rising with height, and one falling).

#include <string>

#include "planner/landing_planner.h"
#include "verify/independent_check.h"

namespace dzbrief {

/// The grid: level k (1..levels) adds the winds `speed_step_kt * k` stronger
/// or weaker (every level, up to that offset) and `direction_step_deg * k`
/// either side; the forecast's profile is turned and offset as a whole.
struct EnvelopeGrid {
  double speed_step_kt = 2.0;
  double direction_step_deg = 10.0;
  int levels = 3;
  /// Shear: the wind this much stronger at the opening and weaker at the
  /// ground, linearly between, and the reverse.
  double shear_kt = 4.0;
  /// Gust and lull: the wind below the hand-over this many times the
  /// forecast's, and one over it.
  double gust_factor = 1.5;
};

/// One flight under a wind that changes with height off the forecast.
struct StressFlight {
  std::string what;  ///< "a wind 4 kt (2.1 m/s) stronger at the opening and as much weaker at the ground"
  bool safe = true;
  /// Not flown: in this wind the site's rules land on another direction
  /// (see landsOnFinal), which needs a plan of its own.
  bool left_out = false;
  SafetyViolation failure{SafetyRule::kModel, 0, 0, 0, 0, {}};
};

struct WindEnvelope {
  bool computed = false;  ///< false without a verified plan
  /// The largest level whose whole square box is safe: -1 when even the
  /// forecast wind, flown by the pilot model, breaks a rule; 0 for the
  /// forecast alone.
  int level = -1;
  /// The safe box, in grid steps off the forecast (lo <= 0 <= hi): the one
  /// of most winds in which every flight is safe (ties: the squarer, then
  /// the more even about the forecast). All 0 when level is -1.
  int speed_steps_lo = 0, speed_steps_hi = 0, direction_steps_lo = 0, direction_steps_hi = 0;
  /// How far the forecast's direction alone reaches in speed, and its
  /// speed alone in direction, in steps (at least the box's).
  int speed_steps_alone_lo = 0, speed_steps_alone_hi = 0, direction_steps_alone_lo = 0, direction_steps_alone_hi = 0;
  double from_deg = 0, speed_kt = 0;  ///< the forecast's surface wind
  double speed_step_kt = 0, direction_step_deg = 0;
  size_t flights = 0;
  /// Winds of the grid not flown: in them the site's rules land on another
  /// direction or not at all (see landsOnFinal). They are neither safe nor
  /// failures of this plan, as in the robust check.
  size_t left_out = 0;
  double time_s = 0;
  /// The unsafe flight of the grid nearest the forecast (in steps), if any:
  /// its wind and what it broke.
  bool failed = false;
  double failure_from_deg = 0, failure_speed_kt = 0;
  SafetyViolation failure{SafetyRule::kModel, 0, 0, 0, 0, {}};
  /// The shear, gust and lull flights (after the box's), and their sizes.
  std::vector<StressFlight> stresses;
  double shear_kt = 0, gust_factor = 0;
  /// The forecast is calm at every level: the stresses are a wind from every
  /// 30 degrees that rises with height from calm to shear_kt, and one that
  /// falls (a gust or a lull of calm air is calm air).
  bool stresses_any_direction = false;
  /// The forecast is calm at the surface: the winds off it add a wind from
  /// every direction to every level (see addedWind), and the box is those
  /// up to speedHi() from any direction.
  bool calm() const;
  bool stressesSafe() const;
  /// The direction and the speed `steps` grid steps off the forecast.
  double fromAt(int steps) const;
  double speedAt(int steps) const;
  /// [lo, hi] of the safe box.
  double fromLo() const;
  double fromHi() const;
  double speedLo() const;
  double speedHi() const;
  /// "Safe for winds 250-290° at 6-14 kt (pilot model, 49 flights); beyond: ..."
  std::string words() const;
  /// "Also safe in a shear of ±4 kt ..." or "Not safe in a gust: ...".
  std::string stressWords() const;
};

/// Flies the grid for a verified plan (an envelope with computed false otherwise).
WindEnvelope windEnvelope(const PlanRequest& in, const PlanOutcome& outcome, const EnvelopeGrid& grid = {});

/// Whether the site's rules land in wind `w` on the final heading
/// `final_rad`: it is the site's allowed direction nearest into the wind,
/// with no tailwind and a crosswind within the site's limit. A site without
/// landing directions of its own lands into whatever wind the pilot finds.
/// A plan is judged only in the winds it lands on: in the others, another
/// direction's plan (another sheet) is flown.
bool landsOnFinal(const Site& site, const WindProfile& w, double final_rad);

/// What breaking a rule means for the pilot: "it touches down outside the landing area's margin".
std::string ruleWords(const SafetyViolation& v);

/// The pilot model's flight of `plan` (a verified plan's samples) under
/// `wind`, landing on `final_heading_rad`, as the independent check's rows.
std::vector<TrackRow> pilotTrack(const PlanRequest& in, const std::vector<FlightSample>& plan, const WindProfile& wind,
                                 double final_heading_rad);

/// The pilot model flies `plan` (a verified plan's samples) under `wind`,
/// landing on the site's allowed direction nearest into that wind, and the
/// independent check judges the flight by the site's rules.
IndependentVerdict judgePilotFlight(const PlanRequest& in, const std::vector<FlightSample>& plan, const WindProfile& wind);

/// A profile turned by `turn_rad` (the direction winds come from grows) and
/// with `offset_ms` added to every level's speed (never below calm).
WindProfile perturbedWind(const WindProfile& wind, double turn_rad, double offset_ms);

/// A profile with a wind from `from_rad` at `speed_ms` added to every level.
WindProfile addedWind(const WindProfile& wind, double from_rad, double speed_ms);

/// A profile whose speed is `shear_ms` stronger at `top_m` and as much
/// weaker at the ground, the offset linear in height between (and beyond
/// top_m, held), never below calm; directions are the profile's.
WindProfile shearedWind(const WindProfile& wind, double shear_ms, double top_m);

/// A profile with a wind from `from_rad` added to every level, `ground_ms`
/// at the ground and `top_ms` at `top_m` (and above), linear in height between.
WindProfile addedShear(const WindProfile& wind, double from_rad, double ground_ms, double top_ms, double top_m);

/// A profile `factor` times as strong below `below_m`, as it is from
/// `below_m` + 10 m up.
WindProfile gustedWind(const WindProfile& wind, double factor, double below_m);

}  // namespace dzbrief
