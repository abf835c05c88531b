#include "pilot/wind_envelope.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <tuple>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "core/unit_words.h"
#include "core/units.h"
#include "pilot/pilot_model.h"

namespace dzbrief {

namespace {

/// A wind from `from_rad` at `speed_ms`; calm at or below kCalmWindMs (a
/// change of speed may take a level down to nothing, never below).
WindVector windAt(double from_rad, double speed_ms) {
  return speed_ms <= kCalmWindMs ? WindVector{} : WindVector::fromDirection(from_rad, speed_ms);
}

/// `heights` and the profile's own levels, sorted, those within 0.5 m of
/// another once.
std::vector<double> withLevelsOf(const WindProfile& wind, std::vector<double> heights) {
  for (const WindLevel& l : wind.levels()) heights.push_back(l.height_m);
  std::sort(heights.begin(), heights.end());
  heights.erase(std::unique(heights.begin(), heights.end(), [](double a, double b) { return std::abs(a - b) < 0.5; }),
                heights.end());
  return heights;
}

/// The profile at the given heights and at its own levels, each level's
/// speed changed by `change(height, speed)`.
template <typename Change>
WindProfile respeeded(const WindProfile& wind, const std::vector<double>& heights, Change change) {
  std::vector<WindLevel> levels;
  for (const double h : withLevelsOf(wind, heights)) {
    const WindVector w = wind.at(h);
    // A calm level has no direction of its own: it takes that of the
    // nearest level with a wind (windEnvelope gives air calm at every level
    // winds from every direction instead).
    WindVector dir = w;
    double nearest_m = INFINITY;
    if (w.isCalm())
      for (const WindLevel& l : wind.levels())
        if (!l.wind.isCalm() && std::abs(l.height_m - h) < nearest_m) {
          nearest_m = std::abs(l.height_m - h);
          dir = l.wind;
        }
    levels.push_back({h, windAt(dir.fromRad(), change(h, w.speed()))});
  }
  return WindProfile(levels);
}


/// Heights every 50 m from the ground to top_m: a change of speed linear in
/// height is not linear in the wind vector, which the profile interpolates.
std::vector<double> heightsTo(double top_m) {
  std::vector<double> heights;
  for (double h = 0.0; h < top_m; h += 50.0) heights.push_back(h);
  heights.push_back(top_m);
  return heights;
}

/// A wind of the envelope's grid: not flown yet, flown safe or unsafe, or
/// left out (the site lands the other way in it).
enum class Cell : char { kUnknown, kSafe, kUnsafe, kLeftOut };

/// Sets env's box: of the boxes of the grid (n steps each side) that hold the
/// forecast, the one of most winds with no unsafe flight in it (ties: the
/// squarer, then the more even about the forecast), each side reaching as
/// far as it can; then how far the forecast's direction alone reaches in
/// speed, and its speed alone in direction. `known(i, j)` is a wind's cell
/// so far; `fly(i, j)` flies it if need be. The candidates are tried best
/// first, the first whose winds all fly safely winning; a candidate's winds
/// already known unsafe are looked at first, then those nearest the
/// forecast, so that few new flights are needed.
template <typename Known, typename Fly>
void setLargestSafeBox(WindEnvelope& env, int n, Known known, Fly fly) {
  struct Box {
    int s_lo, s_hi, d_lo, d_hi;
    std::tuple<int, int, int> rank;  // winds, squareness, -unevenness
  };
  std::vector<Box> boxes;
  for (int s_lo = -n; s_lo <= 0; ++s_lo)
    for (int s_hi = 0; s_hi <= n; ++s_hi)
      for (int d_lo = -n; d_lo <= 0; ++d_lo)
        for (int d_hi = 0; d_hi <= n; ++d_hi)
          boxes.push_back({s_lo, s_hi, d_lo, d_hi,
                           {(s_hi - s_lo + 1) * (d_hi - d_lo + 1), std::min(s_hi - s_lo, d_hi - d_lo),
                            -(std::abs(s_lo + s_hi) + std::abs(d_lo + d_hi))}});
  std::stable_sort(boxes.begin(), boxes.end(), [](const Box& a, const Box& b) { return a.rank > b.rank; });
  for (const Box& b : boxes) {
    std::vector<std::pair<int, int>> winds;
    bool known_unsafe = false;
    for (int i = b.s_lo; i <= b.s_hi && !known_unsafe; ++i)
      for (int j = b.d_lo; j <= b.d_hi; ++j) {
        if (known(i, j) == Cell::kUnsafe) known_unsafe = true;
        if (known(i, j) == Cell::kUnknown) winds.emplace_back(i, j);
      }
    if (known_unsafe) continue;
    std::stable_sort(winds.begin(), winds.end(), [](const auto& a, const auto& b) {
      return std::max(std::abs(a.first), std::abs(a.second)) < std::max(std::abs(b.first), std::abs(b.second));
    });
    if (std::any_of(winds.begin(), winds.end(), [&](const auto& w) { return fly(w.first, w.second) == Cell::kUnsafe; }))
      continue;
    env.speed_steps_lo = b.s_lo;
    env.speed_steps_hi = b.s_hi;
    env.direction_steps_lo = b.d_lo;
    env.direction_steps_hi = b.d_hi;
    break;
  }
  // The forecast's direction alone may take a wider range of speeds than
  // the box (a METAR's 280 deg at 6-18 kt, beside a box of 270-290 deg at
  // 6-14 kt), and its speed a wider range of directions; a robust plan's
  // box is often that narrow, so the sheet gives them too.
  auto reach = [&](int& lo, int& hi, bool speeds) {
    auto safe = [&](int k) { return (speeds ? fly(k, 0) : fly(0, k)) != Cell::kUnsafe; };
    for (lo = 0; lo > -n && safe(lo - 1);) --lo;
    for (hi = 0; hi < n && safe(hi + 1);) ++hi;
  };
  reach(env.speed_steps_alone_lo, env.speed_steps_alone_hi, true);
  reach(env.direction_steps_alone_lo, env.direction_steps_alone_hi, false);
}

}  // namespace

WindProfile perturbedWind(const WindProfile& wind, double turn_rad, double offset_ms) {
  auto perturb = [&](const WindVector& w) { return windAt(w.fromRad() + turn_rad, w.speed() + offset_ms); };
  if (wind.isConstant()) return WindProfile(perturb(wind.surface()));
  std::vector<WindLevel> levels = wind.levels();
  for (WindLevel& l : levels) l.wind = perturb(l.wind);
  return WindProfile(levels);
}

WindProfile shearedWind(const WindProfile& wind, double shear_ms, double top_m) {
  return respeeded(wind, heightsTo(top_m), [&](double h, double speed) {
    return speed + shear_ms * (2.0 * std::min(h, top_m) / top_m - 1.0);
  });
}

WindProfile addedShear(const WindProfile& wind, double from_rad, double ground_ms, double top_ms, double top_m) {
  std::vector<WindLevel> levels;
  for (const double h : withLevelsOf(wind, heightsTo(top_m))) {
    const double f = std::min(h, top_m) / top_m;
    const WindVector w = wind.at(h), extra = WindVector::fromDirection(from_rad, ground_ms + f * (top_ms - ground_ms));
    levels.push_back({h, {w.north + extra.north, w.east + extra.east}});
  }
  return WindProfile(levels);
}

WindProfile gustedWind(const WindProfile& wind, double factor, double below_m) {
  constexpr double kTransitionM = 10.0;
  return respeeded(wind, {0.0, below_m, below_m + kTransitionM},
                   [&](double h, double speed) { return h <= below_m ? speed * factor : speed; });
}

WindProfile addedWind(const WindProfile& wind, double from_rad, double speed_ms) {
  const WindVector extra = WindVector::fromDirection(from_rad, speed_ms);
  std::vector<WindLevel> levels = wind.levels();
  for (WindLevel& l : levels) l.wind = {l.wind.north + extra.north, l.wind.east + extra.east};
  return WindProfile(levels);
}

bool landsOnFinal(const Site& site, const WindProfile& w, double final_rad) {
  if (site.final_approach.landing_headings_rad.empty()) return true;
  const WindVector surface = w.surface();
  if (std::abs(wrapPi(site.final_approach.finalHeading(surface) - final_rad)) > 1e-9) return false;
  if (surface.isCalm()) return true;
  const WindOnFinal on_final = windOnFinal(final_rad, surface.fromRad(), surface.speed());
  return !on_final.tailwind && on_final.crosswind_ms <= site.landing_rules.max_crosswind_ms;
}

bool WindEnvelope::calm() const { return speed_kt <= msToKnots(kCalmWindMs); }

bool WindEnvelope::stressesSafe() const {
  return std::all_of(stresses.begin(), stresses.end(), [](const StressFlight& s) { return s.safe; });
}

std::string WindEnvelope::stressWords() const {
  if (stresses.empty()) return "";
  std::vector<const StressFlight*> left;
  for (const StressFlight& s : stresses)
    if (s.left_out) left.push_back(&s);
  // A brief of one forecast has no other sheet to point to.
  const std::string other_direction =
      left.empty()       ? ""
      : left.size() == 1 ? fmt::format(" In {}, the site's rules land on another direction, which needs a plan of its "
                                       "own.",
                                       left.front()->what)
                         : fmt::format(" {} of the {} winds that change with height are left out: in them the "
                                       "site's rules land on another direction, which needs a plan of its own.",
                                       left.size(), stresses.size());
  for (const StressFlight& s : stresses)
    if (!s.safe) return fmt::format("Not safe in {}: {}.{}", s.what, ruleWords(s.failure), other_direction);
  const std::string shear = speedWords(knotsToMs(shear_kt));
  if (stresses_any_direction)
    return fmt::format("Also safe in a wind from any direction (every 30\u00b0) that rises from calm at the ground to "
                       "{} at the opening, or falls from {} at the ground to calm at the opening.{}",
                       shear, shear, other_direction);
  return fmt::format("Also safe in a shear of \u00b1{} between the opening and the ground, and with the wind below the "
                     "hand-over {:.1f} or {:.2f} times the forecast's.{}",
                     shear, gust_factor, 1.0 / gust_factor, other_direction);
}

double WindEnvelope::fromAt(int steps) const { return std::fmod(from_deg + steps * direction_step_deg + 360.0, 360.0); }
double WindEnvelope::speedAt(int steps) const { return std::max(0.0, speed_kt + steps * speed_step_kt); }
double WindEnvelope::fromLo() const { return fromAt(direction_steps_lo); }
double WindEnvelope::fromHi() const { return fromAt(direction_steps_hi); }
double WindEnvelope::speedLo() const { return speedAt(speed_steps_lo); }
double WindEnvelope::speedHi() const { return speedAt(speed_steps_hi); }

std::string ruleWords(const SafetyViolation& v) {
  switch (v.rule) {
    case SafetyRule::kTouchdown: return "it touches down outside the landing area's margin";
    case SafetyRule::kNoTouchdown: return "it does not reach the ground";
    case SafetyRule::kVolume: return "it enters no-fly volume " + v.detail;
    case SafetyRule::kWorkspace: return "it leaves the site's airspace";
    case SafetyRule::kFinalHeading: return "it is off the final heading below the final height";
    case SafetyRule::kFinalBank: return "it banks too much on final";
    case SafetyRule::kLowBank: return "it banks more than the site allows low down";
    case SafetyRule::kHandoverHeading: return "it reaches the hand-over too far off the final heading";
    case SafetyRule::kBankLimit: return "it needs more bank than the canopy has";
    case SafetyRule::kCrosswind: return "the crosswind on the final is over the site's limit";
    case SafetyRule::kModel:
    case SafetyRule::kMalformed: return "the flight model does not follow it";
  }
  return safetyRuleName(v.rule);
}

std::string WindEnvelope::words() const {
  if (!computed) return "";
  std::string beyond;
  if (failed)
    beyond = fmt::format("; at {:03.0f}\u00b0 {:.0f} kt {}", failure_from_deg, failure_speed_kt, ruleWords(failure));
  // As the robust check says it (RobustReport::words).
  const std::string others =
      left_out == 0 ? ""
                    : fmt::format(" {} winds of the grid are left out: in them the site's rules land on another "
                                  "direction, which needs a plan of its own, or not at all.",
                                  left_out);
  if (level < 0)
    return fmt::format("NOT SAFE even in the planned wind when flown by following the track (pilot model){}.{}", beyond,
                       others);
  if (calm() && speed_steps_hi == 0)
    return fmt::format("Safe only in calm air (pilot model following the track): a wind of {:.0f} kt already fails{}.{}",
                       speed_step_kt, beyond, others);
  if (calm())
    return fmt::format("Safe in calm air and in winds of up to {:.0f} kt from any direction (pilot model following the "
                       "track, {} flights){}.{}",
                       speedHi(), flights, failed ? beyond : "; the whole grid is safe", others);
  if (speed_steps_lo == 0 && speed_steps_hi == 0 && direction_steps_lo == 0 && direction_steps_hi == 0)
    return fmt::format("Safe only for the planned wind (pilot model following the track): {:.0f} kt or {:.0f}\u00b0 off "
                       "it already fails{}.{}",
                       speed_step_kt, direction_step_deg, beyond, others);
  const std::string from = direction_steps_lo == direction_steps_hi
                               ? fmt::format("{:03.0f}\u00b0 only", fromLo())
                               : fmt::format("{:03.0f}\u2013{:03.0f}\u00b0", fromLo(), fromHi());
  const std::string speeds = speedLo() == speedHi()
                                 ? fmt::format("{:.0f} kt only", speedLo())
                                 : fmt::format("{:.0f}\u2013{:.0f} kt", speedLo(), speedHi());
  std::vector<std::string> alone;
  if (speed_steps_alone_lo < speed_steps_lo || speed_steps_alone_hi > speed_steps_hi)
    alone.push_back(fmt::format("from {:03.0f}\u00b0 at {:.0f}\u2013{:.0f} kt", from_deg, speedAt(speed_steps_alone_lo),
                                speedAt(speed_steps_alone_hi)));
  if (direction_steps_alone_lo < direction_steps_lo || direction_steps_alone_hi > direction_steps_hi)
    alone.push_back(fmt::format("at {:.0f} kt from {:03.0f}\u2013{:03.0f}\u00b0", speed_kt,
                                fromAt(direction_steps_alone_lo), fromAt(direction_steps_alone_hi)));
  const std::string also = alone.empty() ? "" : fmt::format("; also {}", fmt::join(alone, " and "));
  return fmt::format("Safe for winds from {} at {}{} (pilot model following the track, {} flights){}.{}", from, speeds,
                     also, flights, failed ? beyond : "; the whole grid is safe", others);
}

std::vector<TrackRow> pilotTrack(const PlanRequest& in, const std::vector<FlightSample>& plan, const WindProfile& wind,
                                 double final_heading_rad) {
  std::vector<TrackRow> rows;
  for (const FlightSample& s : flyLikeAPilot(plan, in.wind, CanopyModel(in.canopy), wind, in.site->final_approach, final_heading_rad))
    rows.push_back({s.t, s.state.north, s.state.east, s.state.h, s.state.heading, s.bank});
  return rows;
}

IndependentVerdict judgePilotFlight(const PlanRequest& in, const std::vector<FlightSample>& plan, const WindProfile& wind) {
  // The pilot lands into the wind they find, on the site's allowed direction nearest it.
  return checkTrackIndependently(*in.site, in.canopy, wind,
                                 pilotTrack(in, plan, wind, in.site->final_approach.finalHeading(wind.surface())));
}

WindEnvelope windEnvelope(const PlanRequest& in, const PlanOutcome& o, const EnvelopeGrid& grid) {
  const auto t0 = std::chrono::steady_clock::now();
  WindEnvelope env;
  if (!o.verified()) return env;
  env.computed = true;
  const WindVector surface = in.wind.surface();
  env.from_deg = surface.isCalm() ? 0.0 : headingDeg(surface.fromRad());
  env.speed_kt = msToKnots(surface.speed());
  env.speed_step_kt = grid.speed_step_kt;
  env.direction_step_deg = grid.direction_step_deg;
  const double final_rad = in.site->final_approach.finalHeading(surface);
  // Each wind of the grid is flown at most once (a flight of the pilot model
  // and the independent check is the envelope's whole cost). A wind the
  // site lands the other way in is left out: it neither bounds the box nor
  // counts as flown.
  const int n = std::max(grid.levels, 0);
  const int side = 2 * n + 1;
  std::vector<Cell> cells(static_cast<size_t>(side * side), Cell::kUnknown);
  auto at = [&](int i, int j) -> Cell& { return cells[static_cast<size_t>((i + n) * side + (j + n))]; };
  struct Failure {
    int ring;
    SafetyViolation rule;
    double from_deg, speed_kt;
  };
  std::optional<Failure> nearest_failure;  // the unsafe flight nearest the forecast
  // One wind off the forecast, `ring` steps out: left out, or flown and judged.
  auto judge = [&](const WindProfile& wind, int ring) {
    if (ring > 0 && !landsOnFinal(*in.site, wind, final_rad)) {
      ++env.left_out;
      return Cell::kLeftOut;
    }
    ++env.flights;
    const IndependentVerdict v = judgePilotFlight(in, o.plan.samples, wind);
    if (v.verified) return Cell::kSafe;
    if (v.failure && (!nearest_failure || ring < nearest_failure->ring)) {
      const WindVector w = wind.surface();
      nearest_failure = Failure{ring, *v.failure, w.isCalm() ? 0.0 : headingDeg(w.fromRad()), msToKnots(w.speed())};
    }
    return Cell::kUnsafe;
  };
  auto fly = [&](int i, int j) {
    Cell& c = at(i, j);
    if (c == Cell::kUnknown)
      c = judge(perturbedWind(in.wind, degToRad(j * grid.direction_step_deg), knotsToMs(i * grid.speed_step_kt)),
                std::max(std::abs(i), std::abs(j)));
    return c;
  };
  env.level = n;
  if (env.calm()) {
    // A calm forecast has no direction to turn or wind to strengthen: the
    // winds off it add a wind from every direction (every 30 deg), step by
    // step in speed, to every level, up to the first step with an unsafe
    // flight. (Turning calm air would give winds from north only.)
    for (int k = 0; k <= n && env.level >= k; ++k)
      for (int d = 0; d < (k == 0 ? 1 : 12); ++d) {
        const WindProfile wind = k == 0 ? in.wind : addedWind(in.wind, degToRad(30.0 * d), knotsToMs(k * grid.speed_step_kt));
        if (judge(wind, k) == Cell::kUnsafe) env.level = std::min(env.level, k - 1);
      }
    env.speed_steps_hi = env.speed_steps_alone_hi = std::max(env.level, 0);
  } else {
    // The largest square box, ring by ring (level k: the larger of a wind's
    // two offsets is k steps) to the first ring with an unsafe flight.
    for (int k = 0; k <= n && env.level >= k; ++k)
      for (int i = -k; i <= k; ++i)
        for (int j = -k; j <= k; ++j)
          if (std::max(std::abs(i), std::abs(j)) == k && fly(i, j) == Cell::kUnsafe) env.level = std::min(env.level, k - 1);
    if (env.level >= 0) setLargestSafeBox(env, n, at, fly);
  }
  if (nearest_failure) {
    env.failed = true;
    env.failure = nearest_failure->rule;
    env.failure_from_deg = nearest_failure->from_deg;
    env.failure_speed_kt = nearest_failure->speed_kt;
  }
  // Winds that change with height: a shear each way over the whole descent,
  // a gust and a lull below the hand-over.
  const double top_m = o.plan.samples.front().state.h;
  const double handover_m = in.site->final_approach.handover_m;
  env.shear_kt = grid.shear_kt;
  env.gust_factor = grid.gust_factor;
  const double shear_ms = knotsToMs(grid.shear_kt);
  const std::string shear = speedWords(shear_ms);
  const std::string below = fmt::format("the wind below the hand-over ({:.0f} ft)", metresToFeet(handover_m));
  // Each `what` follows "Not safe in ": it names the wind without a colon.
  std::vector<std::pair<std::string, WindProfile>> stresses;
  env.stresses_any_direction = in.wind.maxSpeed() <= kCalmWindMs;
  if (env.stresses_any_direction) {
    // Still air has no direction to shear, and a gust of it is still air: a
    // wind from every 30 degrees that grows with height, and one that fades.
    for (int deg = 0; deg < 360; deg += 30)
      stresses.push_back({fmt::format("a wind from {:03d}\u00b0 that rises from calm at the ground to {} at the opening",
                                      deg, shear),
                          addedShear(in.wind, degToRad(deg), 0.0, shear_ms, top_m)});
    for (int deg = 0; deg < 360; deg += 30)
      stresses.push_back({fmt::format("a wind from {:03d}\u00b0 that falls from {} at the ground to calm at the opening",
                                      deg, shear),
                          addedShear(in.wind, degToRad(deg), shear_ms, 0.0, top_m)});
  } else {
    stresses = {{"a wind " + shear + " stronger at the opening and as much weaker at the ground",
                 shearedWind(in.wind, shear_ms, top_m)},
                {"a wind " + shear + " weaker at the opening and as much stronger at the ground",
                 shearedWind(in.wind, -shear_ms, top_m)},
                {fmt::format("a gust to {:.1f} times {}", grid.gust_factor, below),
                 gustedWind(in.wind, grid.gust_factor, handover_m)},
                {fmt::format("a lull to {:.2f} times {}", 1.0 / grid.gust_factor, below),
                 gustedWind(in.wind, 1.0 / grid.gust_factor, handover_m)}};
  }
  for (const auto& [what, wind] : stresses) {
    if (!landsOnFinal(*in.site, wind, final_rad)) {
      env.stresses.push_back({what, true, true, {SafetyRule::kModel, 0, 0, 0, 0, {}}});
      continue;
    }
    ++env.flights;
    const IndependentVerdict v = judgePilotFlight(in, o.plan.samples, wind);
    StressFlight s{what, v.verified, false, {SafetyRule::kModel, 0, 0, 0, 0, {}}};
    if (!v.verified && v.failure) s.failure = *v.failure;
    env.stresses.push_back(std::move(s));
  }
  env.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return env;
}

}  // namespace dzbrief
