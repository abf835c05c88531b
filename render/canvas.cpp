#include "render/canvas.h"

#include <cairo-pdf.h>
#include <pango/pangocairo.h>

#include <zlib.h>

#include <cstdint>
#include <cstdlib>
#include <ctime>
#include <stdexcept>

namespace dzbrief {

void setColour(cairo_t* cr, Rgb c, double alpha) { cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha); }

std::string escapeMarkup(const std::string& text) {
  gchar* escaped = g_markup_escape_text(text.c_str(), static_cast<gssize>(text.size()));
  std::string out(escaped);
  g_free(escaped);
  return out;
}

std::string shortened(const std::string& text, size_t max_chars) {
  if (max_chars == 0 || !g_utf8_validate(text.c_str(), static_cast<gssize>(text.size()), nullptr) ||
      g_utf8_strlen(text.c_str(), static_cast<gssize>(text.size())) <= static_cast<glong>(max_chars))
    return text;
  const char* cut = g_utf8_offset_to_pointer(text.c_str(), static_cast<glong>(max_chars - 1));
  std::string out(text.c_str(), cut);
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out + "\u2026";
}

namespace {

struct LayoutSpec {
  double size_px;
  bool bold;
  Align align;
  double max_width;  // <= 0: no limit
  bool markup;
  bool one_line;     // ellipsize instead of wrapping
};

PangoLayout* makeLayout(cairo_t* cr, const std::string& text, const LayoutSpec& spec) {
  PangoLayout* layout = pango_cairo_create_layout(cr);
  PangoFontDescription* font = pango_font_description_from_string(spec.bold ? "DejaVu Sans Bold" : "DejaVu Sans");
  pango_font_description_set_absolute_size(font, spec.size_px * PANGO_SCALE);
  pango_layout_set_font_description(layout, font);
  pango_font_description_free(font);
  if (spec.max_width > 0) {
    pango_layout_set_width(layout, static_cast<int>(spec.max_width * PANGO_SCALE));
    if (spec.one_line) {
      pango_layout_set_ellipsize(layout, PANGO_ELLIPSIZE_END);
    } else {
      pango_layout_set_wrap(layout, PANGO_WRAP_WORD_CHAR);
    }
  }
  if (spec.one_line) pango_layout_set_single_paragraph_mode(layout, TRUE);
  pango_layout_set_alignment(layout, spec.align == Align::kLeft    ? PANGO_ALIGN_LEFT
                                     : spec.align == Align::kCentre ? PANGO_ALIGN_CENTER
                                                                    : PANGO_ALIGN_RIGHT);
  if (spec.markup)
    pango_layout_set_markup(layout, text.c_str(), -1);
  else
    pango_layout_set_text(layout, text.c_str(), -1);
  return layout;
}

double show(cairo_t* cr, double x, double y, const std::string& text, const LayoutSpec& spec) {
  PangoLayout* layout = makeLayout(cr, text, spec);
  int w, h;
  pango_layout_get_pixel_size(layout, &w, &h);
  double left = x;
  // Without a width x is the anchor the alignment names; with one, the left edge of the box.
  if (spec.max_width <= 0) left = spec.align == Align::kLeft ? x : spec.align == Align::kCentre ? x - w / 2.0 : x - w;
  cairo_move_to(cr, left, y);
  pango_cairo_show_layout(cr, layout);
  g_object_unref(layout);
  return h;
}

}  // namespace

double drawText(cairo_t* cr, double x, double y, const std::string& text, double size_px, bool bold, Align align,
                double max_width, bool markup) {
  return show(cr, x, y, text, {size_px, bold, align, max_width, markup, false});
}

double drawTextLine(cairo_t* cr, double x, double y, const std::string& text, double size_px, bool bold,
                    double max_width, Align align) {
  return show(cr, x, y, text, {size_px, bold, align, max_width, false, true});
}

double measureText(cairo_t* cr, const std::string& text, double size_px, bool bold, double max_width, bool markup) {
  PangoLayout* layout = makeLayout(cr, text, {size_px, bold, Align::kLeft, max_width, markup, false});
  int w, h;
  pango_layout_get_pixel_size(layout, &w, &h);
  g_object_unref(layout);
  return h;
}

void withScratchContext(const std::function<void(cairo_t*)>& use) {
  cairo_surface_t* scratch = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 8, 8);
  cairo_t* cr = cairo_create(scratch);
  use(cr);
  cairo_destroy(cr);
  cairo_surface_destroy(scratch);
}

double textWidth(cairo_t* cr, const std::string& text, double size_px, bool bold) {
  PangoLayout* layout = makeLayout(cr, text, {size_px, bold, Align::kLeft, -1, false, false});
  int w, h;
  pango_layout_get_pixel_size(layout, &w, &h);
  g_object_unref(layout);
  return w;
}

namespace {
cairo_status_t appendBytes(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}
}  // namespace

std::string renderPng(int width, int height, const std::function<void(cairo_t*)>& draw) {
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height);
  cairo_t* cr = cairo_create(surface);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  draw(cr);
  cairo_destroy(cr);
  std::string bytes;
  cairo_status_t status = cairo_surface_write_to_png_stream(surface, appendBytes, &bytes);
  cairo_surface_destroy(surface);
  if (status != CAIRO_STATUS_SUCCESS) throw std::runtime_error("Cairo could not encode a PNG");
  return withResolution(bytes, kSheetDpi);
}

std::string withResolution(const std::string& png, double dpi) {
  // Cairo's PNG writer has no resolution setting, so the pHYs chunk (PNG
  // spec 11.3.5.3) goes in by hand, right after the 8-byte signature and
  // the 25-byte IHDR chunk, with zlib's CRC-32.
  constexpr size_t kAfterIhdr = 8 + 25;
  if (png.size() < kAfterIhdr || png.compare(12, 4, "IHDR") != 0) return png;
  const uint32_t per_metre = static_cast<uint32_t>(dpi / 0.0254 + 0.5);
  std::string chunk;
  auto be32 = [&](uint32_t v) {
    for (int shift = 24; shift >= 0; shift -= 8) chunk.push_back(static_cast<char>((v >> shift) & 0xff));
  };
  be32(9);
  chunk += "pHYs";
  be32(per_metre);
  be32(per_metre);
  chunk.push_back(1);  // unit: the metre
  be32(static_cast<uint32_t>(crc32(0L, reinterpret_cast<const Bytef*>(chunk.data() + 4), 13)));
  return png.substr(0, kAfterIhdr) + chunk + png.substr(kAfterIhdr);
}

PdfDocument::PdfDocument(double page_w_pt, double page_h_pt, int width_px, const std::string& title,
                         const std::string& date)
    : surface_(cairo_pdf_surface_create_for_stream(appendBytes, &bytes_, page_w_pt, page_h_pt)),
      scale_(page_w_pt / width_px) {
  std::string stamp = date + "T12:00:00Z";
  if (const char* epoch = std::getenv("SOURCE_DATE_EPOCH"); epoch && *epoch) {
    const std::time_t t = static_cast<std::time_t>(std::strtoll(epoch, nullptr, 10));
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
    stamp = buf;
  }
  cairo_pdf_surface_set_metadata(surface_, CAIRO_PDF_METADATA_TITLE, title.c_str());
  cairo_pdf_surface_set_metadata(surface_, CAIRO_PDF_METADATA_CREATOR, "dzbrief " DZBRIEF_VERSION);
  cairo_pdf_surface_set_metadata(surface_, CAIRO_PDF_METADATA_CREATE_DATE, stamp.c_str());
  cairo_pdf_surface_set_metadata(surface_, CAIRO_PDF_METADATA_MOD_DATE, stamp.c_str());
}

PdfDocument::~PdfDocument() { cairo_surface_destroy(surface_); }

void PdfDocument::addPage(const std::function<void(cairo_t*)>& draw, const std::string& outline) {
  cairo_t* cr = cairo_create(surface_);
  if (!outline.empty()) {
    const std::string dest = "page=" + std::to_string(++pages_);
    cairo_pdf_surface_add_outline(surface_, CAIRO_PDF_OUTLINE_ROOT, outline.c_str(), dest.c_str(),
                                  CAIRO_PDF_OUTLINE_FLAG_OPEN);
  } else {
    ++pages_;
  }
  cairo_scale(cr, scale_, scale_);
  draw(cr);
  cairo_show_page(cr);
  cairo_destroy(cr);
}

std::string PdfDocument::finish() {
  if (!finished_) {
    cairo_surface_finish(surface_);
    finished_ = true;
    if (cairo_surface_status(surface_) != CAIRO_STATUS_SUCCESS) throw std::runtime_error("Cairo could not write the PDF");
  }
  return bytes_;
}

void drawOverlayBox(cairo_t* cr, double x, double y, double w, double h) {
  cairo_set_source_rgba(cr, 1, 1, 1, 0.92);
  cairo_rectangle(cr, x, y, w, h);
  cairo_fill(cr);
  setColour(cr, {0.1, 0.1, 0.1});
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, x, y, w, h);
  cairo_stroke(cr);
}

}  // namespace dzbrief
