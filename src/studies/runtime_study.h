#pragma once
// The paper's analyses (Sec. V), each method side by side in one run, so
// that the figures compare like with like on a noisy machine: cost against
// planning budget, and the success rate against the wind and the opening.

#include <string>
#include <vector>

#include "planner/plan_request.h"
#include "render/charts.h"

namespace dzbrief {

struct RuntimeStudy {
  std::vector<Method> methods;
  std::vector<double> budgets_s;
  unsigned runs = 20;  ///< seeds 1..runs per method and budget
};

struct RuntimeResult {
  std::vector<CostBox> boxes;  ///< budgets outer, methods inner
  std::string csv;             ///< method,budget_s,seed,verified,cost,planning_time_s,iterations
};

/// Plans from `base` for every method, budget and seed.
RuntimeResult runRuntimeStudy(const PlanRequest& base, const RuntimeStudy& study);

/// The success rate of each method (as in the paper's Sec. V-C, V = 15 m/s,
/// L/D = 3): by wind speed 0-10 m/s (4 directions each), by opening heading
/// (4 start points each), and the same runs by wind direction and by start.
struct SensitivityResult {
  std::vector<std::string> labels;         ///< one per bar group
  std::vector<std::vector<double>> rates;  ///< [method][label], 0-1
  std::vector<std::vector<double>> by_speed, by_direction;  ///< [method][...], for the printed table
  std::string csv;                                           ///< method,factor,value,seed,verified,cost
};
SensitivityResult runSensitivityStudy(const PlanRequest& base, const std::vector<Method>& methods, double budget_s);

}  // namespace dzbrief
