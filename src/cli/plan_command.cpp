// dzbrief plan: one landing for one wind condition.

#include <fmt/format.h>

#include "cli/commands.h"
#include "cli/request_flags.h"
#include "core/diagnostics.h"
#include "core/output_folder.h"
#include "core/units.h"
#include "output/plan_files.h"
#include "planner/landing_planner.h"
#include "render/briefing_sheet.h"
#include "studies/briefing.h"
#include "studies/checked_plan.h"

namespace dzbrief {

namespace {

const char* kDescription =
    "Plans a landing for one wind condition, verifies it densely (every 0.1 s\n"
    "against every constraint volume), puts it through the independent check,\n"
    "and writes DIR/plan.csv, DIR/plan.geojson, DIR/plan.kml, DIR/plan.gpx and\n"
    "DIR/summary.json. Without a verified plan only DIR/summary.json is written,\n"
    "with the reason. DIR may hold other files: plan removes only what an earlier\n"
    "plan wrote there. Flags override the site file's defaults.";

const char* kExits =
    "exit status of plan: 0 a verified plan was written; 1 no safe plan\n"
    "(summary.json says why); 2 bad input (nothing is written, and an earlier\n"
    "plan's files are removed); 3 internal error; 4 the machine";

void printOutcome(const PlanRequest& in, const PlanOutcome& o) {
  if (!o.verified()) {
    std::fprintf(stderr, "dzbrief: no safe plan: %s\n", o.reason.c_str());
    return;
  }
  const VerifiedPlan& p = o.plan;
  std::fprintf(stderr, "%s\n",
               fmt::format("dzbrief: verified plan for {}: cost {:.3f} rad^2 s, flight {:.0f} s, max bank {:.1f} deg, "
                           "{} iterations in {:.2f} s (seed {}, {})",
                           in.site->name, p.cost, p.flight_time_s, radToDeg(p.max_bank_rad), o.search.iterations,
                           o.search.planning_time_s, in.settings.seed, methodName(in.settings.method))
                   .c_str());
  if (const std::string note = landingNote(o); !note.empty()) std::fprintf(stderr, "dzbrief: %s\n", note.c_str());
}

int runPlan(const Args& args) {
  const std::string site_path = args.required("site");
  // First, so that any failure below retracts this command's earlier output.
  auto folder = outputFolderFlag(args, "plan");
  auto site = loadSiteForCommand(site_path);
  PlanRequest request = requestFromFlags(*site, args);
  const WindCondition wind = oneWindFromFlags(*site, args, request);
  const CheckedPlan plan = planAndCheck(request);
  if (plan.checks_disagree) {
    std::fprintf(stderr, "dzbrief: internal error: the two safety checks disagree. %s\n", plan.outcome.reason.c_str());
    return kExitInternal;  // nothing is written, and the folder's earlier plan is retracted
  }
  writePlanFiles(*folder, request, plan.outcome, wind, plan.independent, plan.robust);
  printOutcome(request, plan.outcome);
  if (plan.robust.requested) std::fprintf(stderr, "dzbrief: %s\n", plan.robust.words().c_str());
  return plan.outcome.verified() ? kExitOk : kExitNoSafePlan;
}

}  // namespace

Subcommand declarePlanCommand(CLI::App& root) {
  CLI::App* app = addSubcommand(root, "plan", "Plan and verify one landing: dzbrief plan --site sites/paper-sample.json --out DIR", kDescription, kExits);
  declareSiteFlag(*app);
  addValueFlag(*app, "out", "DIR", "The output folder (required; created if needed)", "Required");
  declarePlannerFlags(*app);
  declareOpeningFlag(*app);
  declareCanopyFlags(*app);
  declarePointWindFlags(*app);
  declareForecastWindFlags(*app);
  return {app, runPlan};
}

}  // namespace dzbrief
