#include "cli/request_flags.h"

#include <cstdio>

#include <fmt/format.h>

#include "core/diagnostics.h"
#include "core/units.h"
#include "planner/landing_planner.h"
#include "studies/briefing.h"

namespace dzbrief {

namespace {

const char* kPlanning = "Planning";
const char* kWind = "Wind";
const char* kCanopy = "Canopy";

/// Throws "--FLAG: WHY" when the library refuses the value.
void refuseIf(const std::string& flag, const std::string& why) {
  if (!why.empty()) throw InputError("--" + flag + ": " + why);
}

}  // namespace

CLI::Option* addValueFlag(CLI::App& app, const std::string& name, const std::string& type, const std::string& help,
                          const std::string& group) {
  return app.add_option("--" + name, help)
      ->type_name(type)
      ->multi_option_policy(CLI::MultiOptionPolicy::Throw)
      ->group(group);
}

void declareSiteFlag(CLI::App& app) {
  addValueFlag(app, "site", "SITE.json", "The site file (required), e.g. sites/elsinore.json", "Required");
}

void declarePlannerFlags(CLI::App& app) {
  addValueFlag(app, "seed", "N", "Random seed (default: the site's, else 1)", kPlanning);
  addValueFlag(app, "time", "SECONDS",
               "Planning budget in wall-clock seconds: a slower or busier machine gets\n"
               "fewer rounds, and can get a costlier plan (default: the site's budget, else 5)",
               kPlanning);
  addValueFlag(app, "iterations", "N",
               "Planning budget in SST iterations: the same plan on every machine\n"
               "(default: the site's budget; the bundled sites give 2000)",
               kPlanning);
  addValueFlag(app, "method", "NAME",
           "sst-smooth (default): sst-gate, then its plan polished into a smooth\n"
           "bank schedule of lower cost; sst-gate: SST flying the final-approach\n"
           "law from the hand-over to touchdown in one motion; sst: the paper's\n"
           "plain SST (discrete bank angles)",
           kPlanning);
  addValueFlag(app, "threads", "N",
           "Independent searches, each with the whole budget (search i uses\n"
           "seed + 100000 i); the cheapest verified plan wins. Default: 2 for\n"
           "plan, 1 per condition for brief (never the core count, so that every\n"
           "machine gives the same plan)",
           kPlanning);
  addValueFlag(app, "robust", "SPEC",
           "Plan for a box of winds around the forecast, e.g. 4kt,20deg for\n"
           "\u00b14 kt and \u00b120\u00b0: the cheapest plan that the pilot model, following\n"
           "the track, flies safely in every wind of it; when none is found, the\n"
           "forecast's plan marked NOT ROBUST. forecast: the forecast's own\n"
           "spread (its gusts, a METAR's direction range and, in a brief, the\n"
           "forecasts within 90 min of it). none: the forecast alone (default:\n"
           "the site's planner.robust, else forecast for a brief of --winds or\n"
           "--forecast, else none)",
           kPlanning);
}

void declareCanopyFlags(CLI::App& app) {
  addValueFlag(app, "speed", "SPEED", "Canopy airspeed with its unit: 30kt, 15ms, 34mph, 54kmh", kCanopy);
  addValueFlag(app, "glide", "LD", "Canopy glide ratio, e.g. 2.5", kCanopy);
}

void declarePointWindFlags(CLI::App& app) {
  addValueFlag(app, "wind-from", "DEG", "Wind direction: compass degrees it blows FROM", kWind);
  addValueFlag(app, "wind-speed", "SPEED", "Wind speed with its unit: 10kt, 5ms, 12mph, 20kmh", kWind);
}

void declareForecastWindFlags(CLI::App& app, bool forecast) {
  app.add_option("--winds", "Winds that vary with height, from a file; may be given twice (a METAR\n"
                            "for the surface plus a source aloft): a profile CSV (alt_ft,from_deg,\n"
                            "speed_kt, heights above the landing area), an Open-Meteo forecast\n"
                            "(JSON), a NOAA FB winds-aloft bulletin (with --station) or METARs")
      ->type_name("FILE")
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->group(kWind);
  if (forecast) {
    app.add_flag("--forecast", "Download an Open-Meteo forecast for the site")->group(kWind);
    addValueFlag(app, "model", "NAME", "The forecast's model (default: Open-Meteo's best match)", kWind);
    addValueFlag(app, "forecast-url", "URL", "The forecast server (default: $DZBRIEF_OPEN_METEO_URL, else Open-Meteo's)",
             kWind);
  }
  addValueFlag(app, "station", "ID", "The FB bulletin's station, e.g. ONT; for a METAR file of several stations, the site's, e.g. KF70", kWind);
  addValueFlag(app, "hour", "H", "The forecast for H:00 on --date (or the forecast's first day), site time", kWind);
  addValueFlag(app, "from", "T", "Forecast times from T (YYYY-MM-DDTHH:MM, the site's time zone)", kWind);
  addValueFlag(app, "to", "T", "Forecast times up to T", kWind);
  addValueFlag(app, "date", "YYYY-MM-DD", "The day METAR and FB times (day of month only) fall near (default: today)",
           kWind);
}

void declareOpeningFlag(CLI::App& app) {
  addValueFlag(app, "start", "N,E,H,HDG",
           "Opening point: north and east of the site origin, height above the\n"
           "landing area (metres, or with ft/m: 0,-600,3000ft,270) and heading, degrees",
           kPlanning);
}

std::unique_ptr<OutputFolder> outputFolderFlag(const Args& args, const std::string& command_key) {
  const std::string dir = args.required("out");
  return namingFlag("--out", [&] { return std::make_unique<OutputFolder>(dir, command_key); });
}

std::unique_ptr<Site> loadSiteForCommand(const std::string& path) {
  std::vector<Diagnostic> warnings;
  auto site = loadSiteOrThrow(path, &warnings);
  for (const auto& d : warnings) std::fprintf(stderr, "%s\n", d.str().c_str());
  return site;
}

ForecastRequest forecastRequestFor(const Site& site, const Args& args) {
  ForecastRequest r;
  const GeoPoint g = site.frame->toGeo(site.landingTarget());
  r.lat_deg = g.lat_deg;
  r.lon_deg = g.lon_deg;
  r.time_zone = site.time_zone;
  r.model = args.get("model").value_or("");
  r.base_url = args.get("forecast-url").value_or(defaultForecastUrl());
  r.advice = " (no forecast was written; save one by hand and give it with --winds FILE)";
  return r;
}

std::optional<UtcDay> dateFromFlags(const Args& args) {
  auto d = args.get("date");
  if (!d) return std::nullopt;
  auto day = parseDate(*d);
  if (!day) throw InputError("--date: \"" + *d + "\" is not a calendar date YYYY-MM-DD");
  return day;
}

namespace {

std::optional<UtcTime> localTimeFlag(const Site& site, const Args& args, const char* flag) {
  auto v = args.get(flag);
  if (!v) return std::nullopt;
  auto t = parseLocalDateTime(*v, site.time_zone);
  if (!t)
    throw InputError(std::string("--") + flag + ": \"" + *v + "\" is not a date and time YYYY-MM-DDTHH:MM that exists in " +
                     site.time_zone);
  return t;
}

/// --hour H as a one-hour window: on --date, else on the first day the winds cover.
UtcTime hourFlag(const Site& site, const Args& args, unsigned hour, const std::vector<WindCondition>& winds) {
  if (hour > 23) throw InputError("--hour: give an hour of the day, 0-23");
  std::string day;
  if (auto d = args.get("date")) {
    day = *d;
  } else {
    for (const auto& w : winds)
      if (w.valid_utc && (day.empty() || dateInZone(*w.valid_utc, site.time_zone) < day))
        day = dateInZone(*w.valid_utc, site.time_zone);
    if (day.empty()) throw InputError("--hour: the winds have no valid time to pick an hour from");
  }
  const std::string text = fmt::format("{}T{:02}:00", day, hour);
  auto t = parseLocalDateTime(text, site.time_zone);
  if (!t) throw InputError("--hour: " + text + " does not exist in " + site.time_zone);
  return *t;
}

}  // namespace

std::vector<WindCondition> windsFromFlags(const Site& site, const Args& args) {
  const std::vector<std::string> files = args.all("winds");
  const bool forecast = args.declares("forecast") && args.has("forecast");
  if (files.empty() && !forecast) {
    for (const char* f : {"hour", "from", "to", "station", "model", "forecast-url"})
      if (args.declares(f) && args.has(f)) throw InputError(std::string("--") + f + " goes with --winds FILE or --forecast");
    return {};
  }
  if (args.declares("wind-from") && (args.has("wind-from") || args.has("wind-speed")))
    throw InputError("give --winds/--forecast or --wind-from/--wind-speed, not both");
  if (args.declares("forecast"))
    for (const char* f : {"model", "forecast-url"})
      if (args.has(f) && !forecast) throw InputError(std::string("--") + f + " goes with --forecast");
  WindSourceOptions o;
  o.field_elevation_m = site.field_elevation_m;
  o.station = args.get("station").value_or("");
  o.station_advice = ": give it with --station ID";
  o.time_zone = site.time_zone;
  const auto date = dateFromFlags(args);
  o.reference_utc = date ? UtcTime(*date + std::chrono::hours(12)) : nowUtc();
  std::vector<std::vector<WindCondition>> sources;
  std::vector<std::string> names = files;
  for (const std::string& f : files) sources.push_back(loadWinds(f, o));
  if (forecast) {
    const ForecastRequest r = forecastRequestFor(site, args);
    sources.push_back(parseOpenMeteo(fetchForecast(r), "the forecast downloaded from " + r.base_url, o));
    names.push_back("--forecast");
  }
  std::vector<WindCondition> winds = namingFlag("--winds:", [&] { return combineWinds(sources, names); });

  std::optional<UtcTime> from = localTimeFlag(site, args, "from"), to = localTimeFlag(site, args, "to");
  if (auto h = args.count("hour")) {
    if (from || to) throw InputError("give --hour or --from/--to, not both");
    from = to = hourFlag(site, args, *h, winds);
  }
  if (from && to && *to < *from) throw InputError("--from must not be after --to");
  return namingFlag(args.has("hour") ? "--hour:" : "--from/--to:",
                    [&] { return selectValidTimes(std::move(winds), from, to, site.time_zone); });
}

namespace {

void applyPlannerFlags(const Args& args, PlannerSettings& s) {
  if (auto v = args.count("seed")) s.seed = *v;
  if (args.has("time") && args.has("iterations")) throw InputError("give --time or --iterations, not both");
  if (auto v = args.number("time")) {
    if (!(*v > 0.0 && *v <= 3600.0)) throw InputError("--time: must be more than 0 and at most 3600 seconds");
    s.time_s = *v;
    s.iterations = 0;
  }
  if (auto v = args.count("iterations")) {
    if (*v == 0) throw InputError("--iterations: must be at least 1");
    s.iterations = *v;
  }
  if (auto v = args.count("threads")) {
    if (*v < 1 || *v > 64) throw InputError("--threads: must be from 1 to 64");
    s.threads = *v;
  }
  if (auto v = args.get("robust")) s.robust = namingFlag("--robust", [&] { return parseRobustSpec(*v); });
  if (auto v = args.get("method")) {
    auto m = methodNamed(*v);
    if (!m) throw InputError("--method: unknown method \"" + *v + "\" (use " + methodNames() + ")");
    s.method = *m;
  }
}

void applyCanopyFlags(const Args& args, CanopyParams& c) {
  if (auto v = args.get("speed")) {
    c.airspeed_ms = parseSpeed("--speed", *v);
    refuseIf("speed", airspeedProblem(c.airspeed_ms));
  }
  if (auto v = args.number("glide")) {
    c.glide_ratio = *v;
    refuseIf("glide", glideRatioProblem(c.glide_ratio));
  }
}

std::optional<WindProfile> pointWindFlags(const Args& args) {
  if (args.has("wind-from") != args.has("wind-speed")) throw InputError("--wind-from and --wind-speed go together");
  if (!args.has("wind-from")) return std::nullopt;
  const double from = *args.number("wind-from");
  if (from < 0.0 || from > 360.0) throw InputError("--wind-from: give a compass direction from 0 to 360 degrees");
  return WindProfile(WindVector::fromDirection(degToRad(from), *args.speed("wind-speed")));
}

FlightState openingFlag(const std::string& text) {
  const std::vector<std::string> parts = splitList("--start", text);
  if (parts.size() != 4)
    throw InputError("--start: expected 4 comma-separated numbers, got " + std::to_string(parts.size()));
  return {parseLength("--start", parts[0]), parseLength("--start", parts[1]), parseLength("--start", parts[2]),
          wrapPi(degToRad(parseNumber("--start", parts[3]))), 0.0};
}

}  // namespace

PlanRequest requestFromFlags(const Site& site, const Args& args) {
  PlanRequest request = PlanRequest::forSite(site);
  // A fixed number of searches, not the core count: the same plan on every machine.
  request.settings.threads = kDefaultSearches;
  if (args.declares("seed")) applyPlannerFlags(args, request.settings);
  if (args.declares("speed")) applyCanopyFlags(args, request.canopy);
  if (args.declares("start"))
    if (auto v = args.get("start")) request.setOpening(openingFlag(*v));
  if (args.declares("wind-from"))
    if (auto wind = pointWindFlags(args)) request.setWind(*wind);
  return request;
}

WindCondition oneWindFromFlags(const Site& site, const Args& args, PlanRequest& request) {
  std::vector<WindCondition> winds = windsFromFlags(site, args);
  if (winds.empty())
    return whatIfCondition(request.wind, args.has("wind-from") ? "--wind-from/--wind-speed (not a forecast)"
                                                                         : "the site file's default wind");
  if (winds.size() != 1)
    throw InputError("the winds hold " + std::to_string(winds.size()) +
                     " forecast hours; pick one with --hour H or --from/--to (brief makes a sheet for each)");
  request.setWind(winds.front().wind, winds.front().spread);
  for (const auto& w : winds.front().warnings) std::fprintf(stderr, "dzbrief: wind: %s\n", w.c_str());
  return winds.front();
}

}  // namespace dzbrief
