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

/// Plain text made safe to splice into Pango markup (& < > " ' escaped, by GLib).
std::string escapeMarkup(const std::string& text);

/// `text` cut to at most `max_chars` characters (UTF-8 code points, never
/// inside one), ending in an ellipsis when cut.
std::string shortened(const std::string& text, size_t max_chars);

/// Draws text with its top edge at y; returns its height in pixels.
/// `markup` uses Pango markup (<b>, <span>) when true: then every piece of
/// the text that comes from a file must have gone through escapeMarkup.
double drawText(cairo_t* cr, double x, double y, const std::string& text, double size_px, bool bold = false,
                Align align = Align::kLeft, double max_width = -1, bool markup = false);

/// One line of plain text, cut with an ellipsis where it would pass max_width
/// (x is then the left edge of that width); returns its height.
double drawTextLine(cairo_t* cr, double x, double y, const std::string& text, double size_px, bool bold,
                    double max_width, Align align = Align::kLeft);

/// Height of text wrapped to max_width, as drawText would draw it.
double measureText(cairo_t* cr, const std::string& text, double size_px, bool bold, double max_width,
                   bool markup = false);

/// Calls `use` with a context on a small scratch surface, for measuring
/// text before the page it goes on exists (its size may wait on the measure).
void withScratchContext(const std::function<void(cairo_t*)>& use);

/// Width in pixels of one line of plain text, as Pango lays it out.
double textWidth(cairo_t* cr, const std::string& text, double size_px, bool bold);

/// A box over the map for furniture (the wind box, the legend): white at
/// 92 % with a thin dark border.
void drawOverlayBox(cairo_t* cr, double x, double y, double w, double h);

/// The resolution every PNG records: a sheet prints at A4 at this.
constexpr double kSheetDpi = 150.0;

/// Renders width x height pixels with `draw` and returns the PNG bytes,
/// marked as kSheetDpi.
std::string renderPng(int width, int height, const std::function<void(cairo_t*)>& draw);

/// The PNG with a pHYs chunk saying it is `dpi` dots per inch.
std::string withResolution(const std::string& png, double dpi);

/// Collects pages, each drawn in a width x height pixel space, into one PDF.
class PdfDocument {
 public:
  /// `date` (YYYY-MM-DD) is the document's creation date, so that the same
  /// briefing gives the same bytes; $SOURCE_DATE_EPOCH overrides it.
  PdfDocument(double page_w_pt, double page_h_pt, int width_px, const std::string& title, const std::string& date);
  ~PdfDocument();
  PdfDocument(const PdfDocument&) = delete;
  PdfDocument& operator=(const PdfDocument&) = delete;
  /// Adds a page; `outline` (if not empty) names it in the PDF's outline.
  void addPage(const std::function<void(cairo_t*)>& draw, const std::string& outline = {});
  /// Finishes the document and returns its bytes.
  std::string finish();

 private:
  std::string bytes_;
  cairo_surface_t* surface_;
  double scale_;
  int pages_ = 0;
  bool finished_ = false;
};

}  // namespace dzbrief
