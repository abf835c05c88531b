#include "render/plot.h"

#include <algorithm>
#include <cmath>

namespace dzbrief {

namespace {
double axisFraction(const AxisRange& r, double v) {
  if (r.log10) {
    const double lo = std::log10(r.lo), hi = std::log10(r.hi);
    return (std::log10(std::max(v, r.lo)) - lo) / (hi - lo);
  }
  return (v - r.lo) / (r.hi - r.lo);
}
}  // namespace

std::vector<double> axisTicks(double lo, double hi, double step) {
  std::vector<double> out;
  for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + 1e-9 * std::max(1.0, std::abs(hi)); v += step)
    out.push_back(v + 0.0);  // + 0.0: never print "-0"
  return out;
}

PlotPanel::PlotPanel(double x, double y, double w, double h, AxisRange x_axis, AxisRange y_axis)
    : x_(x), y_(y), w_(w), h_(h), xr_(x_axis), yr_(y_axis) {}

double PlotPanel::px(double v) const { return x_ + axisFraction(xr_, v) * w_; }
double PlotPanel::py(double v) const { return y_ + h_ - axisFraction(yr_, v) * h_; }

void PlotPanel::drawTitle(cairo_t* cr, const std::string& title, double size_px) const {
  setColour(cr, {0.1, 0.1, 0.1});
  drawText(cr, x_, y_ - size_px - 10, title, size_px, true);
}

void PlotPanel::drawBackground(cairo_t* cr) const {
  cairo_set_source_rgb(cr, 0.97, 0.97, 0.97);
  cairo_rectangle(cr, x_, y_, w_, h_);
  cairo_fill(cr);
}

void PlotPanel::drawYGrid(cairo_t* cr, const std::vector<double>& values,
                          const std::function<std::string(double)>& label) const {
  cairo_set_line_width(cr, 1);
  for (double v : values) {
    cairo_set_source_rgb(cr, 0.82, 0.82, 0.82);
    cairo_move_to(cr, x_, py(v));
    cairo_line_to(cr, x_ + w_, py(v));
    cairo_stroke(cr);
    setColour(cr, {0.2, 0.2, 0.2});
    drawText(cr, x_ - 6, py(v) - 8, label(v), 12, false, Align::kRight);
  }
}

void PlotPanel::drawXLabels(cairo_t* cr, const std::vector<double>& values,
                            const std::function<std::string(double)>& label, const std::string& axis_name) const {
  setColour(cr, {0.2, 0.2, 0.2});
  for (double v : values) drawText(cr, px(v), y_ + h_ + 4, label(v), 12, false, Align::kCentre);
  drawText(cr, x_ + w_, y_ + h_ + 18, axis_name, 12, false, Align::kRight);
}

void PlotPanel::drawGuide(cairo_t* cr, double v, const std::string& note) const {
  setColour(cr, {0.9, 0.5, 0.0});
  const double dash[] = {5, 4};
  cairo_set_dash(cr, dash, 2, 0);
  cairo_move_to(cr, x_, py(v));
  cairo_line_to(cr, x_ + w_, py(v));
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0);
  drawText(cr, x_ + w_ - 4, py(v) - 16, note, 11, false, Align::kRight);
}

void PlotPanel::drawLine(cairo_t* cr, const std::vector<double>& xs, const std::vector<double>& ys, Rgb colour,
                         double width) const {
  setColour(cr, colour);
  cairo_set_line_width(cr, width);
  bool started = false;
  for (size_t i = 0; i < std::min(xs.size(), ys.size()); ++i) {
    if (!std::isfinite(xs[i]) || !std::isfinite(ys[i])) {
      started = false;
      continue;
    }
    const double y = py(std::clamp(ys[i], std::min(yr_.lo, yr_.hi), std::max(yr_.lo, yr_.hi)));
    (started ? cairo_line_to : cairo_move_to)(cr, px(xs[i]), y);
    started = true;
  }
  cairo_stroke(cr);
}

void PlotPanel::drawBorder(cairo_t* cr) const {
  setColour(cr, {0.3, 0.3, 0.3});
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, x_, y_, w_, h_);
  cairo_stroke(cr);
}

void drawLegendRow(cairo_t* cr, const std::vector<std::pair<std::string, Rgb>>& entries, double x, double y) {
  for (size_t i = 0; i < entries.size(); ++i) {
    setColour(cr, entries[i].second);
    cairo_rectangle(cr, x + 20 + i * 200, y, 24, 16);
    cairo_fill(cr);
    setColour(cr, {0.1, 0.1, 0.1});
    drawText(cr, x + 52 + i * 200, y - 2, entries[i].first, 15);
  }
}

Rgb seriesColour(size_t index) {
  static const Rgb colours[] = {{0.85, 0.35, 0.1}, {0.15, 0.45, 0.8}, {0.2, 0.6, 0.3}, {0.5, 0.3, 0.7}};
  return colours[index % 4];
}

}  // namespace dzbrief
