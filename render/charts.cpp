#include "render/charts.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "render/plot.h"

namespace dzbrief {

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  double pos = q * (v.size() - 1);
  size_t i = static_cast<size_t>(pos);
  return i + 1 < v.size() ? v[i] + (v[i + 1] - v[i]) * (pos - i) : v[i];
}

namespace {

std::vector<std::pair<std::string, Rgb>> methodLegend(const std::vector<std::string>& methods) {
  std::vector<std::pair<std::string, Rgb>> entries;
  for (size_t m = 0; m < methods.size(); ++m) entries.push_back({methods[m], seriesColour(m)});
  return entries;
}

void drawBox(cairo_t* cr, const PlotPanel& panel, const CostBox& c, double x, double w, Rgb colour) {
  const double q1 = quantile(c.costs, 0.25), q2 = quantile(c.costs, 0.5), q3 = quantile(c.costs, 0.75);
  const double lo = *std::min_element(c.costs.begin(), c.costs.end());
  const double hi = *std::max_element(c.costs.begin(), c.costs.end());
  setColour(cr, colour, 0.35);
  cairo_rectangle(cr, x, panel.py(q3), w, panel.py(q1) - panel.py(q3));
  cairo_fill(cr);
  setColour(cr, colour);
  cairo_set_line_width(cr, 2);
  cairo_rectangle(cr, x, panel.py(q3), w, panel.py(q1) - panel.py(q3));
  cairo_move_to(cr, x, panel.py(q2));
  cairo_line_to(cr, x + w, panel.py(q2));
  cairo_move_to(cr, x + w / 2, panel.py(q3));
  cairo_line_to(cr, x + w / 2, panel.py(hi));
  cairo_move_to(cr, x + w / 2, panel.py(q1));
  cairo_line_to(cr, x + w / 2, panel.py(lo));
  cairo_stroke(cr);
}

}  // namespace

std::string costBoxPlotPng(const std::vector<CostBox>& boxes, const std::vector<std::string>& methods,
                           const std::vector<double>& budgets) {
  const int W = 1200, H = 700;
  return renderPng(W, H, [&](cairo_t* cr) {
    setColour(cr, {0.1, 0.1, 0.1});
    drawText(cr, 20, 10, "Verified plan cost against planning budget (paper Fig. 6 style)", 24, true);
    double vmax = 1.0;
    for (const auto& c : boxes)
      for (double v : c.costs) vmax = std::max(vmax, v);
    const PlotPanel panel(90, 60, W - 120, H - 140, {0.0, 1.0}, {0.1, vmax * 1.5, true});
    std::vector<double> grid;
    for (double v : {0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0})
      if (v <= vmax * 1.5) grid.push_back(v);
    panel.drawYGrid(cr, grid, [](double v) { return fmt::format("{:g}", v); });
    drawText(cr, 10, panel.top() + panel.height() / 2, "cost\nrad\u00b2 s", 13);
    const double group = panel.width() / budgets.size(), box = group / (methods.size() + 1);
    for (size_t b = 0; b < budgets.size(); ++b) {
      setColour(cr, {0.1, 0.1, 0.1});
      const double bottom = panel.top() + panel.height();
      drawText(cr, panel.left() + group * (b + 0.5), bottom + 8, fmt::format("{:g} s", budgets[b]), 15, true,
               Align::kCentre);
      for (size_t m = 0; m < methods.size(); ++m) {
        auto c = std::find_if(boxes.begin(), boxes.end(),
                              [&](const CostBox& x) { return x.method == methods[m] && x.budget_s == budgets[b]; });
        if (c == boxes.end() || c->costs.empty()) continue;
        const double x = panel.left() + group * b + box * (m + 0.5), w = box * 0.7;
        drawBox(cr, panel, *c, x, w, seriesColour(m));
        drawText(cr, x + w / 2, bottom + 30, fmt::format("{}/{}", c->costs.size(), c->runs), 12, false, Align::kCentre);
      }
    }
    drawLegendRow(cr, methodLegend(methods), panel.left(), H - 40);
  });
}

std::string barChartPng(const std::string& title, const std::vector<std::string>& labels,
                        const std::vector<std::vector<double>>& values, const std::vector<std::string>& series,
                        double y_max, const std::function<std::string(double)>& tick, double reference) {
  const int W = std::max<int>(1200, 90 * static_cast<int>(labels.size()) + 110), H = 520;
  return renderPng(W, H, [&](cairo_t* cr) {
    setColour(cr, {0.1, 0.1, 0.1});
    drawText(cr, 20, 10, title, 22, true);
    const PlotPanel panel(80, 60, W - 110, H - 170, {0.0, 1.0}, {0.0, y_max});
    panel.drawYGrid(cr, axisTicks(0.0, y_max, y_max / 4), tick);
    const double group = panel.width() / labels.size(), bar = group / (series.size() + 1);
    for (size_t i = 0; i < labels.size(); ++i) {
      setColour(cr, {0.1, 0.1, 0.1});
      drawText(cr, panel.left() + group * i, panel.top() + panel.height() + 8, labels[i], 13, false, Align::kCentre,
               group);
      for (size_t m = 0; m < series.size(); ++m) {
        const double v = values[m][i];
        if (std::isnan(v)) continue;
        setColour(cr, seriesColour(m));
        const double x = panel.left() + group * i + bar * (m + 0.5);
        const double top = panel.py(std::min(v, y_max));
        cairo_rectangle(cr, x, top, bar * 0.8, panel.py(0.0) - top);
        cairo_fill(cr);
      }
    }
    if (reference > 0.0) {
      setColour(cr, {0.7, 0.1, 0.1});
      const double dashes[] = {6.0, 4.0};
      cairo_set_dash(cr, dashes, 2, 0.0);
      cairo_set_line_width(cr, 1.5);
      cairo_move_to(cr, panel.left(), panel.py(reference));
      cairo_line_to(cr, panel.left() + panel.width(), panel.py(reference));
      cairo_stroke(cr);
      cairo_set_dash(cr, nullptr, 0, 0.0);
    }
    drawLegendRow(cr, methodLegend(series), panel.left(), H - 40);
  });
}

std::string successBarChartPng(const std::string& title, const std::vector<std::string>& labels,
                               const std::vector<std::vector<double>>& rates, const std::vector<std::string>& methods) {
  return barChartPng(title, labels, rates, methods, 1.0, [](double r) { return fmt::format("{:.0f}%", 100 * r); });
}

namespace {

const Rgb kHumanColour = {0.85, 0.35, 0.1}, kPlannerColour = {0.15, 0.45, 0.8};

void drawTopDown(cairo_t* cr, const ComparisonFigure& f, double x0, double y0, double size) {
  double span = 100;
  for (const TopDownTrack* t : {&f.human, &f.planner})
    for (size_t i = 0; i < t->north.size(); ++i) span = std::max({span, std::abs(t->north[i]), std::abs(t->east[i])});
  const double half = 1.1 * span;
  const PlotPanel map(x0, y0, size, size, {-half, half}, {-half, half});  // x: east, y: north
  cairo_set_source_rgb(cr, 0.96, 0.95, 0.9);
  cairo_rectangle(cr, x0, y0, size, size);
  cairo_fill(cr);
  cairo_set_source_rgba(cr, 0.2, 0.65, 0.25, 0.6);
  for (const auto& b : f.landing_boxes) {
    cairo_rectangle(cr, map.px(b[2]), map.py(b[1]), map.px(b[3]) - map.px(b[2]), map.py(b[0]) - map.py(b[1]));
    cairo_fill(cr);
  }
  map.drawLine(cr, f.human.east, f.human.north, kHumanColour, 2.5);
  map.drawLine(cr, f.planner.east, f.planner.north, kPlannerColour, 2.5);
  setColour(cr, {0.1, 0.1, 0.1});
  drawText(cr, x0 + 10, y0 + size - 50, "orange: human (FlySight)   blue: planner", 15);
  drawText(cr, x0 + 10, y0 + size - 28,
           fmt::format("north up; green: landing area; the square is {:.0f} m wide", 2 * half), 15);
}

void drawNormalisedPanel(cairo_t* cr, const PlotPanel& panel, const std::string& title, const std::vector<double>& xs,
                         const std::vector<std::pair<std::vector<double>, Rgb>>& series, double lo, double hi) {
  panel.drawTitle(cr, title, 17);
  panel.drawBackground(cr);
  panel.drawYGrid(cr, {lo, 0.0, hi}, [](double v) { return fmt::format("{:g}", v); });
  for (const auto& [ys, colour] : series) panel.drawLine(cr, xs, ys, colour);
  panel.drawXLabels(cr, {}, nullptr, "normalised time");
  panel.drawBorder(cr);
}

}  // namespace

std::string comparisonPng(const ComparisonFigure& f) {
  return renderPng(1800, 700, [&](cairo_t* cr) {
    setColour(cr, {0.1, 0.1, 0.1});
    drawTextLine(cr, 20, 12, f.title, 22, true, 1760);
    if (!f.warning.empty()) {
      setColour(cr, {0.72, 0.05, 0.05});
      drawTextLine(cr, 20, 40, f.warning, 13, false, 1760);
    }
    drawTopDown(cr, f, 20, 60, 620);
    drawNormalisedPanel(cr, PlotPanel(720, 90, 1040, 250, {0.0, 1.0}, {-0.2, 1.0}),
                        "ROG(t) = (c_h(t) - c_a(t)) / c_h(1)", f.tau, {{f.rog, kPlannerColour}}, -0.2, 1.0);
    drawNormalisedPanel(cr, PlotPanel(720, 400, 1040, 250, {0.0, 1.0}, {-45.0, 45.0}),
                        "Bank angle, deg (orange: human, blue: planner)", f.bank_tau,
                        {{f.human_bank_deg, kHumanColour}, {f.planner_bank_deg, kPlannerColour}}, -45.0, 45.0);
  });
}

}  // namespace dzbrief
