#pragma once
// A human canopy flight (FlySight) against the planner from the same opening
// state and wind, with the relative optimality gap (ROG) of Fainkich et al.,
// Sec. VI: best of several seeded runs, as in the paper.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "flysight/track.h"
#include "planner/plan_request.h"
#include "render/charts.h"
#include "studies/checked_plan.h"

namespace dzbrief {

struct ComparisonSetup {
  unsigned first_seed = 1;
  unsigned runs = 10;
  double budget_s = 2.0;
  /// Plan with the airspeed and glide estimated from the track instead of
  /// the paper's V = 15 m/s, L/D = 3.
  bool estimated_canopy = false;
};

struct FlightComparison {
  Track track;
  CanopyPhase phase;
  CanopyFlight human;
  /// The site planned at: the one given, or a 100 m square around the landing.
  std::unique_ptr<Site> site;
  PlanRequest request;  ///< settings.seed: the best run's seed
  CheckedPlan best;     ///< the cheapest verified of the runs
  double human_cost = 0.0;
  std::vector<double> tau, human_cost_at, planner_cost_at, rog;  ///< every 0.01 of normalised time

  /// (human - planner) / human at the end; NaN without a verified plan.
  double finalRog() const;
};

/// Reads the track and plans against it. `site` may be null (see FlightComparison::site).
/// `on_run(k, seed, outcome)` is called after each run.
FlightComparison compareFlight(const std::string& track_path, std::unique_ptr<Site> site, const ComparisonSetup& setup,
                               const std::function<void(unsigned, unsigned, const PlanOutcome&)>& on_run);

/// The picture: both tracks from above, ROG(t) and both bank histories.
ComparisonFigure comparisonFigure(const FlightComparison& c, const std::string& title, const std::string& warning);

}  // namespace dzbrief
