#include "planner/landing_planner.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
#include <optional>

#include <fmt/format.h>

#include "core/diagnostics.h"
#include "core/parallel.h"
#include "core/unit_words.h"
#include "core/units.h"
#include "planner/gates.h"
#include "planner/smoother.h"
#include "planner/sst_planner.h"

namespace dzbrief {

ConstraintSet searchConstraints(const PlanRequest& in) {
  ConstraintSet constraints(*in.site, kSearchClearanceM, in.landing_areas);
  constraints.setTraffic(in.traffic.get(), in.opening_clock_s);
  return constraints;
}


PlanOutcome planLandingWithRetries(PlanRequest& in, unsigned attempts) {
  const unsigned first = in.settings.seed;
  PlanOutcome out;
  for (unsigned a = 0; a < std::max(1u, attempts); ++a) {
    in.settings.seed = first + a;
    out = planLanding(in);
    // Only a search that found nothing is worth another seed (not, e.g., too
    // much wind, or no final approach at all).
    if (out.status != PlanStatus::kNotFound || out.no_final_approach) break;
  }
  return out;
}

const char* planStatusName(PlanStatus status) {
  switch (status) {
    case PlanStatus::kRuledOut:
      return "ruled_out";
    case PlanStatus::kNotFound:
      return "not_found";
    case PlanStatus::kRejected:
      return "rejected";
    case PlanStatus::kWithheld:
      return "withheld";
    case PlanStatus::kVerified:
      return "verified";
  }
  return "?";
}

namespace {
double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Why the day's wind rules the condition out before any search, or "". Only
// the air the canopy flies through counts: from the ground to the opening
// (a winds-aloft level at 39,000 ft is no reason). The surface wind's gusts
// and variable direction are checked as well as its mean.
std::string surfaceWindProblem(const PlanRequest& in, const FlightSimulator& sim, const CanopyModel& canopy) {
  const double airspeed = canopy.horizontalAirspeed(0.0);
  const SurfaceWindSpread& spread = in.surface_spread;
  const double top = std::max(0.0, in.start.h);
  const double strongest = std::max({in.wind.maxSpeedBetween(0.0, top), spread.gust_ms, spread.variable_speed_ms});
  if (strongest >= airspeed)
    return fmt::format("the wind below the opening ({:.1f} kt, {:.1f} m/s, gusts included) is at or above the canopy's "
                       "airspeed ({:.1f} kt, {:.1f} m/s over the ground in still air; {:.1f} m/s along its glide): it "
                       "cannot fly forward into it",
               msToKnots(strongest), strongest, msToKnots(airspeed), airspeed, canopy.params().airspeed_ms);
  if (spread.any_direction && spread.variable_speed_ms > in.site->max_variable_wind_ms)
    return fmt::format("the surface wind is variable in direction at {}, above the site's limit of {:.0f} kt for "
                       "planning a variable wind as calm: no final direction can be chosen",
                       speedWords(spread.variable_speed_ms), msToKnots(in.site->max_variable_wind_ms));

  // Every surface wind the final must accept: the mean and the gust, over the direction's range.
  const WindVector mean = in.wind.surface();
  if (mean.isCalm()) return "";
  std::vector<double> speeds{mean.speed()};
  if (spread.gust_ms > mean.speed()) speeds.push_back(spread.gust_ms);
  std::vector<double> directions{mean.fromRad()};
  if (spread.from_range_rad) {
    const auto [lo, hi] = *spread.from_range_rad;
    const double span = wrapTwoPi(hi - lo);
    for (int k = 0; k <= 36; ++k) directions.push_back(lo + span * k / 36.0);
  }
  const LandingRules& rules = in.site->landing_rules;
  for (double speed : speeds)
    for (double from : directions) {
      const auto [crosswind, tailwind] = windOnFinal(sim.finalHeading(), from, speed);
      if (crosswind <= rules.max_crosswind_ms && !tailwind) continue;
      std::string why = fmt::format(
          "a surface wind from {:03.0f} deg at {:.0f} kt gives a {:.1f} kt ({:.1f} m/s) crosswind on the site's landing "
          "direction {:03.0f} deg (limit {:.0f} kt)",
          headingDeg(from), msToKnots(speed), msToKnots(crosswind), crosswind, headingDeg(sim.finalHeading()),
          msToKnots(rules.max_crosswind_ms));
      if (tailwind) why += " and a tailwind";
      return why;
    }
  return "";
}

}  // namespace

std::string openingProblem(const Site& site, const FlightState& s) {
  const ConstraintSet constraints(site);
  if (!constraints.insideWorkspace({s.north, s.east, s.h}))
    return site.file + ": " +
           fmt::format("the start ({:.0f} m N, {:.0f} m E, {:.0f} m) is outside the workspace or below the ground",
                       s.north, s.east, s.h);
  if (const SiteFeature* f = constraints.volumeHit({s.north, s.east, s.h}, {s.north, s.east, s.h}))
    return site.file + ": the start is inside no-fly volume " + std::to_string(f->index) + " '" + f->name + "'";
  if (s.h <= site.final_approach.handover_m)
    return site.file + ": " + fmt::format("the start height ({:.0f} m) must be above the hand-over height ({:.0f} m)",
                                          s.h, site.final_approach.handover_m);
  return "";
}

namespace {

// The cheapest plan the dense verifier has passed, kept in `out`: every
// candidate of the search and the smoother is offered here. Holds
// references to its arguments.
class Incumbent {
 public:
  Incumbent(PlanOutcome& out, const FlightSimulator& sim, const FlightCheck& check, const FlightState& start,
            std::function<double()> clock_s)
      : out_(out), sim_(sim), check_(check), start_(start), clock_s_(std::move(clock_s)) {}
  /// Verifies `s` densely; keeps it when it passes and is cheaper. Whether it passed.
  bool offer(const BankSchedule& s) { return offer(s, verifyPlan(sim_, check_, start_, s)); }
  /// The same for a plan already verified.
  bool offer(const BankSchedule& s, VerifiedPlan p) {
    if (!p.verified) return false;
    if (!out_.verified() || p.cost < out_.plan.cost) {
      out_.plan = std::move(p);
      out_.search.schedule = s;
      out_.search.found = true;
      out_.status = PlanStatus::kVerified;
      out_.reason.clear();
      out_.improvements.push_back({clock_s_(), out_.plan.cost});
    }
    return true;
  }
  /// Offers the newest of a round's candidates that passes.
  void offerRound(const Polisher& polisher) {
    newestVerified(polisher.roundCandidates(), [this](const BankSchedule& c) { return offer(c); });
  }

 private:
  PlanOutcome& out_;
  const FlightSimulator& sim_;
  const FlightCheck& check_;
  const FlightState& start_;
  std::function<double()> clock_s_;
};

/// Further rounds for the most promising stuck start, then smoother
/// restarts, after the structured starts and before SST's first round (see
/// searchAndPolish): at least two, and more until two in a row that ended
/// safe take less than kRestartGain off the incumbent's cost, up to
/// kMaxRestartsBeforeSst. (A smoothed restart often takes off under 1%,
/// and the next noisy one more: at 1% the restarts stopped at Elsinore
/// 180 deg/5 kt seed 2's 0.578, and at 0.5% they go on to 0.536. Prairie
/// Strip 090 deg/5 kt was still paying at the eighth.)
constexpr int kStuckContinuations = 2;
constexpr int kRestartsBeforeSst = 2;
constexpr int kMaxRestartsBeforeSst = 12;
constexpr double kRestartGain = 0.005;

// sst-smooth: rounds of the smoother and SST in turn, keeping the cheapest
// plan the dense verifier passes (the incumbent). First one round from each
// structured start (and a second from each that ended unsafe, and two more
// for the most promising of those), then the rounds round the ends of what
// the stuck starts crossed (Polisher::roundTheEnds), then restarts around
// the best (two or more, see kMaxRestartsBeforeSst), then the arc starts
// that could still beat it (Polisher::fromArcStart), with restarts again
// when one does; then, in turn, SST grows its tree by
// settings.sst_round_iterations and the smoother runs one round, from SST's plan when it improved, else
// around the best so far. No round's work depends on the budget left, so a
// larger budget (iterations or time) runs the same rounds and more, and its
// plan is never costlier.
void searchAndPolish(const PlanRequest& in, const FlightSimulator& sim, const FlightCheck& check,
                     const SstOptions& options, std::chrono::steady_clock::time_point t_start, PlanOutcome& out) {
  const PlannerSettings& cfg = in.settings;
  const bool by_iterations = cfg.iterations > 0;
  auto timeLeft = [&] { return std::max(0.0, cfg.time_s - secondsSince(t_start)); };
  auto outOfTime = [&] { return !by_iterations && timeLeft() <= 0.0; };

  SmoothOptions so;
  so.seed = cfg.seed;
  so.gates = options.gates;
  so.round_evaluations = cfg.polish_evaluations;
  so.evaluations = std::numeric_limits<unsigned>::max();
  so.time_s = by_iterations ? 0.0 : timeLeft();
  if (!by_iterations && so.time_s <= 0.0) so.time_s = 1e-9;  // the gates took the whole budget
  Polisher polisher(sim, check, in.start, so);

  Incumbent incumbent(out, sim, check, in.start, [&] { return secondsSince(t_start); });
  for (size_t k = 0; k < polisher.structuredStarts() && !polisher.outOfBudget(); ++k) {
    polisher.fromStructuredStart(k);
    incumbent.offerRound(polisher);
  }
  for (size_t i = 0; i < polisher.stuckStarts() && !polisher.outOfBudget(); ++i) {
    polisher.fromStuckStart(i);
    incumbent.offerRound(polisher);
  }
  for (int c = 0; c < kStuckContinuations && !polisher.outOfBudget(); ++c) {
    const std::optional<size_t> i = polisher.mostPromisingStuckStart();
    if (!i) break;
    polisher.fromStuckStart(*i);
    incumbent.offerRound(polisher);
  }
  while (!polisher.outOfBudget() && polisher.roundTheEnds()) incumbent.offerRound(polisher);
  // A descent stops where its Gauss-Newton steps and small random moves
  // stall, a few percent above the optimum nearby (on the paper sample 0.389
  // against 0.356; continuing from there without noise stalls at once). The
  // restarts' noise knocks it off, so two of them run before SST takes its
  // first round: on the paper sample that takes the median plan at 0.5 s
  // from 9% above the best known to 2%.
  // Where the descent stalled far above the optimum (a final turn pressed
  // against a runway, Prairie Strip 090 deg/5 kt), each restart still takes
  // several percent off, and more of them pay; where they stop paying, SST
  // gets the budget. The rule looks only at costs, never at the budget left.
  // A restart whose descent never got back to a safe plan says nothing about
  // whether the polish has converged: its noise put it somewhere the round
  // could not repair, so it is not counted as unpaid (Prairie Strip
  // 090 deg/10 kt, seed 4: two such rounds stopped the restarts at 0.779,
  // and the third found 0.400; up to kMaxRestartsBeforeSst still).
  auto restartWhilePaying = [&] {
    int unpaid_in_a_row = 0;
    for (int r = 0; r < kMaxRestartsBeforeSst && !polisher.outOfBudget(); ++r) {
      const double before = out.verified() ? out.plan.cost : std::numeric_limits<double>::infinity();
      const bool ended_safe = polisher.restart();
      incumbent.offerRound(polisher);
      const bool paid = out.verified() && out.plan.cost < (1.0 - kRestartGain) * before;
      if (!ended_safe && !paid) continue;
      unpaid_in_a_row = paid ? 0 : unpaid_in_a_row + 1;
      if (r + 1 >= kRestartsBeforeSst && unpaid_in_a_row >= 2) break;
    }
  };
  restartWhilePaying();
  // The arc starts, after the restarts so that a site where the structured
  // starts do well plans as it did without them (one ran first, and Prairie
  // Strip 090 deg/5 kt's restarts, around its cheaper start, ended 0.464
  // rather than 0.460); where one pays, restarts around it as around the
  // first best.
  bool an_arc_paid = false;
  for (size_t i = 0; i < polisher.arcStarts() && !polisher.outOfBudget(); ++i) {
    const double before = out.verified() ? out.plan.cost : std::numeric_limits<double>::infinity();
    if (!polisher.fromArcStart(i)) continue;
    incumbent.offerRound(polisher);
    an_arc_paid = an_arc_paid || (out.verified() && out.plan.cost < (1.0 - kRestartGain) * before);
  }
  if (an_arc_paid) restartWhilePaying();
  // Every solution SST finds is verified as it is found, so that a longer
  // search has met every plan a shorter one met. The smoother runs one round
  // after each whole SST round: from SST's newest plan, else a restart.
  SstSearch sst(in, sim, check, options);
  std::optional<BankSchedule> newest_sst;  // since the smoother's last round
  auto onSstSolution = [&](const BankSchedule& s, double) {
    VerifiedPlan p = verifyPlan(sim, check, in.start, s);
    if (p.verified && (out.sst_cost == 0.0 || p.cost < out.sst_cost)) out.sst_cost = p.cost;
    if (!p.verified && !out.verified()) {
      out.status = PlanStatus::kRejected;
      out.plan = p;
    }
    incumbent.offer(s, std::move(p));
    newest_sst = s;
  };
  double searched_best = std::numeric_limits<double>::infinity();
  unsigned sst_left = cfg.iterations;
  while (by_iterations ? sst_left > 0 : !outOfTime()) {
    const unsigned chunk = by_iterations ? std::min(sst_left, cfg.sst_round_iterations) : cfg.sst_round_iterations;
    // A timed round stops at the deadline (1e-9: 0 would mean no limit).
    const SearchResult& r = sst.run(chunk, by_iterations ? 0.0 : std::max(timeLeft(), 1e-9), onSstSolution);
    if (!options.prune && r.found && r.cost < searched_best) onSstSolution(r.schedule, r.cost);  // no hook
    if (r.found) searched_best = std::min(searched_best, r.cost);
    BankSchedule kept = std::move(out.search.schedule);  // SST's totals, the incumbent's schedule
    out.search = r;
    out.search.schedule = std::move(kept);
    if (by_iterations) sst_left -= chunk;
    if (chunk < cfg.sst_round_iterations || polisher.outOfBudget()) break;  // a partial round gets no polish
    if (newest_sst) {
      polisher.from(*newest_sst);
      newest_sst.reset();
    } else {
      polisher.restart();
    }
    incumbent.offerRound(polisher);
  }
  out.polish_evaluations = polisher.evaluations();
  out.search.found = out.verified();
  if (!out.verified() && out.status != PlanStatus::kRejected) out.status = PlanStatus::kNotFound;
}

PlanOutcome planOnce(const PlanRequest& in) {
  const auto t_start = std::chrono::steady_clock::now();
  const Site& site = *in.site;
  CanopyModel canopy(in.canopy);
  FlightSimulator sim(canopy, in.wind, site.final_approach);
  // The site's rules exactly, for the message.
  if (const std::string problem = openingProblem(site, in.start); !problem.empty()) throw InputError(problem);
  const ConstraintSet constraints = searchConstraints(in);
  FlightCheck check(constraints, sim);

  PlanOutcome out;
  out.search_seed = in.settings.seed;
  out.volumes_checked = constraints.volumeCount();
  if (const std::string why = surfaceWindProblem(in, sim, canopy); !why.empty()) {
    out.reason = why;
    return out;
  }

  SstOptions options;
  options.gate = in.settings.method != Method::kSst;
  std::string no_gate;
  const std::vector<Gate> gates = options.gate ? findGates(sim, check, 20.0, 15.0, 150, &no_gate) : std::vector<Gate>{};
  options.gates = &gates;
  options.goal_bias = options.gate ? in.settings.goal_bias : 0.0;
  options.prune = options.gate && in.settings.prune;  // the paper's "sst" stays OMPL's SST as shipped
  options.max_witnesses = in.settings.max_witnesses;
  // The budget covers finding the gates too.
  const double gates_s = secondsSince(t_start);
  if (in.settings.method == Method::kSstSmooth) {
    searchAndPolish(in, sim, check, options, t_start, out);
  } else {
    PlanRequest sst_in = in;
    if (in.settings.iterations == 0) sst_in.settings.time_s = std::max(0.0, in.settings.time_s - gates_s);
    out.search = runSst(sst_in, sim, check, options);
    if (out.search.found) {
      out.plan = verifyPlan(sim, check, in.start, out.search.schedule);
      out.status = out.plan.verified ? PlanStatus::kVerified : PlanStatus::kRejected;
      out.sst_cost = out.plan.cost;
      if (out.plan.verified) out.improvements.push_back({secondsSince(t_start), out.plan.cost});
    } else {
      out.status = PlanStatus::kNotFound;
    }
  }
  out.search.planning_time_s = secondsSince(t_start);
  if (out.status == PlanStatus::kNotFound && in.settings.iterations == 0 && gates_s >= 0.5 * in.settings.time_s)
    out.reason = fmt::format("no solution within the budget: setting up the search (final-approach gates against {} "
                             "volumes) took {:.1f} s of the {:.1f} s budget; give a larger time budget",
                             constraints.volumeCount(), gates_s, in.settings.time_s);
  else if (out.status == PlanStatus::kNotFound && !no_gate.empty()) {
    out.no_final_approach = true;
    out.reason = no_gate + ". The search found no plan either; this canopy may not be able to land here in this wind";
  }
  else if (out.status == PlanStatus::kNotFound)
    out.reason = "no solution reaching the landing area was found within the budget";
  else if (out.status == PlanStatus::kRejected)
    out.reason = "the planner's solution failed dense verification: " + out.plan.failure;
  return out;
}

}  // namespace

PlanOutcome polishFrom(const PlanRequest& in, PlanOutcome current, const std::vector<WarmStart>& starts) {
  if (starts.empty() || (!current.verified() && current.status != PlanStatus::kNotFound)) return current;
  const auto t_start = std::chrono::steady_clock::now();
  CanopyModel canopy(in.canopy);
  FlightSimulator sim(canopy, in.wind, in.site->final_approach);
  const ConstraintSet constraints = searchConstraints(in);
  FlightCheck check(constraints, sim);
  SmoothOptions so;
  so.seed = in.settings.seed;
  so.round_evaluations = in.settings.polish_evaluations;
  so.evaluations = std::numeric_limits<unsigned>::max();
  const double earlier_s = current.search.planning_time_s;
  Incumbent incumbent(current, sim, check, in.start, [&] { return earlier_s + secondsSince(t_start); });
  // Restarts polish the best start's plan as they polish the search's
  // (planOnce): a neighbour's track re-flown here is often the cheap way
  // round, but its first round ends a few per cent above the best
  // (Elsinore 180 deg/10 kt). Only the best start's: restarts for every
  // start made the README's brief 24.3 s, not 20.2 (with every neighbour's
  // tracks as starts).
  std::unique_ptr<Polisher> best;  // the start whose round found the cheapest safe plan
  for (const WarmStart& start : starts) {
    auto polisher = std::make_unique<Polisher>(sim, check, in.start, so);
    if (start.smooth)
      polisher->fromSmooth(start.schedule);
    else
      polisher->from(start.schedule);
    incumbent.offerRound(*polisher);
    if (polisher->bestCost() && (!best || *polisher->bestCost() < *best->bestCost())) std::swap(best, polisher);
    if (polisher) current.polish_evaluations += polisher->evaluations();
  }
  if (best && (!current.verified() || *best->bestCost() < kWarmRestartFraction * current.plan.cost))
    for (int r = 0; r < kWarmRestarts; ++r) {
      best->restart();
      incumbent.offerRound(*best);
    }
  if (best) current.polish_evaluations += best->evaluations();
  current.search.planning_time_s += secondsSince(t_start);
  return current;
}

PlanOutcome planLanding(const PlanRequest& in) {
  const unsigned threads = std::clamp(in.settings.threads, 1u, 64u);
  if (threads == 1) return planOnce(in);
  std::vector<PlanOutcome> outcomes(threads);
  const auto t0 = std::chrono::steady_clock::now();
  // Bad input fails every search alike, and is rethrown.
  forEachIndex(threads, threads, [&](size_t i) {
    PlanRequest mine = in;
    mine.settings.threads = 1;
    mine.settings.seed = in.settings.seed + static_cast<unsigned>(i) * kSeedStride;
    outcomes[i] = planOnce(mine);
  });
  size_t best = 0;  // the first search's outcome, unless another verified a cheaper plan
  for (size_t i = 1; i < outcomes.size(); ++i)
    if (outcomes[i].verified() && (!outcomes[best].verified() || outcomes[i].plan.cost < outcomes[best].plan.cost))
      best = i;
  PlanOutcome out = std::move(outcomes[best]);
  out.search.planning_time_s = secondsSince(t0);
  return out;
}

}  // namespace dzbrief
