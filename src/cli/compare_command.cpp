// dzbrief compare: a FlySight canopy flight against the planner, with the
// relative optimality gap (ROG) of Fainkich et al., Sec. VI.

#include <cmath>
#include <cstdio>
#include <filesystem>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/request_flags.h"
#include "core/diagnostics.h"
#include "core/json_reader.h"
#include "core/output_folder.h"
#include "core/progress.h"
#include "core/units.h"
#include "output/plan_files.h"
#include "studies/flight_comparison.h"

namespace dzbrief {

namespace {

const char* kDescription =
    "Reads a FlySight 1 or 2 track, finds the canopy flight, estimates the wind\n"
    "(least squares: ground velocity = air velocity + wind), the airspeed, the glide\n"
    "ratio and the pilot's bank from the turn rate, and plans from the same opening\n"
    "state and wind (best of 10 seeded runs, as in the paper). Writes\n"
    "DIR/summary.json, DIR/rog.csv and DIR/compare.png.";

const char* kExits = "exit status of compare: 0 written, with a verified plan; 1 no safe plan; 2 bad input";

nlohmann::json comparisonSummary(const FlightComparison& c, const ComparisonSetup& setup, const std::string& track_path,
                                 const Args& args) {
  using nlohmann::json;
  const WindVector w = c.human.wind;
  const bool ok = c.best.outcome.verified();
  json s = {
      {"track", track_path},
      {"format", c.track.format},
      {"site", args.get("site").value_or("")},
      {"canopy_phase",
       {{"had_freefall", c.phase.had_freefall},
        {"deploy_time_s", c.track.points[c.phase.deploy].t},
        {"land_time_s", c.track.points[c.phase.land].t},
        {"duration_s", c.track.points[c.phase.land].t - c.track.points[c.phase.deploy].t},
        {"deploy_height_m", c.human.h.front()},
        {"track_start_utc", c.track.start_time}}},
      {"wind_from_deg", headingDeg(w.fromRad())},
      {"wind_speed_ms", w.speed()},
      {"wind_speed_kt", msToKnots(w.speed())},
      {"estimated_airspeed_ms", c.human.airspeed_ms},
      {"estimated_glide_ratio", c.human.glide_ratio},
      {"planned_with", {{"airspeed_ms", c.request.canopy.airspeed_ms}, {"glide_ratio", c.request.canopy.glide_ratio}}},
      {"human_cost", c.human_cost},
      {"algorithm_cost", ok ? json(c.best.outcome.plan.cost) : json(nullptr)},
      {"rog_final", ok ? json(c.finalRog()) : json(nullptr)},
      {"best_seed", c.request.settings.seed},
      {"runs", setup.runs},
      {"verified", ok},
      {"dropped_rows", c.track.dropped_rows},
      {"warnings", c.track.droppedRowNotes()},
  };
  if (!ok) s["reason"] = c.best.outcome.reason;
  if (ok) s["independent_check"] = independentSummary(c.best.independent);
  return s;
}

std::string rogCsv(const FlightComparison& c) {
  std::string csv = "tau,human_cost,algorithm_cost,rog\n";
  for (size_t i = 0; i < c.tau.size(); ++i)
    csv += fmt::format("{:.2f},{:.6f},{:.6f},{:.6f}\n", c.tau[i], c.human_cost_at[i], c.planner_cost_at[i], c.rog[i]);
  return csv;
}

int runCompare(const Args& args) {
  const std::string track_path = args.required("track");
  const std::string out = args.required("out");
  ComparisonSetup setup;
  setup.budget_s = args.number("time").value_or(2.0);
  if (!(setup.budget_s > 0 && setup.budget_s <= 600)) throw InputError("--time: must be in (0, 600] seconds");
  setup.first_seed = args.count("seed").value_or(1);
  setup.estimated_canopy = args.has("estimated");
  std::unique_ptr<Site> site;
  if (auto s = args.get("site")) site = loadSiteForCommand(*s);
  auto folder = outputFolderFlag(args, "compare");

  const FlightComparison c =
      compareFlight(track_path, std::move(site), setup, [&](unsigned k, unsigned seed, const PlanOutcome& o) {
        progress(fmt::format("[{}/{}] seed {}: {}", k, setup.runs, seed,
                             o.verified() ? fmt::format("cost {:.3f}", o.plan.cost) : o.reason));
      });
  if (c.best.checks_disagree) {
    std::fprintf(stderr, "dzbrief: internal error: the two safety checks disagree. %s\n", c.best.outcome.reason.c_str());
    return kExitInternal;
  }
  const std::vector<std::string> dropped = c.track.droppedRowNotes();
  for (const auto& n : dropped) std::fprintf(stderr, "dzbrief: %s: %s\n", track_path.c_str(), n.c_str());
  const WindVector w = c.human.wind;
  const bool ok = c.best.outcome.verified();
  const std::string cost = ok ? fmt::format("{:.3f}", c.best.outcome.plan.cost) : "-";
  const std::string rog = ok ? fmt::format("{:.3f}", c.finalRog()) : "-";
  const std::string title =
      fmt::format("{}: human {:.2f} vs planner {} rad\u00b2 s, ROG {}   (wind from {:03.0f}\u00b0 at {:.1f} m/s)",
                  std::filesystem::path(track_path).filename().string(), c.human_cost, cost, rog,
                  headingDeg(w.fromRad()), w.speed());
  std::string warning;
  for (const auto& n : dropped) warning += (warning.empty() ? "Track: " : "; ") + n;
  folder->commit({{"summary.json", jsonFileText(comparisonSummary(c, setup, track_path, args))},
                 {"rog.csv", rogCsv(c)},
                 {"compare.png", comparisonPng(comparisonFigure(c, title, warning))}});
  std::fprintf(stderr, "dzbrief: wind from %03.0f at %.1f m/s; human cost %.3f; planner %s; ROG %s\n",
               headingDeg(w.fromRad()), w.speed(), c.human_cost, ok ? cost.c_str() : "none", rog.c_str());
  return ok ? kExitOk : kExitNoSafePlan;
}

}  // namespace

Subcommand declareCompareCommand(CLI::App& root) {
  CLI::App* app = addSubcommand(root, "compare", "A FlySight canopy flight against the planner (cost and ROG)", kDescription, kExits);
  addValueFlag(*app, "track", "FILE", "The FlySight track, e.g. TRACK.CSV (required)", "Required");
  addValueFlag(*app, "out", "DIR", "The output folder (required; created if needed)", "Required");
  addValueFlag(*app, "site", "SITE.json",
               "Plan at a site (its volumes and landing area); without it the landing\n"
               "area is a 100 m square around the actual landing",
               "Planning");
  addValueFlag(*app, "seed", "N", "First of the 10 seeds (default 1)", "Planning");
  addValueFlag(*app, "time", "SECONDS", "Budget per run (default 2)", "Planning");
  app->add_flag("--estimated", "Plan with the estimated airspeed and glide instead of the paper's V = 15 m/s, L/D = 3")
      ->group("Planning");
  return {app, runCompare};
}

}  // namespace dzbrief
