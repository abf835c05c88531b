#pragma once
// Plan quality on a site's brief grid: for each wind condition, the verified
// cost a plan has reached by each planning budget, against the best cost
// known for that condition (long runs, and a file of earlier bests). On a
// site with landing areas of several priorities every run plans as the
// brief does, the main areas first, and a plan counts only against the
// best known plan into the same rank of areas: a cheap plan into the
// student field is no measure of one into the main field.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "planner/plan_request.h"
#include "studies/briefing.h"

namespace dzbrief {

struct QualityStudy {
  std::vector<double> budgets_s = {1, 5};
  unsigned seed = 1;
  /// Long runs per condition for the best known, with seeds after `seed`.
  unsigned best_runs = 2;
  double best_time_s = 30.0;
  /// Runs at a time (each one search thread): with two cores, two runs take
  /// the time of one, and ten 60 s runs of 16 conditions 80 min, not 160.
  unsigned jobs = 1;
  /// Also run the brief itself (the site's budget, its warm starts) with
  /// this many conditions at a time; 0: no brief.
  unsigned brief_jobs = 0;
};

/// The best known plan of a condition: its cost (rad^2 s) and where it
/// lands, as an index into landingAreaGroups (0: the main landing areas).
struct KnownBest {
  double cost = 0.0;
  size_t landing_rank = 0;
  /// Whether `other` would be the better plan: into a better rank of areas, or cheaper into the same.
  bool beatenBy(double other_cost, size_t other_rank) const {
    return other_rank < landing_rank || (other_rank == landing_rank && other_cost < cost);
  }
};
/// Best known plan per condition name.
using BestKnown = std::map<std::string, KnownBest>;
/// Reads a best-known CSV (condition,best_cost[,landing_rank]; a file
/// without the rank, of a site with one rank of landing areas, reads as
/// rank 0); throws InputError naming the file and line.
BestKnown readBestKnown(const std::string& path);

struct QualityRow {
  std::string condition;
  std::vector<std::optional<double>> cost_at;  ///< per budget: the verified cost by then, if any
  size_t landing_rank = 0;                     ///< where the measured run's plans land (see KnownBest)
  std::optional<KnownBest> best;               ///< the best known, if any plan was ever verified
  std::optional<double> seconds_to_5pct;       ///< when the measured run came within 5% of `best`
  std::optional<double> brief_cost;            ///< the brief's plan (with QualityStudy::brief_jobs)
  size_t brief_landing_rank = 0;

  /// cost / the best known's; NaN without either; +infinity for a plan into
  /// a lower rank of landing areas than the best known's, a miss at any cost.
  double ratio(const std::optional<double>& cost, size_t rank) const;
};

struct QualityResult {
  std::vector<QualityRow> rows;
  BestKnown best;   ///< the known bests after this run (the file's, improved)
  double brief_wall_s = 0.0;
  /// condition,run,budget_s,cost,best_cost,ratio,seconds_to_5pct,landing_rank,
  /// best_landing_rank; run is "single" (one search thread, one condition)
  /// or "brief"; the ratio is empty for a plan into a lower rank of areas.
  std::string csv;
  std::string best_csv;
};

/// One single-thread run per condition with the largest budget: because the
/// planner's rounds do not depend on the budget left (see searchAndPolish),
/// its cost at each smaller budget is the incumbent it held by that time.
/// Then `best_runs` runs of `best_time_s` per condition, and `known`; then
/// the brief, if asked for (its plans count towards the best known too).
QualityResult runQualityStudy(const PlanRequest& base, const std::vector<BriefingCondition>& conditions,
                              const QualityStudy& study, const BestKnown& known);

}  // namespace dzbrief
