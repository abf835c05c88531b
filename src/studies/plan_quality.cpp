#include "studies/plan_quality.h"

#include <algorithm>
#include <atomic>
#include <cmath>

#include <fmt/format.h>

#include "core/diagnostics.h"
#include "core/file_io.h"
#include "core/parallel.h"
#include "core/progress.h"
#include "planner/landing_planner.h"

namespace dzbrief {

BestKnown readBestKnown(const std::string& path) {
  // Two columns of names and numbers, the file this bench writes: read by
  // hand, since GDAL's CSV driver would add a dependency to the studies and
  // could not name the bad line the way this does.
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

/// Keeps `o`'s cost as the condition's best known when it is verified and cheaper.
void keepCheaper(BestKnown& best, const std::string& condition, const PlanOutcome& o) {
  if (!o.verified()) return;
  auto it = best.find(condition);
  if (it == best.end() || o.plan.cost < it->second) best[condition] = o.plan.cost;
}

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
  std::vector<std::optional<double>> brief_costs(conditions.size());
  if (study.brief_jobs > 0) {
    const Briefing brief = planBriefing(base, conditions, study.brief_jobs, nullptr);
    r.brief_wall_s = brief.wall_s;
    for (size_t i = 0; i < conditions.size(); ++i) {
      const PlanOutcome& o = brief.plans[i].outcome;
      if (o.verified()) brief_costs[i] = o.plan.cost;
      keepCheaper(r.best, conditions[i].name, o);
    }
    progress(fmt::format("bench: the brief took {:.1f} s", brief.wall_s));
  }
  auto ratioText = [](const std::optional<double>& cost, const std::optional<double>& best) {
    return cost && best ? fmt::format("{:.4f}", *cost / *best) : std::string();
  };
  auto costText = [](const std::optional<double>& cost) { return cost ? fmt::format("{:.6f}", *cost) : std::string(); };
  // Every run of every condition at once, `study.jobs` at a time: run 0 of a
  // condition is the measured one, runs 1… the long ones.
  const size_t runs_per_condition = 1 + study.best_runs;
  std::vector<PlanOutcome> outcomes(conditions.size() * runs_per_condition);
  std::atomic<size_t> finished{0};
  forEachIndex(outcomes.size(), std::max(1u, study.jobs), [&](size_t i) {
    const size_t run = i % runs_per_condition;
    const BriefingCondition& c = conditions[i / runs_per_condition];
    outcomes[i] = runFor(base, c, study.seed + static_cast<unsigned>(run), run == 0 ? longest : study.best_time_s);
    progress(fmt::format("bench: [{}/{}] {} seed {}: {}", ++finished, outcomes.size(), c.name,
                         study.seed + run,
                         outcomes[i].verified() ? fmt::format("cost {:.4f}", outcomes[i].plan.cost) : "no plan"));
  });
  r.csv = "condition,run,budget_s,cost,best_cost,ratio,seconds_to_5pct\n";
  for (size_t ci = 0; ci < conditions.size(); ++ci) {
    const BriefingCondition& c = conditions[ci];
    const PlanOutcome& measured = outcomes[ci * runs_per_condition];
    for (size_t run = 0; run < runs_per_condition; ++run) keepCheaper(r.best, c.name, outcomes[ci * runs_per_condition + run]);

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
    for (size_t b = 0; b < study.budgets_s.size(); ++b)
      r.csv += fmt::format("{},single,{:g},{},{},{},{}\n", c.name, study.budgets_s[b], costText(row.cost_at[b]),
                           costText(row.best), ratioText(row.cost_at[b], row.best),
                           row.seconds_to_5pct ? fmt::format("{:.3f}", *row.seconds_to_5pct) : "");
    if (study.brief_jobs > 0) {
      row.brief_cost = brief_costs[ci];
      // An iteration budget has no seconds to give.
      const std::string budget_s = base.settings.iterations > 0 ? "" : fmt::format("{:g}", base.settings.time_s);
      r.csv += fmt::format("{},brief,{},{},{},{},\n", c.name, budget_s, costText(row.brief_cost),
                           costText(row.best), ratioText(row.brief_cost, row.best));
    }
    progress(fmt::format("bench: {}: best known {}", c.name, row.best ? fmt::format("{:.3f}", *row.best) : "none"));
    r.rows.push_back(std::move(row));
  }
  r.best_csv = "condition,best_cost\n";
  for (const auto& [name, cost] : r.best) r.best_csv += fmt::format("{},{:.6f}\n", name, cost);
  return r;
}

}  // namespace dzbrief
