#include "studies/plan_quality.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/diagnostics.h"
#include "core/file_io.h"
#include "core/progress.h"
#include "planner/landing_planner.h"

namespace dzbrief {

BestKnown readBestKnown(const std::string& path) {
  BestKnown out;
  std::string text, error;
  if (!readTextFile(path, text, error)) throw InputError(error);
  size_t line_no = 0, pos = 0;
  while (pos < text.size()) {
    const size_t end = std::min(text.find('\n', pos), text.size());
    const std::string line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (line_no == 1 || line.empty()) continue;  // the header
    const size_t comma = line.find(',');
    const size_t next = line.find(',', comma + 1);
    try {
      if (comma == std::string::npos) throw std::invalid_argument("no comma");
      const double cost = std::stod(line.substr(comma + 1, next - comma - 1));
      if (!(cost >= 0 && std::isfinite(cost))) throw std::invalid_argument("not a cost");
      out[line.substr(0, comma)] = cost;
    } catch (const std::exception&) {
      throw InputError(fmt::format("{}: line {}: expected condition,best_cost (e.g. wind-270-10kt,0.42), got \"{}\"",
                                   path, line_no, line));
    }
  }
  return out;
}

namespace {

PlanOutcome runFor(PlanRequest in, const BriefingCondition& c, unsigned seed, double time_s) {
  in.setWind(c.wind.wind, c.wind.spread);
  in.settings.threads = 1;
  in.settings.iterations = 0;
  in.settings.time_s = time_s;
  in.settings.seed = seed;
  return planLanding(in);
}

}  // namespace

QualityResult runQualityStudy(const PlanRequest& base, const std::vector<BriefingCondition>& conditions,
                              const QualityStudy& study, const BestKnown& known) {
  QualityResult r;
  r.best = known;
  const double longest = *std::max_element(study.budgets_s.begin(), study.budgets_s.end());
  r.csv = "condition,budget_s,cost,best_cost,ratio,seconds_to_5pct\n";
  for (const BriefingCondition& c : conditions) {
    const PlanOutcome measured = runFor(base, c, study.seed, longest);
    auto improve = [&](const PlanOutcome& o) {
      if (!o.verified()) return;
      auto it = r.best.find(c.name);
      if (it == r.best.end() || o.plan.cost < it->second) r.best[c.name] = o.plan.cost;
    };
    improve(measured);
    for (unsigned k = 1; k <= study.best_runs; ++k) improve(runFor(base, c, study.seed + k, study.best_time_s));

    QualityRow row;
    row.condition = c.name;
    if (auto it = r.best.find(c.name); it != r.best.end()) row.best = it->second;
    for (double budget : study.budgets_s) {
      std::optional<double> cost;
      for (const auto& imp : measured.improvements)
        if (imp.time_s <= budget) cost = imp.cost;
      row.cost_at.push_back(cost);
    }
    if (row.best)
      for (const auto& imp : measured.improvements)
        if (imp.cost <= 1.05 * *row.best) {
          row.seconds_to_5pct = imp.time_s;
          break;
        }
    for (size_t b = 0; b < study.budgets_s.size(); ++b) {
      const auto& cost = row.cost_at[b];
      r.csv += fmt::format("{},{:g},{},{},{},{}\n", c.name, study.budgets_s[b], cost ? fmt::format("{:.6f}", *cost) : "",
                           row.best ? fmt::format("{:.6f}", *row.best) : "",
                           cost && row.best ? fmt::format("{:.4f}", *cost / *row.best) : "",
                           row.seconds_to_5pct ? fmt::format("{:.3f}", *row.seconds_to_5pct) : "");
    }
    progress(fmt::format("bench: {}: best known {}", c.name, row.best ? fmt::format("{:.3f}", *row.best) : "none"));
    r.rows.push_back(std::move(row));
  }
  r.best_csv = "condition,best_cost\n";
  for (const auto& [name, cost] : r.best) r.best_csv += fmt::format("{},{:.6f}\n", name, cost);
  return r;
}

}  // namespace dzbrief
