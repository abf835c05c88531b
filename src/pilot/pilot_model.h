#pragma once
// A pilot who flies a plan's ground track, not its bank schedule: what a
// canopy pilot does with a briefed pattern when the wind is not the
// forecast. It lets dzbrief ask how much wind error a plan tolerates.
//
// The model (parameters in PilotParams):
// - Above the hand-over the pilot flies the plan's turns as they see them on
//   the briefed track: the plan's bank where it passes the height they will
//   reach one reaction time from now, plus a correction that steers back
//   onto the track (towards the track point `lookahead_s` of glide ahead,
//   crabbing for the wind felt now) with `heading_gain` rad of bank per rad
//   of heading error. Everything is indexed by height, as pilots fly a
//   pattern: "at 1000 ft I should be there".
// - A pilot behind that point along the track (a stronger headwind, a weaker
//   tailwind) cuts towards where the plan will be as much later as they
//   are behind, wholly so from `catch_up_m` behind, as pilots cut a base
//   short when low. (Without it, 4 kt more wind at Elsinore 270 deg/10 kt
//   left the pilot 700 m from the hand-over point.)
// - The pilot moves the hand-over point for the wind they find: the
//   windsock's error against the forecast's surface wind, times the final's
//   descent at wings level (hand-over height over sink rate), is how much
//   further the final will drift than planned; the pilot hands over that
//   much upwind of the plan's hand-over point, as pilots turn final closer
//   in a stronger wind. They move their track towards it from
//   `move_handover_from` times the hand-over height down, and on final
//   steer along the line from there to the plan's touchdown. In the
//   forecast wind the move is nil.
// - In the last `lineup_s` of glide above the hand-over the pilot lines up:
//   the heading stays no further off the final heading than the plan's own
//   at that height, plus `lineup_margin_deg`, whatever the track asks.
// - The bank stays within the canopy's limit and the site's limit low down
//   (bankLimitAt), as briefed.
// - Below the hand-over the pilot flies the site's final-approach law on the
//   briefed final heading, as the plan did, turned by at most
//   final_correction_deg (and never more than 80% of the site's heading
//   tolerance) towards the plan's own final ground track: a pilot keeps
//   the target ahead rather than drift off it in a crosswind. On the plan
//   the correction is nil.
// - The bank follows the command with a first-order lag of `reaction_s`,
//   and rolls no faster than `max_roll_rate_deg_s`: a canopy answers the
//   toggles over a second or more. (Below the independent check's
//   kStepRateDegS too, so that it re-flies the pilot's rows as the ramps
//   they are.)
// The canopy is the paper's model (canopy/CanopyModel), integrated by RK4.

#include <vector>

#include "canopy/canopy_model.h"
#include "canopy/flight.h"
#include "canopy/wind.h"

namespace dzbrief {

struct PilotParams {
  double lookahead_s = 6.0;   ///< how far ahead along the track the pilot steers to, in seconds of glide
  double heading_gain = 1.2;  ///< rad of bank commanded per rad of heading error
  double reaction_s = 1.0;    ///< time constant of the bank's lag behind the command
  double max_roll_rate_deg_s = 15.0;  ///< fastest change of bank
  double step_s = 0.1;        ///< the pilot's decision step, and the spacing of the samples
  double rk4_step_s = 0.05;   ///< largest RK4 step within one (the robust search, which only ranks, coarsens it)
  double final_correction_deg = 8.0;           ///< largest turn off the final heading, towards the plan's final track
  double final_correction_distance_m = 30.0;   ///< off that track by this much or more: the whole correction
  double catch_up_m = 100.0;  ///< this far behind the plan, the pilot cuts wholly towards where it will be (0: never)
  bool adjust_handover = true;  ///< move the hand-over point for the windsock's error (false: the plan's point)
  double move_handover_from = 4.0;  ///< start moving towards it at this many times the hand-over height
  double lineup_s = 10.0;  ///< seconds of glide above the hand-over in which the pilot lines up (0: never)
  double lineup_margin_deg = 5.0;  ///< lining up: at most this much further off the final heading than the plan
};

/// Flies `plan` (a verified plan's samples, flown in `forecast`) from its
/// first sample under `wind` (the true wind), to the ground.
/// `final_heading_rad` is the briefed final. A sample every step_s, the
/// bank linear between samples.
std::vector<FlightSample> flyLikeAPilot(const std::vector<FlightSample>& plan, const WindProfile& forecast,
                                        const CanopyModel& canopy, const WindProfile& wind,
                                        const FinalApproachRules& rules, double final_heading_rad,
                                        const PilotParams& params = {});

}  // namespace dzbrief
