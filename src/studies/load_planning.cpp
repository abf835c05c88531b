#include "studies/load_planning.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <numeric>

#include <fmt/format.h>

#include "core/diagnostics.h"
#include "core/units.h"

namespace dzbrief {

namespace {

TrafficTrack trafficOf(const LoadJumperPlan& j) {
  TrafficTrack k;
  k.name = j.jumper.name;
  for (const FlightSample& s : j.plan.outcome.plan.samples)
    k.points.push_back({j.jumper.opening_clock_s + s.t, s.state.north, s.state.east, s.state.h});
  return k;
}

PlanRequest requestFor(const PlanRequest& base, const LoadJumper& j, std::shared_ptr<const Traffic> traffic) {
  PlanRequest r = base;
  r.canopy = j.canopy;
  r.setOpening(j.opening);
  r.opening_clock_s = j.opening_clock_s;
  r.traffic = std::move(traffic);
  r.settings.robust = {};
  return r;
}

// planAndCheck for one jumper. An opening the site's rules refuse (inside a
// no-fly volume, outside the workspace: the jump run put it there in this
// wind) is that jumper's problem, not the load's: no plan, with the reason.
CheckedPlan planJumper(PlanRequest& request, unsigned attempts) {
  try {
    return planAndCheck(request, attempts);
  } catch (const InputError& e) {
    CheckedPlan c;
    c.outcome.status = PlanStatus::kRuledOut;
    const FlightState& o = request.start;
    c.outcome.reason = fmt::format("the opening ({:.0f} m {}, {:.0f} m {} of the site origin, {:.0f} ft) cannot be "
                                   "planned from: {}. Move the jump run (the load file's jump_run) or give this jumper "
                                   "an \"opening\"",
                                   std::abs(o.north), o.north < 0 ? "S" : "N", std::abs(o.east), o.east < 0 ? "W" : "E",
                                   metresToFeet(o.h), e.what());
    return c;
  }
}

// The expected touchdown time: the opening plus a wings-level descent.
double expectedTouchdown(const LoadJumper& j) {
  return j.opening_clock_s + j.opening.h / CanopyModel(j.canopy).sinkRate(0.0);
}

}  // namespace

size_t LoadPlan::verifiedCount() const {
  return static_cast<size_t>(std::count_if(jumpers.begin(), jumpers.end(),
                                           [](const LoadJumperPlan& j) { return j.plan.outcome.verified(); }));
}

std::vector<LoadTrackRows> loadTrackRows(const std::vector<LoadJumperPlan>& jumpers) {
  std::vector<LoadTrackRows> out;
  for (const LoadJumperPlan& j : jumpers)
    if (j.plan.outcome.verified()) out.push_back({j.jumper.name, j.jumper.opening_clock_s, trackRowsOf(j.plan.outcome.plan)});
  return out;
}

LoadPlan planLoad(const PlanRequest& base, const LoadSpec& load, const LoadOptions& options,
                  const LoadProgress& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  const Site& site = *base.site;
  LoadPlan out;
  out.name = load.name;
  out.rule = site.separation;
  const std::vector<LoadJumper> jumpers = loadJumpers(load, site, base.wind);
  std::vector<size_t> order(jumpers.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return expectedTouchdown(jumpers[a]) < expectedTouchdown(jumpers[b]); });

  out.jumpers.resize(jumpers.size());
  std::vector<TrafficTrack> planned;
  for (size_t step = 0; step < order.size(); ++step) {
    const size_t i = order[step];
    LoadJumperPlan& jp = out.jumpers[i];
    jp.jumper = jumpers[i];
    jp.planned_as = step;
    auto traffic = std::make_shared<const Traffic>(out.rule, planned);
    jp.request = requestFor(base, jp.jumper, traffic);
    jp.plan = planJumper(jp.request, options.attempts);
    // Late in a busy load the sky is crowded and the search needs longer:
    // once more, with a larger budget, before the jumper is given up on.
    if (jp.plan.outcome.status == PlanStatus::kNotFound && options.retry_budget_factor > 1.0) {
      PlanRequest longer = jp.request;
      longer.settings.seed = jp.request.settings.seed + options.attempts;
      longer.settings.time_s *= options.retry_budget_factor;
      longer.settings.iterations = static_cast<unsigned>(longer.settings.iterations * options.retry_budget_factor);
      CheckedPlan second = planJumper(longer, 1);
      if (second.outcome.verified() || second.checks_disagree) {
        jp.request = std::move(longer);
        jp.plan = std::move(second);
      }
    }
    if (jp.plan.outcome.verified()) {
      planned.push_back(trafficOf(jp));
      jp.touchdown_clock_s = jp.jumper.opening_clock_s + jp.plan.outcome.plan.flight_time_s;
    } else {
      // What to change, computed: first whether the jumper has a plan with
      // no one else in the sky (if not, separation is not the reason), then
      // the smallest exit delay that gives a separated plan.
      PlanRequest alone = requestFor(base, jp.jumper, nullptr);
      const FlightState& o = jp.jumper.opening;
      if (const TrafficTrack* k = traffic->conflict(jp.jumper.opening_clock_s, o.north, o.east, o.h, 0.0)) {
        jp.advice = fmt::format("opens within the separation of {}, who is in the air there at that moment. ", k->name);
      } else if (!planJumper(alone, options.attempts).outcome.verified()) {
        jp.advice = "no plan even alone in the sky: " + jp.plan.outcome.reason;
      } else {
        jp.advice = fmt::format("no separated plan behind the {} canopies planned before; alone they would have one. ",
                                planned.size());
      }
      if (jp.advice.rfind("no plan even alone", 0) != 0) {
        bool found = false;
        for (double delay : options.advice_delays_s) {
          LoadSpec later = load;
          LoadJumperSpec& spec = later.jumpers[i];
          spec.exit_s = (spec.exit_s ? *spec.exit_s : i * load.exit_spacing_s) + delay;
          const LoadJumper moved = loadJumpers(later, site, base.wind)[i];
          // The delayed jumper's clock is the original load's (its zero does not move).
          LoadJumper shifted = moved;
          shifted.opening_clock_s = jp.jumper.opening_clock_s + delay;
          PlanRequest r = requestFor(base, shifted, traffic);
          if (planJumper(r, options.attempts).outcome.verified()) {
            jp.advice += fmt::format("With {:.0f} s more exit spacing before {} (and everyone after), dzbrief finds "
                                     "one: plan the load again with that spacing.",
                                     delay, jp.jumper.name);
            found = true;
            break;
          }
        }
        if (!found)
          jp.advice += fmt::format("Up to {:.0f} s more exit spacing before {} gives none either: put them on another "
                                   "pass or load, or earlier in the exit order.",
                                   options.advice_delays_s.empty() ? 0.0 : options.advice_delays_s.back(), jp.jumper.name);
      }
    }
    if (progress) progress(step + 1, order.size(), jp);
  }

  std::vector<size_t> landed;
  for (size_t i = 0; i < out.jumpers.size(); ++i)
    if (out.jumpers[i].plan.outcome.verified()) landed.push_back(i);
  std::stable_sort(landed.begin(), landed.end(), [&](size_t a, size_t b) {
    return out.jumpers[a].touchdown_clock_s < out.jumpers[b].touchdown_clock_s;
  });
  for (size_t k = 0; k < landed.size(); ++k) out.jumpers[landed[k]].landing_order = k + 1;
  out.separation = checkSeparationIndependently(loadTrackRows(out.jumpers), out.rule);

  if (options.compare_alone) {
    std::vector<LoadTrackRows> alone_rows;
    for (LoadJumperPlan& jp : out.jumpers) {
      PlanRequest alone = requestFor(base, jp.jumper, nullptr);
      const CheckedPlan c = planJumper(alone, options.attempts);
      if (!c.outcome.verified()) continue;
      jp.alone_cost = c.outcome.plan.cost;
      alone_rows.push_back({jp.jumper.name, jp.jumper.opening_clock_s, trackRowsOf(c.outcome.plan)});
    }
    out.alone_separation = checkSeparationIndependently(alone_rows, out.rule);
  }
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace dzbrief
