#include "planner/plan_request.h"

#include <cmath>
#include <optional>
#include <regex>

#include <fmt/format.h>

#include "core/json_reader.h"
#include "core/units.h"

namespace dzbrief {

const char* methodName(Method method) {
  switch (method) {
    case Method::kSstSmooth:
      return "sst-smooth";
    case Method::kSstGate:
      return "sst-gate";
    case Method::kSst:
      return "sst";
  }
  return "?";
}

std::optional<Method> methodNamed(const std::string& name) {
  for (Method m : kAllMethods)
    if (name == methodName(m)) return m;
  return std::nullopt;
}

std::string methodNames() { return "sst-smooth, sst-gate or sst"; }

std::string RobustSpec::text() const {
  if (pending()) return "forecast";
  if (empty()) return "";
  return fmt::format("{:g}kt,{:g}deg", speed_kt, direction_deg);
}

std::string RobustSpec::words() const {
  if (pending()) return "the forecast's spread";
  const std::string speed = fmt::format("\u00b1{:g} kt ({:.1f} m/s)", speed_kt, knotsToMs(speed_kt));
  const std::string direction = fmt::format("\u00b1{:g}\u00b0", direction_deg);
  const std::string origin = from_forecast ? " (the forecast's spread)" : "";
  if (direction_deg <= 0.0) return speed + origin;
  if (speed_kt <= 0.0) return direction + origin;
  return speed + " and " + direction + origin;
}

RobustSpec parseRobustSpec(const std::string& text) {
  RobustSpec spec;
  if (text == "none" || text == "0") return spec;
  if (text == "forecast") {
    spec.from_forecast = true;
    return spec;
  }
  // Two short tokens with units: a regular expression says it more plainly than a hand-written scanner.
  static const std::regex part(R"(\s*([0-9]+(?:\.[0-9]+)?)\s*(kt|deg)\s*)");
  bool speed = false, direction = false;
  size_t from = 0;
  while (from <= text.size()) {
    const size_t comma = text.find(',', from);
    const std::string piece = text.substr(from, comma == std::string::npos ? std::string::npos : comma - from);
    std::smatch m;
    if (!std::regex_match(piece, m, part))
      throw InputError(fmt::format("\"{}\": expected a speed and a direction spread such as \"4kt,20deg\" "
                                   "(±4 kt, ±20°), either alone, \"forecast\" (its own spread) or \"none\"",
                                   text));
    const double v = std::stod(m[1]);
    bool& seen = m[2] == "kt" ? speed : direction;
    if (seen) throw InputError(fmt::format("\"{}\": {} is given twice", text, m[2] == "kt" ? "the speed" : "the direction"));
    seen = true;
    (m[2] == "kt" ? spec.speed_kt : spec.direction_deg) = v;
    if (comma == std::string::npos) break;
    from = comma + 1;
  }
  // "0kt,0deg" used to be taken quietly as the forecast alone, which a user
  // who meant a box would not notice on the sheet.
  if (spec.speed_kt <= 0.0 && spec.direction_deg <= 0.0)
    throw InputError(fmt::format("\"{}\": a box of no width is the forecast alone; give \"none\" for that, or a "
                                 "spread such as \"4kt,20deg\" (±4 kt, ±20°)",
                                 text));
  if (spec.speed_kt > kMaxRobustSpeedKt)
    throw InputError(fmt::format("\"{}\": a speed spread of {:g} kt is more than {:g} kt; no pattern is flown that way",
                                 text, spec.speed_kt, kMaxRobustSpeedKt));
  if (spec.direction_deg > kMaxRobustDirectionDeg)
    throw InputError(fmt::format("\"{}\": a direction spread of {:g} deg is more than {:g} deg", text, spec.direction_deg,
                                 kMaxRobustDirectionDeg));
  return spec;
}

PlannerSettings readPlannerSettings(const nlohmann::json& section, DiagnosticList& diags) {
  PlannerSettings s;
  if (section.is_null()) return s;
  JsonObject p(section, "planner", diags);
  if (!p.valid()) return s;
  if (auto v = p.string("method")) {
    if (auto m = methodNamed(*v))
      s.method = *m;
    else
      diags.error("\"planner.method\": unknown method \"" + *v + "\" (use " + methodNames() + ")");
  }
  const std::optional<double> time_s = p.number("time_s");
  const std::optional<unsigned> iterations = p.count("iterations");
  if (time_s) s.time_s = *time_s;
  if (iterations) s.iterations = *iterations;
  if (time_s && iterations)
    diags.error("\"planner\": give \"time_s\" or \"iterations\", not both (iterations give the same plan on every "
                "machine; a time budget's plan depends on the machine's speed and load)");
  if (auto v = p.count("seed")) s.seed = *v;
  if (auto v = p.number("step_s")) s.step_s = *v;
  if (auto v = p.count("min_steps")) s.min_steps = *v;
  if (auto v = p.count("max_steps")) s.max_steps = *v;
  if (auto v = p.length("selection_radius")) s.selection_radius_m = *v;
  if (auto v = p.length("pruning_radius")) s.pruning_radius_m = *v;
  if (auto v = p.count("polish_evaluations")) s.polish_evaluations = *v;
  if (auto v = p.count("sst_round_iterations")) s.sst_round_iterations = *v;
  if (auto v = p.number("goal_bias")) s.goal_bias = *v;
  if (auto v = p.boolean("prune")) s.prune = *v;
  if (auto v = p.count("max_witnesses")) s.max_witnesses = *v;
  if (auto v = p.string("robust")) {
    try {
      s.robust = parseRobustSpec(*v);
    } catch (const InputError& e) {
      diags.error(std::string("\"planner.robust\": ") + e.what());
    }
  }
  if (auto v = p.count("robust_evaluations")) s.robust_evaluations = *v;
  p.rejectUnknownKeys();
  if (!(s.time_s > 0.0 && s.time_s <= 3600.0)) diags.error("\"planner.time_s\" must be more than 0 and at most 3600");
  if (!(s.step_s > 0.0 && s.step_s <= 10.0)) diags.error("\"planner.step_s\" must be in (0, 10]");
  if (!(s.goal_bias >= 0.0 && s.goal_bias < 1.0)) diags.error("\"planner.goal_bias\" must be in [0, 1)");
  if (s.polish_evaluations == 0) diags.error("\"planner.polish_evaluations\" must be at least 1");
  if (s.sst_round_iterations == 0) diags.error("\"planner.sst_round_iterations\" must be at least 1");
  if (!(s.min_steps >= 1 && s.min_steps <= s.max_steps)) diags.error("\"planner\": need 1 <= min_steps <= max_steps");
  return s;
}

PlanRequest PlanRequest::forSite(const Site& site) {
  PlanRequest r;
  r.site = &site;
  r.canopy = site.canopy;
  DiagnosticList diags(site.file);
  r.settings = readPlannerSettings(site.planner_section, diags);
  if (diags.hasErrors()) throw InputError(diags);
  r.setWind(site.wind);
  return r;
}

void PlanRequest::setWind(const WindProfile& w, const SurfaceWindSpread& spread) {
  wind = w;
  surface_spread = spread;
  if (!opening_given_) start = site->openingState(wind);
}

void PlanRequest::setOpening(const FlightState& opening) {
  start = opening;
  opening_given_ = true;
}

}  // namespace dzbrief
