#pragma once
// Polishes a plan into a smooth one of lower cost: the pilot's bank becomes
// piecewise linear between knots a few seconds apart, and a local descent
// moves the knots to lower the integral of bank^2 while every candidate is
// flown to touchdown (in coarse steps) and checked against every rule. It
// runs in rounds (Polisher); the caller keeps the cheapest candidate that
// also passes the dense 0.1 s verification.
//
// The descent has four parts, each testable alone:
//   coarse starts      a straight glide, both S-turns and both loops on widely
//                      spaced knots (coarsePatterns), each refined on the fine knots;
//   Gauss-Newton step  the least-effort change that, to first order, puts the
//                      hand-over on the final heading and the touchdown in the
//                      area, or the hand-over on a gate (leastEffortStep), and
//                      in rounds from a safe plan keeps clear of the no-fly
//                      volumes it passes near (leastEffortStepKeepingClear);
//   evolution strategy random local moves with the 1/5 success rule
//                      (StepSize), which get past what the linear model misses;
//   verification       after each round, the newest of its improvements
//                      that the dense verifier passes (newestVerified).

#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <random>
#include <vector>

#include <Eigen/Dense>

#include "planner/flight_check.h"
#include "planner/gates.h"
#include "site/constraints.h"

namespace dzbrief {

/// The smoother's tuning, by name. The defaults are the values the golden
/// plans (tests/golden/plans.txt) were recorded with.
struct SmoothParams {
  double knot_spacing_s = 6.0;       ///< fine knots this far apart
  double coarse_spacing_factor = 4;  ///< coarse knots: this many fine spacings apart
  double coarse_turn_deg = 6.0;      ///< bank of the coarse S-turns' halves
  double search_step_s = 0.5;        ///< chunk and integration step of the search's flights
  double aim_margin_m = 1.0;         ///< a free touchdown is aimed this far inside the area's edge
  size_t candidates_kept = 24;       ///< newest safe candidates kept for the dense verification
  double penalty_weight = 1000.0;    ///< cost units per unit of rule-breaking (see Score::value)
  double gradient_step_deg = 0.5;    ///< finite-difference step of the Gauss-Newton sensitivities
  double min_backtrack = 0.01;       ///< the step is halved until this fraction
  int stalls_allowed = 4;            ///< rounds without progress that end a descent
  int moves_after_step = 5;          ///< random moves after a Gauss-Newton step that helped
  int moves_without_step = 40;       ///< ... and after one that did not
  double initial_sigma_deg = 4.0;    ///< first random-move size
  double max_sigma_deg = 10.0;
  double min_sigma_deg = 0.2;
  double sigma_grow = 1.5;    ///< after a successful move (the 1/5 rule)
  double sigma_shrink = 0.92; ///< after a failed one
  double restart_noise_deg = 3.0;  ///< knot noise of every other restart around the best schedule
  /// A structured start that ends unsafe gets a second round (see
  /// Polisher::fromStuckStart) that also grades the hand-over's heading
  /// error beyond the rule, at this weight per degree against a metre of
  /// touchdown miss, ...
  double handover_heading_weight = 1.0;
  /// ... and how deep in no-fly volumes the flight is, per metre.
  double depth_weight = 0.3;
  /// In that round an unsafe flight's touchdown is aimed this far inside
  /// the landing area's far edge along the final heading (beyond the
  /// touchdown margin and clearance), not at its centre: a final that
  /// crosses a strip before the area (a runway, a road) clears it by
  /// landing long, which the centre aim keeps it from.
  double stuck_aim_inset_m = 20.0;
  /// A stuck start gets further rounds (Polisher::mostPromisingStuckStart)
  /// while it costs less than this fraction of the best safe plan.
  double promising_cost_fraction = 0.9;
  /// A stuck start that crosses a no-fly volume with a corner within
  /// detour_reach_m of the crossing gets detours instead of graded rounds
  /// (Polisher::fromStuckStart): steered past that corner, detour_push_m
  /// beyond it (away from the volume's centroid), and, when the flight
  /// then crosses another volume, past one of its corners too, up to
  /// detour_max_waypoints. (Elsinore's two parallel runways: a loop that
  /// cuts across both near their ends goes round them.)
  double detour_reach_m = 300.0;
  /// ... and enters it at least this long after the opening: a flight
  /// that meets a volume at once has no room to bend round it (the graded
  /// round turns it away instead).
  double detour_min_lead_s = 20.0;
  double detour_push_m = 40.0;
  size_t detour_max_waypoints = 2;
  /// Rounds the other way round (Polisher::roundTheEnds): a detour there
  /// that ends this nearly safe (a second of a rule broken) gets a graded
  /// round to repair it, ...
  double repair_penalty = 1.0;
  /// ... and the cheapest safe plan they find gets up to other_way_rounds
  /// rounds of its own while it costs less than other_way_cost_fraction of
  /// the best and each round takes other_way_min_gain off it.
  int other_way_rounds = 8;
  double other_way_cost_fraction = 1.25;
  double other_way_min_gain = 0.01;
  /// In the rounds that start from a safe plan (the restarts, and polishing
  /// a given plan), the Gauss-Newton step also keeps the flight clear of
  /// every no-fly volume it passes within watch_margin_m of (beyond the
  /// clearance the search keeps), to first order, by keep_clear_m: without
  /// it a plan pressed against a corner (a runway's end, a building by the
  /// opening) gets no step that slides along it, and the random moves leave
  /// its bank wavy (Prairie Strip 045 deg/5 kt: 0.457, now 0.394). Not in
  /// the first rounds, from the structured starts: there it steered flights
  /// into other ways round the volumes, and the brief's plans over four
  /// seeds came out costlier (the median as before, the worst 2.4x the best known).
  double watch_margin_m = 15.0;
  double keep_clear_m = 0.5;
  /// ... unless the knots cannot move that clearance (metres per radian of
  /// every knot together; the opening point's own clearance, say).
  double min_keep_sensitivity = 1.0;
  /// Each pass near a volume (passesNear) is kept clear on its own, its
  /// stretch widened by this much either side.
  double watch_pad_s = 5.0;
  /// A watched pass's clearance is measured up to this far: the
  /// sensitivities' finite-difference step (gradient_step_deg) moves a pass
  /// by tens of metres, and a clearance cut off at watch_margin_m flattens
  /// the slope they see (Prairie Strip 090 deg/5 kt, seed 1: 0.476, now 0.460).
  double watch_measure_m = 50.0;
  /// Arc starts aimed at the gates (Polisher::fromArcStart): the cheapest
  /// this many by their arcs' and finals' cost.
  size_t arc_starts = 2;
};

struct SmoothOptions {
  unsigned evaluations = 3000;  ///< flights to try in all
  double time_s = 0.0;          ///< wall-clock limit as well, when > 0
  unsigned seed = 1;
  /// Flights per round (see Polisher): a round's work does not depend on
  /// the whole budget, so a longer budget runs the same rounds and more.
  unsigned round_evaluations = 800;
  /// Safe final-approach gates to aim the hand-over at (may be empty; not owned).
  const std::vector<Gate>* gates = nullptr;
  SmoothParams params;
};

/// The smoother, run in rounds. Each round is one local descent of at most
/// options.round_evaluations flights from one start:
///   structured starts  a straight glide, both S-turns and both slow loops
///                      on widely spaced knots (coarsePatterns), each refined
///                      on the fine knots;
///   stuck starts       a second round from where each structured start that
///                      ended unsafe stopped, its flights graded also by the
///                      hand-over's heading error and the depth in no-fly
///                      volumes, and aimed to land long, or steered past
///                      the nearest corner of a volume it crossed
///                      (fromStuckStart); further rounds for the most
///                      promising of them;
///   from(schedule)     a given plan (SST's, a neighbouring condition's): its
///                      own pieces first, then on the fine knots; a smooth
///                      one (fromSmooth) on the fine knots at once;
///   round the ends     detours the other way round what a stuck start
///                      crossed, and rounds of their own (roundTheEnds);
///   restart            around the best schedule so far, alternately with
///                      noise and smoothed, the smoothed ones aimed at the
///                      gate nearest its hand-over; or at a random gate
///                      while nothing is safe;
///   arc starts         one bank held from the opening onto a gate's heading,
///                      each way round (arcStartsToGates), aimed at that gate,
///                      where every gate is more than 90 deg off the final heading.
/// The random stream and each round's work depend only on the seed and the
/// rounds before, never on the budget left, so a run with a larger budget
/// repeats a smaller one and goes on. After each round, roundCandidates()
/// holds the round's successive improvements for the dense verifier; the
/// caller keeps the cheapest verified one (the incumbent).
///
/// Holds references to `sim`, `check`, `start` and `options`, which must
/// outlive it.
class Polisher {
 public:
  Polisher(const FlightSimulator& sim, const FlightCheck& check, const FlightState& start, const SmoothOptions& options);
  ~Polisher();
  Polisher(const Polisher&) = delete;
  Polisher& operator=(const Polisher&) = delete;

  /// The number of structured starts.
  size_t structuredStarts() const;
  /// A round from structured start k (k < structuredStarts()).
  void fromStructuredStart(size_t k);
  /// The structured starts whose round ended unsafe, so far.
  size_t stuckStarts() const;
  /// A round from where stuck start i (i < stuckStarts()) last ended,
  /// grading unsafe flights also by how far off the hand-over heading and
  /// how deep in no-fly volumes they are (the first grading is flat there),
  /// and aiming their touchdown long (SmoothParams::stuck_aim_inset_m).
  /// While it has detours left (a way past a corner of a volume it
  /// crossed, SmoothParams::detour_reach_m), the round is the next detour.
  void fromStuckStart(size_t i);
  /// The stuck start most worth another round: still unsafe where its last
  /// round ended, cheaper than promising_cost_fraction of the best safe
  /// plan (or no safe plan yet), and of those the one breaking the rules
  /// least. None when there is none.
  std::optional<size_t> mostPromisingStuckStart() const;
  /// The next round the other way round what the stuck starts crossed, or
  /// false when there is none left. A detour past the nearest corner
  /// (fromStuckStart) bends a flight round the near side of what it
  /// crossed; where that corner is halfway along a strip (Elsinore's
  /// runways), the flight stays beside the strip. These detours go round
  /// its ends instead: past the vertex furthest across the crossing on each
  /// side, for each stuck start whose first round ended cheaper than
  /// promising_cost_fraction of the best. Then a graded round for each of
  /// them that ended nearly safe, and rounds for the cheapest safe plan
  /// they found (SmoothParams::other_way_rounds). They draw on a random
  /// stream of their own, so every other round draws what it drew without them.
  bool roundTheEnds();
  /// The arc starts to the gates (arcStartsToGates), the cheapest
  /// SmoothParams::arc_starts of them; none unless every gate is more than
  /// 90 deg off the final heading.
  size_t arcStarts();
  /// A round from arc start i (i < arcStarts()), aimed at its gate; where it
  /// ends unsafe, a graded round goes on from there. None, and false, when
  /// the best safe plan so far costs no more than the start's expected
  /// cost. On a random stream of its own, as roundTheEnds.
  bool fromArcStart(size_t i);
  /// A round from `schedule`.
  void from(const BankSchedule& schedule);
  /// A round on the fine knots from `schedule`'s bank at each knot, without
  /// from()'s first descent on the schedule's own pieces: for a smooth
  /// schedule of many short pieces (a flown track, scheduleOf), where that
  /// descent would have a parameter per piece and would leave the bank in
  /// steps. Where it ends unsafe, a graded round goes on from there, as
  /// for a stuck start (a neighbour's track flown in a stronger wind ends
  /// nearly safe; Elsinore 180 deg/10 kt, seed 7: 0.660 from the 5 kt
  /// plan's track, which ended unsafe without it).
  void fromSmooth(const BankSchedule& schedule);
  /// The coarse cost of the cheapest safe schedule met so far, if any.
  std::optional<double> bestCost() const;
  /// A round of restarts around the best schedule so far: every other one
  /// from its knots with noise (SmoothParams::restart_noise_deg), and the
  /// rest from its knots smoothed (smoothedKnots). Returns whether its
  /// descent ended safe.
  bool restart();
  /// The round's improvements on the best so far, oldest first: the newest
  /// is the cheapest (see newestVerified).
  const std::vector<BankSchedule>& roundCandidates() const;
  bool outOfBudget() const;
  unsigned evaluations() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

// The parts, for the smoother and its tests.

/// A family of schedules described by a parameter vector, with the quadratic
/// form Q such that p' Q p is the schedule's integral of bank^2 dt.
struct Parametrization {
  std::function<BankSchedule(const std::vector<double>&)> schedule;
  Eigen::MatrixXd Q;
  bool smooth = true;  ///< bank continuous in time
  /// When each parameter's bank is flown last (a knot's time, a piece's
  /// end), seconds from the start: where a site's low-turn limit applies.
  std::vector<double> times;
};
/// Bank piecewise linear between n knots `spacing` seconds apart, then held.
Parametrization knotsEvery(double spacing, size_t n);
/// The given schedule's pieces, each held at its own constant bank.
Parametrization piecesOf(const BankSchedule& initial);

/// The coarse starting patterns on n knots: a straight glide, a left then
/// right S-turn and a right then left one, each half at `bank_rad`, and a
/// slow loop each way at half that bank.
std::vector<std::vector<double>> coarsePatterns(size_t n, double bank_rad);

/// The least-effort parameters p (least p' Q p) with rows * p = rows * x + miss:
/// p = Q^-1 R' (R Q^-1 R')^-1 (miss + R x). `q_inverse` factors Q.
Eigen::VectorXd leastEffortStep(const Eigen::LDLT<Eigen::MatrixXd>& q_inverse, const Eigen::MatrixXd& rows,
                                const Eigen::VectorXd& x, const Eigen::VectorXd& miss);

/// The same with inequality rows too: the least-effort p with
/// rows * p = rows * x + miss and keep * p >= keep * x + keep_miss (each
/// keep row a clearance's change per parameter, each keep_miss how much it
/// must grow, negative when it may shrink). An active-set solve: every keep
/// row starts as an equality, and the one whose multiplier is most negative
/// (it holds p back from moving clear) is let go, until none is.
Eigen::VectorXd leastEffortStepKeepingClear(const Eigen::LDLT<Eigen::MatrixXd>& q_inverse, const Eigen::MatrixXd& rows,
                                            const Eigen::VectorXd& x, const Eigen::VectorXd& miss,
                                            const Eigen::MatrixXd& keep, const Eigen::VectorXd& keep_miss);

/// The random-move size of a (1+1) evolution strategy under the 1/5 rule:
/// larger after a success, smaller after a failure, within bounds.
class StepSize {
 public:
  explicit StepSize(const SmoothParams& p);
  double sigma() const { return sigma_; }
  void success();
  void failure();

 private:
  double sigma_, max_, min_, grow_, shrink_;
};

/// Each inner knot replaced by the [1 2 1]/4 average of it and its
/// neighbours; the first and the last are kept. A plan pressed against a
/// corner is left wavy by the descent's random moves: the wave costs bank
/// and the filter takes it out while moving the track little, so a restart
/// from it finds the smoother plan the same way round that noise misses
/// (Elsinore 180 deg/5 kt: 0.564 at seed 1, now 0.535).
std::vector<double> smoothedKnots(const std::vector<double>& knots);

/// A stretch of a flight that passes near a no-fly volume, in seconds from
/// the opening.
struct VolumePass {
  unsigned volume = 0;  ///< ConstraintSet's index
  double from_s = 0.0, to_s = 0.0;
  bool operator==(const VolumePass& o) const { return volume == o.volume && from_s == o.from_s && to_s == o.to_s; }
};

/// Where the flight of `schedule` passes within margin_m of each no-fly
/// volume: the runs of its step_s chunks that near, each widened by pad_s
/// either side, runs that then overlap one pass; by volume, then time. The
/// smoother keeps each pass clear on its own: a flight that passes one
/// volume twice (round a runway's end, then along its side to the landing
/// area) has a least clearance that jumps from one pass to the other as the
/// knots move, and a step that kept only the nearer one clear pushed the
/// other into the volume (Elsinore 180 deg/10 kt, seed 1: 0.680, now 0.659).
std::vector<VolumePass> passesNear(const FlightSimulator& sim, const ConstraintSet& constraints,
                                   const FlightState& start, const BankSchedule& schedule, double step_s,
                                   double margin_m, double pad_s);

/// The newest of `kept` that `passes`, or nullptr.
const BankSchedule* newestVerified(const std::vector<BankSchedule>& kept,
                                   const std::function<bool(const BankSchedule&)>& passes);

}  // namespace dzbrief
