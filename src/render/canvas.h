#pragma once
// Thin helpers over Cairo and Pango: colours, text and encoding to PNG/PDF bytes.

#include <cairo.h>

#include <functional>
#include <string>

namespace dzbrief {

struct Rgb {
  double r, g, b;
};

void setColour(cairo_t* cr, Rgb c, double alpha = 1.0);

enum class Align { kLeft, kCentre, kRight };

/// Draws text with its top edge at y; returns its height in pixels.
/// `markup` uses Pango markup (<b>, <span>) when true.
double drawText(cairo_t* cr, double x, double y, const std::string& text, double size_px, bool bold = false,
                Align align = Align::kLeft, double max_width = -1, bool markup = false);

/// Renders width x height pixels with `draw` and returns the PNG bytes.
std::string renderPng(int width, int height, const std::function<void(cairo_t*)>& draw);

/// Collects pages, each drawn in a width x height pixel space, into one PDF.
class PdfDocument {
 public:
  PdfDocument(double page_w_pt, double page_h_pt, int width_px, int height_px);
  ~PdfDocument();
  PdfDocument(const PdfDocument&) = delete;
  PdfDocument& operator=(const PdfDocument&) = delete;
  void addPage(const std::function<void(cairo_t*)>& draw);
  /// Finishes the document and returns its bytes.
  std::string finish();

 private:
  std::string bytes_;
  cairo_surface_t* surface_;
  double scale_;
  bool finished_ = false;
};

}  // namespace dzbrief
