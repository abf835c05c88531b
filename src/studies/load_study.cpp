#include "studies/load_study.h"

#include <sys/resource.h>

#include <cmath>

#include <fmt/format.h>

#include "core/parallel.h"
#include "studies/load_planning.h"

namespace dzbrief {

namespace {

double peakRssMiB() {
  struct rusage u {};
  ::getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;  // kilobytes on Linux
}

LoadStudyRow studyOne(const PlanRequest& base, const LoadSpec& load, size_t size, const BriefingCondition& c) {
  LoadStudyRow row;
  row.size = size;
  row.condition = c.name;
  PlanRequest in = base;
  in.settings.threads = 1;
  in.setWind(c.wind.wind, c.wind.spread);
  LoadSpec part = load;
  part.jumpers.resize(std::min(size, load.jumpers.size()));
  LoadOptions options;
  options.compare_alone = true;
  options.advice_delays_s = {};  // the bench measures; it does not advise
  const LoadPlan plan = planLoad(in, part, options);
  row.verified = plan.verified();
  row.jumpers_verified = plan.verifiedCount();
  row.reordered = plan.reordered;
  row.wall_s = plan.wall_s;
  for (const LoadJumperPlan& j : plan.jumpers) {
    if (j.plan.outcome.status == PlanStatus::kRuledOut) ++row.openings_refused;
    if (!j.plan.outcome.verified()) continue;
    row.total_cost += j.plan.outcome.plan.cost;
    row.alone_total_cost += j.alone_cost.value_or(std::nan(""));
  }
  const std::optional<JumpRunMove> move =
      row.openings_refused > 0 ? clearJumpRun(part, *in.site, in.wind) : std::nullopt;
  if (move) {
    LoadOptions verdict_only = options;  // only the verdict is kept: no plans alone
    verdict_only.compare_alone = false;
    row.moved_jump_run_verified = planLoad(in, move->moved, verdict_only).verified();
  }
  row.min_horizontal_m = row.min_distance_m = std::numeric_limits<double>::infinity();
  for (const PairSeparation& p : plan.separation.pairs) {
    row.min_horizontal_m = std::min(row.min_horizontal_m, p.min_horizontal_m);
    row.min_distance_m = std::min(row.min_distance_m, p.min_distance_m);
  }
  return row;
}

std::string number(double v, const char* f = "{:.3f}") { return std::isfinite(v) ? fmt::format(f, v) : ""; }

}  // namespace

LoadStudyResult runLoadStudy(const PlanRequest& base, const LoadSpec& load, const std::vector<size_t>& sizes,
                             const std::vector<BriefingCondition>& conditions, unsigned jobs) {
  LoadStudyResult r;
  for (size_t size : sizes) {
    std::vector<LoadStudyRow> rows(conditions.size());
    forEachIndex(conditions.size(), jobs, [&](size_t i) { rows[i] = studyOne(base, load, size, conditions[i]); });
    r.rows.insert(r.rows.end(), rows.begin(), rows.end());
    r.peak_rss_mib.push_back(peakRssMiB());
  }
  r.csv = "size,condition,verified,jumpers_verified,openings_refused,reordered,moved_jump_run_verified,wall_s,total_cost,alone_total_cost,extra_cost_ratio,min_horizontal_m,"
          "min_distance_m\n";
  for (const LoadStudyRow& row : r.rows)
    r.csv += fmt::format("{},{},{},{},{},{},{},{:.3f},{:.4f},{},{},{},{}\n", row.size, row.condition,
                         row.verified ? 1 : 0, row.jumpers_verified, row.openings_refused, row.reordered ? 1 : 0,
                         row.moved_jump_run_verified ? (*row.moved_jump_run_verified ? "1" : "0") : "", row.wall_s, row.total_cost, number(row.alone_total_cost, "{:.4f}"),
                         number(row.total_cost / row.alone_total_cost), number(row.min_horizontal_m, "{:.1f}"),
                         number(row.min_distance_m, "{:.1f}"));
  return r;
}

}  // namespace dzbrief
