#pragma once
// The site drawn top-down: constraint volumes labelled with their bands in ft
// and m, the landing area, a north arrow and a scale bar. The briefing sheet
// draws its track over this layer.

#include <cairo.h>

#include <optional>
#include <string>
#include <vector>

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
  /// The inverses of px and py: the site point at a page position.
  double east(double px) const { return centre_east + (px - x - w / 2) / px_per_m; }
  double north(double py) const { return centre_north - (py - y - h / 2) / px_per_m; }
};

/// A rectangle on the page, pixels.
struct PageBox {
  double x = 0, y = 0, w = 0, h = 0;
  bool overlaps(const PageBox& o) const { return x < o.x + o.w && o.x < x + w && y < o.y + o.h && o.y < y + h; }
  bool contains(double px, double py) const { return px >= x && px <= x + w && py >= y && py <= y + h; }
};

/// Chooses where labels go on a map: never off the map or over another label
/// or map furniture when a candidate avoids it, and over as few of the marks
/// to keep visible (the track) as possible.
class LabelPlacer {
 public:
  explicit LabelPlacer(const MapFrame& frame);
  void avoid(double x, double y);
  void occupy(const PageBox& b);
  /// The best candidate (earlier ones win ties), which is then occupied.
  PageBox place(const std::vector<PageBox>& candidates);
  /// The best candidate if it overlaps no occupied box and stays on the
  /// map (then occupied); nullopt otherwise, for a label that can be left out.
  std::optional<PageBox> placeIfClear(const std::vector<PageBox>& candidates);

 private:
  // A uniform grid of kCell-pixel cells over the map: each query looks only
  // at the cells a candidate covers, so placing labels stays linear in the
  // number of marks (a 100k-vertex outline gives 100k of them). The page is
  // small and bounded, which suits a grid better than a tree (CGAL's
  // box_intersection_d works on whole batches, not one query at a time).
  static constexpr double kCell = 32.0;
  static constexpr double kOverlapPenalty = 1e4;  // per occupied box overlapped (off the map: 1e6)
  PageBox best(const std::vector<PageBox>& candidates, double& best_penalty);
  struct Mark {
    double x, y;
  };
  struct Cell {
    std::vector<Mark> marks;
    std::vector<size_t> boxes;  // indices into boxes_
  };
  bool cellRange(const PageBox& b, int& c0, int& c1, int& r0, int& r1) const;
  MapFrame frame_;
  int cols_, rows_;
  std::vector<Cell> cells_;
  std::vector<PageBox> boxes_;
  std::vector<size_t> seen_;  // per box: the query that last counted it
  size_t query_ = 0;
};

/// "SFC-1500 ft (457 m)", "above 1000 ft (305 m)", "all altitudes".
std::string bandLabel(const AltitudeBand& band);

/// The box (north_min, north_max, east_min, east_max) holding every feature.
void siteExtent(const Site& site, double out[4]);

/// Fill colours: landing area, ground-up volumes, bands starting aloft.
extern const Rgb kLandingColour, kGroundVolumeColour, kAloftVolumeColour;

/// The volumes and landing areas; with_labels: their labels too (see drawFeatureLabels).
void drawSiteLayer(cairo_t* cr, const MapFrame& frame, const Site& site, bool with_labels = true);
/// Asks the placer to keep labels off the features' outlines.
void avoidFeatureEdges(LabelPlacer& placer, const MapFrame& frame, const Site& site);
/// Each feature's name and band, inside the feature where the placer allows;
/// a feature of parts far apart on the page, once for each cluster of them
/// (labelClusters). A count of the no-fly features too small on the page to
/// be labelled at all is written at the map's foot; returns it.
size_t drawFeatureLabels(cairo_t* cr, const MapFrame& frame, const Site& site, LabelPlacer& placer);
/// The parts of `drawn` grouped so that parts more than `label_width_px`
/// apart on the page are in different groups, each to get a label of its
/// own; empty (one label for the whole) for a single part, for one group,
/// or for more than 4 groups (many small volumes drawn as one feature:
/// a label on each would bury them).
std::vector<Area> labelClusters(const MapFrame& frame, const Area& drawn, double label_width_px);
void drawNorthArrow(cairo_t* cr, double x, double y, double size);
void drawScaleBar(cairo_t* cr, const MapFrame& frame, double x, double y);

/// Where `renderSitePng` puts the map on its page (for tests and overlays).
MapFrame siteRenderFrame(const Site& site, int width, int height);
/// `dzbrief site render`: the site on its own, as PNG bytes.
std::string renderSitePng(const Site& site, int width = 1600, int height = 1200);

}  // namespace dzbrief
