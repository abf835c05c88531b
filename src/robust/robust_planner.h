#pragma once
// Plans that stay safe when the wind is not the forecast. The nominal plan
// is least-effort: it grazes its limits, so a wind a knot off may already
// break one. For a box of winds (RobustSpec: ±speed, ±direction around the
// forecast) this stage looks for the cheapest plan that the pilot model
// (pilot/pilot_model.h), following the plan's track, flies safely in every
// wind of the box:
//
//   tighten  the planner's own plans for the site with tightened rules
//            (volumes further off, the touchdown deeper inside the area,
//            the hand-over heading within half the tolerance), the lighter
//            first: the first that passes acceptance (below) is the plan;
//   search   else a (1+1) evolution strategy on the bank knots, from the
//            nominal or tightened plan the pilot model comes closest to
//            flying safely; each candidate is flown in the forecast and by the
//            pilot model in the box's corners and edge midpoints, then in
//            25 winds, all checked by the planner's rules (FlightCheck, 2 m
//            further from every volume than the planner keeps, 2 deg inside
//            the hand-over's heading tolerance), coarsely;
//   accept   the newest candidate that breaks nothing there is verified
//            densely in the forecast (the planner's verifier) and flown by
//            the pilot model in every wind of a grid twice as fine as the
//            search's, each flight judged by the independent check (verify/),
//            and in winds between those wherever two neighbours' margins do
//            not cover how far apart their tracks are (acceptUnderWindBox).
//            Only then is it robust;
//   rounds   search and acceptance take turns, four times: a wind that
//            acceptance fails a candidate in joins the search's winds, and
//            the search goes on from where it was.
//
// When no candidate passes, the nominal plan stays, and the report says it
// is not robust (the sheet says so in red). Before any of this, a box that
// holds a wind in which the site's final-approach law brings no final down
// in a landing area at all, on the final the site's rules give in it, is
// said to be one no plan can cover, and nothing is searched (Elsinore 180 deg/10 kt at
// 4kt,20deg: at 185 deg 11 kt the crosswind drifts every final on 128 deg
// off the area or into Runway 11L/29R).

#include <optional>
#include <string>

#include "core/units.h"
#include "planner/landing_planner.h"
#include "verify/independent_check.h"

namespace dzbrief {

/// Pilot flights in a grid of winds over a box, each judged independently.
struct RobustVerdict {
  bool robust = false;  ///< every flight passed
  size_t flights = 0;  ///< flown: the grid's, and those acceptUnderWindBox adds between them
  /// Winds left out, of the grid and of those acceptUnderWindBox adds
  /// between its winds: the site's rules land on another direction in
  /// them, or not at all (too much crosswind, a tailwind). They are flown
  /// only for their margins, never judged.
  size_t left_out = 0;
  /// The first failure met, nearest the forecast first.
  bool failed = false;
  SafetyViolation failure{SafetyRule::kModel, 0, 0, 0, 0, {}};
  double failure_from_deg = 0.0, failure_speed_kt = 0.0;
  WindProfile failure_wind;  ///< the wind of that failure, whole
  /// The failure is no flight's: every flight passed, but near this wind
  /// one's margin (to a volume, inside the landing area) is less than the
  /// winds between the flights move the track (acceptUnderWindBox).
  bool between_grid_winds = false;
};

/// Flies `plan` by the pilot model in every wind of the grid with
/// `steps_per_side` steps each side of the forecast, in speed and in
/// direction, over the box of `spec` ((2 steps_per_side + 1)^2 winds, nearest
/// the forecast first); each flight is judged by the independent check.
RobustVerdict checkUnderWindBox(const PlanRequest& in, const std::vector<FlightSample>& plan, const RobustSpec& spec,
                                int steps_per_side);

/// The robust stage's acceptance: the flights of checkUnderWindBox over the
/// grid of kRobustAcceptSteps (stopping at the first failure), and then the
/// gaps between neighbouring winds of it (diagonals too). A grid alone can
/// pass a plan that fails between its winds (Elsinore 045 deg/10 kt, 2kt,10deg:
/// all 81 passed, and at 039 deg 12 kt, between two of them, it touched down
/// within the margin). Two neighbours whose margins to the distance rules
/// (clearance from every volume, touchdown inside the landing area's margin)
/// add up to less than their tracks' largest distance at equal times may
/// hide an unsafe wind between them, if the track moves linearly with the
/// wind: then the wind halfway is flown too, and so on, halving the gap up
/// to three times; at the end, the gap still open fails. The rules without a
/// distance (headings, banks) are checked at every wind flown.
RobustVerdict acceptUnderWindBox(const PlanRequest& in, const std::vector<FlightSample>& plan, const RobustSpec& spec);

/// A wind of the box in which no final on the final heading the site's
/// rules give in it comes down in a landing area (see windWithoutAFinal).
struct WindWithoutAFinal {
  double from_deg = 0.0, speed_kt = 0.0;
  double final_heading_deg = 0.0;
  std::string why;  ///< the gate search's sentence: the final's track and the rule it breaks most often
};

/// What the robust stage did for one plan.
struct RobustReport {
  bool requested = false;  ///< false: no spec, nothing done
  /// Set: no plan can be robust for this box, and none was searched for.
  std::optional<WindWithoutAFinal> no_final;
  RobustSpec spec;
  bool robust = false;              ///< the plan in the outcome passed the check grid
  bool nominal_was_robust = false;  ///< the nominal plan already did (no search)
  double nominal_cost = 0.0;
  double cost = 0.0;
  unsigned evaluations = 0;  ///< candidates the search flew
  unsigned winds_added = 0;  ///< winds acceptance failed in, which the search then flew too
  double time_s = 0.0;
  RobustVerdict verdict;  ///< of the plan in the outcome
  double forecast_from_deg = 0.0, forecast_speed_kt = 0.0;  ///< the surface wind the box is around
  /// Then the box adds a wind from any direction (boxWords says so).
  bool forecastCalm() const { return forecast_speed_kt <= msToKnots(kCalmWindMs); }
  /// The box as winds: "from 270–280° at 4–16 kt".
  std::string boxWords() const;
  /// For the sheet: "Planned for winds ±4 kt ... (25 pilot flights pass)" or
  /// "NOT ROBUST for ...: at 290° 14 kt it ...".
  std::string words() const;
};

/// The grids, in steps each side of the forecast: the search first flies
/// the box's corners and edge midpoints (1 step, 8 winds), then 2 steps (25
/// winds); a plan is accepted as robust only when it passes 4 steps (81
/// winds, and the winds between that acceptUnderWindBox adds), each flight
/// judged by the independent check.
constexpr int kRobustSearchSteps = 2;
constexpr int kRobustAcceptSteps = 4;

/// The box a forecast itself spreads over (`--robust forecast`): its
/// surface gusts above the mean, the direction range it reports (METAR
/// dddVddd), and how far the surface winds of `others` (the same day's
/// forecasts within kForecastSpreadWindowS of it: the hours either side,
/// other models' for the same hour) are from its own; each rounded up (to
/// 1 kt and 5 deg) and held to parseRobustSpec's limits. Resolved, and marked
/// as from the forecast; empty when there is no spread at all.
RobustSpec forecastSpread(const WindProfile& wind, const SurfaceWindSpread& spread,
                          const std::vector<WindProfile>& others);
constexpr double kForecastSpreadWindowS = 90 * 60;

/// The wind of the acceptance grid over `spec`'s box nearest the forecast
/// (left-out winds aside) in which the site's final-approach law, flown from
/// any hand-over on any heading, on a grid of
/// touchdowns 10 m apart, brings no final down in a landing area by the
/// planner's rules (hasAFinal, finer than the planner's gates): no plan is
/// safe in that wind, so none is safe in the whole box.
std::optional<WindWithoutAFinal> windWithoutAFinal(const PlanRequest& in, const RobustSpec& spec);

/// Replaces a verified `outcome`'s plan by the cheapest robust plan found for
/// in.settings.robust, when the nominal plan is not robust already. The
/// search is seeded by in.settings.seed and limited to
/// in.settings.robust_evaluations flights, so it is deterministic. Without
/// a verified plan, or with an empty spec, the outcome is left alone. A
/// pending "forecast" spec becomes forecastSpread of the request's own wind
/// (its gusts and direction range; a brief fills in the neighbouring hours).
RobustReport makeRobust(const PlanRequest& in, PlanOutcome& outcome);

}  // namespace dzbrief
