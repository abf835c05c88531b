#pragma once
// Altitude-banded constraint volumes: 2-D CGAL polygons (with holes) extruded
// over a height band. Points use x = east, y = north, so polygons keep their
// usual counter-clockwise orientation.

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_with_holes_2.h>

#include <limits>
#include <string>
#include <vector>

namespace dzbrief {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point2 = Kernel::Point_2;
using Segment2 = Kernel::Segment_2;
using Polygon2 = CGAL::Polygon_2<Kernel>;
using PolygonWithHoles2 = CGAL::Polygon_with_holes_2<Kernel>;

/// A point in the site frame: metres north and east of the origin, metres above the landing area.
struct Point3 {
  double north = 0.0;
  double east = 0.0;
  double h = 0.0;
};

/// Heights [floor, ceiling) above the landing area.
struct AltitudeBand {
  double floor_m = 0.0;
  double ceiling_m = std::numeric_limits<double>::infinity();
  bool contains(double h) const { return h >= floor_m && h < ceiling_m; }
  bool unlimited() const { return ceiling_m == std::numeric_limits<double>::infinity(); }
};

/// An area of one or more polygons with holes. Boundaries belong to the area.
class Area {
 public:
  Area() = default;
  /// Each part's outer boundary must be a simple polygon; holes lie inside it.
  explicit Area(std::vector<PolygonWithHoles2> parts);

  bool contains(double north, double east) const;
  /// Does the closed segment touch the closed area? Exact predicates.
  bool intersects(const Point2& a, const Point2& b) const;
  /// Does the closed segment come within `clearance_m` of the area (touching
  /// it included)? With 0, the same as intersects().
  bool withinDistance(const Point2& a, const Point2& b, double clearance_m) const;
  /// Distance from the point to the nearest edge (outer or hole), metres.
  double distanceToEdge(const Point2& p) const;
  /// The distance from the segment to the nearest edge, but no more than
  /// `limit_m`: only the edges within the limit are looked at, so that a
  /// query near a 100,000-vertex outline stays cheap.
  double distanceToEdgeWithin(const Point2& a, const Point2& b, double limit_m) const;
  const std::vector<PolygonWithHoles2>& parts() const { return parts_; }
  const CGAL::Bbox_2& bbox() const { return bbox_; }
  double area_m2() const;
  Point2 centroid() const;

 private:
  struct Edge {
    Point2 a, b;
    CGAL::Bbox_2 box;
  };
  // A uniform grid over the bounding box. A cell that no edge touches lies
  // wholly inside or wholly outside; such cells are classified by flood fill,
  // with one exact query per connected region, so most point queries cost
  // one lookup. Queries elsewhere use the exact tests on the cell's edges
  // (segments; only outlines of many vertices keep per-cell lists) or on the
  // whole outline (points), so every answer stays exact.
  struct EdgeGrid {
    double x0 = 0, y0 = 0, cell = 1;
    int cols = 0, rows = 0;
    std::vector<std::vector<unsigned>> edges;  // per cell; empty below kEdgeListsFrom edges
    std::vector<signed char> status;           // per cell: -1 has edges, 0 outside, 1 inside
    int col(double x) const;
    int row(double y) const;
  };
  static constexpr size_t kEdgeListsFrom = 64;
  void buildGrid();
  /// Does `test` hold for some edge whose box overlaps `box`? Uses the cells' edge lists when there are any.
  template <class Test>
  bool anyEdgeIn(const CGAL::Bbox_2& box, const Test& test) const;
  bool containsPoint(const Point2& p) const;
  bool containsPointExactly(const Point2& p) const;

  std::vector<PolygonWithHoles2> parts_;
  std::vector<CGAL::Bbox_2> part_boxes_;  // each part's outer boundary's
  std::vector<Edge> edges_;  // every outer and hole edge
  CGAL::Bbox_2 bbox_;
  EdgeGrid grid_;  // empty (cols == 0) for an outline of no width and no height
};

/// An Area extruded over an AltitudeBand.
class PrismVolume {
 public:
  PrismVolume(Area area, AltitudeBand band) : area_(std::move(area)), band_(band) {}

  bool contains(const Point3& p) const;
  /// Exact swept test of the straight 3-D segment a-b: clip it to the band,
  /// then test the 2-D sub-segment against the area.
  bool intersectsSegment(const Point3& a, const Point3& b) const;
  /// The same test against the volume grown by `clearance_m` sideways, up and down.
  bool nearSegment(const Point3& a, const Point3& b, double clearance_m) const;
  /// How far a point inside is from leaving: the distance to the outline's
  /// nearest edge plus the height to the band's ceiling (or to its floor,
  /// when that is nearer and above the ground); 0 outside.
  double depth(const Point3& p) const;
  /// How far the segment a-b passes outside the volume (positive), or how
  /// deep inside its deeper end is (negative; 0 for a segment across the
  /// area with both ends outside it), by the measure nearSegment
  /// grows the volume by: the larger of the horizontal distance outside the
  /// area and the vertical distance outside the band. At most `limit_m`.
  /// Of a segment, not of its ends: a flight's chunks pass a corner between
  /// their ends, and the smoother differentiates this as the bank changes.
  double signedDistance(const Point3& a, const Point3& b, double limit_m) const;

  const Area& area() const { return area_; }
  const AltitudeBand& band() const { return band_; }

 private:
  Area area_;
  AltitudeBand band_;
};

}  // namespace dzbrief
