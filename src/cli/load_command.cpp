// dzbrief load: a whole load planned together, every canopy kept apart.

#include <fmt/format.h>

#include "cli/commands.h"
#include "cli/request_flags.h"
#include "core/diagnostics.h"
#include "core/output_folder.h"
#include "core/progress.h"
#include "core/time.h"
#include "load/load_file.h"
#include "studies/load_files.h"
#include "studies/load_planning.h"

namespace dzbrief {

namespace {

const char* kDescription =
    "Plans every canopy of a load (loads/NAME.json; see loads/README.md) from its\n"
    "opening to a touchdown, in landing order, each one kept apart from those\n"
    "planned before it by the site's separation rule (its \"load\" section); a\n"
    "jumper left without a plan is planned first in another order. It then\n"
    "checks every plan with both verifiers and every pair every 0.1 s. Writes,\n"
    "atomically:\n"
    "  DIR/load.png          every track on one sheet, marks every 30 s, landing order\n"
    "  DIR/summary.json      the separation rule, each jumper's verdicts, the pairs' minima\n"
    "  DIR/NN-NAME/plan.csv  each jumper's track, t_s on the load's clock (0: first opening)\n"
    "  DIR/NN-NAME/plan.kml, plan.gpx, sheet.png   the same for Google Earth, GPS units, the pilot\n"
    "DIR may hold other files: load removes only what an earlier load wrote there.";

const char* kExits =
    "exit status of load: 0 every jumper has a verified plan and every pair kept\n"
    "apart; 1 not (the sheet and summary.json say what to change); 2 bad input\n"
    "(nothing is written); 3 internal error; 4 the machine";

void printProgress(size_t done, size_t total, const LoadJumperPlan& j, unsigned pass) {
  const PlanOutcome& o = j.plan.outcome;
  progress(fmt::format("[{}{}/{}] {} (exit {}, opens at {:.0f} s, {:.0f} ft): {}",
                       pass ? fmt::format("another order {}: ", pass) : "", done, total, j.jumper.name,
                       j.jumper.exit_index + 1, j.jumper.opening_clock_s, metresToFeet(j.jumper.opening.h),
                       o.verified() ? fmt::format("verified, cost {:.3f}, lands at {:.0f} s", o.plan.cost,
                                                  j.touchdown_clock_s)
                                    : "no separated plan: " + o.reason));
}

int runLoad(const Args& args) {
  const std::string site_path = args.required("site");
  const std::string load_path = args.required("load");
  const std::string out = args.required("out");
  auto folder = outputFolderFlag(args, "load");
  if (args.has("robust"))
    throw InputError("--robust: a load is planned for the forecast alone (each jumper's wind envelope against the "
                     "others is not built yet); leave --robust out, or plan one jumper with dzbrief plan --robust");
  dateFromFlags(args);
  auto site = loadSiteForCommand(site_path);
  const LoadSpec spec = loadLoadFile(load_path, *site);
  PlanRequest base = requestFromFlags(*site, args);
  if (!args.has("threads")) base.settings.threads = 1;  // the same plans on every machine
  const WindCondition wind = oneWindFromFlags(*site, args, base);
  const std::string date = args.get("date").value_or(
      wind.valid_utc ? dateInZone(*wind.valid_utc, site->time_zone) : dateInZone(nowUtc(), site->time_zone));
  LoadOptions options;
  options.compare_alone = args.has("compare-alone");
  const LoadPlan plan = planLoad(base, spec, options, printProgress);
  for (const LoadJumperPlan& j : plan.jumpers)
    if (j.plan.checks_disagree) {
      std::fprintf(stderr, "dzbrief: internal error: %s: the two safety checks disagree. %s\n", j.jumper.name.c_str(),
                   j.plan.outcome.reason.c_str());
      return kExitInternal;
    }
  folder->commit(loadFiles(plan, spec, wind, date));
  for (const LoadJumperPlan& j : plan.jumpers)
    if (!j.plan.outcome.verified())
      std::fprintf(stderr, "dzbrief: %s: NO SEPARATED PLAN: %s\n", j.jumper.name.c_str(),
                   (j.advice.empty() ? j.plan.outcome.reason : j.advice).c_str());
  for (const PairSeparation& p : plan.separation.pairs)
    if (!p.separated) std::fprintf(stderr, "dzbrief: lost separation: %s\n", p.failure.c_str());
  std::fprintf(stderr, "dzbrief: %s: %zu of %zu jumpers verified, %s, in %.1f s; files in %s\n", spec.name.c_str(),
               plan.verifiedCount(), plan.jumpers.size(),
               plan.separation.separated ? "every pair kept apart" : "SEPARATION LOST", plan.wall_s, out.c_str());
  return plan.verified() ? kExitOk : kExitNoSafePlan;
}

}  // namespace

Subcommand declareLoadCommand(CLI::App& root) {
  CLI::App* app = addSubcommand(
      root, "load",
      "Plan a whole load, kept apart: dzbrief load --site sites/elsinore.json --load loads/six-way.json --out DIR",
      kDescription, kExits);
  declareSiteFlag(*app);
  addValueFlag(*app, "load", "FILE", "The load file (required; see loads/README.md)", "Required");
  addValueFlag(*app, "out", "DIR", "The output folder (required; created if needed)", "Required");
  app->add_flag("--compare-alone",
                "Also plan each jumper alone in the sky: summary.json gives each one's alone_cost and whether those "
                "plans would have kept apart")
      ->group("Planning");
  declarePlannerFlags(*app);
  declarePointWindFlags(*app);
  declareForecastWindFlags(*app);
  return {app, runLoad};
}

}  // namespace dzbrief
