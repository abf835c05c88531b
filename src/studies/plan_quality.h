#pragma once
// Plan quality on a site's brief grid: for each wind condition, the verified
// cost a plan has reached by each planning budget, against the best cost
// known for that condition (long runs, and a file of earlier bests).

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

/// Best known cost per condition name (rad^2 s).
using BestKnown = std::map<std::string, double>;
/// Reads a best-known CSV (condition,best_cost,...); throws InputError naming the file and line.
BestKnown readBestKnown(const std::string& path);

struct QualityRow {
  std::string condition;
  std::vector<std::optional<double>> cost_at;  ///< per budget: the verified cost by then, if any
  std::optional<double> best;                  ///< the best known, if any plan was ever verified
  std::optional<double> seconds_to_5pct;       ///< when the measured run came within 5% of `best`
  std::optional<double> brief_cost;            ///< the brief's plan (with QualityStudy::brief_jobs)
};

struct QualityResult {
  std::vector<QualityRow> rows;
  BestKnown best;   ///< the known bests after this run (the file's, improved)
  double brief_wall_s = 0.0;
  /// condition,run,budget_s,cost,best_cost,ratio,seconds_to_5pct; run is
  /// "single" (one search thread, one condition) or "brief".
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
