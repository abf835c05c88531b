#pragma once
// The site drawn top-down: constraint volumes labelled with their bands in ft
// and m, the landing area, a north arrow and a scale bar. The briefing sheet
// draws its track over this layer.

#include <cairo.h>

#include <string>

#include "render/canvas.h"
#include "site/site.h"

namespace dzbrief {

/// Maps site metres (north, east) onto a page rectangle, north up, equal scale.
struct MapFrame {
  double x = 0, y = 0, w = 0, h = 0;  ///< page rectangle, pixels
  double centre_north = 0, centre_east = 0;
  double px_per_m = 1;

  /// Fits the north/east box into the rectangle with a margin.
  static MapFrame fit(double x, double y, double w, double h, double north_min, double north_max, double east_min,
                      double east_max);
  double px(double east) const { return x + w / 2 + (east - centre_east) * px_per_m; }
  double py(double north) const { return y + h / 2 - (north - centre_north) * px_per_m; }
};

/// "SFC-1500 ft (457 m)", "above 1000 ft (305 m)", "all altitudes".
std::string bandLabel(const AltitudeBand& band);

/// The box (north_min, north_max, east_min, east_max) holding every feature.
void siteExtent(const Site& site, double out[4]);

/// Fill colours: landing area, ground-up volumes, bands starting aloft.
extern const Rgb kLandingColour, kGroundVolumeColour, kAloftVolumeColour;

void drawSiteLayer(cairo_t* cr, const MapFrame& frame, const Site& site);
void drawNorthArrow(cairo_t* cr, double x, double y, double size);
void drawScaleBar(cairo_t* cr, const MapFrame& frame, double x, double y);

/// `dzbrief site render`: the site on its own, as PNG bytes.
std::string renderSitePng(const Site& site, int width = 1600, int height = 1200);

}  // namespace dzbrief
