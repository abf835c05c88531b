#include "studies/load_files.h"

#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/json_reader.h"
#include "core/units.h"
#include "output/plan_files.h"
#include "render/briefing_sheet.h"
#include "render/load_sheet.h"

namespace dzbrief {

namespace {

using json = nlohmann::json;

std::string ordinal(size_t n) {
  const char* suffix = (n % 100 >= 11 && n % 100 <= 13) ? "th" : n % 10 == 1 ? "st" : n % 10 == 2 ? "nd" : n % 10 == 3 ? "rd" : "th";
  return std::to_string(n) + suffix;
}

json orNull(double v) { return std::isfinite(v) ? json(std::round(v * 1000) / 1000) : json(nullptr); }


std::string pairWords(const LoadPlan& load, const std::vector<LoadTrackRows>& rows, const PairSeparation& p) {
  if (std::isfinite(p.min_horizontal_m))
    return fmt::format("{} and {}, {:.0f} m ({:.0f} ft) apart over the ground while less than {:.0f} m ({:.0f} ft) "
                       "apart in height, at {:.0f} s of the load, {:.0f} ft up",
                       rows[p.a].name, rows[p.b].name, p.min_horizontal_m, metresToFeet(p.min_horizontal_m),
                       load.rule.vertical_m, metresToFeet(load.rule.vertical_m), p.min_horizontal_t_s,
                       metresToFeet(p.min_horizontal_h_m));
  return fmt::format("{} and {}, {:.0f} m ({:.0f} ft) at the closest, at {:.0f} s of the load; never within {:.0f} m "
                     "({:.0f} ft) of each other in height",
                     rows[p.a].name, rows[p.b].name, p.min_distance_m, metresToFeet(p.min_distance_m),
                     p.min_distance_t_s, load.rule.vertical_m, metresToFeet(load.rule.vertical_m));
}

json separationRuleJson(const SeparationRule& r) {
  return {{"horizontal_m", r.horizontal_m},
          {"vertical_m", r.vertical_m},
          {"touchdown", touchdownModeName(r.touchdown)},
          {"touchdown_spacing_m", r.touchdown_spacing_m},
          {"touchdown_interval_s", r.touchdown == SeparationRule::Touchdown::kSequence ? json(r.touchdown_interval_s)
                                                                                       : json(nullptr)},
          {"basis",
           "a pair is separated when at least horizontal_m apart over the ground OR vertical_m apart in height; a "
           "landed canopy holds its spot (touchdown_spacing_m) for touchdown_interval_s, or the whole load when "
           "spread. The defaults (50 m, 30 m, 20 m) are dzbrief's, not a published standard: about 4 s of flight "
           "and 6 s of descent of a sport canopy; a site sets its own in its \"load\" section"}};
}

}  // namespace

std::string jumperFolderName(size_t exit_index, const std::string& name) {
  std::string clean;
  for (unsigned char c : name) {
    if (c == '/' || c == '\\' || c < 0x20 || c == 0x7f || c == ' ' || c == ':' || c == '*' || c == '?' || c == '"' ||
        c == '<' || c == '>' || c == '|')
      clean += '-';
    else
      clean += static_cast<char>(c);
  }
  while (!clean.empty() && (clean.front() == '.' || clean.front() == '-')) clean.erase(0, 1);
  constexpr size_t kMaxBytes = 48;
  if (clean.size() > kMaxBytes) {
    size_t cut = kMaxBytes;
    while (cut > 0 && (static_cast<unsigned char>(clean[cut]) & 0xC0) == 0x80) --cut;  // not inside a character
    clean.resize(cut);
  }
  return fmt::format("{:02d}-{}", exit_index + 1, clean.empty() ? "jumper" : clean);
}

std::vector<std::pair<std::string, std::string>> loadFiles(const LoadPlan& load, const LoadSpec& spec,
                                                           const WindCondition& wind, const std::string& date) {
  std::vector<std::pair<std::string, std::string>> files;
  if (load.jumpers.empty()) return files;
  const PlanRequest& first = load.jumpers.front().request;
  const Site& site = *first.site;
  const std::vector<LoadTrackRows> rows = loadTrackRows(load.jumpers);
  const UtcTime zero = openingTime(wind, site, date);

  LoadSheetData sheet;
  sheet.load_name = load.name;
  sheet.date = date;
  sheet.version = DZBRIEF_VERSION;
  sheet.wind = windWords(first.wind.surface());
  sheet.rule = load.rule;
  sheet.verified = load.verified();
  const size_t n = load.jumpers.size(), ok = load.verifiedCount();
  size_t lost = 0;
  for (const PairSeparation& p : load.separation.pairs) lost += p.separated ? 0 : 1;
  sheet.verdict = load.verified()
                      ? fmt::format("{} of {} jumpers verified; every pair kept apart, checked every {:.1f} s", ok, n,
                                    load.separation.step_s)
                      : fmt::format("{} of {} jumpers verified; {}. This load is not planned as given: see what to "
                                    "change below.",
                                    ok, n,
                                    lost == 0 ? std::string("the plans there are keep every pair apart")
                                              : fmt::format("{} {} lost separation", lost, lost == 1 ? "pair" : "pairs"));
  sheet.separated = lost == 0;
  if (const PairSeparation* c = load.separation.closest()) {
    sheet.has_closest = true;
    sheet.closest = pairWords(load, rows, *c);
    if (std::isfinite(c->min_horizontal_m)) {
      sheet.closest_north = c->min_horizontal_north_m;
      sheet.closest_east = c->min_horizontal_east_m;
    } else {
      sheet.has_closest = false;  // never close in height: nothing to point at
      sheet.verdict += ". Closest approach: " + sheet.closest;
    }
  }

  std::vector<OtherCanopy> all;
  for (const LoadJumperPlan& j : load.jumpers) {
    LoadSheetJumper s;
    s.name = j.jumper.name;
    s.canopy = j.jumper.canopy_label;
    s.opening_h_m = j.jumper.opening.h;
    s.opening_clock_s = j.jumper.opening_clock_s;
    s.verified = j.plan.outcome.verified();
    s.landing_order = j.landing_order;
    s.touchdown_clock_s = j.touchdown_clock_s;
    if (s.verified) {
      s.cost = j.plan.outcome.plan.cost;
      s.samples = j.plan.outcome.plan.samples;
      all.push_back({j.jumper.name, j.plan.outcome.plan.samples});
    } else {
      s.problem = j.advice.empty() ? j.plan.outcome.reason : j.advice;
    }
    sheet.jumpers.push_back(std::move(s));
  }
  files.emplace_back("load.png", renderPng(kSheetWidth, kSheetHeight, [&](cairo_t* cr) { drawLoadSheet(cr, site, sheet); }));

  json jumpers = json::array();
  for (size_t i = 0; i < load.jumpers.size(); ++i) {
    const LoadJumperPlan& j = load.jumpers[i];
    const std::string folder = jumperFolderName(j.jumper.exit_index, j.jumper.name);
    const PlanOutcome& o = j.plan.outcome;
    if (o.verified()) {
      files.emplace_back(folder + "/plan.csv", planCsv(o.plan, *site.frame, j.request.wind, j.jumper.opening_clock_s));
      const std::string title = fmt::format("{} {}: {}", site.name, load.name, j.jumper.name);
      files.emplace_back(folder + "/plan.kml", planKml(j.request, o.plan, title, zero));
      files.emplace_back(folder + "/plan.gpx", planGpx(j.request, o.plan, title, zero));
    }
    std::vector<OtherCanopy> others;
    for (const OtherCanopy& k : all)
      if (k.name != j.jumper.name) others.push_back(k);
    SheetContext ctx;
    ctx.date = date;
    ctx.version = DZBRIEF_VERSION;
    ctx.wind = &wind;
    ctx.time_zone = site.time_zone;
    ctx.independent = &j.plan.independent;
    ctx.others = &others;
    ctx.load_line = fmt::format("{}: exit {} of {}, opens at {}, {}", j.jumper.name, j.jumper.exit_index + 1,
                                load.jumpers.size(), loadClockText(j.jumper.opening_clock_s),
                                j.landing_order ? fmt::format("lands {} at {}", ordinal(j.landing_order),
                                                              loadClockText(j.touchdown_clock_s))
                                                : std::string("NO SEPARATED PLAN"));
    files.emplace_back(folder + "/sheet.png", renderPng(kSheetWidth, kSheetHeight,
                                                        [&](cairo_t* cr) { drawBriefingSheet(cr, j.request, o, ctx); }));
    json r = planSummary(j.request, o, wind, j.plan.independent);
    r.erase("schedule");
    r.erase("wind_source");
    r["name"] = j.jumper.name;
    r["folder"] = folder;
    r["exit_index"] = j.jumper.exit_index;
    r["exit_clock_s"] = j.jumper.exit_clock_s;
    r["opening_clock_s"] = j.jumper.opening_clock_s;
    r["planned_as"] = j.planned_as;
    r["landing_order"] = j.landing_order ? json(j.landing_order) : json(nullptr);
    r["touchdown_clock_s"] = o.verified() ? json(j.touchdown_clock_s) : json(nullptr);
    if (!j.advice.empty()) r["advice"] = j.advice;
    if (j.alone_cost) r["alone_cost"] = *j.alone_cost;
    jumpers.push_back(r);
  }

  json pairs = json::array();
  for (const PairSeparation& p : load.separation.pairs) {
    pairs.push_back({{"a", rows[p.a].name},
                     {"b", rows[p.b].name},
                     {"separated", p.separated},
                     {"min_horizontal_m", orNull(p.min_horizontal_m)},
                     {"min_horizontal_at",
                      std::isfinite(p.min_horizontal_m)
                          ? json{{"t_s", p.min_horizontal_t_s},
                                 {"north_m", p.min_horizontal_north_m},
                                 {"east_m", p.min_horizontal_east_m},
                                 {"h_m", p.min_horizontal_h_m}}
                          : json(nullptr)},
                     {"min_distance_m", orNull(p.min_distance_m)},
                     {"min_distance_t_s", std::isfinite(p.min_distance_m) ? json(p.min_distance_t_s) : json(nullptr)},
                     {"failure", p.failure.empty() ? json(nullptr) : json(p.failure)}});
  }
  json summary = {{"dzbrief_version", DZBRIEF_VERSION},
                  {"summary_version", kSummaryVersion},
                  {"site", site.file},
                  {"load", {{"file", spec.file}, {"name", load.name}}},
                  {"date", date},
                  {"wind_source", windSourceSummary(wind, site.time_zone)},
                  {"separation", separationRuleJson(load.rule)},
                  {"verified", load.verified()},
                  {"planning",
                   {{"order", load.reordered ? "repaired: jumpers left without a plan planned first"
                                             : "expected landing order"},
                    {"repair_rounds", load.repair_rounds}}},
                  {"jumpers_total", n},
                  {"jumpers_verified", ok},
                  {"separation_check",
                   {{"separated", load.separation.separated},
                    {"step_s", load.separation.step_s},
                    {"instants", load.separation.instants},
                    {"pairs_checked", load.separation.pairs.size()}}},
                  {"closest", sheet.closest.empty() ? json(nullptr) : json(sheet.closest)},
                  {"wall_time_s", load.wall_s},
                  {"jumpers", jumpers},
                  {"pairs", pairs}};
  if (load.alone_separation)
    summary["alone"] = {{"separated", load.alone_separation->separated},
                        {"pairs_lost", std::count_if(load.alone_separation->pairs.begin(),
                                                     load.alone_separation->pairs.end(),
                                                     [](const PairSeparation& p) { return !p.separated; })}};
  files.emplace_back("summary.json", jsonFileText(summary));
  return files;
}

}  // namespace dzbrief
