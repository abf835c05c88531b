// Lateral safety buffers: the Minkowski sum of each polygon with a regular
// polygon that circumscribes the buffer circle, so the result contains the
// exact round offset. Computed with exact constructions, then rounded back.

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Boolean_set_operations_2.h>
#include <CGAL/Polygon_set_2.h>
#include <CGAL/convex_hull_2.h>
#include <CGAL/minkowski_sum_2.h>

#include <algorithm>
#include <cmath>
#include <iterator>

#include "core/units.h"
#include "site/site_map.h"

namespace dzbrief {

namespace {
using ExactKernel = CGAL::Exact_predicates_exact_constructions_kernel;
using ExactPolygon = CGAL::Polygon_2<ExactKernel>;
using ExactPolygonWithHoles = CGAL::Polygon_with_holes_2<ExactKernel>;

ExactPolygon toExact(const Polygon2& p) {
  ExactPolygon out;
  for (auto v = p.vertices_begin(); v != p.vertices_end(); ++v) out.push_back({v->x(), v->y()});
  return out;
}

Polygon2 toInexact(const ExactPolygon& p) {
  Polygon2 out;
  for (auto v = p.vertices_begin(); v != p.vertices_end(); ++v)
    out.push_back({CGAL::to_double(v->x()), CGAL::to_double(v->y())});
  return out;
}

/// A regular polygon whose inscribed circle has the buffer radius, plus a
/// millimetre for the rounding back to doubles: it contains the round disk.
ExactPolygon circumscribedDisk(double distance_m) {
  constexpr int kSides = 32;
  const double r = distance_m / std::cos(kPi / kSides) + 1e-3;
  ExactPolygon disk;
  for (int i = 0; i < kSides; ++i) {
    double a = 2.0 * kPi * i / kSides;
    disk.push_back({r * std::cos(a), r * std::sin(a)});
  }
  return disk;
}

Area areaOf(const CGAL::Polygon_set_2<ExactKernel>& set) {
  std::vector<ExactPolygonWithHoles> exact;
  set.polygons_with_holes(std::back_inserter(exact));
  std::vector<PolygonWithHoles2> parts;
  for (const auto& e : exact) {
    PolygonWithHoles2 out(toInexact(e.outer_boundary()));
    for (auto h = e.holes_begin(); h != e.holes_end(); ++h) out.add_hole(toInexact(*h));
    parts.push_back(out);
  }
  return Area(parts);
}

}  // namespace

Area bufferArea(const Area& area, double distance_m) {
  if (!(distance_m > 0.0)) return area;
  const ExactPolygon disk = circumscribedDisk(distance_m);
  std::vector<PolygonWithHoles2> parts;
  for (const auto& part : area.parts()) {
    ExactPolygonWithHoles exact(toExact(part.outer_boundary()));
    for (auto h = part.holes_begin(); h != part.holes_end(); ++h) exact.add_hole(toExact(*h));
    ExactPolygonWithHoles sum = CGAL::minkowski_sum_2(exact, disk);
    PolygonWithHoles2 out(toInexact(sum.outer_boundary()));
    for (auto h = sum.holes_begin(); h != sum.holes_end(); ++h) out.add_hole(toInexact(*h));
    parts.push_back(out);
  }
  return Area(parts);
}

Area bufferLines(const std::vector<std::vector<Point2>>& lines, double distance_m) {
  const ExactPolygon disk = circumscribedDisk(distance_m);
  CGAL::Polygon_set_2<ExactKernel> corridor;
  for (const auto& line : lines) {
    if (line.empty()) continue;
    const size_t segments = std::max<size_t>(line.size(), 2) - 1;  // a lone vertex: one segment of no length
    for (size_t i = 0; i < segments; ++i) {
      // The sum of a segment and a convex disk is the hull of the disk at both ends.
      const Point2& a = line[i];
      const Point2& b = line[std::min(i + 1, line.size() - 1)];
      std::vector<ExactKernel::Point_2> ends, hull;
      for (auto v = disk.vertices_begin(); v != disk.vertices_end(); ++v) {
        ends.push_back({v->x() + a.x(), v->y() + a.y()});
        ends.push_back({v->x() + b.x(), v->y() + b.y()});
      }
      CGAL::convex_hull_2(ends.begin(), ends.end(), std::back_inserter(hull));
      corridor.join(ExactPolygon(hull.begin(), hull.end()));
    }
  }
  return areaOf(corridor);
}

}  // namespace dzbrief
