#pragma once
// The flags the planning commands share, declared once, and the PlanRequest
// and winds they give. Every message names the flag; the library underneath
// describes only the value.

#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/args.h"
#include "core/diagnostics.h"
#include "core/output_folder.h"
#include "core/time.h"
#include "planner/plan_request.h"
#include "weather/forecast_fetch.h"
#include "weather/wind_sources.h"

namespace dzbrief {

/// A flag that takes one value, given at most once, in a --help group.
CLI::Option* addValueFlag(CLI::App& command, const std::string& name, const std::string& type, const std::string& help,
                          const std::string& group);
/// Runs `work`; an InputError or EnvironmentError from it comes out with
/// `flag` in front ("--out DIR: ..."), so that the library underneath need
/// only describe the value.
template <class Work>
auto namingFlag(const std::string& flag, Work&& work) -> decltype(work()) {
  try {
    return work();
  } catch (const InputError& e) {
    throw InputError(flag + " " + e.what());
  } catch (const EnvironmentError& e) {
    throw EnvironmentError(flag + " " + e.what());
  }
}

/// The output folder of --out, for `command_key` (see OutputFolder).
std::unique_ptr<OutputFolder> outputFolderFlag(const Args& args, const std::string& command_key);

/// --site SITE.json.
void declareSiteFlag(CLI::App& command);
/// --seed, --time, --iterations, --method, --threads.
void declarePlannerFlags(CLI::App& command);
/// --speed, --glide.
void declareCanopyFlags(CLI::App& command);
/// --wind-from, --wind-speed: one wind at every height.
void declarePointWindFlags(CLI::App& command);
/// --winds (repeatable), --forecast, --model, --forecast-url, --station,
/// --hour, --from, --to, --date. With `forecast` false, the download flags
/// are left out.
void declareForecastWindFlags(CLI::App& command, bool forecast = true);
/// --start N,E,H,HDG.
void declareOpeningFlag(CLI::App& command);

/// The site file, with its warnings printed once to stderr; throws
/// InputError with every error.
std::unique_ptr<Site> loadSiteForCommand(const std::string& path);

/// The site's request with whichever of the flags above the command declares
/// applied (not the forecast winds: see windsFromFlags).
PlanRequest requestFromFlags(const Site& site, const Args& args);
/// The conditions of --winds FILE (repeatable) and --forecast, combined, with
/// --station, --date, --hour, --from and --to applied; empty without either.
std::vector<WindCondition> windsFromFlags(const Site& site, const Args& args);
/// The Open-Meteo request for a site: its landing area, time zone, --model and --forecast-url.
/// The one wind of a plan or a load: --winds/--forecast (one time), else
/// --wind-from/--wind-speed or the site's; set on `request`. Prints the wind's warnings.
WindCondition oneWindFromFlags(const Site& site, const Args& args, PlanRequest& request);
ForecastRequest forecastRequestFor(const Site& site, const Args& args);
/// --date as a calendar day; throws InputError on an impossible date.
std::optional<UtcDay> dateFromFlags(const Args& args);

}  // namespace dzbrief
