#include "render/canvas.h"

#include <cairo-pdf.h>
#include <pango/pangocairo.h>

#include <stdexcept>

namespace dzbrief {

void setColour(cairo_t* cr, Rgb c, double alpha) { cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha); }

double drawText(cairo_t* cr, double x, double y, const std::string& text, double size_px, bool bold, Align align,
                double max_width, bool markup) {
  PangoLayout* layout = pango_cairo_create_layout(cr);
  PangoFontDescription* font = pango_font_description_from_string(bold ? "DejaVu Sans Bold" : "DejaVu Sans");
  pango_font_description_set_absolute_size(font, size_px * PANGO_SCALE);
  pango_layout_set_font_description(layout, font);
  if (max_width > 0) {
    pango_layout_set_width(layout, static_cast<int>(max_width * PANGO_SCALE));
    pango_layout_set_wrap(layout, PANGO_WRAP_WORD_CHAR);
  }
  pango_layout_set_alignment(layout, align == Align::kLeft    ? PANGO_ALIGN_LEFT
                                     : align == Align::kCentre ? PANGO_ALIGN_CENTER
                                                               : PANGO_ALIGN_RIGHT);
  if (markup)
    pango_layout_set_markup(layout, text.c_str(), -1);
  else
    pango_layout_set_text(layout, text.c_str(), -1);
  int w, h;
  pango_layout_get_pixel_size(layout, &w, &h);
  double left = x;
  if (max_width <= 0) left = align == Align::kLeft ? x : align == Align::kCentre ? x - w / 2.0 : x - w;
  cairo_move_to(cr, left, y);
  pango_cairo_show_layout(cr, layout);
  pango_font_description_free(font);
  g_object_unref(layout);
  return h;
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
  return bytes;
}

PdfDocument::PdfDocument(double page_w_pt, double page_h_pt, int width_px, int /*height_px*/)
    : surface_(cairo_pdf_surface_create_for_stream(appendBytes, &bytes_, page_w_pt, page_h_pt)),
      scale_(page_w_pt / width_px) {}

PdfDocument::~PdfDocument() { cairo_surface_destroy(surface_); }

void PdfDocument::addPage(const std::function<void(cairo_t*)>& draw) {
  cairo_t* cr = cairo_create(surface_);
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

}  // namespace dzbrief
