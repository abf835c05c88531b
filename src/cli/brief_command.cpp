#include <algorithm>
#include <cctype>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <mutex>
#include <thread>

#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "core/diagnostics.h"
#include "core/json_reader.h"
#include "core/file_io.h"
#include "core/output_folder.h"
#include "core/time.h"
#include "core/units.h"
#include "output/plan_files.h"
#include "planner/landing_planner.h"
#include "render/briefing_sheet.h"
#include "render/canvas.h"

namespace dzbrief {

namespace {

const char* kBriefHelp = R"(usage: dzbrief brief --site SITE.json --out DIR [options]

Plans and verifies a landing for each wind condition and writes, atomically:
  DIR/<condition>.png   one briefing sheet per condition (A4 landscape, 150 dpi)
  DIR/index.png         a contact sheet of all conditions
  DIR/briefing.pdf      every sheet, one per page
  DIR/summary.json      each condition's result and wind source
  DIR/<condition>.kml, .gpx   the verified track for Google Earth / GPS units
DIR may hold other files: brief removes only what an earlier brief wrote there
(listed in DIR/.dzbrief-manifest.json) and never touches anything else.

options:
  --site SITE.json      the site file (required)
  --out DIR             the output folder (required; created if needed)
  --wind-grid FROM:TO:STEP@S1,S2,...UNIT
                        directions FROM..TO every STEP degrees, at each speed
                        (default 0:315:45@5,10kt: 8 directions x 2 speeds)
  --winds FILE          the day's winds instead of a grid; may be given twice:
                        a METAR for the surface plus an FB bulletin
                        (--station ID) or an Open-Meteo forecast aloft. Each
                        forecast hour becomes a sheet. Also a profile CSV.
  --forecast            download an Open-Meteo forecast for the site instead
                        of (or as well as a METAR in) --winds
                        ($DZBRIEF_OPEN_METEO_URL changes the server)
  --model NAME          the Open-Meteo model for --forecast (default: best match)
  --station ID          the FB bulletin's station, e.g. ONT
  --from T  --to T      only forecast times from T to T, YYYY-MM-DDTHH:MM in
                        the site's time zone
  --hour H              only H:00 on --date (or the forecast's first day)
  --date YYYY-MM-DD     date printed on grid sheets (default: today in the
                        site's time zone; forecast sheets print their own)
  --time SECONDS        planning budget per condition (default 5)
  --iterations N        planning budget per condition in SST iterations
                        (the same sheets on every machine)
  --jobs N              conditions planned in parallel (default: the CPU count)
  --threads N           independent searches per condition (default 1; the
                        plan does not depend on the machine's core count)
  --seed N  --method NAME  --speed V  --glide LD   as for dzbrief plan
                        (a condition with no solution is tried once more
                        with the next seed)

exit status:
  0  every condition has a verified plan
  1  some conditions have no safe plan (their sheets say so)
  2  bad input (nothing is written, and an earlier brief's files are removed)
  3  internal error
  4  the machine: disk full, no permission, DIR in use by another run
)";

struct Condition {
  std::string name;
  WindVector wind;
};

std::vector<Condition> parseWindGrid(const std::string& spec) {
  const std::string what = "--wind-grid";
  auto at = spec.find('@');
  if (at == std::string::npos) throw InputError(what + ": \"" + spec + "\" must look like 0:315:45@5,10kt");
  std::vector<double> dirs;
  {
    std::string d = spec.substr(0, at);
    auto c1 = d.find(':'), c2 = d.rfind(':');
    if (c1 == std::string::npos || c1 == c2) throw InputError(what + ": directions must be FROM:TO:STEP, e.g. 0:315:45");
    double from = parseNumber(what, d.substr(0, c1)), to = parseNumber(what, d.substr(c1 + 1, c2 - c1 - 1)),
           step = parseNumber(what, d.substr(c2 + 1));
    if (from < 0 || to > 360 || from > to || !(step > 0)) throw InputError(what + ": need 0 <= FROM <= TO <= 360 and STEP > 0");
    for (double v = from; v <= to + 1e-9; v += step) dirs.push_back(v);
    if (dirs.size() > 72) throw InputError(what + ": more than 72 directions");
  }
  std::string speeds = spec.substr(at + 1);
  size_t unit_pos = speeds.find_first_not_of("0123456789.,");
  if (unit_pos == std::string::npos) throw InputError(what + ": speeds need a unit, e.g. 5,10kt");
  std::string unit = speeds.substr(unit_pos);
  std::vector<double> values;
  for (size_t pos = 0; pos < unit_pos;) {
    size_t comma = speeds.find(',', pos);
    if (comma == std::string::npos || comma > unit_pos) comma = unit_pos;
    values.push_back(parseSpeed(what, speeds.substr(pos, comma - pos) + unit));
    pos = comma + 1;
  }
  if (values.empty() || values.size() > 10) throw InputError(what + ": give 1 to 10 speeds");
  std::vector<Condition> out;
  for (double s : values)
    for (double d : dirs) {
      char name[64];
      std::snprintf(name, sizeof name, "wind-%03.0f-%02.0fkt", d, msToKnots(s));
      out.push_back({name, WindVector::fromDirection(degToRad(d), s)});
    }
  return out;
}

}  // namespace

int briefCommand(const std::vector<std::string>& argv) {
  std::vector<FlagSpec> flags;
  for (const auto& f : kConditionFlags)
    if (f.name != "wind-from" && f.name != "wind-speed" && f.name != "start") flags.push_back(f);
  for (const char* f : {"out", "wind-grid", "jobs"}) flags.push_back({f});
  Args args(argv, flags);
  if (args.has("help")) {
    std::fputs(kBriefHelp, stdout);
    return kExitOk;
  }
  args.rejectPositional("brief");
  const std::string site_path = args.required("site", "brief", "SITE.json");
  const std::string out = args.required("out", "brief", "DIR");
  // First, so that any failure below retracts an earlier brief's files.
  OutputFolder folder(out, "brief");
  if ((args.has("winds") || args.has("forecast")) && args.has("wind-grid"))
    throw InputError("give --winds/--forecast or --wind-grid, not both");
  dateFromFlags(args);  // an impossible --date is refused before any work
  unsigned jobs = std::max(1u, std::thread::hardware_concurrency());
  if (auto j = args.count("jobs")) {
    if (*j < 1 || *j > 256) throw InputError("--jobs: must be from 1 to 256");
    jobs = *j;
  }

  auto site = loadSiteOrThrow(site_path);
  const std::string date = args.get("date").value_or(dateInZone(nowUtc(), site->time_zone));
  std::vector<WindCondition> winds = windsFromFlags(*site, args);
  std::vector<std::string> names;
  if (winds.empty()) {
    for (const Condition& c : parseWindGrid(args.get("wind-grid").value_or("0:315:45@5,10kt"))) {
      winds.push_back(windConditionOfProfile(WindProfile(c.wind), "wind grid (a what-if, not a forecast)"));
      names.push_back(c.name);
    }
  } else {
    for (const WindCondition& w : winds) {
      std::string name = w.label;
      for (int k = 2; std::count(names.begin(), names.end(), name); ++k) name = w.label + "-" + std::to_string(k);
      names.push_back(name);
      for (const auto& warning : w.warnings) std::fprintf(stderr, "dzbrief: %s: wind: %s\n", name.c_str(), warning.c_str());
    }
  }
  PlanInputs base = inputsFromFlags(*site, args);
  // A fixed number of searches per condition (not the core count), so the
  // same brief gives the same sheets on every machine.
  if (!args.has("threads")) base.settings.threads = 1;

  std::vector<PlanInputs> inputs(winds.size(), base);
  std::vector<PlanOutcome> outcomes(winds.size());
  std::vector<IndependentVerdict> independent(winds.size());
  std::atomic<bool> disagreed{false};
  for (size_t i = 0; i < winds.size(); ++i) {
    inputs[i].wind = winds[i].wind;
    inputs[i].surface_spread = winds[i].spread;
    inputs[i].start = site->openingState(inputs[i].wind);
  }
  std::atomic<size_t> next{0}, done{0};
  std::mutex io;
  auto t0 = std::chrono::steady_clock::now();
  auto worker = [&] {
    for (size_t i; (i = next++) < winds.size();) {
      try {
        outcomes[i] = planLandingWithRetries(inputs[i], 2);  // a second seed if the first finds nothing
        bool d = false;
        independent[i] = checkIndependently(inputs[i], outcomes[i], d);
        if (d) disagreed = true;
      } catch (const InputError& e) {  // e.g. the opening rule put the start inside a volume
        outcomes[i] = PlanOutcome{};
        outcomes[i].reason = e.what();
      }
      std::lock_guard<std::mutex> lock(io);
      const PlanOutcome& o = outcomes[i];
      std::fprintf(stderr, "[%zu/%zu] %s: %s\n", ++done, winds.size(), names[i].c_str(),
                   o.verified ? ("verified, cost " + std::to_string(o.plan.cost).substr(0, 5) + ", flight " +
                                 std::to_string(static_cast<int>(o.plan.flight_time_s)) + " s")
                                    .c_str()
                              : ("NO SAFE PLAN: " + o.reason).c_str());
    }
  };
  std::vector<std::thread> pool;
  for (unsigned j = 0; j < std::min<size_t>(jobs, winds.size()); ++j) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  std::vector<SheetContext> contexts(winds.size());
  for (size_t i = 0; i < winds.size(); ++i)
    contexts[i] = {winds[i].valid_utc ? dateInZone(*winds[i].valid_utc, site->time_zone) : date, DZBRIEF_VERSION,
                   &winds[i], site->time_zone, &independent[i]};
  std::vector<std::pair<std::string, std::string>> files;
  PdfDocument pdf(842, 595, kSheetWidth, site->name + " landing patterns", contexts.front().date);
  nlohmann::json results = nlohmann::json::array();
  size_t failed = 0;
  for (size_t i = 0; i < winds.size(); ++i) {
    auto draw = [&](cairo_t* cr) { drawBriefingSheet(cr, inputs[i], outcomes[i], contexts[i]); };
    files.emplace_back(names[i] + ".png", renderPng(kSheetWidth, kSheetHeight, draw));
    if (outcomes[i].verified) {
      std::string title = site->name + " " + names[i];
      files.emplace_back(names[i] + ".kml", planKml(outcomes[i].plan, *site, title));
      files.emplace_back(names[i] + ".gpx", planGpx(outcomes[i].plan, *site, title));
    }
    pdf.addPage(draw, names[i]);
    nlohmann::json r = planSummary(inputs[i], outcomes[i], winds[i], independent[i]);
    r.erase("schedule");
    r["condition"] = names[i];
    r["sheet"] = names[i] + ".png";
    r["date"] = contexts[i].date;
    results.push_back(r);
    failed += !outcomes[i].verified;
  }
  // Contact sheet: four sheets a row at a quarter size.
  const int cols = 4, rows = static_cast<int>((winds.size() + cols - 1) / cols);
  const double thumb = 0.25;
  files.emplace_back("index.png",
            renderPng(static_cast<int>(kSheetWidth * thumb * cols) + 50, static_cast<int>(kSheetHeight * thumb * rows) + 10 * rows + 70,
                      [&](cairo_t* cr) {
                        setColour(cr, {0.1, 0.1, 0.1});
                        drawText(cr, 10, 10, site->name + " \u2014 " + contexts.front().date + ": " +
                                                 std::to_string(winds.size() - failed) + " of " +
                                                 std::to_string(winds.size()) + " conditions have a verified plan",
                                 26, true);
                        for (size_t i = 0; i < winds.size(); ++i) {
                          cairo_save(cr);
                          cairo_translate(cr, 10 + (i % cols) * (kSheetWidth * thumb + 10),
                                          60 + (i / cols) * (kSheetHeight * thumb + 10));
                          cairo_scale(cr, thumb, thumb);
                          cairo_rectangle(cr, 0, 0, kSheetWidth, kSheetHeight);
                          cairo_clip(cr);  // the sheet paints its own background
                          drawBriefingSheet(cr, inputs[i], outcomes[i], contexts[i]);
                          cairo_restore(cr);
                        }
                      }));
  files.emplace_back("briefing.pdf", pdf.finish());
  nlohmann::json summary = {{"dzbrief_version", DZBRIEF_VERSION},
                            {"site", site->file},
                            {"date", contexts.front().date},
                            {"time_zone", site->time_zone},
                            {"conditions_total", winds.size()},
                            {"conditions_verified", winds.size() - failed},
                            {"wall_time_s", wall},
                            {"jobs", jobs},
                            {"searches_per_condition", base.settings.threads},
                            {"conditions", results}};
  files.emplace_back("summary.json", jsonFileText(summary));
  folder.commit(std::move(files));
  std::fprintf(stderr, "dzbrief: %zu of %zu conditions verified in %.1f s; sheets in %s\n", winds.size() - failed,
               winds.size(), wall, out.c_str());
  if (disagreed) return kExitInternal;  // those conditions' sheets say NO SAFE PLAN, with both verdicts
  return failed == 0 ? kExitOk : kExitNoSafePlan;
}

}  // namespace dzbrief
