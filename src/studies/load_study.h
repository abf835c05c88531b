#pragma once
// How the load planner does on a site's brief grid (`dzbrief bench --load`):
// for loads of several sizes (the first N jumpers of a load file), per wind
// condition, whether the whole load plans and verifies, its time, its total
// bank effort against each jumper planned alone, and the closest approach.

#include <optional>
#include <string>
#include <vector>

#include "load/load_file.h"
#include "planner/plan_request.h"
#include "studies/briefing.h"

namespace dzbrief {

struct LoadStudyRow {
  size_t size = 0;
  std::string condition;
  bool verified = false;  ///< every jumper verified and every pair separated
  size_t jumpers_verified = 0;
  size_t openings_refused = 0;  ///< jumpers whose opening the site's rules refuse in this wind
  bool reordered = false;       ///< priority repair's order stood (LoadPlan::reordered)
  /// With openings refused: the load planned again with the jump run
  /// clearJumpRun advises, as the sheet tells the dropzone to (nullopt: none
  /// refused, or no such jump run).
  std::optional<bool> moved_jump_run_verified;
  double wall_s = 0.0;
  double total_cost = 0.0;        ///< of the verified plans
  double alone_total_cost = 0.0;  ///< the same jumpers, each planned alone
  double min_horizontal_m = 0.0;  ///< the closest pair's, while within the vertical distance (inf: never)
  double min_distance_m = 0.0;    ///< the closest pair's straight-line minimum
};

struct LoadStudyResult {
  std::vector<LoadStudyRow> rows;
  /// The process's peak resident memory after each size's loads, MiB (sizes in order).
  std::vector<double> peak_rss_mib;
  /// size,condition,verified,jumpers_verified,openings_refused,reordered,moved_jump_run_verified,wall_s,total_cost,alone_total_cost,extra_cost_ratio,min_horizontal_m,min_distance_m
  std::string csv;
};

/// Plans the first `size` jumpers of `load` for each size and condition,
/// `jobs` conditions at a time (one search thread each).
LoadStudyResult runLoadStudy(const PlanRequest& base, const LoadSpec& load, const std::vector<size_t>& sizes,
                             const std::vector<BriefingCondition>& conditions, unsigned jobs);

}  // namespace dzbrief
