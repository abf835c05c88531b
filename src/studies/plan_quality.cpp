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
#include "site/site_map.h"
#include "studies/checked_plan.h"

namespace dzbrief {

BestKnown readBestKnown(const std::string& path) {
  // Names and numbers in columns, the file this bench writes: read by
  // hand, since GDAL's CSV driver would add a dependency to the studies and
  // could not name the bad line the way this does.
  BestKnown out;
  std::string text, error;
  if (!readTextFile(path, text, error)) throw InputError(error);
  size_t line_no = 0, pos = 0;
  while (pos < text.size()) {
    const size_t end = std::min(text.find('\n', pos), text.size());
    std::string line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line_no == 1 || line.empty()) continue;  // the header
    const size_t comma = line.find(',');
    const size_t next = comma == std::string::npos ? comma : line.find(',', comma + 1);
    try {
      if (comma == std::string::npos) throw std::invalid_argument("no comma");
      KnownBest best;
      size_t used = 0;
      const std::string cost_text = line.substr(comma + 1, next - comma - 1);
      best.cost = std::stod(cost_text, &used);
      if (used != cost_text.size() || !(best.cost >= 0 && std::isfinite(best.cost)))
        throw std::invalid_argument("not a cost");
      if (next != std::string::npos) {
        const std::string rank_text = line.substr(next + 1);
        const unsigned long rank = std::stoul(rank_text, &used);
        if (used != rank_text.size() || rank > 100) throw std::invalid_argument("not a rank");
        best.landing_rank = rank;
      }
      out[line.substr(0, comma)] = best;
    } catch (const std::exception&) {
      throw InputError(fmt::format("{}: line {}: expected condition,best_cost[,landing_rank] (e.g. wind-270-10kt,0.42 "
                                   "or wind-270-10kt,0.42,0), got \"{}\"",
                                   path, line_no, line));
    }
  }
  return out;
}

double QualityRow::ratio(const std::optional<double>& cost, size_t rank) const {
  if (!cost || !best) return NAN;
  if (rank > best->landing_rank) return INFINITY;
  return *cost / best->cost;
}

namespace {

/// Keeps a verified plan as the condition's best known when it beats it.
void keepBetter(BestKnown& best, const std::string& condition, const PlanOutcome& o, size_t rank) {
  if (!o.verified()) return;
  auto it = best.find(condition);
  if (it == best.end() || it->second.beatenBy(o.plan.cost, rank)) best[condition] = {o.plan.cost, rank};
}

/// Where a plan lands: one rank passed over per better rank of areas tried first.
size_t landingRank(const PlanOutcome& o) { return o.landing.passed_over.size(); }

/// One run, into each rank of landing areas in turn as planAndCheck plans
/// (each rank with the whole budget, as `plan --time` gives it) until one
/// gives a verified plan, but without its robust stage and independent
/// check: the bench measures the planner. The improvements' times count
/// from the start of that rank's search.
PlanOutcome runFor(PlanRequest in, const BriefingCondition& c, unsigned seed, double time_s) {
  in.setWind(c.wind.wind, c.wind.spread);
  in.settings.threads = 1;
  in.settings.iterations = 0;
  in.settings.time_s = time_s;
  in.settings.seed = seed;
  const std::vector<std::vector<int>> ranks = landingAreaGroups(in.site->map.features);
  if (ranks.size() <= 1) return planLanding(in);
  PlanOutcome o;
  std::vector<std::pair<std::string, std::string>> passed_over;
  for (const std::vector<int>& areas : ranks) {
    in.landing_areas = areas;
    o = planLanding(in);
    o.landing = choiceOf(*in.site, areas);
    o.landing.passed_over = passed_over;
    if (o.verified()) return o;
    passed_over.emplace_back(o.landing.name, o.reason);
  }
  return o;
}

}  // namespace

QualityResult runQualityStudy(const PlanRequest& base, const std::vector<BriefingCondition>& conditions,
                              const QualityStudy& study, const BestKnown& known) {
  QualityResult r;
  r.best = known;
  const double longest = *std::max_element(study.budgets_s.begin(), study.budgets_s.end());
  std::vector<std::optional<double>> brief_costs(conditions.size());
  std::vector<size_t> brief_ranks(conditions.size(), 0);
  if (study.brief_jobs > 0) {
    const Briefing brief = planBriefing(base, conditions, study.brief_jobs, nullptr);
    r.brief_wall_s = brief.wall_s;
    for (size_t i = 0; i < conditions.size(); ++i) {
      const PlanOutcome& o = brief.plans[i].outcome;
      if (o.verified()) brief_costs[i] = o.plan.cost;
      brief_ranks[i] = landingRank(o);
      keepBetter(r.best, conditions[i].name, o, brief_ranks[i]);
    }
    progress(fmt::format("bench: the brief took {:.1f} s", brief.wall_s));
  }
  auto ratioText = [](double ratio) { return std::isfinite(ratio) ? fmt::format("{:.4f}", ratio) : std::string(); };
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
  r.csv = "condition,run,budget_s,cost,best_cost,ratio,seconds_to_5pct,landing_rank,best_landing_rank\n";
  for (size_t ci = 0; ci < conditions.size(); ++ci) {
    const BriefingCondition& c = conditions[ci];
    const PlanOutcome& measured = outcomes[ci * runs_per_condition];
    for (size_t run = 0; run < runs_per_condition; ++run) {
      const PlanOutcome& o = outcomes[ci * runs_per_condition + run];
      keepBetter(r.best, c.name, o, landingRank(o));
    }

    QualityRow row;
    row.condition = c.name;
    row.landing_rank = landingRank(measured);
    if (auto it = r.best.find(c.name); it != r.best.end()) row.best = it->second;
    const std::string best_cost = row.best ? fmt::format("{:.6f}", row.best->cost) : "";
    const std::string best_rank = row.best ? fmt::format("{}", row.best->landing_rank) : "";
    for (double budget : study.budgets_s) {
      std::optional<double> cost;
      for (const auto& imp : measured.improvements)
        if (imp.time_s <= budget) cost = imp.cost;
      row.cost_at.push_back(cost);
    }
    for (const auto& imp : measured.improvements)
      if (row.ratio(imp.cost, row.landing_rank) <= 1.05) {
        row.seconds_to_5pct = imp.time_s;
        break;
      }
    for (size_t b = 0; b < study.budgets_s.size(); ++b)
      r.csv += fmt::format("{},single,{:g},{},{},{},{},{},{}\n", c.name, study.budgets_s[b],
                           costText(row.cost_at[b]), best_cost, ratioText(row.ratio(row.cost_at[b], row.landing_rank)),
                           row.seconds_to_5pct ? fmt::format("{:.3f}", *row.seconds_to_5pct) : "",
                           row.cost_at[b] ? fmt::format("{}", row.landing_rank) : "", best_rank);
    if (study.brief_jobs > 0) {
      row.brief_cost = brief_costs[ci];
      row.brief_landing_rank = brief_ranks[ci];
      // An iteration budget has no seconds to give.
      const std::string budget_s = base.settings.iterations > 0 ? "" : fmt::format("{:g}", base.settings.time_s);
      r.csv += fmt::format("{},brief,{},{},{},{},,{},{}\n", c.name, budget_s, costText(row.brief_cost), best_cost,
                           ratioText(row.ratio(row.brief_cost, row.brief_landing_rank)),
                           row.brief_cost ? fmt::format("{}", row.brief_landing_rank) : "", best_rank);
    }
    progress(fmt::format("bench: {}: best known {}", c.name,
                         row.best ? fmt::format("{:.3f} (landing rank {})", row.best->cost, row.best->landing_rank)
                                  : "none"));
    r.rows.push_back(std::move(row));
  }
  r.best_csv = "condition,best_cost,landing_rank\n";
  for (const auto& [name, best] : r.best) r.best_csv += fmt::format("{},{:.6f},{}\n", name, best.cost, best.landing_rank);
  return r;
}

}  // namespace dzbrief
