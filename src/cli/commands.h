#pragma once
// The dzbrief subcommands. Each returns the process exit status.

#include <string>
#include <vector>

#include "cli/args.h"
#include "planner/plan_types.h"
#include "weather/wind_sources.h"

namespace dzbrief {

/// Exit statuses, documented in --help and the README.
enum ExitCode : int {
  kExitOk = 0,          ///< a verified plan (or every sheet) was written
  kExitNoSafePlan = 1,  ///< no safe plan for the (or some) condition
  kExitBadInput = 2,    ///< bad flags, site files, maps or other input
  kExitInternal = 3,    ///< a bug or an unexpected system failure
};

/// Flags shared by the planning commands.
extern const std::vector<FlagSpec> kConditionFlags;
/// Applies --seed, --time, --iterations, --method, --speed, --glide, --start,
/// --wind-from/--wind-speed over the site's defaults (not --winds: see windsFromFlags).
PlanInputs inputsFromFlags(const Site& site, const Args& args);
/// The conditions of --winds FILE (with --hour, --station); empty without it.
std::vector<WindCondition> windsFromFlags(const Site& site, const Args& args);

int planCommand(const std::vector<std::string>& argv);
int briefCommand(const std::vector<std::string>& argv);
int siteCommand(const std::vector<std::string>& argv);
int benchCommand(const std::vector<std::string>& argv);
int compareCommand(const std::vector<std::string>& argv);

}  // namespace dzbrief
