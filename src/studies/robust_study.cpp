#include "studies/robust_study.h"


#include <fmt/format.h>

#include "core/parallel.h"
#include "robust/robust_planner.h"

namespace dzbrief {

namespace {

RobustRow studyCondition(const PlanRequest& base, const BriefingCondition& c, const RobustStudy& study) {
  RobustRow row;
  row.condition = c.name;
  PlanRequest in = base;
  in.settings.threads = 1;
  in.settings.robust = {};
  in.setWind(c.wind.wind, c.wind.spread);
  PlanOutcome outcome = planLanding(in);
  row.nominal_s = outcome.search.planning_time_s;
  row.survives.assign(study.boxes.size(), false);
  if (!outcome.verified()) return row;
  row.nominal_cost = outcome.plan.cost;
  for (size_t b = 0; b < study.boxes.size(); ++b)
    row.survives[b] = checkUnderWindBox(in, outcome.plan.samples, study.boxes[b], kRobustSearchSteps).robust;
  in.settings.robust = study.spec;
  const RobustReport report = makeRobust(in, outcome);
  row.robust = report.robust;
  row.robust_cost = outcome.plan.cost;
  row.robust_s = report.time_s;
  if (!row.robust) return row;
  const RobustVerdict dense = checkUnderWindBox(in, outcome.plan.samples, study.spec, study.dense_steps);
  row.dense_flights = dense.flights;
  row.dense_left_out = dense.left_out;
  row.dense_pass = dense.robust;
  if (dense.failed)
    row.dense_failure = fmt::format("{:03.0f} deg {:.1f} kt: {}", dense.failure_from_deg, dense.failure_speed_kt,
                                    dense.failure.describe());
  return row;
}

std::string csvField(const std::string& s) {
  // RFC 4180 quoting of one field; a CSV library would be a dependency for one line.
  std::string out = "\"";
  for (char ch : s) out += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return out + "\"";
}

}  // namespace

RobustStudyResult runRobustStudy(const PlanRequest& base, const std::vector<BriefingCondition>& conditions,
                                 const RobustStudy& study) {
  RobustStudyResult r;
  r.rows.resize(conditions.size());
  forEachIndex(conditions.size(), study.jobs,
               [&](size_t i) { r.rows[i] = studyCondition(base, conditions[i], study); });

  r.csv = "condition,nominal_cost,nominal_s";
  for (const RobustSpec& b : study.boxes) r.csv += fmt::format(",survives_{:g}kt_{:g}deg", b.speed_kt, b.direction_deg);
  r.csv += ",robust,robust_cost,cost_ratio,robust_s,dense_flights,dense_left_out,dense_pass,dense_failure\n";
  for (const RobustRow& row : r.rows) {
    r.csv += row.condition + "," + (row.nominal_cost ? fmt::format("{:.4f}", *row.nominal_cost) : "") + "," +
             fmt::format("{:.3f}", row.nominal_s);
    for (bool s : row.survives) r.csv += s ? ",1" : ",0";
    const bool have = row.nominal_cost.has_value();
    r.csv += fmt::format(",{},{},{},{},{},{},{},{}\n", row.robust ? 1 : 0, have ? fmt::format("{:.4f}", row.robust_cost) : "",
                         have ? fmt::format("{:.3f}", row.robust_cost / *row.nominal_cost) : "",
                         fmt::format("{:.3f}", row.robust_s), row.dense_flights, row.dense_left_out,
                         row.dense_pass ? 1 : 0, csvField(row.dense_failure));
  }
  return r;
}

}  // namespace dzbrief
