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
#include "core/file_io.h"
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
  DIR/summary.json      each condition's result
  DIR/<condition>.kml, .gpx   the verified track for Google Earth / GPS units

options:
  --wind-grid FROM:TO:STEP@S1,S2,...UNIT
                        directions FROM..TO every STEP degrees, at each speed
                        (default 0:315:45@5,10kt: 8 directions x 2 speeds)
  --winds FILE          the day's forecast instead of a grid: every hour of an
                        Open-Meteo JSON (or one, with --hour H) becomes a
                        sheet; also a profile CSV, an FB bulletin (--station)
                        or a METAR
  --date YYYY-MM-DD     date printed on the sheets (default: today)
  --time SECONDS        planning budget per condition (default 5)
  --iterations N        planning budget per condition in SST iterations
  --jobs N              conditions planned in parallel (default: the CPU count)
  --threads N           searches per condition (default: the CPU count
                        divided among the jobs)
  --seed N  --method NAME  --speed V  --glide LD   as for dzbrief plan
                        (a condition with no solution is tried once more
                        with the next seed)

exit status:
  0  every condition has a verified plan
  1  some conditions have no safe plan (their sheets say so)
  2  bad input
  3  internal error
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

std::string today() {
  std::time_t t = std::time(nullptr);
  char buf[16];
  std::strftime(buf, sizeof buf, "%Y-%m-%d", std::localtime(&t));
  return buf;
}

bool validDate(const std::string& d) {
  int y, m, day;
  char extra;
  return d.size() == 10 && std::sscanf(d.c_str(), "%4d-%2d-%2d%c", &y, &m, &day, &extra) == 3 && m >= 1 && m <= 12 &&
         day >= 1 && day <= 31;
}

}  // namespace

int briefCommand(const std::vector<std::string>& argv) {
  std::vector<FlagSpec> flags;
  for (const auto& f : kConditionFlags)
    if (f.name != "wind-from" && f.name != "wind-speed" && f.name != "start") flags.push_back(f);
  for (const char* f : {"out", "wind-grid", "date", "jobs"}) flags.push_back({f});
  Args args(argv, flags);
  if (args.has("help")) {
    std::fputs(kBriefHelp, stdout);
    return kExitOk;
  }
  if (!args.positional().empty()) throw InputError("brief: unexpected argument \"" + args.positional()[0] + "\"");
  auto site_path = args.get("site");
  if (!site_path) throw InputError("brief: --site SITE.json is required (see dzbrief brief --help)");
  auto out = args.get("out");
  if (!out) throw InputError("brief: --out DIR is required (see dzbrief brief --help)");
  if (args.has("winds") && args.has("wind-grid")) throw InputError("give --winds FILE or --wind-grid, not both");
  std::string date = args.get("date").value_or(today());
  if (!validDate(date)) throw InputError("--date: \"" + date + "\" is not YYYY-MM-DD");
  unsigned jobs = std::max(1u, std::thread::hardware_concurrency());
  if (auto j = args.count("jobs")) {
    if (*j < 1 || *j > 256) throw InputError("--jobs: must be from 1 to 256");
    jobs = *j;
  }

  auto site = loadSiteOrThrow(*site_path);
  std::vector<Condition> conditions;
  std::vector<WindProfile> profiles;
  if (args.has("winds")) {
    for (const WindCondition& w : windsFromFlags(*site, args)) {
      std::string name = w.label;
      for (char& c : name)
        if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-') c = '-';
      conditions.push_back({"winds-" + name, w.wind.surface()});
      profiles.push_back(w.wind);
      if (!w.note.empty()) std::fprintf(stderr, "dzbrief: %s: note: %s\n", w.label.c_str(), w.note.c_str());
    }
  } else {
    conditions = parseWindGrid(args.get("wind-grid").value_or("0:315:45@5,10kt"));
    for (const auto& c : conditions) profiles.emplace_back(c.wind);
  }
  PlanInputs base = inputsFromFlags(*site, args);
  // The cores are shared between conditions first, then between the searches of each.
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  if (!args.has("threads"))
    base.settings.threads = std::max<unsigned>(1, cores / std::max<size_t>(1, std::min<size_t>(jobs, conditions.size())));
  prepareOutputDir(*out);

  std::vector<PlanInputs> inputs(conditions.size(), base);
  std::vector<PlanOutcome> outcomes(conditions.size());
  for (size_t i = 0; i < conditions.size(); ++i) {
    inputs[i].wind = profiles[i];
    inputs[i].start = site->openingState(inputs[i].wind);
  }
  std::atomic<size_t> next{0}, done{0};
  std::mutex io;
  auto t0 = std::chrono::steady_clock::now();
  auto worker = [&] {
    for (size_t i; (i = next++) < conditions.size();) {
      try {
        outcomes[i] = planLandingWithRetries(inputs[i], 2);  // a second seed if the first finds nothing
      } catch (const InputError& e) {  // e.g. the opening rule put the start inside a volume
        outcomes[i] = PlanOutcome{};
        outcomes[i].reason = e.what();
      }
      std::lock_guard<std::mutex> lock(io);
      const PlanOutcome& o = outcomes[i];
      std::fprintf(stderr, "[%zu/%zu] %s: %s\n", ++done, conditions.size(), conditions[i].name.c_str(),
                   o.verified ? ("verified, cost " + std::to_string(o.plan.cost).substr(0, 5) + ", flight " +
                                 std::to_string(static_cast<int>(o.plan.flight_time_s)) + " s")
                                    .c_str()
                              : ("NO SAFE PLAN: " + o.reason).c_str());
    }
  };
  std::vector<std::thread> pool;
  for (unsigned j = 0; j < std::min<size_t>(jobs, conditions.size()); ++j) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  namespace fs = std::filesystem;
  SheetContext ctx{date, DZBRIEF_VERSION};
  AtomicFileSet files;
  PdfDocument pdf(842, 595, kSheetWidth, kSheetHeight);  // A4 landscape, points
  nlohmann::json results = nlohmann::json::array();
  size_t failed = 0;
  for (size_t i = 0; i < conditions.size(); ++i) {
    auto draw = [&](cairo_t* cr) { drawBriefingSheet(cr, inputs[i], outcomes[i], ctx); };
    files.add((fs::path(*out) / (conditions[i].name + ".png")).string(), renderPng(kSheetWidth, kSheetHeight, draw));
    if (outcomes[i].verified) {
      std::string title = site->name + " " + conditions[i].name;
      files.add((fs::path(*out) / (conditions[i].name + ".kml")).string(), planKml(outcomes[i].plan, *site, title));
      files.add((fs::path(*out) / (conditions[i].name + ".gpx")).string(), planGpx(outcomes[i].plan, *site, title));
    }
    pdf.addPage(draw);
    nlohmann::json r = planSummary(inputs[i], outcomes[i]);
    r.erase("schedule");
    r["condition"] = conditions[i].name;
    r["sheet"] = conditions[i].name + ".png";
    results.push_back(r);
    failed += !outcomes[i].verified;
  }
  // Contact sheet: four sheets a row at a quarter size.
  const int cols = 4, rows = static_cast<int>((conditions.size() + cols - 1) / cols);
  const double thumb = 0.25;
  files.add((fs::path(*out) / "index.png").string(),
            renderPng(static_cast<int>(kSheetWidth * thumb * cols) + 50, static_cast<int>(kSheetHeight * thumb * rows) + 10 * rows + 70,
                      [&](cairo_t* cr) {
                        setColour(cr, {0.1, 0.1, 0.1});
                        drawText(cr, 10, 10, site->name + " \u2014 " + date + ": " +
                                                 std::to_string(conditions.size() - failed) + " of " +
                                                 std::to_string(conditions.size()) + " conditions have a verified plan",
                                 26, true);
                        for (size_t i = 0; i < conditions.size(); ++i) {
                          cairo_save(cr);
                          cairo_translate(cr, 10 + (i % cols) * (kSheetWidth * thumb + 10),
                                          60 + (i / cols) * (kSheetHeight * thumb + 10));
                          cairo_scale(cr, thumb, thumb);
                          cairo_rectangle(cr, 0, 0, kSheetWidth, kSheetHeight);
                          cairo_clip(cr);  // the sheet paints its own background
                          drawBriefingSheet(cr, inputs[i], outcomes[i], ctx);
                          cairo_restore(cr);
                        }
                      }));
  files.add((fs::path(*out) / "briefing.pdf").string(), pdf.finish());
  nlohmann::json summary = {{"dzbrief_version", DZBRIEF_VERSION},
                            {"site", site->file},
                            {"date", date},
                            {"conditions_total", conditions.size()},
                            {"conditions_verified", conditions.size() - failed},
                            {"wall_time_s", wall},
                            {"jobs", jobs},
                            {"conditions", results}};
  files.add((fs::path(*out) / "summary.json").string(), summary.dump(2) + "\n");
  files.commit();
  std::fprintf(stderr, "dzbrief: %zu of %zu conditions verified in %.1f s; sheets in %s\n", conditions.size() - failed,
               conditions.size(), wall, out->c_str());
  return failed == 0 ? kExitOk : kExitNoSafePlan;
}

}  // namespace dzbrief
