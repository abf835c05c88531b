#include <cstdio>

#include "cli/commands.h"
#include "core/diagnostics.h"
#include "core/file_io.h"
#include "core/units.h"
#include "weather/forecast_fetch.h"
#include "weather/wind_sources.h"

namespace dzbrief {

namespace {
const char* kForecastHelp = R"(usage: dzbrief forecast --site SITE.json --out FILE [options]

Downloads an Open-Meteo forecast for the site's landing area (every level a
canopy can fly through, with gusts, in the site's time zone) and saves it as
FILE, ready for --winds FILE. FILE is written only when the download is a
readable forecast; nothing is written otherwise.

options:
  --site SITE.json      the site file (required)
  --out FILE            where to save the forecast (required)
  --model NAME          an Open-Meteo model, e.g. gfs_seamless, icon_seamless
                        (default: Open-Meteo's best match)
  --days N              forecast days, 1-16 (default 2)
  --forecast-url URL    the server (default: $DZBRIEF_OPEN_METEO_URL, else
                        https://api.open-meteo.com/v1/forecast)

exit status:
  0  the forecast was saved
  2  bad input, or the download failed (the message says why; use --winds FILE
     with a forecast saved by hand)
  4  the machine: FILE cannot be written
)";
}  // namespace

int forecastCommand(const std::vector<std::string>& argv) {
  Args args(argv, {{"site"}, {"out"}, {"model"}, {"days"}, {"forecast-url"}, {"help", false}});
  if (args.has("help")) {
    std::fputs(kForecastHelp, stdout);
    return kExitOk;
  }
  args.rejectPositional("forecast");
  const std::string site_path = args.required("site", "forecast", "SITE.json");
  const std::string out = args.required("out", "forecast", "FILE");
  auto site = loadSiteOrThrow(site_path);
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

}  // namespace dzbrief
