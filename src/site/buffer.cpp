// Lateral safety buffers: the Minkowski sum of each polygon with a regular
// polygon that circumscribes the buffer circle, so the result contains the
// exact round offset. Computed with exact constructions, then rounded back.

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/minkowski_sum_2.h>

#include <cmath>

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
}  // namespace

Area bufferArea(const Area& area, double distance_m) {
  if (!(distance_m > 0.0)) return area;
  constexpr int kSides = 32;
  // Circumradius of a regular polygon whose inscribed circle has the buffer
  // radius, plus a millimetre for the rounding back to doubles.
  const double r = distance_m / std::cos(kPi / kSides) + 1e-3;
  ExactPolygon disk;
  for (int i = 0; i < kSides; ++i) {
    double a = 2.0 * kPi * i / kSides;
    disk.push_back({r * std::cos(a), r * std::sin(a)});
  }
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

}  // namespace dzbrief
