// dzbrief brief: the day's briefing sheets, one per wind condition.

#include <algorithm>
#include <cmath>
#include <thread>

#include <fmt/format.h>

#include "cli/commands.h"
#include "cli/request_flags.h"
#include "core/diagnostics.h"
#include "core/output_folder.h"
#include "core/progress.h"
#include "core/time.h"
#include "core/units.h"
#include "render/briefing_sheet.h"
#include "studies/briefing.h"

namespace dzbrief {

namespace {

const char* kDescription =
    "Plans and verifies a landing for each wind condition and writes, atomically:\n"
    "  DIR/<condition>.png   one briefing sheet per condition (A4 landscape, 150 dpi)\n"
    "  DIR/index.png         a contact sheet of all conditions\n"
    "  DIR/briefing.pdf      every sheet, one per page\n"
    "  DIR/summary.json      each condition's result and wind source\n"
    "  DIR/<condition>.kml, .gpx   the verified track for Google Earth / GPS units\n"
    "DIR may hold other files: brief removes only what an earlier brief wrote there\n"
    "(listed in DIR/.dzbrief-manifest.json) and never touches anything else.\n"
    "Without --winds or --forecast, the conditions are a grid of what-if winds.";

const char* kExits =
    "exit status of brief: 0 every condition has a verified plan; 1 some have no\n"
    "safe plan (their sheets say so); 2 bad input (nothing is written, and an\n"
    "earlier brief's files are removed); 3 internal error; 4 the machine";

/// --wind-grid FROM:TO:STEP@S1,S2,...UNIT.
std::vector<BriefingCondition> windGridFlag(const std::string& spec) {
  const std::string what = "--wind-grid";
  const auto at = spec.find('@');
  if (at == std::string::npos) throw InputError(what + ": \"" + spec + "\" must look like 0:315:45@5,10kt");
  const std::string d = spec.substr(0, at);
  const auto c1 = d.find(':'), c2 = d.rfind(':');
  if (c1 == std::string::npos || c1 == c2) throw InputError(what + ": directions must be FROM:TO:STEP, e.g. 0:315:45");
  const double from = parseNumber(what, d.substr(0, c1)), to = parseNumber(what, d.substr(c1 + 1, c2 - c1 - 1)),
               step = parseNumber(what, d.substr(c2 + 1));
  if (!(from >= 0 && to <= 360 && from <= to && step > 0))
    throw InputError(what + ": \"" + d + "\": need 0 <= FROM <= TO <= 360 and STEP > 0");
  // 0:360:45 reads naturally, and 360 is north again: a direction the grid
  // already has, modulo 360, is not planned twice.
  std::vector<double> dirs;
  for (double v = from; v <= to + 1e-9; v += step)
    if (std::none_of(dirs.begin(), dirs.end(),
                     [&](double had) { return std::abs(std::remainder(v - had, 360.0)) < 1e-9; }))
      dirs.push_back(v);
  if (dirs.size() > 72) throw InputError(what + ": more than 72 directions");
  const std::string speeds = spec.substr(at + 1);
  const size_t unit_pos = speeds.find_first_not_of("0123456789.,");
  if (unit_pos == std::string::npos) throw InputError(what + ": speeds need a unit, e.g. 5,10kt");
  if (unit_pos == 0 || speeds.find_first_of("0123456789.,", unit_pos) != std::string::npos)
    throw InputError(what + ": \"" + speeds + "\": speeds must be numbers of 0 or more, then one unit, e.g. 5,10kt");
  std::vector<double> values;
  for (const std::string& s : splitList(what, speeds.substr(0, unit_pos)))
    values.push_back(parseSpeed(what, s + speeds.substr(unit_pos)));
  if (values.size() > 10) throw InputError(what + ": give 1 to 10 speeds");
  return windGridConditions(dirs, values);
}

unsigned jobsFlag(const Args& args) {
  auto j = args.count("jobs");
  if (!j) return std::max(1u, std::thread::hardware_concurrency());
  if (*j < 1 || *j > 256) throw InputError("--jobs: must be from 1 to 256");
  return *j;
}

void printProgress(size_t done, size_t total, const BriefingCondition& c, const CheckedPlan& p) {
  const PlanOutcome& o = p.outcome;
  progress(fmt::format("[{}/{}] {}: {}", done, total, c.name,
                       o.verified() ? fmt::format("verified, cost {:.3f}, flight {:.0f} s", o.plan.cost, o.plan.flight_time_s)
                                  : "NO SAFE PLAN: " + o.reason));
  if (const std::string note = landingNote(o); !note.empty()) progress(fmt::format("  {}: {}", c.name, note));
  if (p.robust.requested)
    progress(fmt::format("  {}: {}", c.name,
                         p.robust.robust ? fmt::format("robust for {} (cost {:.3f} for the forecast alone)",
                                                       p.robust.spec.words(), p.robust.nominal_cost)
                                         : "NOT ROBUST for " + p.robust.spec.words()));
  if (p.checks_disagree)
    std::fprintf(stderr, "dzbrief: internal error: %s: the two safety checks disagree. %s\n", c.name.c_str(),
                 o.reason.c_str());
}

int runBrief(const Args& args) {
  const std::string site_path = args.required("site");
  const std::string out = args.required("out");
  // First, so that any failure below retracts an earlier brief's files.
  auto folder = outputFolderFlag(args, "brief");
  if ((args.has("winds") || args.has("forecast")) && args.has("wind-grid"))
    throw InputError("give --winds/--forecast or --wind-grid, not both");
  dateFromFlags(args);  // an impossible --date is refused before any work
  const unsigned jobs = jobsFlag(args);

  auto site = loadSiteForCommand(site_path);
  const std::string date = args.get("date").value_or(dateInZone(nowUtc(), site->time_zone));
  const std::vector<WindCondition> winds = windsFromFlags(*site, args);
  std::vector<BriefingCondition> conditions =
      winds.empty() ? windGridFlag(args.get("wind-grid").value_or("0:315:45@5,10kt")) : forecastConditions(winds);
  for (const BriefingCondition& c : conditions)
    for (const auto& warning : c.wind.warnings) std::fprintf(stderr, "dzbrief: %s: wind: %s\n", c.name.c_str(), warning.c_str());
  PlanRequest base = requestFromFlags(*site, args);
  // One search per condition by default (not the core count), so that the
  // same brief gives the same sheets on every machine.
  if (!args.has("threads")) base.settings.threads = 1;
  // A brief of forecasts plans for their own spread unless told otherwise:
  // the gusts, a METAR's direction range and the hours either side are the
  // day's own measure of how far the wind may be from the forecast, and a
  // least-effort plan grazes its limits (#18). A forecast without spread
  // costs nothing.
  if (!winds.empty() && !args.has("robust") && !site->planner_section.contains("robust"))
    base.settings.robust = parseRobustSpec("forecast");
  if (winds.empty() && base.settings.robust.pending() && args.has("robust"))
    throw InputError("--robust forecast: a grid of what-if winds has no forecast to take a spread from; give --winds "
                     "or --forecast, or a box such as --robust 4kt,20deg");

  const Briefing briefing = planBriefing(base, std::move(conditions), jobs, printProgress);
  folder->commit(briefingFiles(briefing, date, jobs));
  // The progress lines gave the first pass's costs; say which sheets show a cheaper plan than that.
  for (size_t i = 0; i < briefing.warm_started_from_cost.size(); ++i)
    if (const auto& first = briefing.warm_started_from_cost[i]) {
      // As many decimals as it takes for the two to differ ("0.422 (was 0.422)" said nothing), up to 6.
      const double now = briefing.plans[i].outcome.plan.cost;
      int decimals = 3;
      while (decimals < 6 && fmt::format("{:.{}f}", now, decimals) == fmt::format("{:.{}f}", *first, decimals)) ++decimals;
      progress(fmt::format("{}: cost {:.{}f} (was {:.{}f}), polished from a neighbouring condition's plan",
                           briefing.conditions[i].name, now, decimals, *first, decimals));
    }
  for (size_t i = 0; i < briefing.warm_start_withheld.size(); ++i)
    if (const std::string& why = briefing.warm_start_withheld[i]; !why.empty())
      std::fprintf(stderr,
                   "dzbrief: internal error: %s: a cheaper plan polished from a neighbouring condition's was withheld "
                   "(%s); the sheet shows the earlier plan, which passed both checks\n",
                   briefing.conditions[i].name.c_str(), why.c_str());
  const size_t n = briefing.conditions.size(), verified = briefing.verifiedCount();
  std::fprintf(stderr, "dzbrief: %zu of %zu conditions verified in %.1f s; sheets in %s\n", verified, n,
               briefing.wall_s, out.c_str());
  if (briefing.checksDisagree()) return kExitInternal;  // those sheets say NO SAFE PLAN, with both verdicts
  return verified == n ? kExitOk : kExitNoSafePlan;
}

}  // namespace

Subcommand declareBriefCommand(CLI::App& root) {
  CLI::App* app = addSubcommand(root, "brief", "The day's briefing sheets: dzbrief brief --site sites/elsinore.json --out DIR", kDescription, kExits);
  declareSiteFlag(*app);
  addValueFlag(*app, "out", "DIR", "The output folder (required; created if needed)", "Required");
  addValueFlag(*app, "wind-grid", "FROM:TO:STEP@S1,S2,...UNIT",
               "What-if winds: directions FROM..TO every STEP degrees at each speed\n"
               "(default 0:315:45@5,10kt: 8 directions x 2 speeds)",
               "Wind");
  declareForecastWindFlags(*app);
  declarePlannerFlags(*app);
  declareCanopyFlags(*app);
  addValueFlag(*app, "jobs", "N", "Conditions planned in parallel (default: the CPU count; the sheets do not depend on it)",
               "Planning");
  return {app, runBrief};
}

}  // namespace dzbrief
