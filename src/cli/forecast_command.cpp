// dzbrief forecast: save the day's Open-Meteo forecast for a site.

#include <cstdio>

#include "cli/commands.h"
#include "cli/request_flags.h"
#include "core/diagnostics.h"
#include "core/file_io.h"
#include "weather/forecast_fetch.h"
#include "weather/wind_sources.h"

namespace dzbrief {

namespace {

const char* kDescription =
    "Downloads an Open-Meteo forecast for the site's landing area (every level a\n"
    "canopy can fly through, with gusts, in the site's time zone) and saves it as\n"
    "FILE, ready for --winds FILE. FILE is written only when the download is a\n"
    "readable forecast; nothing is written otherwise.";

const char* kExits =
    "exit status of forecast: 0 the forecast was saved; 2 bad input, or the\n"
    "download failed (the message says why; use --winds FILE with a forecast\n"
    "saved by hand); 4 the machine: FILE cannot be written";

int runForecast(const Args& args) {
  const std::string site_path = args.required("site");
  const std::string out = args.required("out");
  auto site = loadSiteForCommand(site_path);
  ForecastRequest request = forecastRequestFor(*site, args);
  if (auto d = args.count("days")) {
    if (*d < 1 || *d > 16) throw InputError("--days: give 1 to 16 forecast days");
    request.days = static_cast<int>(*d);
  }
  const std::string body = fetchForecast(request);
  // Refuse to save what --winds could not read.
  WindSourceOptions o;
  o.field_elevation_m = site->field_elevation_m;
  o.time_zone = site->time_zone;
  const std::vector<WindCondition> hours = parseOpenMeteo(body, "the forecast from " + request.base_url, o);
  AtomicFileSet files;
  files.add(out, body);
  files.commit();
  std::fprintf(stderr, "dzbrief: saved %zu forecast hours for %s (%s) to %s\n", hours.size(), site->name.c_str(),
               hours.front().source.c_str(), out.c_str());
  return kExitOk;
}

}  // namespace

Subcommand declareForecastCommand(CLI::App& root) {
  CLI::App* app = addSubcommand(root, "forecast", "Download the day's Open-Meteo forecast for a site: dzbrief forecast --site S --out F", kDescription, kExits);
  declareSiteFlag(*app);
  addValueFlag(*app, "out", "FILE", "Where to save the forecast (required)", "Required");
  addValueFlag(*app, "model", "NAME", "An Open-Meteo model, e.g. gfs_seamless, icon_seamless (default: best match)",
               "Forecast");
  addValueFlag(*app, "days", "N", "Forecast days, 1-16 (default 2)", "Forecast");
  addValueFlag(*app, "forecast-url", "URL",
               "The server (default: $DZBRIEF_OPEN_METEO_URL, else https://api.open-meteo.com/v1/forecast)",
               "Forecast");
  return {app, runForecast};
}

}  // namespace dzbrief
