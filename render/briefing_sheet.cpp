#include "render/briefing_sheet.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include <fmt/format.h>

#include "core/time.h"
#include "core/unit_words.h"
#include "core/units.h"
#include "pattern/pattern.h"
#include "render/canvas.h"
#include "render/plot.h"
#include "render/site_layer.h"

namespace dzbrief {

namespace {

constexpr double kMapX = 20, kMapY = 104, kMapW = kMapPixelsW, kMapH = kMapPixelsH;
constexpr double kPanelX = 1130, kPanelW = 604;

// Altitude colours, from the opening (dark blue) to the ground (orange).
Rgb altitudeColour(double fraction) {
  const Rgb stops[] = {{0.93, 0.42, 0.08}, {0.95, 0.78, 0.10}, {0.20, 0.70, 0.55}, {0.15, 0.45, 0.80}, {0.22, 0.12, 0.50}};
  double t = std::clamp(fraction, 0.0, 1.0) * 4;
  int i = std::min(3, static_cast<int>(t));
  double u = t - i;
  return {stops[i].r + (stops[i + 1].r - stops[i].r) * u, stops[i].g + (stops[i + 1].g - stops[i].g) * u,
          stops[i].b + (stops[i + 1].b - stops[i].b) * u};
}

/// The main map: the pattern and the landing areas it may use, with a
/// margin, at no less than kMinMapSpanM across; without a plan, the whole
/// site. A long runway or road then no longer shrinks the pattern. The
/// pattern keeps below the wind box, `wind_box_h` tall (a forecast's table
/// of levels makes it taller than the corners' usual inset).
constexpr double kMinMapSpanM = 600.0;
/// The legend (lower right) and the overview inset (lower left), drawn over the map.
constexpr double kLegendW = 300, kLegendH = 204;
constexpr double kInsetW = 280, kInsetH = 210;

/// The boxes over the map's lower corners: the legend and the inset.
std::array<PageBox, 2> lowerCornerBoxes(const MapFrame& f) {
  return {PageBox{f.x + f.w - kLegendW - 14, f.y + f.h - kLegendH - 14, kLegendW, kLegendH},
          PageBox{f.x + 14, f.y + f.h - kInsetH - 14, kInsetW, kInsetH}};
}

/// Widens an extent {north min, north max, east min, east max} to hold a point.
void includePoint(double ext[4], double north, double east) {
  ext[0] = std::min(ext[0], north);
  ext[1] = std::max(ext[1], north);
  ext[2] = std::min(ext[2], east);
  ext[3] = std::max(ext[3], east);
}

MapFrame sheetFrame(const PlanRequest& in, const PlanOutcome& o, double wind_box_h) {
  double ext[4];
  if (!o.verified()) {
    siteExtent(*in.site, ext);
  } else {
    ext[0] = ext[2] = std::numeric_limits<double>::infinity();
    ext[1] = ext[3] = -std::numeric_limits<double>::infinity();
  }
  auto include = [&](double n, double e) { includePoint(ext, n, e); };
  include(in.start.north, in.start.east);
  if (o.verified()) {
    for (const auto& s : o.plan.samples) include(s.state.north, s.state.east);
    const auto& features = in.site->map.features;
    for (size_t i = 0; i < features.size(); ++i) {
      const bool used = in.landing_areas.empty() ? features[i].kind == FeatureKind::kLandingArea
                                                 : std::count(in.landing_areas.begin(), in.landing_areas.end(), int(i)) > 0;
      if (!used) continue;
      const CGAL::Bbox_2& b = features[i].drawn.bbox();
      include(b.ymin(), b.xmin());
      include(b.ymax(), b.xmax());
    }
    for (double* lo_hi : {ext, ext + 2}) {
      const double grow = std::max(0.0, kMinMapSpanM - (lo_hi[1] - lo_hi[0])) / 2 + 0.04 * (lo_hi[1] - lo_hi[0]);
      lo_hi[0] -= grow;
      lo_hi[1] += grow;
    }
  }
  if (!o.verified()) return MapFrame::fit(kMapX, kMapY, kMapW, kMapH, ext[0], ext[1], ext[2], ext[3]);
  // The pattern fits inside the corners' furniture (wind box, legend, inset):
  // fitted to a rectangle inset from the map, then widened back about the
  // same centre and scale.
  constexpr double kInsetX = 220, kInsetY = 140;
  const double top = std::max(kInsetY, 14 + wind_box_h + 14);
  MapFrame f = MapFrame::fit(kMapX + kInsetX, kMapY + top, kMapW - 2 * kInsetX, kMapH - top - kInsetY, ext[0], ext[1],
                             ext[2], ext[3]);
  f.x = kMapX;
  f.y = kMapY;
  f.w = kMapW;
  f.h = kMapH;
  // The widened map's centre is the fitted rectangle's, which a tall wind box moves down.
  f.centre_north += (top - kInsetY) / 2 / f.px_per_m;
  // The lower corners' boxes are larger than the inset: a track that runs
  // into a corner (an opening far off to one side) would go under the
  // legend or the inset, and with it the opening or a turn's number. Zoom
  // out about the same centre until no point of the track is under either.
  auto hidden = [&](const MapFrame& m) {
    const std::array<PageBox, 2> boxes = lowerCornerBoxes(m);
    auto under = [&](double north, double east) {
      return std::any_of(boxes.begin(), boxes.end(), [&](const PageBox& b) {
        return PageBox{b.x - 8, b.y - 8, b.w + 16, b.h + 16}.contains(m.px(east), m.py(north));
      });
    };
    return under(in.start.north, in.start.east) ||
           std::any_of(o.plan.samples.begin(), o.plan.samples.end(),
                       [&](const FlightSample& s) { return under(s.state.north, s.state.east); });
  };
  for (int k = 0; k < 16 && hidden(f); ++k) f.px_per_m *= 0.92;
  return f;
}

// A boxed label beside a map point: right, left, above or below it, or a
// little further away, wherever it hides the least.
void label(cairo_t* cr, double x, double y, const std::string& text, LabelPlacer& placer, double size = 14) {
  const double w = textWidth(cr, text, size, true) + 10, h = size * 1.5, gap = 12;
  std::vector<PageBox> candidates;
  for (double shift : {0.0, 1.2, -1.2, 2.4, -2.4}) {
    const double dy = shift * h;
    candidates.push_back({x + gap, y - h / 2 + dy, w, h});
    candidates.push_back({x - gap - w, y - h / 2 + dy, w, h});
    if (shift == 0.0) {
      candidates.push_back({x - w / 2, y - gap - h, w, h});
      candidates.push_back({x - w / 2, y + gap, w, h});
    }
  }
  const PageBox b = placer.place(candidates);
  cairo_save(cr);
  // A leader line when the label had to move away from its point.
  const double nx = std::clamp(x, b.x, b.x + b.w), ny = std::clamp(y, b.y, b.y + b.h);
  if (std::hypot(nx - x, ny - y) > gap + 4) {
    setColour(cr, {0.15, 0.15, 0.15});
    cairo_set_line_width(cr, 1.5);
    cairo_move_to(cr, x, y);
    cairo_line_to(cr, nx, ny);
    cairo_stroke(cr);
  }
  cairo_new_path(cr);
  cairo_set_source_rgba(cr, 1, 1, 1, 0.88);
  cairo_rectangle(cr, b.x, b.y, b.w, b.h);
  cairo_fill(cr);
  setColour(cr, {0.05, 0.05, 0.05});
  drawText(cr, b.x + 5, b.y + size * 0.1, text, size, true);
  cairo_restore(cr);
}

std::string altitudeText(double h) { return fmt::format("{:.0f} ft / {:.0f} m", metresToFeet(h), h); }

// The wind box: the surface (or lowest) wind with an arrow, the levels the
// descent passes through (lowest first), and every warning about the wind.
constexpr double kWindBoxW = 390;
constexpr size_t kMaxWindRows = 10;

std::vector<WindLevel> windRows(const PlanRequest& in) {
  std::vector<WindLevel> levels = in.wind.levelsBetween(0.0, in.start.h);
  if (levels.size() <= 1 && in.wind.isConstant()) return {};
  if (levels.size() > kMaxWindRows) {  // evenly spaced, keeping the lowest and highest
    std::vector<WindLevel> picked;
    for (size_t k = 0; k < kMaxWindRows; ++k) picked.push_back(levels[k * (levels.size() - 1) / (kMaxWindRows - 1)]);
    levels = picked;
  }
  return levels;
}

double windBoxHeight(cairo_t* cr, const WindBoxText& text) {
  double h = 120 + (text.rows.empty() ? 0 : 30 + 22 * text.rows.size());
  for (const std::string& n : text.notes) h += measureText(cr, n, 13, false, kWindBoxW - 28) + 4;
  return h + 6;
}

void drawWindBox(cairo_t* cr, const PlanRequest& in, const SheetContext& ctx, const MapFrame& f, double x) {
  const WindVector w = in.wind.surface();
  const WindBoxText text = windBoxText(in, ctx);
  const double y = f.y + 14, box_h = windBoxHeight(cr, text);
  drawOverlayBox(cr, x, y, kWindBoxW, box_h);
  double row_y = y + 118;
  if (!text.rows.empty()) {
    drawText(cr, x + 14, row_y, "Winds in the descent (height AGL)", 15, true);
    row_y += 24;
    for (const std::string& row : text.rows) {
      drawText(cr, x + 14, row_y, row, 15);
      row_y += 22;
    }
    row_y += 6;
  }
  for (const std::string& n : text.notes) {
    setColour(cr, {0.72, 0.05, 0.05});
    row_y += drawText(cr, x + 14, row_y, n, 13, false, Align::kLeft, kWindBoxW - 28) + 4;
  }
  setColour(cr, {0.1, 0.1, 0.1});
  const double gust = ctx.wind ? ctx.wind->spread.gust_ms : 0.0;
  double cx = x + 60, cy = y + 60;
  if (!w.isCalm()) {
    double to = w.fromRad() + kPi;  // arrow points downwind
    double dx = std::sin(to), dy = -std::cos(to);
    cairo_set_line_width(cr, 6);
    cairo_move_to(cr, cx - dx * 40, cy - dy * 40);
    cairo_line_to(cr, cx + dx * 28, cy + dy * 28);
    cairo_stroke(cr);
    cairo_move_to(cr, cx + dx * 44, cy + dy * 44);
    cairo_line_to(cr, cx + dx * 20 - dy * 14, cy + dy * 20 + dx * 14);
    cairo_line_to(cr, cx + dx * 20 + dy * 14, cy + dy * 20 - dx * 14);
    cairo_close_path(cr);
    cairo_fill(cr);
    drawText(cr, x + 120, y + 12, text.title, 15, true);
    drawText(cr, x + 120, y + 34, fmt::format("from {:03.0f}\u00b0", headingDeg(w.fromRad())), 22, true);
    std::string speed = speedWords(w.speed());
    if (gust > w.speed()) speed += fmt::format(", gusts {:.0f} kt", msToKnots(gust));
    drawText(cr, x + 120, y + 66, speed, 17);
  } else {
    const bool variable = ctx.wind && ctx.wind->spread.any_direction;
    drawText(cr, x + 20, y + 28, variable ? "VARIABLE, planned as calm" : "WIND CALM", 22, true);
    if (variable)
      drawText(cr, x + 20, y + 62, speedWords(ctx.wind->spread.variable_speed_ms) + ", direction unknown", 16);
  }
}

// A load's other canopies: faint grey, under this canopy's own track.
void setOtherCanopyColour(cairo_t* cr) { cairo_set_source_rgba(cr, 0.35, 0.35, 0.4, 0.45); }

// The legend's fourth row says what else the map shows: the holding area,
// or on a load's sheet the other canopies' tracks, or neither.
void drawLegend(cairo_t* cr, const MapFrame& f, double top_h, double decision_h, bool holding, bool others) {
  const PageBox box = lowerCornerBoxes(f)[0];
  const double w = box.w, h = box.h, x = box.x, y = box.y;
  drawOverlayBox(cr, x, y, w, h);
  struct Item {
    Rgb c;
    double alpha;
    std::string text;
  };
  std::vector<Item> items{{kLandingColour, 0.6, "Landing area"},
                          {kGroundVolumeColour, 0.6, "No fly from the ground"},
                          {kAloftVolumeColour, 0.6, "No fly above its floor"}};
  if (holding) items.push_back({{0.10, 0.45, 0.85}, 0.3, "Holding area at " + fmt::format("{:.0f} ft", metresToFeet(decision_h))});
  for (size_t i = 0; i < items.size(); ++i) {
    setColour(cr, items[i].c, items[i].alpha);
    cairo_rectangle(cr, x + 12, y + 12 + i * 28, 28, 18);
    cairo_fill(cr);
    setColour(cr, {0.1, 0.1, 0.1});
    drawText(cr, x + 50, y + 12 + i * 28, items[i].text, 14);
  }
  if (others && !holding) {
    const double row_y = y + 12 + 3 * 28 + 9;
    setOtherCanopyColour(cr);
    cairo_set_line_width(cr, 2.0);
    cairo_move_to(cr, x + 12, row_y);
    cairo_line_to(cr, x + 40, row_y);
    cairo_stroke(cr);
    setColour(cr, {0.1, 0.1, 0.1});
    drawText(cr, x + 50, y + 12 + 3 * 28, "Other canopies of the load", 14);
  }
  drawText(cr, x + 12, y + 126, "Track, by height:", 14);
  for (int i = 0; i < 240; ++i) {
    setColour(cr, altitudeColour(1.0 - i / 240.0));
    cairo_rectangle(cr, x + 12 + i, y + 150, 1.2, 14);
    cairo_fill(cr);
  }
  setColour(cr, {0.1, 0.1, 0.1});
  drawText(cr, x + 12, y + 168, fmt::format("{:.0f} ft", metresToFeet(top_h)), 13);
  drawText(cr, x + 252, y + 168, "0 ft", 13, false, Align::kRight);
}

/// The holding area: its cells, filled, under the track.
void drawHoldingArea(cairo_t* cr, const HoldingArea& area, const MapFrame& f) {
  if (!area.found || area.cells.empty()) return;
  const double half = area.cell_m / 2 * f.px_per_m;
  cairo_save(cr);
  cairo_set_source_rgba(cr, 0.10, 0.45, 0.85, 0.22);
  for (const auto& [n, e] : area.cells) cairo_rectangle(cr, f.px(e) - half, f.py(n) - half, 2 * half, 2 * half);
  cairo_fill(cr);
  cairo_restore(cr);
}

void drawTrack(cairo_t* cr, const PlanRequest& in, const PlanOutcome& o, const PatternDescription& pattern,
               double decision_h, const MapFrame& f, LabelPlacer& placer) {
  const auto& s = o.plan.samples;
  const FinalApproachRules& rules = in.site->final_approach;
  // Halo under the final approach, then a white casing, then the coloured track.
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_source_rgba(cr, 1.0, 0.95, 0.2, 0.75);
  cairo_set_line_width(cr, 13);
  bool started = false;
  for (const auto& p : s)
    if (p.final_approach) {
      if (!started) cairo_move_to(cr, f.px(p.state.east), f.py(p.state.north));
      else cairo_line_to(cr, f.px(p.state.east), f.py(p.state.north));
      started = true;
    }
  cairo_stroke(cr);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_set_line_width(cr, 8);
  cairo_move_to(cr, f.px(s.front().state.east), f.py(s.front().state.north));
  for (const auto& p : s) cairo_line_to(cr, f.px(p.state.east), f.py(p.state.north));
  cairo_stroke(cr);
  cairo_set_line_width(cr, 4.5);
  const double top = s.front().state.h;
  for (size_t i = 1; i < s.size(); ++i) {
    setColour(cr, altitudeColour(s[i].state.h / top));
    cairo_move_to(cr, f.px(s[i - 1].state.east), f.py(s[i - 1].state.north));
    cairo_line_to(cr, f.px(s[i].state.east), f.py(s[i].state.north));
    cairo_stroke(cr);
  }
  // Altitude marks: opening, every 1000 ft, hand-over, final, touchdown.
  struct Mark {
    const FlightSample* at;
    std::string text;
    Rgb colour;
  };
  std::vector<Mark> marks;
  marks.push_back({&s.back(), "TOUCHDOWN", {0.8, 0.1, 0.1}});
  for (size_t i = 1; i < s.size(); ++i)
    if (s[i - 1].state.h >= rules.final_m && s[i].state.h < rules.final_m) {
      marks.push_back({&s[i],
                       fmt::format("FINAL {:03.0f}\u00b0  ", headingDeg(rules.finalHeading(in.wind.surface()))) +
                           altitudeText(rules.final_m),
                       {0.93, 0.42, 0.08}});
      break;
    }
  for (size_t i = 1; i < s.size(); ++i)
    if (s[i].final_approach && !s[i - 1].final_approach) {
      marks.push_back({&s[i], "HAND-OVER " + altitudeText(rules.handover_m), {0.9, 0.6, 0.0}});
      break;
    }
  marks.push_back({&s.front(), "OPEN " + altitudeText(s.front().state.h), {0.22, 0.12, 0.50}});
  for (size_t i = 1; i < s.size(); ++i)
    if (s[i - 1].state.h > decision_h && s[i].state.h <= decision_h) {
      marks.push_back({&s[i], "DECISION " + altitudeText(decision_h), {0.10, 0.45, 0.85}});
      break;
    }
  for (double ft = 1000; feetToMetres(ft) < top - 60; ft += 1000) {
    if (std::abs(feetToMetres(ft) - decision_h) < 30) continue;  // the decision mark says it
    for (size_t i = 1; i < s.size(); ++i)
      if (s[i - 1].state.h > feetToMetres(ft) && s[i].state.h <= feetToMetres(ft)) {
        marks.push_back({&s[i], altitudeText(feetToMetres(ft)), altitudeColour(feetToMetres(ft) / top)});
        break;
      }
  }
  // Labels keep off the track, the marks and each other; the most important first.
  for (size_t i = 0; i < s.size(); i += 3) placer.avoid(f.px(s[i].state.east), f.py(s[i].state.north));
  for (const Mark& m : marks) placer.occupy({f.px(m.at->state.east) - 9, f.py(m.at->state.north) - 9, 18, 18});
  for (const Mark& m : marks) {
    const double x = f.px(m.at->state.east), y = f.py(m.at->state.north);
    setColour(cr, m.colour);
    cairo_new_path(cr);
    cairo_arc(cr, x, y, 8, 0, 2 * kPi);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_set_line_width(cr, 2);
    cairo_stroke(cr);
  }
  // Each turn's start: a numbered disc, the number of its row in the turn table.
  for (size_t k = 0; k < pattern.turns.size(); ++k) {
    const Turn& t = pattern.turns[k];
    const double x = f.px(t.start_east_m), y = f.py(t.start_north_m);
    placer.occupy({x - 12, y - 12, 24, 24});
    cairo_new_path(cr);
    cairo_arc(cr, x, y, 11, 0, 2 * kPi);
    setColour(cr, {0.08, 0.08, 0.08});
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_set_line_width(cr, 2);
    cairo_stroke(cr);
    drawText(cr, x, y - 8, std::to_string(k + 1), 13, true, Align::kCentre);
  }
  for (const Mark& m : marks) label(cr, f.px(m.at->state.east), f.py(m.at->state.north), m.text, placer);
}

struct Series {
  std::vector<double> t, v;
};

/// A panel of the sheet: a series against time, with ticks every `tick`
/// and dashed guides (the hand-over and final heights).
void drawTimePanel(cairo_t* cr, double x, double y, double w, double h, const std::string& title, const Series& s,
                   double vmin, double vmax, double tick, const std::string& unit,
                   const std::vector<std::pair<double, std::string>>& guides) {
  const double tmax = s.t.empty() ? 1.0 : std::max(1.0, s.t.back());
  const PlotPanel panel(x + 64, y + 30, w - 74, h - 62, {0.0, tmax}, {vmin, vmax});
  setColour(cr, {0.1, 0.1, 0.1});
  drawText(cr, x, y, title, 18, true);
  panel.drawBackground(cr);
  panel.drawYGrid(cr, axisTicks(vmin, vmax, tick), [](double v) { return fmt::format("{:.0f}", v); });
  for (const auto& [v, text] : guides) panel.drawGuide(cr, v, text);
  panel.drawXLabels(cr, axisTicks(0.0, tmax, tmax > 150 ? 30 : tmax > 60 ? 20 : 10),
                    [](double t) { return fmt::format("{:.0f}", t); }, "time, s");
  drawText(cr, x, panel.top() + 4, unit, 12);
  panel.drawLine(cr, s.t, s.v, {0.15, 0.35, 0.75}, 2.2);
  panel.drawBorder(cr);
}

void drawNoPlan(cairo_t* cr, const PlanRequest& in, const PlanOutcome& o, double x, double y, double w) {
  setColour(cr, {0.75, 0.05, 0.05});
  cairo_rectangle(cr, x, y, w, 110);
  cairo_fill(cr);
  cairo_set_source_rgb(cr, 1, 1, 1);
  drawText(cr, x + w / 2, y + 14, "NO SAFE PLAN", 64, true, Align::kCentre);
  setColour(cr, {0.1, 0.1, 0.1});
  // Every word of the reason and the alternate stays on the sheet: a long text gets smaller type.
  const std::string text = noPlanMarkup(in, o);
  const double room = kMapY + kMapH - (y + 130);
  double size = 20;
  while (size > 9 && measureText(cr, text, size, false, w, true) > room) size -= 1;
  drawText(cr, x, y + 130, text, size, false, Align::kLeft, w, true);
}

void replaceAll(std::string& text, const std::string& from, const std::string& to) {
  for (size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
}

/// A name from the site file (a feature's, the canopy's) in the summary
/// panel is cut to kPanelNameChars: one 300-character runway name, repeated
/// by the clearances, the envelope and the robust verdict, would otherwise
/// fill the panel and shrink the plan's own words to the smallest size.
/// `markup` holds the names escaped, `plain` as written.
void shortenLongNames(const PlanRequest& in, std::string& markup, std::string& plain) {
  std::vector<std::string> names{in.canopy.name};
  for (const SiteFeature& f : in.site->map.features) names.push_back(f.name);
  // Longest first, so that a long name that holds another is cut whole.
  std::sort(names.begin(), names.end(), [](const auto& a, const auto& b) { return a.size() > b.size(); });
  for (const std::string& name : names) {
    const std::string cut = shortened(name, kPanelNameChars);
    if (cut == name) continue;
    replaceAll(markup, escapeMarkup(name), escapeMarkup(cut));
    replaceAll(plain, name, cut);
  }
}

}  // namespace

WindBoxText windBoxText(const PlanRequest& in, const SheetContext& ctx) {
  WindBoxText out;
  const bool surface = !ctx.wind || ctx.wind->surface_measured;
  out.title = surface ? (in.wind.isConstant() ? "WIND" : "SURFACE WIND")
                      : fmt::format("WIND AT {:.0f} ft (lowest level)", metresToFeet(in.wind.levels().front().height_m));
  for (const WindLevel& l : windRows(in))
    out.rows.push_back(fmt::format("{:6.0f} ft {:5.0f} m", metresToFeet(l.height_m), l.height_m) + "   " +
                       (!l.wind.isCalm() ? fmt::format("{:03.0f}° {:3.0f} kt {:4.1f} m/s", headingDeg(l.wind.fromRad()),
                                                              msToKnots(l.wind.speed()), l.wind.speed())
                                                     : std::string("calm")));
  if (ctx.wind) out.notes = ctx.wind->warnings;
  const size_t above = in.wind.levels().size() - in.wind.levelsBetween(0.0, in.start.h).size();
  if (above > 0 && in.wind.levels().back().height_m > in.start.h)
    out.notes.push_back(std::to_string(above) + " level" + (above == 1 ? "" : "s") +
                        " above the opening not shown (the canopy does not fly there)");
  return out;
}

std::string summaryMarkup(const PlanRequest& in, const PlanOutcome& o) {
  const VerifiedPlan& p = o.plan;
  const CanopyParams& c = in.canopy;
  GeoPoint g = in.site->frame->toGeo({in.start.north, in.start.east});
  std::string text =
      "<b>Canopy</b>  " + escapeMarkup(c.name) + "\n" +
      "    airspeed " + speedWords(c.airspeed_ms) +
      fmt::format(", glide {:.1f} : 1, bank limit {:.0f}\u00b0\n", c.glide_ratio, radToDeg(c.max_bank_rad)) +
      "<b>Opening</b>  " + altitudeText(in.start.h) + fmt::format(" AGL, heading {:03.0f}\u00b0\n", headingDeg(in.start.heading)) +
      fmt::format("    {:.5f}, {:.5f}  (", g.lat_deg, g.lon_deg) + offsetInWords(in.start.north, in.start.east) + " of the origin)\n" +
      fmt::format("<b>Flight time</b>  {:.0f} s ({:.1f} min)     ", p.flight_time_s, p.flight_time_s / 60) +
      fmt::format("<b>Maximum bank</b>  {:.0f}\u00b0\n", radToDeg(p.max_bank_rad)) +
      fmt::format("<b>Final approach</b>  {:03.0f}\u00b0 below ", headingDeg(in.site->final_approach.finalHeading(in.wind.surface()))) +
      altitudeText(in.site->final_approach.final_m) + "\n" +
      "    " + heightWords(p.final_leg_m) + " long, " +
      "ground speed " + speedWords(p.final_ground_speed_ms) + "\n" +
      fmt::format("<b>Hand-over</b> at {:.0f} ft: from there fly straight at the final heading, wings level by {:.0f} ft",
                  metresToFeet(in.site->final_approach.handover_m), metresToFeet(in.site->final_approach.final_m));
  if (const double margin = in.site->landing_rules.touchdown_margin_m; margin > 0)
    text += "\n<b>Touchdown</b> at least " + heightWords(margin) + " inside the landing area's edge";
  return text;
}

std::vector<std::string> planWarnings(const PlanRequest& in, const PlanOutcome& o) {
  std::vector<std::string> out;
  if (!o.verified()) return out;
  const double limit = in.canopy.max_bank_rad;
  for (const FlightSample& s : o.plan.samples)
    if (std::abs(s.bank) >= limit - degToRad(0.5)) {
      out.push_back(fmt::format("This plan uses the canopy's full {:.0f}\u00b0 bank limit (first at ", radToDeg(limit)) +
                    altitudeText(s.state.h) + "): there is no bank left in reserve. Brief it with care.");
      break;
    }
  return out;
}

SummaryPanelText summaryPanelText(const PlanRequest& in, const PlanOutcome& o, const SheetContext& ctx) {
  std::string text = summaryMarkup(in, o);
  if (ctx.holding && ctx.holding->found)
    text += "\n<b>Holding area</b> (blue): at " + altitudeText(ctx.holding->height_m) +
            fmt::format(", on heading {:03.0f}\u00b0, this pattern still lands safely from anywhere in it", headingDeg(ctx.holding->entry.state.heading));
  if (ctx.independent && ctx.independent->verified) {
    // The margins the independent check measured: the nearest volume (every
    // volume's is in summary.json) and the touchdown's distance inside the area's edge.
    const auto& clearances = ctx.independent->min_clearance_m;
    const auto nearest = std::min_element(clearances.begin(), clearances.end(),
                                          [](const auto& a, const auto& b) { return a.second < b.second; });
    std::string margins;
    if (nearest != clearances.end()) {
      const std::string& key = nearest->first;
      margins = fmt::format("{:.0f} m ({:.0f} ft) from ", nearest->second, metresToFeet(nearest->second)) +
                escapeMarkup(key.substr(key.find(' ') + 1)) + " at the closest";
    }
    if (const auto& edge = ctx.independent->touchdown_inside_edge_m)
      margins += (margins.empty() ? "" : "; ") +
                 fmt::format("touchdown {:.0f} m ({:.0f} ft) inside the landing area's edge", *edge, metresToFeet(*edge));
    if (!margins.empty()) text += "\n<b>Clearances</b>  " + margins;
  }
  if (!ctx.bracket.empty()) text += "\n<b>Other sheets</b>  " + escapeMarkup(ctx.bracket);
  std::string warnings;  // plain text, drawn as such (no markup)
  for (const std::string& w : planWarnings(in, o)) warnings += (warnings.empty() ? "" : "\n") + w;
  if (ctx.envelope && ctx.envelope->computed) {
    if (ctx.envelope->level >= 1)
      text += "\n<b>Wind envelope</b>  " + escapeMarkup(ctx.envelope->words());
    else  // no margin for a wind off the forecast: in red
      warnings += std::string(warnings.empty() ? "" : "\n") + "Wind envelope: " + ctx.envelope->words();
    // Winds that change with height: a failure is a warning, in red.
    if (!ctx.envelope->stresses.empty()) {
      if (ctx.envelope->stressesSafe())
        text += "\n" + escapeMarkup(ctx.envelope->stressWords());
      else
        warnings += std::string(warnings.empty() ? "" : "\n") + ctx.envelope->stressWords();
    }
  }
  if (ctx.robust && ctx.robust->requested) {
    if (ctx.robust->robust)
      text += "\n<b>Robust</b>  " + escapeMarkup(ctx.robust->words());
    else  // asked for and not found: in red
      warnings += std::string(warnings.empty() ? "" : "\n") + ctx.robust->words();
  }
  shortenLongNames(in, text, warnings);
  return {text, warnings};
}

std::string noPlanMarkup(const PlanRequest& in, const PlanOutcome& o) {
  std::string text = "<b>Why:</b> " + escapeMarkup(o.reason) +
                     "\n\n<b>Do not fly a pattern from this sheet.</b> Hold upwind, high and clear of every no-fly "
                     "area, and land at the alternate: ";
  text += in.site->alternate.empty() ? "ask the DZ's safety officer." : escapeMarkup(in.site->alternate);
  return text;
}

void sheetMapPoint(const PlanRequest& in, const PlanOutcome& o, const SheetContext& ctx, double north, double east,
                   double& x, double& y) {
  double wind_h = 0;
  withScratchContext([&](cairo_t* cr) { wind_h = windBoxHeight(cr, windBoxText(in, ctx)); });
  MapFrame f = sheetFrame(in, o, wind_h);
  x = f.px(east);
  y = f.py(north);
}

namespace {

void drawHeader(cairo_t* cr, const PlanRequest& in, const PlanOutcome& o, const SheetContext& ctx) {
  setColour(cr, {0.1, 0.1, 0.1});
  drawTextLine(cr, 20, 14, in.site->name + " \u2014 landing pattern", 30, true, kSheetWidth - 300);
  drawText(cr, 20, 52, windWords(in.wind.surface()) + "   \u00b7   " + ctx.date + "   \u00b7   heights above the landing area", 20);
  if (ctx.wind) {
    std::string source = "Wind source: " + ctx.wind->source;
    if (ctx.wind->valid_utc)
      source += "   \u00b7   valid " + formatInZone(*ctx.wind->valid_utc, ctx.time_zone, "%a %d %b %Y %H:%M %Z") + " (" +
                formatInZone(*ctx.wind->valid_utc, "UTC", "%H:%MZ") + ")";
    drawTextLine(cr, 20, 78, source, 14, false, kSheetWidth - 40);
  }
  drawText(cr, kSheetWidth - 20, 22, o.verified() ? "VERIFIED" : "NO SAFE PLAN", 26, true, Align::kRight);
  if (!ctx.load_line.empty()) drawTextLine(cr, kSheetWidth - 20 - 800, 56, ctx.load_line, 16, true, 800, Align::kRight);
}

// The load's other canopies: thin grey tracks under this one's, each with a
// dot where it first comes into the map (their openings are spread along the
// jump run; their touchdowns crowd the landing area).
const FlightSample* firstInView(const OtherCanopy& k, const MapFrame& f) {
  const PageBox inner{f.x + 30, f.y + 30, f.w - 60, f.h - 60};
  const auto in_view = std::find_if(k.samples.begin(), k.samples.end(), [&](const FlightSample& p) {
    return inner.contains(f.px(p.state.east), f.py(p.state.north));
  });
  return in_view == k.samples.end() ? nullptr : &*in_view;
}

void drawOtherCanopies(cairo_t* cr, const std::vector<OtherCanopy>& others, const MapFrame& f) {
  cairo_save(cr);
  cairo_set_line_width(cr, 2.0);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  setOtherCanopyColour(cr);
  for (const OtherCanopy& k : others) {
    if (k.samples.empty()) continue;
    cairo_new_path(cr);
    cairo_move_to(cr, f.px(k.samples.front().state.east), f.py(k.samples.front().state.north));
    for (const FlightSample& p : k.samples) cairo_line_to(cr, f.px(p.state.east), f.py(p.state.north));
    cairo_stroke(cr);
    if (const FlightSample* at = firstInView(k, f)) {
      cairo_new_path(cr);
      cairo_arc(cr, f.px(at->state.east), f.py(at->state.north), 3.5, 0, 2 * kPi);
      cairo_fill(cr);
    }
  }
  cairo_restore(cr);
}

// Their names, after this canopy's own labels and the site's: beside the
// dot, or stacked above and below it where several canopies come in at one
// place; a name with no clear place is left out (its track is still drawn)
// rather than written over another label.
void labelOtherCanopies(cairo_t* cr, const std::vector<OtherCanopy>& others, const MapFrame& f, LabelPlacer& placer) {
  for (const OtherCanopy& k : others) {
    const FlightSample* in_view = firstInView(k, f);
    if (!in_view) continue;
    const double x = f.px(in_view->state.east), y = f.py(in_view->state.north);
    const double w = textWidth(cr, k.name, 12, false) + 6;
    std::vector<PageBox> candidates{{x + 6, y - 8, w, 16}, {x - 6 - w, y - 8, w, 16}};
    for (double dy : {-24.0, 8.0, -40.0, 24.0, -56.0, 40.0})
      for (double left : {x + 6, x - 6 - w}) candidates.push_back({left, y + dy, w, 16});
    const std::optional<PageBox> at = placer.placeIfClear(candidates);
    if (!at) continue;
    setColour(cr, {0.3, 0.3, 0.35});
    drawTextLine(cr, at->x + 3, at->y, k.name, 12, false, w);
  }
}

/// The map's top row: the wind box in one corner, the north arrow in the
/// other, and the landing note between them. The wind box goes top left
/// unless it would hide more of the no-fly areas there than top right: a
/// pilot must see every area they may not fly over.
struct TopRow {
  double wind_x = 0, arrow_x = 0, note_x = 0;
};
TopRow topRow(const MapFrame& f, const Site& site, double wind_h) {
  auto hidden = [&](double x) {  // sample points of the box that lie over a no-fly area
    const double y = f.y + 14;
    const CGAL::Bbox_2 box(f.east(x), f.north(y + wind_h), f.east(x + kWindBoxW), f.north(y));
    int n = 0;
    for (const SiteFeature& feature : site.map.features) {
      if (feature.kind != FeatureKind::kNoFly || !CGAL::do_overlap(box, feature.drawn.bbox())) continue;
      for (double py = y; py <= y + wind_h; py += 10)
        for (double px = x; px <= x + kWindBoxW; px += 10) n += feature.drawn.contains(f.north(py), f.east(px));
    }
    return n;
  };
  const double left = f.x + 14, right = f.x + f.w - 14 - kWindBoxW;
  if (hidden(right) < hidden(left)) return {right, f.x + 60, f.x + 130};
  return {left, f.x + f.w - 60, f.x + 14 + kWindBoxW + 14};
}

/// Where the landing note goes (empty when there is none): kept clear of
/// labels, drawn over the track.
PageBox landingNoteBox(cairo_t* cr, const MapFrame& f, const TopRow& row, const std::string& note) {
  if (note.empty()) return {0, 0, 0, 0};
  const double w = f.w - (kWindBoxW + 14) - 14 - 130;
  return {row.note_x, f.y + 14, w, measureText(cr, note, 15, true, w - 20) + 16};
}

/// The red note over the map when the plan does not go to the main landing
/// area: which area it uses, and why each better one was out of reach.
void drawLandingNote(cairo_t* cr, const PageBox& box, const std::string& note) {
  if (note.empty()) return;
  drawOverlayBox(cr, box.x, box.y, box.w, box.h);
  setColour(cr, {0.75, 0.05, 0.05});
  drawText(cr, box.x + 10, box.y + 8, note, 15, true, Align::kLeft, box.w - 20);
}

/// The overview inset: the whole site, small, with the main map's window
/// and the track, so that the zoomed map keeps its bearings. It spans all
/// three: on a site whose features are only the landing area (the paper's
/// sample) the site alone showed a fraction of the track, and the window
/// was drawn far outside the inset.
void drawInset(cairo_t* cr, const PlanRequest& in, const PlanOutcome& o, const MapFrame& main, double x, double y) {
  double ext[4];
  siteExtent(*in.site, ext);
  auto include = [&](double n, double e) { includePoint(ext, n, e); };
  if (o.verified())
    for (const auto& p : o.plan.samples) include(p.state.north, p.state.east);
  const double e0 = main.east(main.x), e1 = main.east(main.x + main.w);
  const double n0 = main.north(main.y + main.h), n1 = main.north(main.y);
  include(n0, e0);
  include(n1, e1);
  const MapFrame f = MapFrame::fit(x, y, kInsetW, kInsetH, ext[0], ext[1], ext[2], ext[3]);
  cairo_save(cr);
  cairo_rectangle(cr, x, y, kInsetW, kInsetH);
  cairo_clip(cr);
  drawSiteLayer(cr, f, *in.site, false);
  if (o.verified()) {
    setColour(cr, {0.1, 0.1, 0.1});
    cairo_set_line_width(cr, 1.5);
    const auto& s = o.plan.samples;
    cairo_move_to(cr, f.px(s.front().state.east), f.py(s.front().state.north));
    for (const auto& p : s) cairo_line_to(cr, f.px(p.state.east), f.py(p.state.north));
    cairo_stroke(cr);
  }
  // The main map's window.
  setColour(cr, {0.05, 0.3, 0.8});
  cairo_set_line_width(cr, 2);
  cairo_rectangle(cr, f.px(e0), f.py(n1), f.px(e1) - f.px(e0), f.py(n0) - f.py(n1));
  cairo_stroke(cr);
  cairo_restore(cr);
  setColour(cr, {0.1, 0.1, 0.1});
  cairo_set_line_width(cr, 1.5);
  cairo_rectangle(cr, x, y, kInsetW, kInsetH);
  cairo_stroke(cr);
  drawText(cr, x + 6, y + 4, "Whole site", 12, true);
}

void drawMap(cairo_t* cr, const PlanRequest& in, const PlanOutcome& o, const PatternDescription& pattern,
             const SheetContext& ctx) {
  const Site& site = *in.site;
  const double wind_h = windBoxHeight(cr, windBoxText(in, ctx));
  const MapFrame f = sheetFrame(in, o, wind_h);
  cairo_save(cr);
  cairo_rectangle(cr, f.x, f.y, f.w, f.h);
  cairo_clip(cr);
  drawSiteLayer(cr, f, site, false);
  if (ctx.holding) drawHoldingArea(cr, *ctx.holding, f);
  // Labels keep clear of the map furniture drawn over the map below.
  const bool inset = o.verified();
  const auto [legend_box, inset_box] = lowerCornerBoxes(f);
  const double inset_x = inset_box.x, inset_y = inset_box.y;
  const double scale_y = inset ? inset_y - 40 : f.y + f.h - 44;
  LabelPlacer placer(f);
  avoidFeatureEdges(placer, f, site);
  const TopRow row = topRow(f, site, wind_h);
  placer.occupy({row.wind_x, f.y + 14, kWindBoxW, wind_h});
  placer.occupy({row.arrow_x - 50, f.y + 10, 100, 90});  // north arrow
  placer.occupy({f.x + 20, scale_y - 28, f.w / 5 + 30, 60});   // scale bar
  placer.occupy(legend_box);
  if (inset) placer.occupy(inset_box);
  const std::string note = landingNote(o);
  const PageBox note_box = landingNoteBox(cr, f, row, note);
  if (!note.empty()) placer.occupy(note_box);
  if (ctx.others) drawOtherCanopies(cr, *ctx.others, f);
  if (o.verified()) drawTrack(cr, in, o, pattern, site.decision_height_m, f, placer);
  drawFeatureLabels(cr, f, site, placer);
  if (ctx.others) labelOtherCanopies(cr, *ctx.others, f, placer);
  cairo_restore(cr);
  drawLandingNote(cr, note_box, note);
  drawWindBox(cr, in, ctx, f, row.wind_x);
  drawNorthArrow(cr, row.arrow_x, f.y + 18, 54);
  drawScaleBar(cr, f, f.x + 34, scale_y);
  drawLegend(cr, f, in.start.h, site.decision_height_m, ctx.holding != nullptr, ctx.others != nullptr);
  if (inset) drawInset(cr, in, o, f, inset_x, inset_y);
}

/// Height against distance flown over the ground, with each no-fly volume's
/// band drawn where the track passes over the volume.
void drawSideView(cairo_t* cr, const PlanRequest& in, const PlanOutcome& o, double x, double y, double w, double h) {
  const auto& s = o.plan.samples;
  std::vector<double> dist{0.0}, height{metresToFeet(s.front().state.h)};
  for (size_t i = 1; i < s.size(); ++i) {
    dist.push_back(dist.back() + std::hypot(s[i].state.north - s[i - 1].state.north, s[i].state.east - s[i - 1].state.east));
    height.push_back(metresToFeet(s[i].state.h));
  }
  const double top_ft = std::ceil(metresToFeet(in.start.h) / 500) * 500;
  const PlotPanel panel(x + 64, y + 30, w - 74, h - 62, {0.0, std::max(1.0, dist.back())}, {0.0, top_ft});
  setColour(cr, {0.1, 0.1, 0.1});
  drawText(cr, x, y, "Side view: height along the track", 18, true);
  panel.drawBackground(cr);
  // Volume bands under the track, sampled every 1 s of flight.
  for (const SiteFeature& f : in.site->map.features) {
    if (f.kind != FeatureKind::kNoFly) continue;
    setColour(cr, f.band.floor_m > 0 ? kAloftVolumeColour : kGroundVolumeColour, 0.35);
    const double lo = metresToFeet(f.band.floor_m), hi = std::min(top_ft, metresToFeet(f.band.ceiling_m));
    for (size_t i = 0; i + 10 < s.size(); i += 10)
      if (f.area.contains(s[i].state.north, s[i].state.east))
        cairo_rectangle(cr, panel.px(dist[i]), panel.py(hi), panel.px(dist[i + 10]) - panel.px(dist[i]),
                        panel.py(lo) - panel.py(hi));
    cairo_fill(cr);
  }
  panel.drawYGrid(cr, axisTicks(0.0, top_ft, 500), [](double v) { return fmt::format("{:.0f}", v); });
  const FinalApproachRules& r = in.site->final_approach;
  panel.drawGuide(cr, metresToFeet(r.handover_m), "hand-over");
  panel.drawGuide(cr, metresToFeet(in.site->decision_height_m), "decision");
  const double step = dist.back() > 4000 ? 1000 : dist.back() > 1500 ? 500 : 200;
  panel.drawXLabels(cr, axisTicks(0.0, dist.back(), step), [](double d) { return fmt::format("{:.0f}", d); },
                    "over the ground, m");
  drawText(cr, x, panel.top() + 4, "ft", 12);
  panel.drawLine(cr, dist, height, {0.15, 0.35, 0.75}, 2.2);
  panel.drawBorder(cr);
}

/// Bank against time, every 0.5 s of the verified samples; the axis reaches
/// the canopy's bank limit, so that no plan draws off it.
void drawBankPanel(cairo_t* cr, const PlanRequest& in, const PlanOutcome& o, double x, double y, double w, double h) {
  Series bank;
  for (size_t i = 0; i < o.plan.samples.size(); i += 5) {
    bank.t.push_back(o.plan.samples[i].t);
    bank.v.push_back(radToDeg(o.plan.samples[i].bank));
  }
  const double bank_top = std::max(30.0, std::ceil(radToDeg(in.canopy.max_bank_rad) / 10.0) * 10.0);
  std::vector<std::pair<double, std::string>> guides;
  if (const double low = in.site->final_approach.low_bank_height_m; low > 0)
    guides = {{radToDeg(in.site->final_approach.low_bank_limit_rad), ""},
              {-radToDeg(in.site->final_approach.low_bank_limit_rad), fmt::format("limit below {:.0f} ft", metresToFeet(low))}};
  drawTimePanel(cr, x, y, w, h, "Bank angle (right +)", bank, -bank_top, bank_top, 10, "deg", guides);
}

/// The pattern in words and the turn table; returns the height used.
double drawPatternTable(cairo_t* cr, const PatternDescription& pattern, double x, double y, double w) {
  setColour(cr, {0.1, 0.1, 0.1});
  double at = y;
  drawText(cr, x, at, "How to fly it", 18, true);
  at += 26;
  at += drawText(cr, x, at, pattern.words(), 14, false, Align::kLeft, w) + 8;
  if (pattern.turns.empty()) return at - y;
  const double cols[] = {0, 22, 222, 276, 314, 414, 470};
  const char* heads[] = {"#", "height, start \u2192 end", "turn", "bank", "track in \u2192 out", "crab", "GS"};
  for (int c = 0; c < 7; ++c) drawText(cr, x + cols[c], at, heads[c], 12, true);
  at += 18;
  constexpr size_t kMaxRows = 9;
  for (size_t k = 0; k < pattern.turns.size() && k < kMaxRows; ++k) {
    const Turn& t = pattern.turns[k];
    const std::string cells[] = {
        std::to_string(k + 1),
        fmt::format("{:.0f}\u2192{:.0f} ft ({:.0f}\u2192{:.0f} m)", metresToFeet(t.start_h_m), metresToFeet(t.end_h_m), t.start_h_m, t.end_h_m),
        std::string(t.right ? "R " : "L ") + fmt::format("{:.0f}\u00b0", radToDeg(t.heading_change_rad)),
        fmt::format("{:.0f}\u00b0", radToDeg(t.max_bank_rad)),
        fmt::format("{:03.0f}\u00b0 \u2192 {:03.0f}\u00b0", headingDeg(t.track_before_rad), headingDeg(t.track_after_rad)),
        fmt::format("{:.0f}\u00b0", std::abs(radToDeg(t.crab_after_rad))) + (std::abs(radToDeg(t.crab_after_rad)) < 0.5 ? "" : t.crab_after_rad > 0 ? " R" : " L"),
        fmt::format("{:.0f} kt", msToKnots(t.ground_speed_after_ms))};
    if (k % 2 == 0) {
      cairo_set_source_rgba(cr, 0.1, 0.3, 0.7, 0.07);
      cairo_rectangle(cr, x - 4, at - 1, w + 4, 19);
      cairo_fill(cr);
      setColour(cr, {0.1, 0.1, 0.1});
    }
    for (int c = 0; c < 7; ++c) drawText(cr, x + cols[c], at, cells[c], 13);
    at += 19;
  }
  if (pattern.turns.size() > kMaxRows)
    at += drawText(cr, x, at, std::to_string(pattern.turns.size() - kMaxRows) + " more turns: see summary.json", 12);
  return at - y + 4;
}

/// The right-hand column of a sheet with a plan.
void drawPanels(cairo_t* cr, const PlanRequest& in, const PlanOutcome& o, const PatternDescription& pattern,
                const SheetContext& ctx) {
  drawSideView(cr, in, o, kPanelX, 104, kPanelW, 250);
  drawBankPanel(cr, in, o, kPanelX, 362, kPanelW, 190);
  double y = 560;
  y += drawPatternTable(cr, pattern, kPanelX, y, kPanelW);
  const auto [text, warnings] = summaryPanelText(in, o, ctx);
  const double room = 1140 - y;
  double size = 15;
  auto height = [&](double px) {
    return 28 + measureText(cr, text, px, false, kPanelW, true) +
           (warnings.empty() ? 0 : 6 + measureText(cr, warnings, px, true, kPanelW));
  };
  while (size > 10 && height(size) > room) size -= 0.5;
  setColour(cr, {0.1, 0.1, 0.1});
  drawText(cr, kPanelX, y, "Plan summary", 18, true);
  y += 28;
  y += drawText(cr, kPanelX, y, text, size, false, Align::kLeft, kPanelW, true) + 6;
  if (!warnings.empty()) {
    setColour(cr, {0.75, 0.05, 0.05});
    drawText(cr, kPanelX, y, warnings, size, true, Align::kLeft, kPanelW);
  }
}

void drawFooter(cairo_t* cr, const PlanRequest& in, const PlanOutcome& o, const SheetContext& ctx) {
  setColour(cr, {0.3, 0.3, 0.3});
  cairo_set_line_width(cr, 1);
  cairo_move_to(cr, 20, 1150);
  cairo_line_to(cr, kSheetWidth - 20, 1150);
  cairo_stroke(cr);
  std::string left = ctx.date + "   \u00b7   seed " + std::to_string(in.settings.seed) + "   \u00b7   method " +
                     methodName(in.settings.method) + "   \u00b7   dzbrief " + ctx.version;
  if (o.verified()) left += fmt::format("   \u00b7   effort \u222b\u03c6\u00b2dt {:.2f} rad\u00b2s", o.plan.cost);
  drawTextLine(cr, 20, 1160, left, 15, false, 820);
  const std::string right = o.verified() ? "Verified every 0.1 s against all " + std::to_string(o.volumes_checked) +
                                               " constraint volumes, the workspace and the final-approach rules"
                                         : "No plan on this sheet: nothing was verified";
  drawText(cr, kSheetWidth - 20, 1160, right, 15, true, Align::kRight);
  if (o.verified() && ctx.independent && ctx.independent->verified)
    drawText(cr, kSheetWidth - 20, 1178,
             fmt::format("and re-checked independently (RK4 every {:.2f} s, GEOS geometry; track within {:.2f} m of its re-flight)",
                    ctx.independent->step_s, ctx.independent->max_track_deviation_m),
             13, false, Align::kRight);
  const auto& features = in.site->map.features;
  if (std::any_of(features.begin(), features.end(), [](const SiteFeature& f) { return f.source.rfind("estimated", 0) == 0; })) {
    setColour(cr, {0.75, 0.05, 0.05});
    drawText(cr, 20, 1198,
             "Map includes ESTIMATED features (see the site file). Check the pattern against the dropzone's own "
             "landing-area map and brief before you fly it.",
             15, true);
  }
  setColour(cr, {0.3, 0.3, 0.3});
  drawText(cr, kSheetWidth - 20, 1220, "A planning aid, not a substitute for the DZ brief or your judgement.", 13,
           false, Align::kRight);
}

}  // namespace

std::string landingNote(const PlanOutcome& o) {
  const LandingChoice& l = o.landing;
  if (!o.verified() || (!l.alternate() && !l.off_field)) return "";
  std::string note = (l.off_field ? "OFF-FIELD LANDING: this plan lands in '" : "ALTERNATE AREA: this plan lands in '") +
                     l.name + "'" + (l.off_field ? ", outside the dropzone." : " (priority " + std::to_string(l.priority) + ").");
  for (const auto& [name, why] : l.passed_over) note += " '" + name + "' was out of reach: " + why + ".";
  return note;
}

void drawBriefingSheet(cairo_t* cr, const PlanRequest& in, const PlanOutcome& o, const SheetContext& ctx) {
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  const PatternDescription pattern =
      o.verified() ? describePattern(o.plan.samples, in.site->final_approach.finalHeading(in.wind.surface()))
                   : PatternDescription{};
  drawHeader(cr, in, o, ctx);
  drawMap(cr, in, o, pattern, ctx);
  if (o.verified()) {
    drawPanels(cr, in, o, pattern, ctx);
  } else {
    drawNoPlan(cr, in, o, kPanelX, 104, kPanelW);
  }
  drawFooter(cr, in, o, ctx);
}

PageBox sheetWindBox(cairo_t* cr, const PlanRequest& in, const PlanOutcome& o, const SheetContext& ctx) {
  const double wind_h = windBoxHeight(cr, windBoxText(in, ctx));
  const MapFrame f = sheetFrame(in, o, wind_h);
  return {topRow(f, *in.site, wind_h).wind_x, f.y + 14, kWindBoxW, wind_h};
}

void drawBriefingMap(cairo_t* cr, const PlanRequest& in, const PlanOutcome& o, const SheetContext& ctx) {
  const PatternDescription pattern =
      o.verified() ? describePattern(o.plan.samples, in.site->final_approach.finalHeading(in.wind.surface()))
                   : PatternDescription{};
  cairo_save(cr);
  cairo_translate(cr, -kMapX, -kMapY);
  cairo_rectangle(cr, kMapX, kMapY, kMapW, kMapH);
  cairo_clip(cr);
  drawMap(cr, in, o, pattern, ctx);
  cairo_restore(cr);
}

std::string renderIndexPng(const std::string& title, const std::vector<IndexCell>& cells,
                           const std::function<void(cairo_t*, size_t)>& draw_map) {
  constexpr double kScale = 0.36, kGap = 12, kCaptionPx = 18, kLabelPx = 16;
  const double cell_w = kMapPixelsW * kScale;
  int rows = 1, cols = 1;
  for (const IndexCell& c : cells) {
    rows = std::max(rows, c.row + 1);
    cols = std::max(cols, c.col + 1);
  }
  const double title_px = cols >= 3 ? 26 : 20;
  const int width = static_cast<int>(kGap + cols * (cell_w + kGap));
  // The title and the captions wrap rather than lose their ends (a one-
  // condition brief's index is one thumbnail wide: the date, the count of
  // verified plans and the METAR's time were cut off), so the page's height
  // waits on their measure.
  double caption_w = 0, title_h = 0, caption_text_h = 0;
  withScratchContext([&](cairo_t* measure) {
    caption_w = cell_w - textWidth(measure, "NO SAFE PLAN", kLabelPx, true) - 10;
    title_h = measureText(measure, title, title_px, true, width - 2 * kGap);
    for (const IndexCell& c : cells)
      caption_text_h = std::max(caption_text_h, measureText(measure, c.caption, kCaptionPx, true, caption_w));
  });
  const double title_band = 12 + title_h + 12, caption_h = std::max(34.0, 4 + caption_text_h + 6);
  const double cell_h = kMapPixelsH * kScale + caption_h;
  const int height = static_cast<int>(title_band + rows * (cell_h + kGap));
  return renderPng(width, height, [&](cairo_t* cr) {
    setColour(cr, {0.1, 0.1, 0.1});
    drawText(cr, kGap, 12, title, title_px, true, Align::kLeft, width - 2 * kGap);
    for (size_t i = 0; i < cells.size(); ++i) {
      const double x = kGap + cells[i].col * (cell_w + kGap), y = title_band + cells[i].row * (cell_h + kGap);
      setColour(cr, cells[i].verified ? Rgb{0.1, 0.1, 0.1} : Rgb{0.75, 0.05, 0.05});
      drawText(cr, x, y + 4, cells[i].caption, kCaptionPx, true, Align::kLeft, caption_w);
      drawText(cr, x + cell_w, y + 6, cells[i].verified ? "VERIFIED" : "NO SAFE PLAN", kLabelPx, true, Align::kRight);
      cairo_save(cr);
      cairo_translate(cr, x, y + caption_h);
      cairo_scale(cr, kScale, kScale);
      cairo_rectangle(cr, 0, 0, kMapPixelsW, kMapPixelsH);
      cairo_clip(cr);
      draw_map(cr, i);
      cairo_restore(cr);
      setColour(cr, cells[i].verified ? Rgb{0.3, 0.3, 0.3} : Rgb{0.75, 0.05, 0.05});
      cairo_set_line_width(cr, cells[i].verified ? 1.5 : 4);
      cairo_rectangle(cr, x, y + caption_h, cell_w, cell_h - caption_h);
      cairo_stroke(cr);
    }
  });
}

}  // namespace dzbrief
