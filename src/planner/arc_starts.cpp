#include "planner/arc_starts.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <utility>

#include "core/units.h"

namespace dzbrief {

namespace {

/// The bank whose turn rate is `rate` (rad/s); none beyond the canopy's limit.
std::optional<double> bankForTurnRate(const CanopyModel& canopy, double rate) {
  const double bank = canopy.bankForTurnRate(rate);
  if (std::abs(bank) > canopy.maxBank()) return std::nullopt;
  return bank;
}

/// The constant bank that turns `turn` rad (unwrapped) on the way down from
/// `start` to the hand-over, flown there.
std::optional<ArcStart> arcTurning(const FlightSimulator& sim, const FlightState& start, const Gate& gate,
                                   double turn) {
  const CanopyModel& canopy = sim.canopy();
  const double height = start.h - sim.rules().handover_m;
  // The time down depends on the bank through the sink rate, and the bank on the time.
  std::optional<double> bank = 0.0;
  for (int i = 0; i < 6 && bank; ++i) bank = bankForTurnRate(canopy, turn * canopy.sinkRate(*bank) / height);
  if (!bank) return std::nullopt;
  // A little longer than the time down, so that the flight meets the
  // hand-over before the schedule ends, whatever the step (the law flies
  // from there).
  const double seconds = height / canopy.sinkRate(*bank) + 5.0;
  ArcStart a{{{*bank, *bank, seconds}}, gate, 0.0};
  // Steps of 2 s: a constant bank is flown exactly whatever the step, which
  // only samples the wind's change with height.
  double cost = 0.0;
  bool reached = false;
  sim.fly(start, a.schedule, 2.0, false, [&](const FlightSample&, const FlightSample& to) {
    cost = to.state.cost - start.cost;
    reached = to.final_approach;
    return !reached;
  });
  if (!reached) return std::nullopt;
  a.expected_cost = cost + gate.final_cost;
  return a;
}

}  // namespace

std::vector<ArcStart> arcStartsToGates(const FlightSimulator& sim, const FlightState& start,
                                       const std::vector<Gate>& gates, size_t max_starts) {
  if (start.h <= sim.rules().handover_m) return {};
  std::map<double, std::vector<const Gate*>> by_heading;
  for (const Gate& g : gates) by_heading[g.heading].push_back(&g);
  // The cheapest arc for each way round (the sign) and number of whole turns.
  std::map<std::pair<int, int>, ArcStart> cheapest;
  for (const auto& [heading, same] : by_heading) {
    double n = 0.0, e = 0.0;
    for (const Gate* g : same) {
      n += g->north / same.size();
      e += g->east / same.size();
    }
    const Gate& central = **std::min_element(same.begin(), same.end(), [&](const Gate* a, const Gate* b) {
      return std::hypot(a->north - n, a->east - e) < std::hypot(b->north - n, b->east - e);
    });
    const double short_way = wrapPi(heading - start.heading);
    const double long_way = short_way - std::copysign(2 * kPi, short_way);
    for (const double turn : {short_way, long_way, short_way + std::copysign(2 * kPi, short_way),
                              long_way + std::copysign(2 * kPi, long_way)}) {
      std::optional<ArcStart> a = arcTurning(sim, start, central, turn);
      if (!a) continue;
      const std::pair<int, int> way{turn > 0 ? 1 : -1, static_cast<int>(std::abs(turn) / (2 * kPi))};
      const auto it = cheapest.find(way);
      if (it == cheapest.end() || a->expected_cost < it->second.expected_cost) cheapest.insert_or_assign(way, std::move(*a));
    }
  }
  std::vector<ArcStart> out;
  for (auto& [way, a] : cheapest) out.push_back(std::move(a));
  std::stable_sort(out.begin(), out.end(),
                   [](const ArcStart& a, const ArcStart& b) { return a.expected_cost < b.expected_cost; });
  if (out.size() > max_starts) out.resize(max_starts);
  return out;
}

}  // namespace dzbrief
