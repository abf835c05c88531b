#include "planner/holding_area.h"

#include <algorithm>
#include <chrono>
#include <vector>
#include <cmath>

#include "planner/verifier.h"

namespace dzbrief {

BankSchedule scheduleAfter(const BankSchedule& schedule, double t_s) {
  BankSchedule out;
  for (const BankSegment& seg : schedule) {
    if (t_s >= seg.duration_s) {
      t_s -= seg.duration_s;
      continue;
    }
    const double u = t_s / seg.duration_s;
    out.push_back({seg.bank_start + (seg.bank_end - seg.bank_start) * u, seg.bank_end, seg.duration_s - t_s});
    t_s = 0;
  }
  return out;
}

HoldingArea holdingArea(const PlanRequest& in, const PlanOutcome& o, double cell_m, double radius_m) {
  const auto t0 = std::chrono::steady_clock::now();
  HoldingArea out;
  out.height_m = in.site->decision_height_m;
  out.cell_m = cell_m;
  if (!o.verified()) return out;
  const auto& s = o.plan.samples;
  const double start_t = s.front().t;
  for (size_t i = 1; i < s.size(); ++i)
    if (s[i - 1].state.h > out.height_m && s[i].state.h <= out.height_m) {
      out.entry = s[i];
      out.found = !s[i].final_approach;
      break;
    }
  if (!out.found) return out;
  const BankSchedule rest = scheduleAfter(o.search.schedule, out.entry.t - start_t);
  CanopyModel canopy(in.canopy);
  FlightSimulator sim(canopy, in.wind, in.site->final_approach);
  const ConstraintSet constraints(*in.site, kSearchClearanceM, in.landing_areas);
  const FlightCheck check(constraints, sim);
  // A flood fill from the plan's own cell: only cells next to a safe one
  // (sideways or diagonally) are flown, so the work follows the area, not the
  // square. The area is the safe region a pilot at the decision point is in;
  // a safe island beyond an unsafe ring is left out, as a pilot could not
  // tell where it is.
  const int n = static_cast<int>(std::floor(radius_m / cell_m));
  const int side = 2 * n + 1;
  std::vector<char> seen(static_cast<size_t>(side) * side, 0);
  std::vector<std::pair<int, int>> frontier{{0, 0}};
  seen[static_cast<size_t>(n) * side + n] = 1;
  while (!frontier.empty()) {
    const auto [di, dj] = frontier.back();
    frontier.pop_back();
    FlightState from = out.entry.state;
    from.north += di * cell_m;
    from.east += dj * cell_m;
    from.cost = 0;
    ++out.tried;
    if (!constraints.insideWorkspace({from.north, from.east, from.h})) continue;
    if (!verifyPlan(sim, check, from, rest).verified) continue;
    out.cells.emplace_back(from.north, from.east);
    for (int ni = std::max(-n, di - 1); ni <= std::min(n, di + 1); ++ni)
      for (int nj = std::max(-n, dj - 1); nj <= std::min(n, dj + 1); ++nj) {
        char& mark = seen[static_cast<size_t>(ni + n) * side + (nj + n)];
        if (mark) continue;
        mark = 1;
        frontier.emplace_back(ni, nj);
      }
  }
  std::sort(out.cells.begin(), out.cells.end());  // the same order whatever the fill's
  out.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace dzbrief
