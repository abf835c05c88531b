#include <algorithm>
#include <cstdio>
#include <thread>

#include "core/output_folder.h"
#include "core/time.h"
#include "weather/forecast_fetch.h"

#include "cli/commands.h"
#include "core/diagnostics.h"
#include "core/file_io.h"
#include "core/units.h"
#include "output/plan_files.h"
#include "planner/landing_planner.h"

namespace dzbrief {

const std::vector<FlagSpec> kConditionFlags = {
    {"site"},    {"seed"},   {"time"},  {"iterations"}, {"method"},  {"wind-from"},     {"wind-speed"},
    {"start"},   {"speed"},  {"glide"}, {"help", false}, {"winds", true, true}, {"forecast", false},
    {"model"},   {"hour"},   {"from"},  {"to"},          {"date"},    {"station"},       {"threads"},
    {"forecast-url"},
};

ForecastRequest forecastRequestFor(const Site& site, const Args& args) {
  ForecastRequest r;
  const GeoPoint g = site.frame->toGeo(site.landingTarget());
  r.lat_deg = g.lat_deg;
  r.lon_deg = g.lon_deg;
  r.time_zone = site.time_zone;
  r.model = args.get("model").value_or("");
  r.base_url = args.get("forecast-url").value_or(defaultForecastUrl());
  return r;
}

std::optional<UtcDay> dateFromFlags(const Args& args) {
  auto d = args.get("date");
  if (!d) return std::nullopt;
  auto day = parseDate(*d);
  if (!day) throw InputError("--date: \"" + *d + "\" is not a calendar date YYYY-MM-DD");
  return day;
}

std::vector<WindCondition> windsFromFlags(const Site& site, const Args& args) {
  const std::vector<std::string> files = args.all("winds");
  const bool forecast = args.has("forecast");
  if (files.empty() && !forecast) {
    for (const char* f : {"hour", "from", "to", "station", "model", "forecast-url"})
      if (args.has(f)) throw InputError(std::string("--") + f + " goes with --winds FILE or --forecast");
    return {};
  }
  if (args.has("wind-from") || args.has("wind-speed"))
    throw InputError("give --winds/--forecast or --wind-from/--wind-speed, not both");
  for (const char* f : {"model", "forecast-url"})
    if (args.has(f) && !forecast) throw InputError(std::string("--") + f + " goes with --forecast");
  WindSourceOptions o;
  o.field_elevation_m = site.field_elevation_m;
  o.station = args.get("station").value_or("");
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
  std::vector<WindCondition> winds = combineWinds(sources, names);

  std::optional<UtcTime> from, to;
  auto localTime = [&](const char* flag) -> std::optional<UtcTime> {
    auto v = args.get(flag);
    if (!v) return std::nullopt;
    auto t = parseLocalDateTime(*v, site.time_zone);
    if (!t)
      throw InputError(std::string("--") + flag + ": \"" + *v + "\" is not a date and time YYYY-MM-DDTHH:MM that exists in " +
                       site.time_zone);
    return t;
  };
  from = localTime("from");
  to = localTime("to");
  if (auto h = args.count("hour")) {
    if (from || to) throw InputError("give --hour or --from/--to, not both");
    if (*h > 23) throw InputError("--hour: give an hour of the day, 0-23");
    // On --date, or else on the first day the winds cover, in the site's time zone.
    std::string day;
    if (date) {
      day = *args.get("date");
    } else {
      for (const auto& w : winds)
        if (w.valid_utc && (day.empty() || dateInZone(*w.valid_utc, site.time_zone) < day))
          day = dateInZone(*w.valid_utc, site.time_zone);
      if (day.empty()) throw InputError("--hour: the winds have no valid time to pick an hour from");
    }
    char hh[8];
    std::snprintf(hh, sizeof hh, "T%02u:00", *h);
    from = to = parseLocalDateTime(day + hh, site.time_zone);
    if (!from) throw InputError("--hour: " + day + hh + " does not exist in " + site.time_zone);
  }
  if (from && to && *to < *from) throw InputError("--from must not be after --to");
  return selectValidTimes(std::move(winds), from, to, site.time_zone);
}

std::vector<TrackRow> trackRowsOf(const VerifiedPlan& plan) {
  std::vector<TrackRow> rows;
  for (const FlightSample& s : plan.samples)
    rows.push_back({s.t, s.state.north, s.state.east, s.state.h, s.state.heading, s.bank});
  return rows;
}

IndependentVerdict checkIndependently(const PlanInputs& in, PlanOutcome& outcome, bool& disagreed) {
  IndependentVerdict v;
  if (!outcome.verified) return v;
  v = checkTrackIndependently(*in.site, in.canopy, in.wind, trackRowsOf(outcome.plan));
  if (!v.verified) {
    disagreed = true;
    outcome.verified = false;
    outcome.reason = "the planner's verifier passed this plan but the independent check did not: " +
                     v.failure->describe() + ". The plan is withheld; please report this.";
    std::fprintf(stderr, "dzbrief: internal error: the two safety checks disagree. Planner's verifier: verified. "
                 "Independent check: %s\n", v.failure->describe().c_str());
  }
  return v;
}

WindCondition windConditionOfProfile(const WindProfile& wind, const std::string& source) {
  WindCondition c;
  c.wind = wind;
  c.source = source;
  c.surface_measured = true;
  const WindVector w = wind.surface();
  char name[64];
  std::snprintf(name, sizeof name, "wind-%03.0f-%02.0fkt", w.speed() > kCalmWindMs ? headingDeg(w.fromRad()) : 0.0,
                msToKnots(w.speed()));
  c.label = name;
  return c;
}

PlanInputs inputsFromFlags(const Site& site, const Args& args) {
  PlanInputs in = PlanInputs::forSite(site);
  if (auto v = args.count("seed")) in.settings.seed = *v;
  if (args.has("time") && args.has("iterations")) throw InputError("give --time or --iterations, not both");
  if (auto v = args.number("time")) {
    if (!(*v > 0.0 && *v <= 3600.0)) throw InputError("--time: must be more than 0 and at most 3600 seconds");
    in.settings.time_s = *v;
    in.settings.iterations = 0;
  }
  if (auto v = args.count("iterations")) {
    if (*v == 0) throw InputError("--iterations: must be at least 1");
    in.settings.iterations = *v;
  }
  // A fixed number of searches, not the core count: the same plan on every machine.
  in.settings.threads = kDefaultSearches;
  if (auto v = args.count("threads")) {
    if (*v < 1 || *v > 64) throw InputError("--threads: must be from 1 to 64");
    in.settings.threads = *v;
  }
  if (auto v = args.get("method")) in.settings.method = *v;
  if (!isKnownMethod(in.settings.method))
    throw InputError("--method: unknown method \"" + in.settings.method + "\" (use sst-smooth, sst-gate or sst)");
  if (auto v = args.number("speed")) {
    if (!(*v > 0.0 && *v < 60.0)) throw InputError("--speed: the airspeed must be between 0 and 60 m/s");
    in.canopy.airspeed_ms = *v;
  }
  if (auto v = args.number("glide")) {
    if (!(*v > 0.0 && *v < 20.0)) throw InputError("--glide: the glide ratio must be between 0 and 20");
    in.canopy.glide_ratio = *v;
  }
  if (args.has("wind-from") != args.has("wind-speed"))
    throw InputError("--wind-from and --wind-speed go together");
  if (args.has("wind-from")) {
    double from = *args.number("wind-from");
    if (from < 0.0 || from > 360.0) throw InputError("--wind-from: give a compass direction from 0 to 360 degrees");
    in.wind = WindProfile(WindVector::fromDirection(degToRad(from), *args.speed("wind-speed")));
  }
  in.start = site.openingState(in.wind);
  if (auto v = args.numbers("start", 4)) {
    const auto& s = *v;
    in.start = {s[0], s[1], s[2], wrapPi(degToRad(s[3])), 0.0};
  }
  return in;
}

namespace {

const char* kPlanHelp = R"(usage: dzbrief plan --site SITE.json --out DIR [options]

Plans a landing for one wind condition, verifies it densely (every 0.1 s
against every constraint volume) and writes DIR/plan.csv, DIR/plan.geojson,
DIR/plan.kml, DIR/plan.gpx and DIR/summary.json. Without a verified plan
only DIR/summary.json is written, with the reason. DIR may hold other files:
plan removes only what an earlier plan wrote there.

options (flags override the site file's defaults):
  --site SITE.json         the site file (required)
  --out DIR                the output folder (required; created if needed)
  --seed N                 random seed (default: the site's, else 1)
  --time SECONDS           planning budget in wall-clock seconds (default 5)
  --iterations N           planning budget in SST iterations (deterministic)
  --method NAME            sst-smooth (default): sst-gate, then the plan polished
                           into a smooth bank schedule of lower cost;
                           sst-gate: SST that flies the final-approach law from
                           the hand-over to touchdown in one motion;
                           sst: the paper's plain SST (discrete bank angles)
  --wind-from DEG          wind direction, compass degrees it blows FROM
  --wind-speed VALUE       wind speed with a unit: 10kt, 5ms, 12mph, 20kmh
  --winds FILE             wind that varies with height, from a file; may be
                           given twice (a METAR for the surface plus a source
                           aloft): a CSV with header alt_ft,from_deg,speed_kt
                           (heights above the landing area), an Open-Meteo
                           forecast (JSON), a NOAA FB winds-aloft bulletin
                           (with --station ID) or METAR reports
  --forecast               download an Open-Meteo forecast for the site
  --model NAME             its model (default: Open-Meteo's best match)
  --forecast-url URL       its server (default: $DZBRIEF_OPEN_METEO_URL, else
                           Open-Meteo's)
  --station ID             the FB bulletin's station, e.g. ONT
  --hour H                 the forecast for H:00 on --date (or the forecast's
                           first day), in the site's time zone
  --from T  --to T         forecast times from T to T (YYYY-MM-DDTHH:MM, the
                           site's time zone); plan needs exactly one
  --date YYYY-MM-DD        the day METAR and FB times (day of month only) fall
                           near (default: today)
  --start N,E,H,HDG        opening point: metres north and east of the site
                           origin, metres above the landing area, heading deg
  --threads N              independent searches, each with the whole budget
                           (search i uses seed + 100000 i); the cheapest
                           verified plan wins (default 2, on every machine)
  --speed V                canopy airspeed, m/s
  --glide LD               canopy glide ratio

exit status:
  0  a verified plan was written
  1  no safe plan was found (summary.json says why)
  2  bad input: flags, site file, map, winds (the message names the problem;
     nothing is written, and an earlier plan's files are removed)
  3  internal error
  4  the machine: disk full, no permission, DIR in use by another run
)";

void printOutcome(const PlanInputs& in, const PlanOutcome& o) {
  if (!o.verified) {
    std::fprintf(stderr, "dzbrief: no safe plan: %s\n", o.reason.c_str());
    return;
  }
  const VerifiedPlan& p = o.plan;
  std::fprintf(stderr,
               "dzbrief: verified plan for %s: cost %.3f rad^2 s, flight %.0f s, max bank %.1f deg, "
               "%u iterations in %.2f s (seed %u, %s)\n",
               in.site->name.c_str(), p.cost, p.flight_time_s, radToDeg(p.max_bank_rad), o.search.iterations,
               o.search.planning_time_s, in.settings.seed, in.settings.method.c_str());
}

}  // namespace

int planCommand(const std::vector<std::string>& argv) {
  std::vector<FlagSpec> flags = kConditionFlags;
  flags.push_back({"out"});
  Args args(argv, flags);
  if (args.has("help")) {
    std::fputs(kPlanHelp, stdout);
    return kExitOk;
  }
  args.rejectPositional("plan");
  const std::string site_path = args.required("site", "plan", "SITE.json");
  const std::string out = args.required("out", "plan", "DIR");
  // First, so that any failure below retracts this command's earlier output.
  OutputFolder folder(out, "plan");

  auto site = loadSiteOrThrow(site_path);
  PlanInputs in = inputsFromFlags(*site, args);
  WindCondition wind = windConditionOfProfile(
      in.wind, args.has("wind-from") ? "--wind-from/--wind-speed (not a forecast)" : "the site file's default wind");
  if (std::vector<WindCondition> winds = windsFromFlags(*site, args); !winds.empty()) {
    if (winds.size() != 1)
      throw InputError("the winds hold " + std::to_string(winds.size()) +
                       " forecast hours; pick one with --hour H or --from/--to (brief makes a sheet for each)");
    wind = winds.front();
    in.wind = wind.wind;
    in.surface_spread = wind.spread;
    if (!args.has("start")) in.start = site->openingState(in.wind);
    for (const auto& w : wind.warnings) std::fprintf(stderr, "dzbrief: wind: %s\n", w.c_str());
  }
  PlanOutcome outcome = planLanding(in);
  bool disagreed = false;
  const IndependentVerdict independent = checkIndependently(in, outcome, disagreed);
  if (disagreed) return kExitInternal;  // nothing is written, and the folder's earlier plan is retracted
  writePlanFiles(folder, in, outcome, wind, independent);
  printOutcome(in, outcome);
  return outcome.verified ? kExitOk : kExitNoSafePlan;
}

}  // namespace dzbrief
