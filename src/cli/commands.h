#pragma once
// The dzbrief subcommands. Each returns the process exit status.

#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "cli/args.h"
#include "core/time.h"
#include "planner/landing_planner.h"
#include "verify/independent_check.h"
#include "weather/forecast_fetch.h"
#include "weather/wind_sources.h"

namespace dzbrief {

/// Exit statuses, documented in --help and the README.
enum ExitCode : int {
  kExitOk = 0,          ///< a verified plan (or every sheet) was written
  kExitNoSafePlan = 1,  ///< no safe plan for the (or some) condition
  kExitBadInput = 2,    ///< bad flags, site files, maps or other input
  kExitInternal = 3,    ///< a bug
  kExitEnvironment = 4, ///< the machine: a full disk, no permission, an output folder locked by another run
};

/// Flags shared by the planning commands.
extern const std::vector<FlagSpec> kConditionFlags;
/// Applies --seed, --time, --iterations, --method, --speed, --glide, --start,
/// --wind-from/--wind-speed over the site's defaults (not --winds: see windsFromFlags).
PlanInputs inputsFromFlags(const Site& site, const Args& args);
/// The conditions of --winds FILE (repeatable) and --forecast, combined, with
/// --station, --date, --hour, --from and --to applied; empty without either.
std::vector<WindCondition> windsFromFlags(const Site& site, const Args& args);
/// The Open-Meteo request for a site: its landing area, time zone, --model and --forecast-url.
ForecastRequest forecastRequestFor(const Site& site, const Args& args);
/// A wind that is not from a forecast (a grid point, flags, the site default).
WindCondition windConditionOfProfile(const WindProfile& wind, const std::string& source);
/// --date as a calendar day; throws InputError on an impossible date.
std::optional<UtcDay> dateFromFlags(const Args& args);

/// Runs the independent check on a plan the planner verified. When the two
/// disagree the plan is dropped (outcome.verified = false, with both verdicts
/// in the reason) and `disagreed` is set, so that the command exits 3.
IndependentVerdict checkIndependently(const PlanInputs& in, PlanOutcome& outcome, bool& disagreed);
/// The rows of a verified plan, for the independent check.
std::vector<TrackRow> trackRowsOf(const VerifiedPlan& plan);

int planCommand(const std::vector<std::string>& argv);
int briefCommand(const std::vector<std::string>& argv);
int siteCommand(const std::vector<std::string>& argv);
int benchCommand(const std::vector<std::string>& argv);
int compareCommand(const std::vector<std::string>& argv);
int forecastCommand(const std::vector<std::string>& argv);
int verifyCommand(const std::vector<std::string>& argv);

}  // namespace dzbrief
