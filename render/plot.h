#pragma once
// The one plotting layer: a panel with linear (or log10) axes on a Cairo
// page. The briefing sheet's panels, the bench charts and the FlySight
// comparison all draw through it, so that every chart reads the same way.

#include <cairo.h>

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "render/canvas.h"

namespace dzbrief {

struct AxisRange {
  double lo = 0.0, hi = 1.0;
  bool log10 = false;  ///< values at or below 0 draw at lo
};

/// Values lo, lo + step, ... up to hi (from the first multiple of step).
std::vector<double> axisTicks(double lo, double hi, double step);

class PlotPanel {
 public:
  /// The plotting rectangle, in page pixels, and the ranges it shows.
  PlotPanel(double x, double y, double w, double h, AxisRange x_axis, AxisRange y_axis);

  double px(double x_value) const;
  double py(double y_value) const;
  double left() const { return x_; }
  double top() const { return y_; }
  double width() const { return w_; }
  double height() const { return h_; }

  /// The title above the panel, left-aligned.
  void drawTitle(cairo_t* cr, const std::string& title, double size_px = 18) const;
  void drawBackground(cairo_t* cr) const;
  /// Horizontal grid lines at `values`, each labelled left of the panel.
  void drawYGrid(cairo_t* cr, const std::vector<double>& values, const std::function<std::string(double)>& label) const;
  /// Labels below the panel at `values`, and the axis name at its right end.
  void drawXLabels(cairo_t* cr, const std::vector<double>& values, const std::function<std::string(double)>& label,
                   const std::string& axis_name) const;
  /// A dashed horizontal line at y with a note above its right end.
  void drawGuide(cairo_t* cr, double y_value, const std::string& note) const;
  /// A polyline; non-finite points break it, values are clamped to the y range.
  void drawLine(cairo_t* cr, const std::vector<double>& xs, const std::vector<double>& ys, Rgb colour,
                double width = 2.0) const;
  void drawBorder(cairo_t* cr) const;

 private:
  double x_, y_, w_, h_;
  AxisRange xr_, yr_;
};

/// Colour swatches with names in a row, 200 px apart.
void drawLegendRow(cairo_t* cr, const std::vector<std::pair<std::string, Rgb>>& entries, double x, double y);

/// The series colours, in order (methods, tracks).
Rgb seriesColour(size_t index);

}  // namespace dzbrief
