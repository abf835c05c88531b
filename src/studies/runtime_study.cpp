#include "studies/runtime_study.h"

#include <cmath>

#include <fmt/format.h>

#include "core/progress.h"
#include "core/units.h"
#include "planner/landing_planner.h"

namespace dzbrief {

RuntimeResult runRuntimeStudy(const PlanRequest& base, const RuntimeStudy& study) {
  RuntimeResult r;
  r.csv = "method,budget_s,seed,verified,cost,planning_time_s,iterations\n";
  for (double budget : study.budgets_s)
    for (Method method : study.methods) {
      CostBox box{methodName(method), budget, {}, study.runs};
      for (unsigned seed = 1; seed <= study.runs; ++seed) {
        PlanRequest in = base;
        in.settings.method = method;
        in.settings.time_s = budget;
        in.settings.iterations = 0;
        in.settings.seed = seed;
        const PlanOutcome o = planLanding(in);
        if (o.verified()) box.costs.push_back(o.plan.cost);
        r.csv += fmt::format("{},{:g},{},{:d},{:.6f},{:.3f},{}\n", box.method, budget, seed, o.verified(),
                             o.verified() ? o.plan.cost : NAN, o.search.planning_time_s, o.search.iterations);
      }
      progress(fmt::format("bench: {:<10} {:5.1f} s budget: {:2}/{} solved, median cost {:.3f}", box.method, budget,
                           box.costs.size(), study.runs, quantile(box.costs, 0.5)));
      r.boxes.push_back(box);
    }
  return r;
}

namespace {

constexpr double kDirections[] = {0, 90, 180, 270};
constexpr double kStarts[][2] = {{-1500, 500}, {-1000, -1000}, {1000, 1000}, {0, 1400}};

bool runOnce(PlanRequest in, Method method, int seed, const char* factor, double value, std::string& csv) {
  in.settings.method = method;
  in.settings.seed = static_cast<unsigned>(seed);
  const PlanOutcome o = planLanding(in);
  csv += fmt::format("{},{},{:g},{},{:d},{:.6f}\n", methodName(method), factor, value, seed, o.verified(),
                     o.verified() ? o.plan.cost : NAN);
  return o.verified();
}

}  // namespace

SensitivityResult runSensitivityStudy(const PlanRequest& base, const std::vector<Method>& methods, double budget_s) {
  PlanRequest s = base;
  s.canopy.airspeed_ms = 15.0;
  s.canopy.glide_ratio = 3.0;
  s.settings.time_s = budget_s;
  s.settings.iterations = 0;
  SensitivityResult r;
  r.csv = "method,factor,value,seed,verified,cost\n";
  const size_t M = methods.size();
  std::vector<std::vector<double>> by_heading(M), by_start(M, std::vector<double>(4));
  r.by_speed.assign(M, {});
  r.by_direction.assign(M, std::vector<double>(4));
  const std::vector<double> speeds = {0, 2, 4, 6, 8, 10};
  for (double ws : speeds)
    for (size_t m = 0; m < M; ++m) {
      int ok = 0;
      for (size_t d = 0; d < 4; ++d) {
        PlanRequest in = s;
        in.setWind(WindProfile(WindVector::fromDirection(degToRad(kDirections[d]), ws)));
        const std::string factor = fmt::format("wind_from_{:03.0f}_ms", kDirections[d]);
        const bool v = runOnce(in, methods[m], static_cast<int>(d + 1), factor.c_str(), ws, r.csv);
        ok += v;
        r.by_direction[m][d] += v / static_cast<double>(speeds.size());
      }
      r.by_speed[m].push_back(ok / 4.0);
    }
  for (double hdg = 0; hdg < 360; hdg += 90)
    for (size_t m = 0; m < M; ++m) {
      int ok = 0;
      for (int p = 0; p < 4; ++p) {
        PlanRequest in = s;
        in.setWind(WindProfile(WindVector{-3, -3}));
        in.setOpening({kStarts[p][0], kStarts[p][1], 1000.0, degToRad(hdg), 0.0});
        const std::string factor = fmt::format("start_{:.0f}_{:.0f}_heading", kStarts[p][0], kStarts[p][1]);
        const bool v = runOnce(in, methods[m], p + 1, factor.c_str(), hdg, r.csv);
        ok += v;
        by_start[m][p] += v / 4.0;
      }
      by_heading[m].push_back(ok / 4.0);
    }
  for (double ws : speeds) r.labels.push_back(fmt::format("{:.0f} m/s", ws));
  for (double hdg = 0; hdg < 360; hdg += 90) r.labels.push_back(fmt::format("opening\nheading {:.0f}\u00b0", hdg));
  for (double d : kDirections) r.labels.push_back(fmt::format("wind from\n{:03.0f}\u00b0", d));
  for (const auto& st : kStarts) r.labels.push_back(fmt::format("start\n{:.0f} N\n{:.0f} E", st[0], st[1]));
  r.rates.resize(M);
  for (size_t m = 0; m < M; ++m)
    for (const auto* part : {&r.by_speed[m], &by_heading[m], &r.by_direction[m], &by_start[m]})
      r.rates[m].insert(r.rates[m].end(), part->begin(), part->end());
  return r;
}

}  // namespace dzbrief
