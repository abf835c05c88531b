#include "robust/robust_planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <utility>

#include <fmt/format.h>

#include "core/units.h"
#include "pilot/pilot_model.h"
#include "pilot/wind_envelope.h"
#include "planner/gates.h"
#include "planner/smoother.h"

namespace dzbrief {

namespace {

// The search keeps 2 m more from every volume than the planner's search
// does: it flies a grid half as fine as acceptance's, and a track that
// grazes a volume in the search's winds enters it in a wind between them
// (Elsinore 225 deg/10 kt: safe in all 25 winds of the search, into the
// Corydon Rd power line at 220 deg/12 kt).
constexpr double kRobustSearchClearanceM = kSearchClearanceM + 2.0;
// And 2 degrees more inside the hand-over's heading tolerance: flown at the
// search's coarse step, a hand-over 19.8 deg off was 20.3 deg off when
// acceptance flew it densely (Elsinore 090 deg/5 kt, at 070 deg 9 kt).
constexpr double kRobustSearchAngleMarginRad = 2.0 * kPi / 180.0;

// The tightenings the robust stage plans for first (see tightenedSite):
// metres further from every volume, and further inside the landing area.
constexpr std::pair<double, double> kRobustTightenings[] = {{10.0, 20.0}, {20.0, 35.0}, {35.0, 30.0}};

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double surfaceFromDeg(const WindProfile& w) {
  const WindVector s = w.surface();
  return s.isCalm() ? 0.0 : headingDeg(s.fromRad());
}

/// A wind of the box, `speed_steps` and `turn_steps` of its n steps each
/// side off the forecast; left out when the site's rules would not land on
/// the forecast's final direction in it (another sheet's pattern, or no
/// landing at all): no one plan can be asked to cover it.
struct BoxWind {
  double speed_steps = 0, turn_steps = 0;
  WindProfile wind;
  bool left_out = false;
};

/// A calm forecast has no direction to turn: turning and strengthening
/// calm air gave winds from north only, and the sheet said "at 0–3 kt". Its
/// box is calm air plus a wind of up to spec.speed_kt from any direction
/// (see addedWind): the speed steps run from calm to the spread, the turn
/// steps once round the compass (-n and n both north, so that bridging
/// between neighbours closes the circle).
WindProfile boxProfile(const WindProfile& forecast, const RobustSpec& spec, int n, double speed_steps, double turn_steps) {
  if (forecast.surface().isCalm())
    return addedWind(forecast, degToRad(180.0 * (turn_steps + n) / n), knotsToMs(spec.speed_kt * (speed_steps + n) / (2 * n)));
  return perturbedWind(forecast, degToRad(spec.direction_deg * turn_steps / n), knotsToMs(spec.speed_kt * speed_steps / n));
}

BoxWind boxWind(const Site& site, const WindProfile& forecast, const RobustSpec& spec, int n, double speed_steps,
                double turn_steps) {
  BoxWind b{speed_steps, turn_steps, boxProfile(forecast, spec, n, speed_steps, turn_steps), false};
  b.left_out = (speed_steps != 0 || turn_steps != 0) &&
               !landsOnFinal(site, b.wind, site.final_approach.finalHeading(forecast.surface()));
  return b;
}

/// The winds of a (2n+1)^2 grid over the box, nearest the forecast first
/// (by ring), the forecast itself first of all.
std::vector<BoxWind> windBox(const Site& site, const WindProfile& forecast, const RobustSpec& spec, int n) {
  std::vector<BoxWind> out;
  for (int k = 0; k <= n; ++k)
    for (int i = -k; i <= k; ++i)
      for (int j = -k; j <= k; ++j)
        if (std::max(std::abs(i), std::abs(j)) == k) out.push_back(boxWind(site, forecast, spec, n, i, j));
  return out;
}

// Rule-breaking of one coarse flight, graded so that the search can descend
// it: seconds spent breaking a rule, the hand-over's heading error beyond
// the tolerance less kRobustSearchAngleMarginRad (10 units per rad), and
// the touchdown's miss of the area (a unit per 10 m), as the smoother
// grades its own candidates.
double flightPenalty(const std::vector<FlightSample>& f, const FlightCheck& check, const FinalApproachRules& rules,
                     double final_heading) {
  if (f.size() < 2) return 1e4;
  double bad = 0.0;
  bool handed_over = false;
  for (size_t i = 1; i < f.size(); ++i) {
    if (!check.ok(f[i - 1], f[i])) bad += std::max(f[i].t - f[i - 1].t, 0.01);
    if (!handed_over && f[i].final_approach) {
      handed_over = true;
      const double off = std::abs(wrapPi(f[i].state.heading - final_heading));
      bad += 10.0 * std::max(0.0, off - (rules.handover_heading_tolerance_rad - kRobustSearchAngleMarginRad));
    }
  }
  const FlightSample& last = f.back();
  const double miss =
      last.state.h <= rules.goal_height_m ? check.constraints().touchdownMiss(last.state.north, last.state.east) : 1e4;
  return bad + miss / 10.0;
}

// The search's score of a schedule: its cost in the forecast, and the rules
// its flights break, in the forecast and flown by the pilot model in each
// wind of the box's grid with `steps_per_side` steps (1: its corners and
// edge midpoints). Holds references to its arguments, which must outlive it.
class RobustScore {
 public:
  RobustScore(const PlanRequest& in, const ConstraintSet& constraints, const RobustSpec& spec, int steps_per_side)
      : in_(in),
        constraints_(constraints),
        canopy_(in.canopy),
        rules_(in.site->final_approach),
        // The planner's own rules, so that the search shares nothing with the acceptance check.
        nominal_sim_(canopy_, in.wind, rules_),
        nominal_check_(constraints, nominal_sim_) {
    for (BoxWind& b : windBox(*in.site, in.wind, spec, steps_per_side))
      if ((b.speed_steps != 0 || b.turn_steps != 0) && !b.left_out) addWind(std::move(b.wind));
    pilot_.step_s = kSearchStep;
    pilot_.rk4_step_s = kSearchStep;
  }
  RobustScore(const RobustScore&) = delete;
  RobustScore& operator=(const RobustScore&) = delete;

  struct Value {
    double cost = 0.0;
    double penalty = 0.0;
    bool safe() const { return penalty == 0.0; }
    double total() const { return cost + kPenaltyWeight * penalty; }
  };

  Value operator()(const BankSchedule& s) const {
    Value v;
    const std::vector<FlightSample> nominal = nominal_sim_.trajectory(in_.start, s, kSearchStep);
    if (nominal.empty()) return {0.0, 1e6};
    v.cost = nominal.back().state.cost;
    v.penalty = flightPenalty(nominal, nominal_check_, rules_, nominal_sim_.finalHeading());
    for (size_t k = 0; k < winds_.size(); ++k) {
      const std::vector<FlightSample> flown =
          flyLikeAPilot(nominal, in_.wind, canopy_, winds_[k], rules_, sims_[k]->finalHeading(), pilot_);
      v.penalty += flightPenalty(flown, *checks_[k], rules_, sims_[k]->finalHeading());
    }
    return v;
  }

  /// Flies the pilot model in `wind` too, from now on: a wind acceptance
  /// failed in, between the grid's (see makeRobust).
  void addWind(WindProfile wind) {
    winds_.push_back(std::move(wind));  // a deque: the simulators hold references into it
    sims_.push_back(std::make_unique<FlightSimulator>(canopy_, winds_.back(), rules_));
    checks_.push_back(std::make_unique<FlightCheck>(constraints_, *sims_.back()));
  }

  double handoverTime(const BankSchedule& s) const {
    for (const FlightSample& f : nominal_sim_.trajectory(in_.start, s, kSearchStep))
      if (f.final_approach) return f.t;
    return 0.0;
  }
  const FlightSimulator& nominalSim() const { return nominal_sim_; }
  const FlightCheck& nominalCheck() const { return nominal_check_; }

 private:
  static constexpr double kSearchStep = 0.5;        // s: the search only ranks; acceptance is dense
  static constexpr double kPenaltyWeight = 1000.0;  // cost units per unit of rule-breaking, as the smoother's

  const PlanRequest& in_;
  const ConstraintSet& constraints_;
  CanopyModel canopy_;
  FinalApproachRules rules_;
  FlightSimulator nominal_sim_;
  FlightCheck nominal_check_;
  std::deque<WindProfile> winds_;
  std::vector<std::unique_ptr<FlightSimulator>> sims_;
  std::vector<std::unique_ptr<FlightCheck>> checks_;
  PilotParams pilot_;
};

/// A copy of `site` whose rules leave room for the wind's error: each
/// volume `clearance_m` further off, the touchdown `touchdown_m` further
/// inside the landing area, and the hand-over heading within half the
/// site's tolerance. A plan for it is a plan for the site, with margins
/// where the nominal plan grazes its rules (constraint tightening, as a
/// robust MPC keeps its tube inside the constraints). Field by field, as a
/// Site owns its frame and is not copyable.
std::unique_ptr<Site> tightenedSite(const Site& site, double clearance_m, double touchdown_m) {
  auto t = std::make_unique<Site>();
  t->file = site.file;
  t->name = site.name;
  t->map_path = site.map_path;
  t->origin = site.origin;
  t->field_elevation_m = site.field_elevation_m;
  t->frame = std::make_unique<LocalFrame>(site.origin);
  t->map = site.map;
  t->opening = site.opening;
  t->canopy = site.canopy;
  t->wind = site.wind;
  t->final_approach = site.final_approach;
  t->final_approach.handover_heading_tolerance_rad =
      std::min(site.final_approach.handover_heading_tolerance_rad, kPi) / 2.0;
  t->landing_rules = site.landing_rules;
  t->landing_rules.volume_clearance_m += clearance_m;
  t->landing_rules.touchdown_margin_m += touchdown_m;
  t->decision_height_m = site.decision_height_m;
  t->workspace = site.workspace;
  t->planner_section = site.planner_section;
  t->max_variable_wind_ms = site.max_variable_wind_ms;
  t->separation = site.separation;
  t->canopy_classes = site.canopy_classes;
  t->alternate = site.alternate;
  t->time_zone = site.time_zone;
  return t;
}

}  // namespace

RobustVerdict checkUnderWindBox(const PlanRequest& in, const std::vector<FlightSample>& plan, const RobustSpec& spec,
                                int steps_per_side) {
  RobustVerdict v;
  for (const BoxWind& b : windBox(*in.site, in.wind, spec, steps_per_side)) {
    if (b.left_out) {
      ++v.left_out;
      continue;
    }
    ++v.flights;
    const IndependentVerdict judged = judgePilotFlight(in, plan, b.wind);
    if (judged.verified || v.failed) continue;
    v.failed = true;
    v.failure = judged.failure ? *judged.failure : SafetyViolation{SafetyRule::kModel, 0, 0, 0, 0, {}};
    v.failure_from_deg = surfaceFromDeg(b.wind);
    v.failure_speed_kt = msToKnots(b.wind.surface().speed());
    v.failure_wind = b.wind;
  }
  v.robust = !v.failed;
  return v;
}

namespace {

/// One pilot flight of the acceptance, at a wind of the box (grid steps
/// off the forecast; fractions of them for the flights that bridge a gap).
struct BoxFlight : BoxWind {
  IndependentVerdict verdict;
  std::vector<TrackRow> track;  ///< every pilot step from the opening
  /// The margins the distance rules leave the flight: the touchdown's
  /// distance inside the touchdown margin, and the least clearance beyond
  /// the site's from any volume (that volume's key).
  double touchdown_slack_m = 0;
  double volume_slack_m = std::numeric_limits<double>::infinity();
  std::string nearest_volume;
  bool verified() const { return !left_out && verdict.verified; }
};

/// Flies the acceptance's winds and bridges the gaps between them (see
/// acceptUnderWindBox). Holds references to its arguments, which must
/// outlive it.
class BoxAcceptance {
 public:
  BoxAcceptance(const PlanRequest& in, const std::vector<FlightSample>& plan, const RobustSpec& spec, int steps)
      : in_(in), plan_(plan), spec_(spec), steps_(steps) {
    for (const SiteFeature& f : in.site->map.features)
      if (f.kind == FeatureKind::kLandingArea) area_deviation_m_ = std::max(area_deviation_m_, f.edge_deviation_m);
  }

  BoxFlight fly(double speed_steps, double turn_steps) const {
    BoxFlight f;
    static_cast<BoxWind&>(f) = boxWind(*in_.site, in_.wind, spec_, steps_, speed_steps, turn_steps);
    // Every wind is flown on the final the site's rules give in it: this
    // plan's, on a site with landing directions, in any wind not left out;
    // into that wind on a site without. A wind left out is flown on this
    // plan's final for its margins only: the edge of the box's winds that
    // land this way lies between it and its neighbours, and the winds up to
    // that edge are this plan's.
    const WindProfile& final_wind = f.left_out ? in_.wind : f.wind;
    f.track = pilotTrack(in_, plan_, f.wind, in_.site->final_approach.finalHeading(final_wind.surface()));
    f.verdict = checkTrackIndependently(*in_.site, in_.canopy, f.wind, f.track);
    const double margin = in_.site->landing_rules.touchdown_margin_m + area_deviation_m_;
    f.touchdown_slack_m = f.verdict.touchdown_inside_edge_m.value_or(0.0) - margin;
    for (const auto& [key, clearance] : f.verdict.min_clearance_m) {
      const double slack = clearance - in_.site->landing_rules.volume_clearance_m;
      if (slack >= f.volume_slack_m) continue;
      f.volume_slack_m = slack;
      f.nearest_volume = key;
    }
    return f;
  }

  /// Whether every wind between flights p and q (each safe, or left out)
  /// that lands this way is safe too, by their margins; else by the flight
  /// halfway, recursively, `depth` more times. A failure goes into `verdict`.
  bool bridged(const BoxFlight& p, const BoxFlight& q, int depth, RobustVerdict& verdict) const {
    if (p.left_out && q.left_out) return true;  // none of the winds between is this plan's
    // If a track moves linearly with the wind, a flight in a wind between
    // p's and q's lies within t*D of p's track and (1-t)*D of q's, D their
    // largest distance apart at equal times. Its margin to a rule is then at
    // least max(p's - t D, q's - (1-t) D), which is least, (p's + q's - D) / 2,
    // where the two meet. For the touchdown D is the touchdowns' distance.
    const double touchdowns = distance(p.track.back(), q.track.back());
    const bool touchdown_ok = p.touchdown_slack_m + q.touchdown_slack_m >= touchdowns;
    const bool volumes_ok = p.volume_slack_m + q.volume_slack_m >= std::max(touchdowns, trackSpread(p, q));
    if (touchdown_ok && volumes_ok) return true;
    const BoxFlight m = fly((p.speed_steps + q.speed_steps) / 2, (p.turn_steps + q.turn_steps) / 2);
    if (m.left_out) {
      ++verdict.left_out;
    } else {
      ++verdict.flights;
      if (!m.verified()) return fail(m, verdict, std::nullopt);
    }
    if (depth == 0)
      return fail(!m.left_out ? m : p.left_out ? q : p, verdict,
                  touchdown_ok ? SafetyRule::kVolume : SafetyRule::kTouchdown);
    return bridged(p, m, depth - 1, verdict) && bridged(m, q, depth - 1, verdict);
  }

  /// Puts flight f's failure into v: its own, or, with `thin`, that its
  /// margin to that rule is thinner than its neighbours' tracks differ.
  static bool fail(const BoxFlight& f, RobustVerdict& v, std::optional<SafetyRule> thin) {
    v.failed = true;
    v.between_grid_winds = thin.has_value();
    if (thin == SafetyRule::kVolume)
      v.failure = SafetyViolation{*thin, 0, 0, 0, 0,
                                  fmt::format("{}: {:.1f} m beyond the site's clearance", f.nearest_volume, f.volume_slack_m)};
    else if (thin)
      v.failure = SafetyViolation{*thin, f.track.back().t, f.track.back().north, f.track.back().east, 0,
                                  fmt::format("{:.1f} m inside the touchdown margin", f.touchdown_slack_m)};
    else
      v.failure = f.verdict.failure ? *f.verdict.failure : SafetyViolation{SafetyRule::kModel, 0, 0, 0, 0, {}};
    v.failure_from_deg = surfaceFromDeg(f.wind);
    v.failure_speed_kt = msToKnots(f.wind.surface().speed());
    v.failure_wind = f.wind;
    return false;
  }

 private:
  static double distance(const TrackRow& a, const TrackRow& b) { return std::hypot(a.north - b.north, a.east - b.east); }
  /// The largest distance between two tracks at equal times.
  static double trackSpread(const BoxFlight& p, const BoxFlight& q) {
    double d = 0;
    for (size_t k = 0; k < std::min(p.track.size(), q.track.size()); ++k) d = std::max(d, distance(p.track[k], q.track[k]));
    return d;
  }

  const PlanRequest& in_;
  const std::vector<FlightSample>& plan_;
  const RobustSpec& spec_;
  const int steps_;
  double area_deviation_m_ = 0;
};

}  // namespace

RobustVerdict acceptUnderWindBox(const PlanRequest& in, const std::vector<FlightSample>& plan, const RobustSpec& spec) {
  const int n = kRobustAcceptSteps;
  const BoxAcceptance box(in, plan, spec, n);
  RobustVerdict v;
  // The grid, ring by ring from the forecast out, so that the failure
  // reported is the one nearest the forecast.
  std::map<std::pair<int, int>, BoxFlight> grid;
  for (int k = 0; k <= n && !v.failed; ++k)
    for (int i = -k; i <= k && !v.failed; ++i)
      for (int j = -k; j <= k && !v.failed; ++j) {
        if (std::max(std::abs(i), std::abs(j)) != k) continue;
        BoxFlight f = box.fly(i, j);
        if (f.left_out) {
          ++v.left_out;
        } else {
          ++v.flights;
          if (!f.verified()) BoxAcceptance::fail(f, v, std::nullopt);
        }
        grid.emplace(std::make_pair(i, j), std::move(f));
      }
  // Then the gaps between neighbouring winds of the grid (diagonals too).
  constexpr int kBridgeDepth = 3;  // halvings: at most 7 flights between two of the grid's
  for (auto it = grid.begin(); it != grid.end() && !v.failed; ++it) {
    const auto [i, j] = it->first;
    for (const auto& [di, dj] : {std::pair{1, 0}, {0, 1}, {1, 1}, {1, -1}}) {
      const auto other = grid.find({i + di, j + dj});
      if (other == grid.end()) continue;
      if (!box.bridged(it->second, other->second, kBridgeDepth, v)) break;
    }
  }
  v.robust = !v.failed;
  return v;
}

std::string RobustReport::boxWords() const {
  const std::string speeds =
      spec.speed_kt > 0 ? fmt::format("{:.0f}\u2013{:.0f} kt", std::max(0.0, forecast_speed_kt - spec.speed_kt),
                                      forecast_speed_kt + spec.speed_kt)
                        : fmt::format("{:.0f} kt", forecast_speed_kt);
  if (forecastCalm())  // see boxProfile
    return spec.speed_kt > 0 ? fmt::format("in calm air and in winds of up to {:.0f} kt from any direction", spec.speed_kt)
                             : "in calm air only";
  auto from = [&](double d) { return std::fmod(forecast_from_deg + d + 720.0, 360.0); };
  return (spec.direction_deg > 0 ? fmt::format("from {:03.0f}\u2013{:03.0f}\u00b0", from(-spec.direction_deg),
                                               from(spec.direction_deg))
                                 : fmt::format("from {:03.0f}\u00b0", forecast_from_deg)) +
         " at " + speeds;
}

std::string RobustReport::words() const {
  if (!requested) return "";
  const std::string left_out =
      verdict.left_out == 0
          ? ""
          : fmt::format(" {} winds of the box are left out: in them the site's rules land on another direction, "
                        "which needs a plan of its own, or not at all.",
                        verdict.left_out);
  // As many decimals as it takes for the two costs to differ ("0.46 against 0.46" said nothing), up to 4.
  int decimals = 2;
  while (decimals < 4 && fmt::format("{:.{}f}", cost, decimals) == fmt::format("{:.{}f}", nominal_cost, decimals)) ++decimals;
  if (robust)
    return fmt::format("Planned for winds {} off the forecast, that is {}: the pilot model, following the track, flies it "
                       "safely in all {} winds of that box{}.{}",
                       spec.words(), boxWords(), verdict.flights,
                       nominal_was_robust ? ""
                                          : fmt::format(" (cost {:.{}f} rad\u00b2s against {:.{}f} for the forecast alone)",
                                                        cost, decimals, nominal_cost, decimals),
                       left_out);
  std::string why = "no plan found flies safely in all of them";
  if (no_final)
    why = fmt::format("in {:03.0f}\u00b0 at {:.0f} kt, one of them, the site's final-approach law brings no final on "
                      "{:03.0f}\u00b0 down in the landing area from any hand-over, so no plan by the site's rules is safe "
                      "in all of them",
                      no_final->from_deg, no_final->speed_kt, no_final->final_heading_deg);
  else if (verdict.failed && verdict.between_grid_winds)
    why += fmt::format(": near {:03.0f}\u00b0 {:.0f} kt its margin ({}) is less than a small change of wind moves it by",
                       verdict.failure_from_deg, verdict.failure_speed_kt,
                       verdict.failure.rule == SafetyRule::kVolume ? "to a no-fly volume" : "inside the landing area");
  else if (verdict.failed)
    why += fmt::format(": at {:03.0f}\u00b0 {:.0f} kt {}", verdict.failure_from_deg, verdict.failure_speed_kt,
                       ruleWords(verdict.failure));
  return fmt::format("NOT ROBUST for winds {} off the forecast, that is {}: {}. This is the plan for the forecast alone.{}",
                     spec.words(), boxWords(), why, left_out);
}

std::optional<WindWithoutAFinal> windWithoutAFinal(const PlanRequest& in, const RobustSpec& spec) {
  // Finer than the planner's gates (20 m, 15 deg), which only guide a
  // search: this says that no plan exists. It is the law's own final: the
  // pilot model's small turn towards the plan's track on final (PilotParams::
  // final_correction_deg) is left out, so the answer errs towards NOT ROBUST.
  constexpr double kTouchdownSpacingM = 10.0, kHeadingStepDeg = 5.0;
  constexpr size_t kMaxTouchdowns = 600;
  const ConstraintSet constraints = searchConstraints(in);
  const CanopyModel canopy(in.canopy);
  for (const BoxWind& b : windBox(*in.site, in.wind, spec, kRobustAcceptSteps)) {
    if (b.left_out || (b.speed_steps == 0 && b.turn_steps == 0)) continue;
    const FlightSimulator sim(canopy, b.wind, in.site->final_approach);
    const FlightCheck check(constraints, sim);
    std::string why;
    if (hasAFinal(sim, check, kTouchdownSpacingM, kHeadingStepDeg, kMaxTouchdowns, &why)) continue;
    return WindWithoutAFinal{surfaceFromDeg(b.wind), msToKnots(b.wind.surface().speed()), headingDeg(sim.finalHeading()),
                             why};
  }
  return std::nullopt;
}

RobustSpec forecastSpread(const WindProfile& wind, const SurfaceWindSpread& spread,
                          const std::vector<WindProfile>& others) {
  const WindVector surface = wind.surface();
  double speed_kt = 0.0, direction_deg = 0.0;
  if (spread.gust_ms > surface.speed()) speed_kt = msToKnots(spread.gust_ms - surface.speed());
  if (spread.any_direction) speed_kt = std::max(speed_kt, msToKnots(spread.variable_speed_ms - surface.speed()));
  auto widen = [&](double from_rad) {
    if (!surface.isCalm()) direction_deg = std::max(direction_deg, std::abs(radToDeg(wrapPi(from_rad - surface.fromRad()))));
  };
  if (spread.from_range_rad) {
    widen(spread.from_range_rad->first);
    widen(spread.from_range_rad->second);
  }
  for (const WindProfile& other : others) {
    const WindVector w = other.surface();
    speed_kt = std::max(speed_kt, std::abs(msToKnots(w.speed() - surface.speed())));
    if (!w.isCalm()) widen(w.fromRad());
  }
  RobustSpec spec;
  spec.from_forecast = spec.resolved = true;
  // Rounded up, so that the box covers the spread; 1e-6 keeps a whole
  // number whole after the unit conversions.
  spec.speed_kt = std::min(kMaxRobustSpeedKt, std::ceil(speed_kt - 1e-6));
  spec.direction_deg = std::min(kMaxRobustDirectionDeg, 5.0 * std::ceil(direction_deg / 5.0 - 1e-6));
  return spec;
}

RobustReport makeRobust(const PlanRequest& in, PlanOutcome& outcome) {
  RobustReport report;
  report.spec = in.settings.robust;
  if (report.spec.pending()) report.spec = forecastSpread(in.wind, in.surface_spread, {});
  if (report.spec.empty() || !outcome.verified()) return report;
  report.requested = true;
  report.forecast_from_deg = surfaceFromDeg(in.wind);
  report.forecast_speed_kt = msToKnots(in.wind.surface().speed());
  const auto t0 = std::chrono::steady_clock::now();
  report.nominal_cost = report.cost = outcome.plan.cost;
  report.verdict = acceptUnderWindBox(in, outcome.plan.samples, report.spec);
  if (report.verdict.robust)
    report.robust = report.nominal_was_robust = true;
  else
    report.no_final = windWithoutAFinal(in, report.spec);
  if (report.robust || report.no_final) {
    report.time_s = secondsSince(t0);
    return report;
  }

  const ConstraintSet constraints(*in.site, kRobustSearchClearanceM, in.landing_areas);
  // Two phases: the box's corners and edge midpoints until a candidate
  // breaks nothing in them, then the finer grid (three times the flights),
  // so that what the search calls safe is close to what acceptance asks.
  const RobustScore coarse(in, constraints, report.spec, 1);
  RobustScore fine(in, constraints, report.spec, kRobustSearchSteps);
  const RobustScore* score = &coarse;

  // Accepts `schedule` if it passes both checks: the planner's verifier in
  // the forecast, and the pilot's flights over the box. A wind the pilot's
  // flight fails in goes into `failed_in`, when given.
  auto accept = [&](const BankSchedule& schedule, std::vector<WindProfile>* failed_in = nullptr) {
    VerifiedPlan plan = verifyPlan(coarse.nominalSim(), coarse.nominalCheck(), in.start, schedule);
    if (!plan.verified) return false;
    RobustVerdict verdict = acceptUnderWindBox(in, plan.samples, report.spec);
    if (!verdict.robust) {
      if (failed_in && verdict.failed) failed_in->push_back(verdict.failure_wind);
      return false;
    }
    report.robust = true;
    report.verdict = verdict;
    report.cost = plan.cost;
    outcome.plan = std::move(plan);
    outcome.search.schedule = schedule;
    return true;
  };
  auto finish = [&] {
    report.time_s = secondsSince(t0);
    outcome.search.planning_time_s += report.time_s;
    return report;
  };

  // First the planner's own plans for the site with tightened rules, the
  // lighter tightening first; the one the pilot model comes closest to
  // flying safely, if closer than the nominal plan, starts the search.
  BankSchedule start = outcome.search.schedule;
  RobustScore::Value start_value = coarse(start);
  for (const auto& [clearance_m, touchdown_m] : kRobustTightenings) {
    const std::unique_ptr<Site> tightened = tightenedSite(*in.site, clearance_m, touchdown_m);
    PlanRequest tight = in;
    tight.site = tightened.get();
    tight.settings.robust = {};
    const PlanOutcome planned = planLanding(tight);
    if (!planned.verified()) continue;
    if (accept(planned.search.schedule)) return finish();
    const RobustScore::Value v = coarse(planned.search.schedule);
    if (v.total() < start_value.total()) {
      start = planned.search.schedule;
      start_value = v;
    }
  }

  // The start on knots every 6 s up to its hand-over (and a little beyond,
  // so that a later hand-over can turn too).
  constexpr double kKnotSpacingS = 6.0;
  const size_t n = static_cast<size_t>(std::ceil(coarse.handoverTime(start) / kKnotSpacingS)) + 3;
  const Parametrization param = knotsEvery(kKnotSpacingS, n);
  std::vector<double> x(n);
  for (size_t i = 0; i < n; ++i) x[i] = bankAt(start, i * kKnotSpacingS);
  RobustScore::Value current = (*score)(param.schedule(x));
  auto refine = [&] {
    if (score == &fine || !current.safe()) return;
    score = &fine;
    current = fine(param.schedule(x));
  };
  refine();

  // A (1+1) evolution strategy with the 1/5 success rule: the pilot model's
  // flights are not smooth enough in the knots for the smoother's
  // Gauss-Newton step, and random moves need nothing but the score.
  SmoothParams step_params;
  StepSize step(step_params);
  std::mt19937 rng(in.settings.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const double max_bank = in.canopy.max_bank_rad;
  std::vector<BankSchedule> safe_improvements;  // in every wind of the check grid, oldest first
  if (current.safe()) safe_improvements.push_back(param.schedule(x));
  constexpr unsigned kStallEvaluations = 60;
  unsigned failures = 0;
  auto searchUntil = [&](unsigned evaluations) {
    for (; report.evaluations < evaluations; ++report.evaluations) {
      std::vector<double> trial = x;
      for (double& b : trial) b = std::clamp(b + step.sigma() * gauss(rng), -max_bank, max_bank);
      const RobustScore::Value v = (*score)(param.schedule(trial));
      if (v.total() < current.total()) {
        x = std::move(trial);
        current = v;
        step.success();
        refine();
        if (current.safe()) safe_improvements.push_back(param.schedule(x));
        failures = 0;
      } else {
        step.failure();
        // Stalled at the smallest step: start again from the best, at the first step size.
        if (++failures >= kStallEvaluations) {
          step = StepSize(step_params);
          failures = 0;
        }
      }
    }
  };

  // In rounds, each a share of the flights: the search, then acceptance of
  // its newest safe candidates, cheapest first. The winds acceptance fails
  // them in (between the search grid's winds, as a rule) join the search's
  // winds, and it goes on from where it was: the box's worst winds, found
  // one at a time, as a scenario approach to robust planning adds them
  // (Elsinore 045 deg/10 kt at 4kt,20deg: every candidate safe in the 25
  // winds of the search entered the Raceway at 040 deg 12 kt).
  constexpr unsigned kRounds = 4;
  constexpr size_t kAcceptanceTries = 3;
  for (unsigned round = 1; round <= kRounds; ++round) {
    searchUntil(in.settings.robust_evaluations * round / kRounds);
    std::vector<WindProfile> failed_in;
    for (size_t tried = 0; tried < kAcceptanceTries && !safe_improvements.empty(); ++tried) {
      const BankSchedule candidate = std::move(safe_improvements.back());
      safe_improvements.pop_back();
      if (accept(candidate, &failed_in)) return finish();
    }
    if (failed_in.empty()) continue;
    report.winds_added += static_cast<unsigned>(failed_in.size());
    for (WindProfile& w : failed_in) fine.addWind(std::move(w));
    safe_improvements.clear();  // safe in fewer winds than the search now flies
    if (score == &fine) current = fine(param.schedule(x));
    step = StepSize(step_params);
    failures = 0;
  }
  return finish();
}

}  // namespace dzbrief
