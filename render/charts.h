#pragma once
// The charts of the studies: bench's cost box plot and success-rate bars, and
// compare's human-against-planner picture. They take plain figures, so that
// rendering never depends on how a study computed them.

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "render/canvas.h"

namespace dzbrief {

/// The verified costs of one method at one budget.
struct CostBox {
  std::string method;
  double budget_s = 0.0;
  std::vector<double> costs;  ///< verified runs only
  unsigned runs = 0;
};

/// Verified cost against planning budget, a box per method and budget (PNG).
std::string costBoxPlotPng(const std::vector<CostBox>& boxes, const std::vector<std::string>& methods,
                           const std::vector<double>& budgets);

/// values[series][label] as grouped bars (PNG) on an axis from 0 to y_max,
/// its ticks labelled by `tick`; a NaN value draws no bar. A dashed line
/// marks `reference` when it is above 0.
std::string barChartPng(const std::string& title, const std::vector<std::string>& labels,
                        const std::vector<std::vector<double>>& values, const std::vector<std::string>& series,
                        double y_max, const std::function<std::string(double)>& tick, double reference = 0.0);

/// Success rates (0-1), rates[method][label], as grouped bars (PNG).
std::string successBarChartPng(const std::string& title, const std::vector<std::string>& labels,
                               const std::vector<std::vector<double>>& rates, const std::vector<std::string>& methods);

/// A track seen from above, metres north and east.
struct TopDownTrack {
  std::vector<double> north, east;
};

/// What compare draws: both tracks from above, ROG over normalised time and
/// both bank histories.
struct ComparisonFigure {
  std::string title;
  std::string warning;  ///< in red under the title when not empty
  TopDownTrack human, planner;  ///< planner empty without a verified plan
  std::vector<std::array<double, 4>> landing_boxes;  ///< {north_min, north_max, east_min, east_max}
  std::vector<double> tau, rog;                      ///< ROG(tau)
  std::vector<double> bank_tau, human_bank_deg, planner_bank_deg;
};
std::string comparisonPng(const ComparisonFigure& figure);

/// Quantile q of v (linear between order statistics); NaN when empty.
double quantile(std::vector<double> v, double q);

}  // namespace dzbrief
