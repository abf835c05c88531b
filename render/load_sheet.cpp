#include "render/load_sheet.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "core/units.h"
#include "render/briefing_sheet.h"
#include "render/canvas.h"
#include "render/site_layer.h"

namespace dzbrief {

namespace {

constexpr double kMapX = 20, kMapY = 104, kMapW = 1090, kMapH = 1036;
constexpr double kPanelX = 1130, kPanelW = kSheetWidth - kPanelX - 20;
constexpr double kMarkEveryS = 30.0;
constexpr double kInsetPx = 340;  // the landing-area inset, in the map's lower right

// A touchdown: a disc in the track's colour with its landing order in white.
void drawTouchdownDisc(cairo_t* cr, double x, double y, double radius, Rgb colour, size_t order) {
  cairo_new_path(cr);  // text drawing leaves a current point: no line to the arc
  cairo_arc(cr, x, y, radius, 0, 2 * kPi);
  setColour(cr, colour);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_set_line_width(cr, radius / 6);
  cairo_stroke(cr);
  drawText(cr, x, y - radius * 0.75, std::to_string(order), radius * 1.2, true, Align::kCentre);
}

// A north/east box grown point by point: {north_min, north_max, east_min, east_max}.
struct Extent {
  double v[4] = {std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                 std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  void include(double north, double east) {
    v[0] = std::min(v[0], north);
    v[1] = std::max(v[1], north);
    v[2] = std::min(v[2], east);
    v[3] = std::max(v[3], east);
  }
  bool empty() const { return !std::isfinite(v[0]); }
};

MapFrame loadFrame(const Site& site, const LoadSheetData& d) {
  Extent ext;
  for (const LoadSheetJumper& j : d.jumpers)
    for (const FlightSample& s : j.samples) ext.include(s.state.north, s.state.east);
  for (const SiteFeature& f : site.map.features)
    if (f.kind == FeatureKind::kLandingArea) {
      const CGAL::Bbox_2& b = f.drawn.bbox();
      ext.include(b.ymin(), b.xmin());
      ext.include(b.ymax(), b.xmax());
    }
  if (ext.empty()) siteExtent(site, ext.v);
  for (double* lo_hi : {ext.v, ext.v + 2}) {
    const double grow = std::max(0.0, 600.0 - (lo_hi[1] - lo_hi[0])) / 2 + 0.05 * (lo_hi[1] - lo_hi[0]);
    lo_hi[0] -= grow;
    lo_hi[1] += grow;
  }
  // The tracks fit left of the landing-area inset, then the frame widens
  // back to the whole map about the same scale.
  MapFrame f = MapFrame::fit(kMapX, kMapY, kMapW - kInsetPx - 20, kMapH, ext.v[0], ext.v[1], ext.v[2], ext.v[3]);
  f.centre_east += (kInsetPx + 20) / 2 / f.px_per_m;
  f.w = kMapW;
  return f;
}

void drawTracks(cairo_t* cr, const LoadSheetData& d, const MapFrame& f, LabelPlacer& placer) {
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  for (size_t i = 0; i < d.jumpers.size(); ++i) {
    const auto& s = d.jumpers[i].samples;
    if (s.empty()) continue;
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_set_line_width(cr, 6);
    cairo_move_to(cr, f.px(s.front().state.east), f.py(s.front().state.north));
    for (const FlightSample& p : s) cairo_line_to(cr, f.px(p.state.east), f.py(p.state.north));
    cairo_stroke(cr);
    setColour(cr, loadTrackColour(i));
    cairo_set_line_width(cr, 3);
    cairo_move_to(cr, f.px(s.front().state.east), f.py(s.front().state.north));
    for (const FlightSample& p : s) {
      cairo_line_to(cr, f.px(p.state.east), f.py(p.state.north));
      placer.avoid(f.px(p.state.east), f.py(p.state.north));
    }
    cairo_stroke(cr);
  }
  // Marks every 30 s of the load's clock on each track (a white-ringed dot;
  // each whole minute also labelled), so that two tracks that cross can be
  // told apart in time.
  for (size_t i = 0; i < d.jumpers.size(); ++i) {
    const LoadSheetJumper& j = d.jumpers[i];
    if (j.samples.empty()) continue;
    double next = std::ceil(j.opening_clock_s / kMarkEveryS) * kMarkEveryS;
    for (const FlightSample& p : j.samples) {
      const double t = j.opening_clock_s + p.t;
      if (t + 1e-9 < next) continue;
      const double x = f.px(p.state.east), y = f.py(p.state.north);
      cairo_new_path(cr);  // text drawing leaves a current point: no line to the arc
      cairo_arc(cr, x, y, 4.5, 0, 2 * kPi);
      cairo_set_source_rgb(cr, 1, 1, 1);
      cairo_fill_preserve(cr);
      setColour(cr, loadTrackColour(i));
      cairo_set_line_width(cr, 2);
      cairo_stroke(cr);
      if (std::fmod(next, 60.0) < 1e-6) {
        const std::string text = loadClockText(next);
        const double w = textWidth(cr, text, 11, false) + 4;
        const PageBox at = placer.place({{x + 6, y - 7, w, 14}, {x - 6 - w, y - 7, w, 14}, {x - w / 2, y + 6, w, 14},
                                         {x - w / 2, y - 20, w, 14}});
        setColour(cr, loadTrackColour(i));
        drawTextLine(cr, at.x + 2, at.y, text, 11, false, w);
      }
      next += kMarkEveryS;
    }
  }
  // Touchdowns, numbered in landing order.
  for (size_t i = 0; i < d.jumpers.size(); ++i) {
    const LoadSheetJumper& j = d.jumpers[i];
    if (j.samples.empty() || j.landing_order == 0) continue;
    drawTouchdownDisc(cr, f.px(j.samples.back().state.east), f.py(j.samples.back().state.north), 11,
                      loadTrackColour(i), j.landing_order);
  }
}

Rgb closestColour(const LoadSheetData& d) {
  return d.separated ? Rgb{0.15, 0.15, 0.2} : Rgb{0.8, 0.05, 0.05};
}

void drawClosest(cairo_t* cr, const LoadSheetData& d, const MapFrame& f) {
  if (!d.has_closest) return;
  const double x = f.px(d.closest_east), y = f.py(d.closest_north);
  // Red is for danger: a closest approach that keeps the rule is marked in ink.
  const Rgb mark = closestColour(d);
  setColour(cr, mark);
  cairo_set_line_width(cr, 3);
  cairo_new_path(cr);
  cairo_arc(cr, x, y, 22, 0, 2 * kPi);
  cairo_stroke(cr);
  cairo_move_to(cr, x + 16, y - 16);
  cairo_line_to(cr, x + 40, y - 40);
  cairo_stroke(cr);
  const double w = std::min(textWidth(cr, "closest approach", 14, true) + 10, 300.0);
  drawOverlayBox(cr, x + 40, y - 58, w, 22);
  setColour(cr, mark);
  drawTextLine(cr, x + 45, y - 55, "closest approach", 14, true, w - 10);
}

// The landing area close up, where the touchdowns crowd: each track's last
// 40 s and its touchdown disc, in the corner of the map.
void drawLandingInset(cairo_t* cr, const Site& site, const LoadSheetData& d, double x, double y, double size) {
  constexpr double kLastS = 40.0;
  Extent ext;
  for (const SiteFeature& f : site.map.features)
    if (f.kind == FeatureKind::kLandingArea && f.priority <= 1 && !f.off_field) {
      const CGAL::Bbox_2& b = f.drawn.bbox();
      ext.include(b.ymin(), b.xmin());
      ext.include(b.ymax(), b.xmax());
    }
  for (const LoadSheetJumper& j : d.jumpers)
    if (!j.samples.empty()) ext.include(j.samples.back().state.north, j.samples.back().state.east);
  if (ext.empty()) return;
  drawOverlayBox(cr, x, y, size, size);
  const MapFrame f = MapFrame::fit(x + 6, y + 26, size - 12, size - 32, ext.v[0] - 25, ext.v[1] + 25,
                                    ext.v[2] - 25, ext.v[3] + 25);
  cairo_save(cr);
  cairo_rectangle(cr, x + 6, y + 26, size - 12, size - 32);
  cairo_clip(cr);
  drawSiteLayer(cr, f, site, false);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  for (size_t i = 0; i < d.jumpers.size(); ++i) {
    const auto& s = d.jumpers[i].samples;
    if (s.empty()) continue;
    cairo_new_path(cr);
    setColour(cr, loadTrackColour(i));
    cairo_set_line_width(cr, 3);
    bool started = false;
    for (const FlightSample& p : s) {
      if (p.t < s.back().t - kLastS) continue;
      if (!started) cairo_move_to(cr, f.px(p.state.east), f.py(p.state.north));
      else cairo_line_to(cr, f.px(p.state.east), f.py(p.state.north));
      started = true;
    }
    cairo_stroke(cr);
  }
  for (size_t i = 0; i < d.jumpers.size(); ++i) {
    const LoadSheetJumper& j = d.jumpers[i];
    if (j.samples.empty() || j.landing_order == 0) continue;
    drawTouchdownDisc(cr, f.px(j.samples.back().state.east), f.py(j.samples.back().state.north), 9,
                      loadTrackColour(i), j.landing_order);
  }
  cairo_restore(cr);
  setColour(cr, {0.1, 0.1, 0.1});
  drawTextLine(cr, x + 8, y + 5, fmt::format("Landing area: the last {:.0f} s of each track", kLastS), 13, true, size - 16);
}

double drawJumperTable(cairo_t* cr, const LoadSheetData& d, double x, double y, double w) {
  setColour(cr, {0.1, 0.1, 0.1});
  y += drawText(cr, x, y, "Jumpers, in exit order", 20, true) + 6;
  const double cols[] = {x, x + 34, x + 230, x + 370, x + 450, x + 515};
  const char* heads[] = {"land", "jumper", "canopy", "opens", "at", "lands"};
  for (size_t c = 0; c < 6; ++c) drawTextLine(cr, cols[c], y, heads[c], 13, true, 200);
  y += 20;
  const double row_h = std::min(26.0, 560.0 / std::max<size_t>(1, d.jumpers.size()));
  const double size = std::min(14.0, row_h - 8);
  for (size_t i = 0; i < d.jumpers.size(); ++i) {
    const LoadSheetJumper& j = d.jumpers[i];
    setColour(cr, loadTrackColour(i));
    cairo_rectangle(cr, x, y + 2, 26, row_h - 6);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 1, 1, 1);
    drawText(cr, x + 13, y + 2, j.landing_order ? std::to_string(j.landing_order) : "\u2013", size, true, Align::kCentre);
    setColour(cr, j.verified ? Rgb{0.1, 0.1, 0.1} : Rgb{0.8, 0.05, 0.05});
    drawTextLine(cr, cols[1], y + 2, j.name, size, j.verified ? false : true, cols[2] - cols[1] - 8);
    drawTextLine(cr, cols[2], y + 2, j.canopy, size, false, cols[3] - cols[2] - 8);
    drawTextLine(cr, cols[3], y + 2, fmt::format("{:.0f} ft", metresToFeet(j.opening_h_m)), size, false, 80);
    drawTextLine(cr, cols[4], y + 2, loadClockText(j.opening_clock_s), size, false, 70);
    drawTextLine(cr, cols[5], y + 2, j.verified ? loadClockText(j.touchdown_clock_s) : "NO PLAN", size, !j.verified,
                 x + w - cols[5]);
    y += row_h;
  }
  return y;
}

}  // namespace

std::string loadClockText(double t) {
  const long s = std::lround(std::max(0.0, t));
  return fmt::format("{}:{:02d}", s / 60, s % 60);
}

Rgb loadTrackColour(size_t i) {
  // Sixteen colours that stay distinct on a white map and in print
  // (Kelly's colours of maximum contrast, without white, black and the
  // map's own greys), then repeated.
  static const Rgb kColours[] = {
      {0.95, 0.76, 0.00}, {0.53, 0.34, 0.57}, {0.95, 0.52, 0.00}, {0.63, 0.79, 0.95}, {0.75, 0.00, 0.20},
      {0.76, 0.70, 0.50}, {0.00, 0.53, 0.34}, {0.90, 0.56, 0.67}, {0.00, 0.40, 0.65}, {0.98, 0.58, 0.47},
      {0.38, 0.31, 0.59}, {0.96, 0.65, 0.00}, {0.70, 0.27, 0.42}, {0.86, 0.83, 0.00}, {0.53, 0.18, 0.09},
      {0.55, 0.71, 0.00}};
  return kColours[i % (sizeof kColours / sizeof kColours[0])];
}

void drawLoadSheet(cairo_t* cr, const Site& site, const LoadSheetData& d) {
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  setColour(cr, {0.1, 0.1, 0.1});
  drawTextLine(cr, 20, 14, d.load_name + " \u2014 " + site.name, 30, true, kSheetWidth - 420);
  drawTextLine(cr, 20, 52, d.wind + "   \u00b7   " + d.date + "   \u00b7   heights above the landing area", 20, false,
               kSheetWidth - 420);
  drawTextLine(cr, 20, 78,
               fmt::format("Time on the load's clock: 0:00 is the first canopy open. Dots every 30 s, labelled each "
                           "minute; touchdowns numbered in landing order."),
               14, false, kSheetWidth - 40);
  if (!d.verified) setColour(cr, {0.8, 0.05, 0.05});
  drawText(cr, kSheetWidth - 20, 22,
           d.verified ? "LOAD VERIFIED" : d.separated ? "NOT ALL JUMPERS PLANNED" : "LOAD NOT SEPARATED", 26, true,
           Align::kRight);

  const MapFrame f = loadFrame(site, d);
  cairo_save(cr);
  cairo_rectangle(cr, f.x, f.y, f.w, f.h);
  cairo_clip(cr);
  drawSiteLayer(cr, f, site, false);
  LabelPlacer placer(f);
  avoidFeatureEdges(placer, f, site);
  placer.occupy({f.x + f.w - 110, f.y + 10, 100, 90});
  placer.occupy({f.x + 20, f.y + f.h - 72, f.w / 5 + 30, 60});
  placer.occupy({f.x + f.w - kInsetPx - 14, f.y + f.h - kInsetPx - 14, kInsetPx, kInsetPx});
  drawTracks(cr, d, f, placer);
  drawClosest(cr, d, f);
  drawFeatureLabels(cr, f, site, placer);
  cairo_restore(cr);
  drawNorthArrow(cr, f.x + f.w - 60, f.y + 18, 54);
  drawScaleBar(cr, f, f.x + 34, f.y + f.h - 44);
  drawLandingInset(cr, site, d, f.x + f.w - kInsetPx - 14, f.y + f.h - kInsetPx - 14, kInsetPx);
  cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, f.x, f.y, f.w, f.h);
  cairo_stroke(cr);

  double y = kMapY;
  if (!d.verified) setColour(cr, {0.8, 0.05, 0.05});
  else setColour(cr, {0.1, 0.1, 0.1});
  y += drawText(cr, kPanelX, y, d.verdict, 18, true, Align::kLeft, kPanelW) + 10;
  setColour(cr, {0.1, 0.1, 0.1});
  const SeparationRule& r = d.rule;
  y += drawText(cr, kPanelX, y,
                fmt::format("Separation: at least {:.0f} m ({:.0f} ft) apart over the ground, or {:.0f} m ({:.0f} ft) "
                            "in height, at every moment; touchdowns {}, at least {:.0f} m ({:.0f} ft) apart{}.",
                            r.horizontal_m, metresToFeet(r.horizontal_m), r.vertical_m, metresToFeet(r.vertical_m),
                            r.touchdown == SeparationRule::Touchdown::kSpread ? "spread over the landing area"
                                                                              : "sequenced on the spot",
                            r.touchdown_spacing_m, metresToFeet(r.touchdown_spacing_m),
                            r.touchdown == SeparationRule::Touchdown::kSpread
                                ? ""
                                : fmt::format(" or {:.0f} s apart", r.touchdown_interval_s)),
                15, false, Align::kLeft, kPanelW) +
       8;
  if (d.has_closest) {
    setColour(cr, closestColour(d));
    y += drawText(cr, kPanelX, y, "Closest approach: " + d.closest, 15, true, Align::kLeft, kPanelW) + 12;
  }
  y = drawJumperTable(cr, d, kPanelX, y, kPanelW) + 10;
  for (const LoadSheetJumper& j : d.jumpers) {
    if (j.problem.empty() || y > 1120) continue;
    setColour(cr, {0.8, 0.05, 0.05});
    y += drawText(cr, kPanelX, y, j.name + ": " + j.problem, 13, false, Align::kLeft, kPanelW) + 6;
  }

  setColour(cr, {0.3, 0.3, 0.3});
  cairo_move_to(cr, 20, 1150);
  cairo_line_to(cr, kSheetWidth - 20, 1150);
  cairo_stroke(cr);
  drawTextLine(cr, 20, 1160,
               "Each plan verified every 0.1 s by the planner and re-checked independently; every pair of canopies "
               "checked every 0.1 s of the load's clock by a separate check. dzbrief " + d.version,
               15, false, kSheetWidth - 40);
  drawText(cr, kSheetWidth - 20, 1220,
           "A planning aid, not a substitute for the DZ brief, the load organiser or your judgement. Keep looking.", 13,
           false, Align::kRight);
}

}  // namespace dzbrief
