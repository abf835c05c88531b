// dzbrief compare: a human canopy flight (FlySight) against the planner from
// the same opening state and wind, with the relative optimality gap (ROG) of
// Fainkich et al., Sec. VI.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "core/diagnostics.h"
#include "core/json_reader.h"
#include "core/file_io.h"
#include "core/output_folder.h"
#include "output/plan_files.h"
#include "core/units.h"
#include "flysight/track.h"
#include "planner/landing_planner.h"
#include "render/canvas.h"

namespace dzbrief {

namespace {

const char* kCompareHelp = R"(usage: dzbrief compare --track FILE --out DIR [--site SITE.json] [options]

Reads a FlySight 1 or 2 track, finds the canopy flight, estimates the wind
(least squares: ground velocity = air velocity + wind), the airspeed, the glide
ratio and the pilot's bank from the turn rate, and plans from the same opening
state and wind (best of 10 seeded runs, as in the paper). Writes
DIR/summary.json, DIR/rog.csv and DIR/compare.png.

options:
  --site SITE.json   plan at a site (its volumes and landing area); without it
                     the landing area is a 100 m square around the actual landing
  --seed N           first of the 10 seeds (default 1)
  --time SECONDS     budget per run (default 2)
  --estimated        plan with the estimated airspeed and glide instead of the
                     paper's V = 15 m/s, L/D = 3
)";

// Value of a cumulative series at normalised time tau in [0, 1].
double at(const std::vector<double>& t, const std::vector<double>& v, double tau) {
  double T = t.back(), x = tau * T;
  auto it = std::lower_bound(t.begin(), t.end(), x);
  if (it == t.begin()) return v.front();
  if (it == t.end()) return v.back();
  size_t i = it - t.begin();
  double u = (x - t[i - 1]) / std::max(t[i] - t[i - 1], 1e-9);
  return v[i - 1] + u * (v[i] - v[i - 1]);
}

std::unique_ptr<Site> squareSite(const CanopyFlight& f, const std::string& file) {
  auto site = std::make_unique<Site>();
  site->file = file;
  site->name = "FlySight comparison (100 m square around the landing point)";
  site->origin = {f.landing_lat, f.landing_lon};
  site->field_elevation_m = f.landing_h_msl;
  site->frame = std::make_unique<LocalFrame>(site->origin);
  SiteFeature lz;
  lz.name = "Landing square";
  lz.kind = FeatureKind::kLandingArea;
  Polygon2 sq;
  for (auto [x, y] : {std::pair{-50.0, -50.0}, {50.0, -50.0}, {50.0, 50.0}, {-50.0, 50.0}}) sq.push_back(Point2(x, y));
  lz.drawn = lz.area = Area({PolygonWithHoles2(sq)});
  site->map.features.push_back(lz);
  double reach = 500;
  for (size_t i = 0; i < f.t.size(); ++i) reach = std::max({reach, std::abs(f.north[i]) + 500, std::abs(f.east[i]) + 500});
  site->workspace = {-reach, reach, -reach, reach, *std::max_element(f.h.begin(), f.h.end()) + 300};
  return site;
}

}  // namespace

int compareCommand(const std::vector<std::string>& argv) {
  Args args(argv, {{"track"}, {"out"}, {"site"}, {"seed"}, {"time"}, {"estimated", false}, {"help", false}});
  if (args.has("help")) {
    std::fputs(kCompareHelp, stdout);
    return kExitOk;
  }
  const std::string track_path = args.required("track", "compare", "FILE");
  auto out = args.get("out");
  if (!out) throw InputError("compare: --out DIR is required");
  double budget = args.number("time").value_or(2.0);
  if (!(budget > 0 && budget <= 600)) throw InputError("--time: must be in (0, 600] seconds");
  unsigned first_seed = args.count("seed").value_or(1);

  Track track = loadFlySight(track_path);
  CanopyPhase phase = findCanopyPhase(track);
  CanopyFlight human = analyseCanopyFlight(track, phase);

  std::unique_ptr<Site> site;
  FlightState start;
  const TrackPoint& dp = track.points[phase.deploy];
  if (auto s = args.get("site")) {
    site = loadSiteOrThrow(*s);
    LocalPoint lp = site->frame->toLocal({dp.lat, dp.lon});
    start = {lp.north, lp.east, dp.h_msl - site->field_elevation_m, human.heading.front(), 0};
  } else {
    site = squareSite(human, track_path);
    start = {human.north.front(), human.east.front(), human.h.front(), human.heading.front(), 0};
  }
  OutputFolder folder(*out, "compare");

  PlanInputs in;
  in.site = site.get();
  in.canopy = site->canopy;
  in.canopy.name = args.has("estimated") ? "estimated from the track" : "paper Sec. VI (V = 15 m/s, L/D = 3)";
  in.canopy.airspeed_ms = args.has("estimated") ? human.airspeed_ms : 15.0;
  in.canopy.glide_ratio = args.has("estimated") ? human.glide_ratio : 3.0;
  in.wind = WindProfile(human.wind);
  in.start = start;
  in.start.heading = wrapPi(in.start.heading);
  in.settings = site->planner;
  in.settings.time_s = budget;
  in.settings.iterations = 0;

  // Best of 10 runs, as in the paper.
  PlanOutcome best;
  unsigned best_seed = 0;
  for (unsigned k = 0; k < 10; ++k) {
    in.settings.seed = first_seed + k;
    PlanOutcome o = planLanding(in);
    std::fprintf(stderr, "[%u/10] seed %u: %s\n", k + 1, in.settings.seed,
                 o.verified ? ("cost " + std::to_string(o.plan.cost)).c_str() : o.reason.c_str());
    if (o.verified && (!best.verified || o.plan.cost < best.plan.cost)) {
      best = std::move(o);
      best_seed = in.settings.seed;
    }
  }
  in.settings.seed = best_seed;
  bool disagreed = false;
  const IndependentVerdict independent = checkIndependently(in, best, disagreed);
  if (disagreed) return kExitInternal;

  std::vector<double> at_t, at_c, at_b;
  if (best.verified)
    for (const auto& s : best.plan.samples) {
      at_t.push_back(s.t);
      at_c.push_back(s.state.cost);
      at_b.push_back(s.bank);
    }
  const double human_cost = human.cost.back();
  std::string csv = "tau,human_cost,algorithm_cost,rog\n";
  std::vector<double> taus, rogs;
  for (int i = 0; i <= 100; ++i) {
    double tau = i / 100.0, ch = at(human.t, human.cost, tau);
    double ca = best.verified ? at(at_t, at_c, tau) : NAN;
    double rog = (ch - ca) / human_cost;
    char row[128];
    std::snprintf(row, sizeof row, "%.2f,%.6f,%.6f,%.6f\n", tau, ch, ca, rog);
    csv += row;
    taus.push_back(tau);
    rogs.push_back(rog);
  }
  WindVector w = human.wind;
  nlohmann::json summary = {
      {"track", track_path},
      {"format", track.format},
      {"site", args.get("site").value_or("")},
      {"canopy_phase",
       {{"had_freefall", phase.had_freefall},
        {"deploy_time_s", track.points[phase.deploy].t},
        {"land_time_s", track.points[phase.land].t},
        {"duration_s", track.points[phase.land].t - track.points[phase.deploy].t},
        {"deploy_height_m", human.h.front()},
        {"track_start_utc", track.start_time}}},
      {"wind_from_deg", headingDeg(w.fromRad())},
      {"wind_speed_ms", w.speed()},
      {"wind_speed_kt", msToKnots(w.speed())},
      {"estimated_airspeed_ms", human.airspeed_ms},
      {"estimated_glide_ratio", human.glide_ratio},
      {"planned_with", {{"airspeed_ms", in.canopy.airspeed_ms}, {"glide_ratio", in.canopy.glide_ratio}}},
      {"human_cost", human_cost},
      {"algorithm_cost", best.verified ? nlohmann::json(best.plan.cost) : nlohmann::json(nullptr)},
      {"rog_final", best.verified ? nlohmann::json((human_cost - best.plan.cost) / human_cost) : nlohmann::json(nullptr)},
      {"best_seed", best_seed},
      {"runs", 10},
      {"verified", best.verified},
  };
  if (!best.verified) summary["reason"] = best.reason;
  if (best.verified) summary["independent_check"] = independentSummary(independent);
  const std::vector<std::string> dropped = track.droppedRowNotes();
  summary["dropped_rows"] = track.dropped_rows;
  summary["warnings"] = dropped;
  for (const auto& n : dropped) std::fprintf(stderr, "dzbrief: %s: %s\n", track_path.c_str(), n.c_str());

  // Picture: both tracks top-down, the ROG curve (as the paper's Fig. 7) and the bank histories.
  std::string png = renderPng(1800, 700, [&](cairo_t* cr) {
    setColour(cr, {0.1, 0.1, 0.1});
    char title[256];
    std::snprintf(title, sizeof title, "%s: human %.2f vs planner %s rad\u00b2 s, ROG %s   (wind from %03.0f\u00b0 at %.1f m/s)",
                  std::filesystem::path(track_path).filename().c_str(), human_cost,
                  best.verified ? std::to_string(best.plan.cost).substr(0, 5).c_str() : "-",
                  best.verified ? std::to_string((human_cost - best.plan.cost) / human_cost).substr(0, 5).c_str() : "-",
                  headingDeg(w.fromRad()), w.speed());
    drawTextLine(cr, 20, 12, title, 22, true, 1760);
    if (!dropped.empty()) {
      std::string all;
      for (const auto& n : dropped) all += (all.empty() ? "" : "; ") + n;
      setColour(cr, {0.72, 0.05, 0.05});
      drawTextLine(cr, 20, 40, "Track: " + all, 13, false, 1760);
      setColour(cr, {0.1, 0.1, 0.1});
    }
    // Top-down.
    double x0 = 20, y0 = 60, size = 620;
    double span = 100;
    for (size_t i = 0; i < human.t.size(); ++i) span = std::max({span, std::abs(human.north[i]), std::abs(human.east[i])});
    if (best.verified)
      for (const auto& s : best.plan.samples) span = std::max({span, std::abs(s.state.north), std::abs(s.state.east)});
    double k = size / (2.2 * span);
    auto X = [&](double e) { return x0 + size / 2 + e * k; };
    auto Y = [&](double n) { return y0 + size / 2 - n * k; };
    cairo_set_source_rgb(cr, 0.96, 0.95, 0.9);
    cairo_rectangle(cr, x0, y0, size, size);
    cairo_fill(cr);
    cairo_set_source_rgba(cr, 0.2, 0.65, 0.25, 0.6);
    for (const auto& feat : site->map.features)
      if (feat.kind == FeatureKind::kLandingArea) {
        const auto& b = feat.drawn.bbox();
        cairo_rectangle(cr, X(b.xmin()), Y(b.ymax()), (b.xmax() - b.xmin()) * k, (b.ymax() - b.ymin()) * k);
        cairo_fill(cr);
      }
    auto line = [&](const std::vector<double>& n, const std::vector<double>& e, Rgb c) {
      setColour(cr, c);
      cairo_set_line_width(cr, 2.5);
      for (size_t i = 0; i < n.size(); ++i) (i ? cairo_line_to : cairo_move_to)(cr, X(e[i]), Y(n[i]));
      cairo_stroke(cr);
    };
    line(human.north, human.east, {0.85, 0.35, 0.1});
    if (best.verified) {
      std::vector<double> n, e;
      for (const auto& s : best.plan.samples) n.push_back(s.state.north), e.push_back(s.state.east);
      line(n, e, {0.15, 0.45, 0.8});
    }
    setColour(cr, {0.1, 0.1, 0.1});
    drawText(cr, x0 + 10, y0 + size - 50, "orange: human (FlySight)   blue: planner", 15);
    drawText(cr, x0 + 10, y0 + size - 28, "north up; green: landing area; the square is " + std::to_string(static_cast<int>(2.2 * span)) + " m wide", 15);
    // Plots.
    auto plot = [&](double px, double py, double pw, double ph, const char* name, double lo, double hi,
                    const std::vector<std::pair<std::vector<double>, Rgb>>& series, const std::vector<double>& xs_tau) {
      setColour(cr, {0.1, 0.1, 0.1});
      drawText(cr, px, py - 26, name, 17, true);
      cairo_set_source_rgb(cr, 0.97, 0.97, 0.97);
      cairo_rectangle(cr, px, py, pw, ph);
      cairo_fill(cr);
      auto PY = [&](double v) { return py + ph - (v - lo) / (hi - lo) * ph; };
      cairo_set_source_rgb(cr, 0.6, 0.6, 0.6);
      cairo_move_to(cr, px, PY(0));
      cairo_line_to(cr, px + pw, PY(0));
      cairo_stroke(cr);
      for (const auto& [v, c] : series) {
        setColour(cr, c);
        cairo_set_line_width(cr, 2);
        bool started = false;
        for (size_t i = 0; i < v.size(); ++i) {
          if (!std::isfinite(v[i])) continue;
          double xx = px + (xs_tau.empty() ? double(i) / (v.size() - 1) : xs_tau[i]) * pw;
          (started ? cairo_line_to : cairo_move_to)(cr, xx, PY(std::clamp(v[i], lo, hi)));
          started = true;
        }
        cairo_stroke(cr);
      }
      setColour(cr, {0.2, 0.2, 0.2});
      drawText(cr, px - 6, py - 8, std::to_string(hi).substr(0, 4), 12, false, Align::kRight);
      drawText(cr, px - 6, py + ph - 8, std::to_string(lo).substr(0, 5), 12, false, Align::kRight);
      drawText(cr, px + pw, py + ph + 4, "normalised time", 12, false, Align::kRight);
      cairo_rectangle(cr, px, py, pw, ph);
      cairo_stroke(cr);
    };
    plot(720, 90, 1040, 250, "ROG(t) = (c_h(t) - c_a(t)) / c_h(1)", -0.2, 1.0, {{rogs, {0.15, 0.45, 0.8}}}, taus);
    // Both bank histories resampled on normalised time.
    std::vector<double> hb, ab, fine;
    for (int i = 0; i <= 1000; ++i) fine.push_back(i / 1000.0);
    for (double tau : fine) {
      hb.push_back(radToDeg(at(human.t, human.bank, tau)));
      if (best.verified) ab.push_back(radToDeg(at(at_t, at_b, tau)));
    }
    plot(720, 400, 1040, 250, "Bank angle, deg (orange: human, blue: planner)", -45, 45,
         {{hb, {0.85, 0.35, 0.1}}, {ab, {0.15, 0.45, 0.8}}}, fine);
  });
  folder.commit({{"summary.json", jsonFileText(summary)}, {"rog.csv", csv}, {"compare.png", png}});
  std::fprintf(stderr, "dzbrief: wind from %03.0f at %.1f m/s; human cost %.3f; planner %s; ROG %s\n",
               headingDeg(w.fromRad()), w.speed(), human_cost,
               best.verified ? std::to_string(best.plan.cost).c_str() : "none",
               best.verified ? std::to_string((human_cost - best.plan.cost) / human_cost).c_str() : "-");
  return best.verified ? kExitOk : kExitNoSafePlan;
}

}  // namespace dzbrief
