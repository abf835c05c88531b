#include "studies/briefing.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>
#include <optional>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "core/diagnostics.h"
#include "core/json_reader.h"
#include "core/parallel.h"
#include "core/time.h"
#include "core/units.h"
#include "output/plan_files.h"
#include "pilot/pilot_model.h"
#include "render/briefing_sheet.h"
#include "render/canvas.h"
#include "robust/robust_planner.h"
#include "site/site_map.h"

namespace dzbrief {

namespace {
/// A condition's file stem: wind-DDD-SSkt.
std::string windLabel(double from_deg, double speed_ms) {
  return fmt::format("wind-{:03.0f}-{:02.0f}kt", from_deg, msToKnots(speed_ms));
}
}  // namespace

WindCondition whatIfCondition(const WindProfile& wind, const std::string& source) {
  WindCondition c;
  c.wind = wind;
  c.source = source;
  c.surface_measured = true;
  const WindVector w = wind.surface();
  c.label = windLabel(w.isCalm() ? 0.0 : headingDeg(w.fromRad()), w.speed());
  return c;
}

std::vector<BriefingCondition> windGridConditions(const std::vector<double>& from_deg,
                                                  const std::vector<double>& speeds_ms) {
  std::vector<BriefingCondition> out;
  for (double s : speeds_ms)
    for (double d : from_deg) {
      WindCondition w = whatIfCondition(WindProfile(WindVector::fromDirection(degToRad(d), s)),
                                        "wind grid (a what-if, not a forecast)");
      w.label = windLabel(d, s);  // the grid's direction, even at 0 kt, so that every sheet has its own name
      out.push_back({w.label, w});
    }
  return out;
}

std::vector<BriefingCondition> forecastConditions(const std::vector<WindCondition>& winds) {
  std::vector<BriefingCondition> out;
  auto taken = [&](const std::string& name) {
    return std::any_of(out.begin(), out.end(), [&](const BriefingCondition& c) { return c.name == name; });
  };
  for (const WindCondition& w : winds) {
    std::string name = w.label;
    for (int k = 2; taken(name); ++k) name = w.label + "-" + std::to_string(k);
    out.push_back({name, w});
  }
  return out;
}

size_t Briefing::verifiedCount() const {
  return std::count_if(plans.begin(), plans.end(), [](const CheckedPlan& p) { return p.outcome.verified(); });
}

bool Briefing::checksDisagree() const {
  return std::any_of(plans.begin(), plans.end(), [](const CheckedPlan& p) { return p.checks_disagree; });
}

namespace {

// A neighbour's plan as a pilot would fly it in this condition's wind:
// along its ground track, not by its bank schedule (pilot/pilot_model.h),
// either moving the hand-over for the wind found, as pilots do, or keeping
// the plan's hand-over point. Its schedule flown in a stronger wind drifts
// off the track and round other sides of the volumes; its track keeps the
// way round and ends nearly safe (Elsinore 180 deg/10 kt from the 5 kt
// plan's loop round the runways' far ends, which 10 kt's own search seldom
// finds).
WarmStart neighboursTrackFlownHere(const PlanRequest& here, const PlanRequest& theirs, const PlanOutcome& their_plan,
                                   bool move_handover) {
  const FinalApproachRules& rules = here.site->final_approach;
  PilotParams pilot;
  pilot.adjust_handover = move_handover;
  return {scheduleOf(flyLikeAPilot(their_plan.plan.samples, theirs.wind, CanopyModel(here.canopy), here.wind, rules,
                                   rules.finalHeading(here.wind.surface()), pilot)),
          true};
}

// Nearby winds give nearby plans: a condition whose plan costs clearly more
// than a nearby condition's (or that found none) gets smoother rounds from
// each of its nearest conditions' plans (their bank schedules), and one
// whose plan costs more than the nearest condition's at all gets rounds from
// that plan's track flown here; it keeps a cheaper verified plan (checked
// independently again). Returns which conditions' plans it replaced. Given
// those of a pass before (`replaced_before`), it gives only the starts that
// pass could not: from a replaced plan whose first one was not cheaper
// enough. The rounds are of fixed size and see only the plans held when the
// pass began, so a brief stays deterministic. A plan kept was made for the
// main rank of landing areas: `planned_for` says so.
std::vector<bool> warmStartFromNeighbours(Briefing& b, unsigned jobs, std::vector<PlanRequest>& planned_for,
                                          const std::vector<bool>* replaced_before) {
  constexpr size_t kNeighbours = 3;
  constexpr double kClearlyCheaper = 0.9;
  const size_t n = b.conditions.size();
  auto usable = [&](size_t k) {
    const PlanOutcome& o = b.plans[k].outcome;
    return o.verified() && !o.landing.alternate();
  };
  std::vector<std::vector<WarmStart>> starts(n);
  for (size_t i = 0; i < n; ++i) {
    const PlanOutcome& own = b.plans[i].outcome;
    if (!(usable(i) || own.status == PlanStatus::kNotFound)) continue;
    const WindVector wi = b.conditions[i].wind.wind.surface();
    std::vector<std::pair<double, size_t>> near;
    for (size_t j = 0; j < n; ++j) {
      if (j == i || !usable(j)) continue;
      const WindVector wj = b.conditions[j].wind.wind.surface();
      near.emplace_back(std::hypot(wi.north - wj.north, wi.east - wj.east), j);
    }
    std::sort(near.begin(), near.end());
    const std::optional<double> mine = own.verified() ? std::optional<double>(own.plan.cost) : std::nullopt;
    const std::optional<double> mine_first = b.warm_started_from_cost[i] ? b.warm_started_from_cost[i] : mine;
    for (size_t k = 0; k < std::min(kNeighbours, near.size()); ++k) {
      const size_t j = near[k].second;
      if (replaced_before && !(*replaced_before)[j]) continue;
      const PlanOutcome& other = b.plans[j].outcome;
      const std::optional<double>& theirs_first = b.warm_started_from_cost[j];
      auto cheaper = [](double theirs, const std::optional<double>& own_cost, double fraction) {
        return !own_cost || theirs < fraction * *own_cost;
      };
      // In a second pass, only where j's first plan was not cheap enough.
      auto cheaperBy = [&](double fraction) {
        return cheaper(other.plan.cost, mine, fraction) &&
               (!replaced_before || !theirs_first || !cheaper(*theirs_first, mine_first, fraction));
      };
      if (cheaperBy(kClearlyCheaper)) starts[i].push_back({other.search.schedule, false});
      // The nearest neighbour's track, both ways: a descent from a nearly
      // safe start is a toss of its random moves, and two starts the same
      // way round win it more often (Elsinore 180 deg/10 kt over seeds
      // 5-12: within 5% of the best known on 2 of 8 with the moved
      // hand-over alone, on 6 with both). Every neighbour's tracks gave
      // the same there, and made the README's brief 20.2 s, not 18.2. Its
      // way round can pay where its cost alone does not say so (Prairie
      // Strip 045 deg/10 kt, seed 5: 0.4375 from its own plan of 0.4405,
      // 0.3895 from the track of 045 deg/5 kt's plan of 0.3966).
      if (k == 0 && cheaperBy(1.0))
        for (bool move_handover : {true, false})
          starts[i].push_back(neighboursTrackFlownHere(b.requests[i], b.requests[j], other, move_handover));
    }
  }
  const std::vector<std::vector<int>> ranks = landingAreaGroups(b.requests.front().site->map.features);
  std::vector<char> replaced(n, 0);  // not vector<bool>: the jobs write it in parallel
  forEachIndex(n, jobs, [&](size_t i) {
    if (starts[i].empty()) return;
    try {
      PlanRequest in = b.requests[i];
      if (ranks.size() > 1) in.landing_areas = ranks.front();  // the main rank, as planAndCheck tried first
      const PlanOutcome& before = b.plans[i].outcome;
      PlanOutcome after = polishFrom(in, before, starts[i]);
      if (!after.verified() || (before.verified() && after.plan.cost >= before.plan.cost)) return;
      // A cheaper plan for the forecast is made robust in turn (when asked),
      // and never replaces a robust plan unless it is robust as well.
      RobustReport robust = makeRobust(in, after);
      const RobustReport& had = b.plans[i].robust;
      if (had.requested && had.robust && (!robust.robust || after.plan.cost >= before.plan.cost)) return;
      CheckedPlan checked = checkOutcome(in, std::move(after));
      checked.robust = std::move(robust);
      if (checked.checks_disagree) b.warm_start_withheld[i] = checked.outcome.reason;
      if (!checked.outcome.verified()) return;  // kept only when both checks pass
      // The main rank: `before` either landed there or found nothing anywhere.
      checked.outcome.landing = before.landing;
      checked.outcome.landing.passed_over.clear();
      // The first pass's cost, when a second pass replaces a plan again.
      if (before.verified() && !b.warm_started_from_cost[i]) b.warm_started_from_cost[i] = before.plan.cost;
      b.plans[i] = std::move(checked);
      planned_for[i] = std::move(in);
      replaced[i] = 1;
    } catch (const InputError&) {
      // The first pass already reported this condition's bad input.
    }
  });
  return std::vector<bool>(replaced.begin(), replaced.end());
}

}  // namespace

std::vector<WindProfile> forecastNeighbours(const std::vector<BriefingCondition>& conditions, size_t i) {
  std::vector<WindProfile> out;
  const std::optional<UtcTime>& at = conditions[i].wind.valid_utc;
  if (!at) return out;
  for (size_t j = 0; j < conditions.size(); ++j) {
    const std::optional<UtcTime>& other = conditions[j].wind.valid_utc;
    if (j != i && other && std::abs(std::chrono::duration<double>(*other - *at).count()) <= kForecastSpreadWindowS)
      out.push_back(conditions[j].wind.wind);
  }
  return out;
}

Briefing planBriefing(const PlanRequest& base, std::vector<BriefingCondition> conditions, unsigned jobs,
                      const BriefingProgress& progress) {
  Briefing b;
  b.conditions = std::move(conditions);
  const size_t n = b.conditions.size();
  b.requests.assign(n, base);
  b.plans.resize(n);
  b.holding.resize(n);
  b.envelope.resize(n);
  for (size_t i = 0; i < n; ++i) {
    b.requests[i].setWind(b.conditions[i].wind.wind, b.conditions[i].wind.spread);
    RobustSpec& robust = b.requests[i].settings.robust;
    if (robust.pending()) robust = forecastSpread(b.conditions[i].wind.wind, b.conditions[i].wind.spread,
                                                  forecastNeighbours(b.conditions, i));
  }
  size_t done = 0;
  std::mutex progress_mutex;
  const auto t0 = std::chrono::steady_clock::now();
  forEachIndex(n, jobs, [&](size_t i) {
    try {
      b.plans[i] = planAndCheck(b.requests[i], 2);  // a second seed if the first finds nothing
    } catch (const InputError& e) {  // e.g. the opening rule put the start inside a volume
      CheckedPlan refused;
      refused.outcome.reason = e.what();
      b.plans[i] = std::move(refused);
    }
    std::lock_guard<std::mutex> lock(progress_mutex);
    if (progress) progress(++done, n, b.conditions[i], b.plans[i]);
  });
  b.warm_start_withheld.assign(b.conditions.size(), "");
  b.warm_started_from_cost.assign(b.conditions.size(), std::nullopt);
  std::vector<PlanRequest> planned_for = b.requests;
  // A second pass from the plans the first one replaced: a cheaper plan
  // passes its way round on to its own neighbours (Prairie Strip
  // 090 deg/5 kt, seed 7, from 045 deg/5 kt's plan once warm-started).
  const std::vector<bool> replaced = warmStartFromNeighbours(b, jobs, planned_for, nullptr);
  warmStartFromNeighbours(b, jobs, planned_for, &replaced);
  // Once, for the plans kept (a warm start replaces some of the first pass's).
  forEachIndex(n, jobs, [&](size_t i) {
    b.holding[i] = holdingArea(planned_for[i], b.plans[i].outcome);
    b.envelope[i] = windEnvelope(planned_for[i], b.plans[i].outcome);
  });
  b.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return b;
}

namespace {
/// A grid point's direction: a constant what-if wind named wind-DDD-SSkt
/// (DDD is the grid's own direction, even at 0 kt); nullopt for a forecast.
std::optional<double> gridDirection(const BriefingCondition& c) {
  if (c.wind.valid_utc || !c.wind.wind.isConstant() || c.name.size() < 13 || c.name.rfind("wind-", 0) != 0 ||
      !std::all_of(c.name.begin() + 5, c.name.begin() + 8, [](char ch) { return ch >= '0' && ch <= '9'; }))
    return std::nullopt;
  return std::stod(c.name.substr(5, 3));
}
}  // namespace

std::string bracketText(const std::vector<BriefingCondition>& conditions, size_t i) {
  auto gridWind = [&](size_t k, double& from_deg, double& speed_kt) {
    const auto d = gridDirection(conditions[k]);
    if (!d) return false;
    from_deg = *d;
    speed_kt = msToKnots(conditions[k].wind.wind.surface().speed());
    return true;
  };
  double d0, s0;
  if (!gridWind(i, d0, s0) || s0 < 0.5) return "";
  // Nearest neighbours: counter-clockwise and clockwise at this speed, lower and higher at this direction.
  double ccw = 360, cw = 360, lower = 1e9, higher = 1e9;
  std::string ccw_name, cw_name, lower_name, higher_name;
  for (size_t k = 0; k < conditions.size(); ++k) {
    double d, sp;
    if (k == i || !gridWind(k, d, sp)) continue;
    if (std::abs(sp - s0) < 0.5) {
      const double right = std::fmod(d - d0 + 720, 360), left = 360 - right;
      if (right > 0 && right < cw) cw = right, cw_name = conditions[k].name;
      if (left > 0 && left < ccw) ccw = left, ccw_name = conditions[k].name;
    } else if (std::abs(d - d0) < 0.5) {
      if (sp < s0 && s0 - sp < lower) lower = s0 - sp, lower_name = conditions[k].name;
      if (sp > s0 && sp - s0 < higher) higher = sp - s0, higher_name = conditions[k].name;
    }
  }
  if (ccw_name.empty() && cw_name.empty() && lower_name.empty() && higher_name.empty()) return "";
  const double from_lo = std::fmod(d0 - (ccw_name.empty() ? 0 : ccw / 2) + 360, 360);
  const double from_hi = std::fmod(d0 + (cw_name.empty() ? 0 : cw / 2) + 360, 360);
  const double kt_lo = lower_name.empty() ? s0 : s0 - lower / 2, kt_hi = higher_name.empty() ? s0 : s0 + higher / 2;
  std::string text = fmt::format("nearest sheet for winds from {:03.0f}–{:03.0f}° at {:.0f}–{:.0f} kt, "
                                 "verified only for {:03.0f}° {:.0f} kt.",
                                 from_lo, from_hi, kt_lo, kt_hi, d0, s0);
  std::vector<std::string> next;
  for (const std::string* name : {&ccw_name, &cw_name, &lower_name, &higher_name})
    if (!name->empty() && std::find(next.begin(), next.end(), *name) == next.end()) next.push_back(*name);
  if (!next.empty()) text += fmt::format(" Neighbours: {}.", fmt::join(next, ", "));
  return text;
}

std::vector<IndexCell> indexCells(const std::vector<BriefingCondition>& conditions, const std::vector<CheckedPlan>& plans) {
  std::vector<IndexCell> cells(conditions.size());
  // A wind grid: a column per direction and a row per speed; otherwise (a
  // forecast's hours) in order, four to a row.
  std::vector<double> directions, speeds;
  bool grid = true;
  for (const BriefingCondition& c : conditions) {
    const auto d = gridDirection(c);
    if (!d) {
      grid = false;
      break;
    }
    directions.push_back(*d);
    speeds.push_back(std::round(msToKnots(c.wind.wind.surface().speed())));
  }
  auto sortedUnique = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
    return v;
  };
  const std::vector<double> cols = sortedUnique(directions), rows = sortedUnique(speeds);
  for (size_t i = 0; i < conditions.size(); ++i) {
    const WindVector w = conditions[i].wind.wind.surface();
    const std::string wind = w.isCalm() ? std::string("calm")
                                        : fmt::format("from {:03.0f}\u00b0 at {:.0f} kt", headingDeg(w.fromRad()), msToKnots(w.speed()));
    cells[i].caption = grid ? wind : conditions[i].name + "  " + wind;
    cells[i].verified = plans[i].outcome.verified();
    if (grid) {
      cells[i].col = static_cast<int>(std::find(cols.begin(), cols.end(), directions[i]) - cols.begin());
      cells[i].row = static_cast<int>(std::find(rows.begin(), rows.end(), speeds[i]) - rows.begin());
    } else {
      cells[i].col = static_cast<int>(i % 4);
      cells[i].row = static_cast<int>(i / 4);
    }
  }
  return cells;
}

std::vector<std::pair<std::string, std::string>> briefingFiles(const Briefing& b, const std::string& date,
                                                               unsigned jobs) {
  const size_t n = b.conditions.size();
  const Site& site = *b.requests.front().site;
  std::vector<SheetContext> contexts(n);
  for (size_t i = 0; i < n; ++i) {
    const WindCondition& w = b.conditions[i].wind;
    contexts[i] = {w.valid_utc ? dateInZone(*w.valid_utc, site.time_zone) : date, DZBRIEF_VERSION, &w, site.time_zone,
                   &b.plans[i].independent, &b.holding[i], bracketText(b.conditions, i), &b.envelope[i],
                   &b.plans[i].robust, /*others=*/nullptr, /*load_line=*/""};
  }
  auto drawSheet = [&](cairo_t* cr, size_t i) {
    drawBriefingSheet(cr, b.requests[i], b.plans[i].outcome, contexts[i]);
  };
  const size_t verified = b.verifiedCount();
  // The PDF, the index and each sheet's PNG, `jobs` at a time (Pango gives
  // each thread its own font map). The PDF's pages must be drawn in order,
  // one after another, so it is one task, and the first to start.
  std::string pdf_bytes, index_png;
  std::vector<std::string> pngs(n);
  forEachIndex(n + 2, jobs, [&](size_t task) {
    if (task == 0) {
      PdfDocument pdf(842, 595, kSheetWidth, site.name + " landing patterns", contexts.front().date);
      for (size_t i = 0; i < n; ++i) pdf.addPage([&](cairo_t* cr) { drawSheet(cr, i); }, b.conditions[i].name);
      pdf_bytes = pdf.finish();
    } else if (task == 1) {
      index_png = renderIndexPng(
          fmt::format("{} \u2014 {}: {} of {} conditions have a verified plan", site.name, contexts.front().date,
                      verified, n),
          indexCells(b.conditions, b.plans),
          [&](cairo_t* cr, size_t i) { drawBriefingMap(cr, b.requests[i], b.plans[i].outcome, contexts[i]); });
    } else {
      const size_t i = task - 2;
      pngs[i] = renderPng(kSheetWidth, kSheetHeight, [&](cairo_t* cr) { drawSheet(cr, i); });
    }
  });

  std::vector<std::pair<std::string, std::string>> files;
  nlohmann::json results = nlohmann::json::array();
  for (size_t i = 0; i < n; ++i) {
    const std::string& name = b.conditions[i].name;
    const PlanOutcome& o = b.plans[i].outcome;
    files.emplace_back(name + ".png", std::move(pngs[i]));
    if (o.verified()) {
      const UtcTime opening = openingTime(b.conditions[i].wind, site, contexts[i].date);
      files.emplace_back(name + ".kml", planKml(b.requests[i], o.plan, site.name + " " + name, opening));
      files.emplace_back(name + ".gpx", planGpx(b.requests[i], o.plan, site.name + " " + name, opening));
      files.emplace_back(name + "-flysight.csv", planFlySightCsv(o.plan, site, opening));
    }
    nlohmann::json r = planSummary(b.requests[i], o, b.conditions[i].wind, b.plans[i].independent);
    r.erase("schedule");
    r["condition"] = name;
    r["sheet"] = name + ".png";
    r["date"] = contexts[i].date;
    if (!contexts[i].bracket.empty()) r["nearest_sheet_for"] = contexts[i].bracket;
    if (const WindEnvelope& e = b.envelope[i]; e.computed) r["wind_envelope"] = windEnvelopeSummary(e);
    if (const RobustReport& rr = b.plans[i].robust; rr.requested) r["robust"] = robustSummary(rr);
    if (i < b.warm_start_withheld.size() && !b.warm_start_withheld[i].empty())
      r["warm_start_withheld"] = b.warm_start_withheld[i];
    if (i < b.warm_started_from_cost.size() && b.warm_started_from_cost[i])
      r["warm_started_from_cost"] = *b.warm_started_from_cost[i];
    if (const HoldingArea& h = b.holding[i]; h.found)
      r["holding_area"] = {{"height_m", h.height_m},
                           {"heading_deg", headingDeg(h.entry.state.heading)},
                           {"entry", {{"north_m", h.entry.state.north}, {"east_m", h.entry.state.east}}},
                           {"cell_m", h.cell_m},
                           {"cells_safe", h.cells.size()},
                           {"cells_tried", h.tried},
                           {"area_m2", h.cells.size() * h.cell_m * h.cell_m},
                           {"time_s", h.time_s}};
    results.push_back(r);
  }
  files.emplace_back("index.png", std::move(index_png));
  files.emplace_back("briefing.pdf", std::move(pdf_bytes));
  const nlohmann::json summary = {{"dzbrief_version", DZBRIEF_VERSION},
                                  {"summary_version", kSummaryVersion},
                                  {"site", site.file},
                                  {"date", contexts.front().date},
                                  {"time_zone", site.time_zone},
                                  {"conditions_total", n},
                                  {"conditions_verified", verified},
                                  {"wall_time_s", b.wall_s},
                                  {"jobs", jobs},
                                  {"searches_per_condition", b.requests.front().settings.threads},
                                  {"conditions", results}};
  files.emplace_back("summary.json", jsonFileText(summary));
  return files;
}

}  // namespace dzbrief
