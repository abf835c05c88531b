#include "studies/load_planning.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <map>
#include <numeric>
#include <set>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "core/diagnostics.h"
#include "core/units.h"
#include "planner/landing_planner.h"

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
                                   "planned from: {}",
                                   std::abs(o.north), o.north < 0 ? "S" : "N", std::abs(o.east), o.east < 0 ? "W" : "E",
                                   metresToFeet(o.h), e.what());
    return c;
  }
}

// "A", "A and B", "A, B and C".
std::string namesInWords(const std::vector<std::string>& names) {
  if (names.size() <= 1) return names.empty() ? std::string("no one") : names.front();
  return fmt::format("{} and {}", fmt::join(names.begin(), names.end() - 1, ", "), names.back());
}

// The expected touchdown time: the opening plus a wings-level descent.
double expectedTouchdown(const LoadJumper& j) {
  return j.opening_clock_s + j.opening.h / CanopyModel(j.canopy).sinkRate(0.0);
}

// Whether a plan made earlier keeps clear of `traffic` at every sample and
// on its touchdown spot, with the search's margin: then it stands in a new
// planning order unchanged.
bool clearOf(const LoadJumperPlan& jp, const Traffic& traffic) {
  const auto& samples = jp.plan.outcome.plan.samples;
  const double t0 = jp.jumper.opening_clock_s;
  for (const FlightSample& s : samples)
    if (traffic.conflict(t0 + s.t, s.state.north, s.state.east, s.state.h, kSearchSeparationMarginM)) return false;
  return samples.empty() || !traffic.landingConflict(t0 + samples.back().t, samples.back().state.north,
                                                     samples.back().state.east, kSearchSeparationMarginM);
}

// The jumpers of `jumpers` planned one at a time in `order` (indices into
// it), each clear of the tracks of those before it. With `earlier` (a pass
// in another order), a jumper whose plan there is clear of the new traffic
// keeps it, and the rest are planned again.
std::vector<LoadJumperPlan> planInOrder(const PlanRequest& base, const std::vector<LoadJumper>& jumpers,
                                        const std::vector<size_t>& order, const SeparationRule& rule,
                                        const LoadOptions& options, const std::vector<LoadJumperPlan>* earlier,
                                        unsigned pass, const LoadProgress& progress) {
  std::vector<LoadJumperPlan> out(jumpers.size());
  std::vector<TrafficTrack> planned;
  for (size_t step = 0; step < order.size(); ++step) {
    const size_t i = order[step];
    LoadJumperPlan& jp = out[i];
    auto traffic = std::make_shared<const Traffic>(rule, planned);
    if (earlier && (*earlier)[i].plan.outcome.verified() && clearOf((*earlier)[i], *traffic)) {
      jp = (*earlier)[i];
      jp.request.traffic = traffic;
    } else {
      jp.jumper = jumpers[i];
      jp.request = requestFor(base, jp.jumper, traffic);
      jp.plan = planJumper(jp.request, options.attempts);
      // Late in a busy load the sky is crowded and the search needs longer:
      // once more, with a larger budget, before the jumper is given up on.
      if (jp.plan.outcome.status == PlanStatus::kNotFound && !jp.plan.outcome.no_final_approach &&
          options.retry_budget_factor > 1.0) {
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
    }
    jp.planned_as = step;
    if (jp.plan.outcome.verified()) {
      planned.push_back(trafficOf(jp));
      jp.touchdown_clock_s = jp.jumper.opening_clock_s + jp.plan.outcome.plan.flight_time_s;
    }
    if (progress) progress(step + 1, order.size(), jp, pass);
  }
  return out;
}

size_t verifiedIn(const std::vector<LoadJumperPlan>& jumpers) {
  return static_cast<size_t>(std::count_if(jumpers.begin(), jumpers.end(),
                                           [](const LoadJumperPlan& j) { return j.plan.outcome.verified(); }));
}

// What to change for a jumper with no separated plan, computed: first
// whether they have a plan with no one else in the sky (if not, separation
// is not the reason), then the smallest exit delay that gives a separated
// plan behind the same traffic.
std::string adviceFor(const PlanRequest& base, const LoadSpec& load, const LoadJumperPlan& jp, size_t exit_index,
                      const LoadOptions& options, bool reordered) {
  const Site& site = *base.site;
  const Traffic& traffic = *jp.request.traffic;
  const FlightState& o = jp.jumper.opening;
  std::string advice;
  if (const TrafficTrack* k = traffic.conflict(jp.jumper.opening_clock_s, o.north, o.east, o.h, 0.0)) {
    advice = fmt::format("opens within the separation of {}, who is in the air there at that moment. ", k->name);
  } else if (jp.plan.outcome.no_final_approach) {
    // No gate even without traffic (other canopies only filter gates): no
    // need to plan alone to know.
    return "no plan even alone in the sky: " + jp.plan.outcome.reason;
  } else {
    PlanRequest alone = requestFor(base, jp.jumper, nullptr);
    if (!planJumper(alone, options.attempts).outcome.verified())
      return "no plan even alone in the sky: " + jp.plan.outcome.reason;
    advice = fmt::format("no separated plan behind the {} canopies planned before{}; alone they would have one. ",
                         traffic.tracks().size(), reordered ? " (planned earlier in another order, too)" : "");
  }
  for (double delay : options.advice_delays_s) {
    LoadSpec later = load;
    LoadJumperSpec& spec = later.jumpers[exit_index];
    spec.exit_s = (spec.exit_s ? *spec.exit_s : exit_index * load.exit_spacing_s) + delay;
    // The delayed jumper's clock is the original load's (its zero does not move).
    LoadJumper shifted = loadJumpers(later, site, base.wind)[exit_index];
    shifted.opening_clock_s = jp.jumper.opening_clock_s + delay;
    PlanRequest r = requestFor(base, shifted, jp.request.traffic);
    if (planJumper(r, options.attempts).outcome.verified())
      return advice + fmt::format("With {:.0f} s more exit spacing before {} (and everyone after), dzbrief finds "
                                  "one: plan the load again with that spacing.",
                                  delay, jp.jumper.name);
  }
  return advice + fmt::format("Up to {:.0f} s more exit spacing before {} gives none either: put them on another "
                              "pass or load.",
                              options.advice_delays_s.empty() ? 0.0 : options.advice_delays_s.back(), jp.jumper.name);
}

}  // namespace

std::optional<JumpRunMove> clearJumpRun(const LoadSpec& load, const Site& site, const WindProfile& wind) {
  struct Move {
    double sideways_m, along_m;
  };
  std::vector<Move> moves;
  for (double sideways = -1000; sideways <= 1000; sideways += 100)
    for (double along = -600; along <= 600; along += 200)
      if (sideways != 0 || along != 0) moves.push_back({sideways, along});
  std::stable_sort(moves.begin(), moves.end(), [](const Move& a, const Move& b) {
    return std::abs(a.sideways_m) + std::abs(a.along_m) < std::abs(b.sideways_m) + std::abs(b.along_m);
  });
  for (const Move& m : moves) {
    JumpRunMove out{load, ""};
    out.moved.jump_run_offset_m += m.sideways_m;
    out.moved.first_opening_along_m += m.along_m;
    const std::vector<LoadJumper> jumpers = loadJumpers(out.moved, site, wind);
    bool clear = true;
    for (size_t i = 0; i < jumpers.size() && clear; ++i)
      clear = load.jumpers[i].opening || openingProblem(site, jumpers[i].opening).empty();
    if (!clear) continue;
    if (m.sideways_m != 0)
      out.change = fmt::format("{:.0f} m further {} (\"offset_m\": {:.0f})", std::abs(m.sideways_m),
                               m.sideways_m > 0 ? "right" : "left", out.moved.jump_run_offset_m);
    if (m.along_m != 0)
      out.change += fmt::format("{}with the first opening {:.0f} m {} along it (\"first_opening_along_m\": {:.0f})",
                                out.change.empty() ? "" : " and ", std::abs(m.along_m),
                                m.along_m > 0 ? "later" : "earlier", out.moved.first_opening_along_m);
    return out;
  }
  return std::nullopt;
}

size_t LoadPlan::verifiedCount() const { return verifiedIn(jumpers); }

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
  out.jumpers = planInOrder(base, jumpers, order, out.rule, options, nullptr, 0, progress);

  // Priority repair: a jumper the traffic left without a plan is planned
  // first in a new order, and those after keep their plans where these stay
  // clear of it. The new order stands only if more jumpers have plans and
  // it loses no separation the first order kept.
  std::map<size_t, std::string> order_notes;  // per jumper: what the other order, tried and not kept, would cost
  std::set<size_t> tried_earlier;             // jumpers that priority repair planned first
  for (unsigned round = 0; round < options.repair_rounds; ++round) {
    std::vector<size_t> promoted, rest;
    for (size_t i : order) {
      const LoadJumperPlan& jp = out.jumpers[i];
      const bool blocked_by_traffic =
          jp.plan.outcome.status == PlanStatus::kNotFound && !jp.request.traffic->empty();
      (blocked_by_traffic ? promoted : rest).push_back(i);
    }
    if (promoted.empty()) break;
    tried_earlier.insert(promoted.begin(), promoted.end());
    std::vector<size_t> reordered = promoted;
    reordered.insert(reordered.end(), rest.begin(), rest.end());
    std::vector<LoadJumperPlan> candidate =
        planInOrder(base, jumpers, reordered, out.rule, options, &out.jumpers, round + 1, progress);
    ++out.repair_rounds;
    // More plans, and no loss of separation that the order before did not
    // have: the searches keep the rule, but the pairwise check, which shares
    // nothing with them, has the last word on which order stands.
    const SeparationVerdict apart = checkSeparationIndependently(loadTrackRows(candidate), out.rule);
    const bool loses_separation =
        !apart.separated && checkSeparationIndependently(loadTrackRows(out.jumpers), out.rule).separated;
    if (verifiedIn(candidate) <= verifiedIn(out.jumpers) || loses_separation) {
      // The other order, computed: say what it would cost.
      std::vector<std::string> lost;
      for (size_t j = 0; j < jumpers.size(); ++j)
        if (out.jumpers[j].plan.outcome.verified() && !candidate[j].plan.outcome.verified())
          lost.push_back(jumpers[j].name);
      const auto first_loss = std::find_if(apart.pairs.begin(), apart.pairs.end(),
                                           [](const PairSeparation& p) { return !p.separated; });
      const std::string cost =
          loses_separation && first_loss != apart.pairs.end()
              ? "the pairwise check finds " + first_loss->failure + "; dzbrief keeps the order that keeps every pair apart"
              : fmt::format("then {} {} none; dzbrief keeps the order in which more jumpers have one",
                            namesInWords(lost), lost.size() == 1 ? "has" : "have");
      for (size_t i : promoted)
        if (candidate[i].plan.outcome.verified())
          order_notes[i] =
              fmt::format(" Planned earlier in the landing order, {} has a plan, but {}.", jumpers[i].name, cost);
      break;
    }
    out.jumpers = std::move(candidate);
    order = std::move(reordered);
    out.reordered = true;
  }
  std::optional<std::string> jump_run_advice;  // computed once, for every opening the jump run put in a volume
  for (size_t i = 0; i < out.jumpers.size(); ++i) {
    LoadJumperPlan& jp = out.jumpers[i];
    if (jp.plan.outcome.verified()) continue;
    if (jp.plan.outcome.status != PlanStatus::kRuledOut) {
      const auto note = order_notes.find(i);
      const bool none_earlier_either = tried_earlier.count(i) && note == order_notes.end();
      jp.advice = adviceFor(base, load, jp, i, options, none_earlier_either);
      if (note != order_notes.end()) jp.advice += note->second;
    } else if (load.jumpers[i].opening) {
      jp.advice = jp.plan.outcome.reason + ". Give this jumper another \"opening\" in the load file.";
    } else {
      if (!jump_run_advice) {
        const std::optional<JumpRunMove> move = clearJumpRun(load, site, base.wind);
        jump_run_advice = move ? "With the jump run " + move->change +
                                     ", every opening on it is where a plan can start: plan the load again with "
                                     "that jump run."
                               : "No jump run within 1 km sideways and 600 m along of this one puts every opening "
                                 "where a plan can start: give these jumpers an \"opening\".";
      }
      jp.advice = jp.plan.outcome.reason + ". " + *jump_run_advice;
    }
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
