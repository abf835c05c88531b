#include "site/volumes.h"

#include <CGAL/intersections.h>
#include <CGAL/squared_distance_2.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace dzbrief {

namespace {
bool boxesOverlap(const CGAL::Bbox_2& a, const CGAL::Bbox_2& b) {
  return a.xmin() <= b.xmax() && b.xmin() <= a.xmax() && a.ymin() <= b.ymax() && b.ymin() <= a.ymax();
}
CGAL::Bbox_2 segmentBox(const Point2& a, const Point2& b) {
  return CGAL::Bbox_2(std::min(a.x(), b.x()), std::min(a.y(), b.y()), std::max(a.x(), b.x()),
                      std::max(a.y(), b.y()));
}
}  // namespace

Area::Area(std::vector<PolygonWithHoles2> parts) : parts_(std::move(parts)) {
  bool first = true;
  auto addRing = [&](const Polygon2& ring) {
    for (auto e = ring.edges_begin(); e != ring.edges_end(); ++e)
      edges_.push_back({e->source(), e->target(), segmentBox(e->source(), e->target())});
  };
  for (const auto& part : parts_) {
    if (part.outer_boundary().size() < 3) throw std::invalid_argument("a polygon needs 3 or more vertices");
    part_boxes_.push_back(part.outer_boundary().bbox());
    bbox_ = first ? part_boxes_.back() : bbox_ + part_boxes_.back();
    first = false;
    addRing(part.outer_boundary());
    for (auto h = part.holes_begin(); h != part.holes_end(); ++h) addRing(*h);
  }
  buildGrid();
}

int Area::EdgeGrid::col(double x) const { return std::clamp(static_cast<int>(std::floor((x - x0) / cell)), 0, cols - 1); }
int Area::EdgeGrid::row(double y) const { return std::clamp(static_cast<int>(std::floor((y - y0) / cell)), 0, rows - 1); }

void Area::buildGrid() {
  const double w = bbox_.xmax() - bbox_.xmin(), h = bbox_.ymax() - bbox_.ymin();
  const int side = std::clamp(static_cast<int>(std::ceil(std::sqrt(static_cast<double>(edges_.size())))), 16, 256);
  grid_.cell = std::max(w, h) / side;
  if (!(grid_.cell > 0)) return;
  grid_.x0 = bbox_.xmin();
  grid_.y0 = bbox_.ymin();
  grid_.cols = std::max(1, static_cast<int>(std::ceil(w / grid_.cell)));
  grid_.rows = std::max(1, static_cast<int>(std::ceil(h / grid_.cell)));
  const size_t n = static_cast<size_t>(grid_.cols) * grid_.rows;
  // A short outline's edges are quicker to scan whole than through the cells'
  // lists, so it keeps none: its grid only classifies the empty cells.
  const bool lists = edges_.size() >= kEdgeListsFrom;
  if (lists) grid_.edges.assign(n, {});
  grid_.status.assign(n, 2);  // 2: empty, not yet classified
  // Each edge goes into the cells it touches (not every cell of its box: a
  // long diagonal edge's box covers the whole outline), each cell grown by a
  // hair so that rounding in its corners cannot lose a contact.
  const double pad = 1e-6 * grid_.cell;
  for (unsigned i = 0; i < edges_.size(); ++i) {
    const Segment2 edge(edges_[i].a, edges_[i].b);
    const CGAL::Bbox_2& b = edges_[i].box;
    for (int r = grid_.row(b.ymin()); r <= grid_.row(b.ymax()); ++r)
      for (int c = grid_.col(b.xmin()); c <= grid_.col(b.xmax()); ++c) {
        const double x = grid_.x0 + c * grid_.cell, y = grid_.y0 + r * grid_.cell;
        if (!CGAL::do_intersect(edge, Kernel::Iso_rectangle_2(x - pad, y - pad, x + grid_.cell + pad, y + grid_.cell + pad)))
          continue;
        if (lists) grid_.edges[static_cast<size_t>(r) * grid_.cols + c].push_back(i);
        grid_.status[static_cast<size_t>(r) * grid_.cols + c] = -1;
      }
  }
  // Neighbouring empty cells are on the same side of every edge: no edge
  // touches either, so no edge passes between their centres.
  std::vector<size_t> stack;
  for (size_t start = 0; start < n; ++start) {
    if (grid_.status[start] != 2) continue;
    const int c = static_cast<int>(start % grid_.cols), r = static_cast<int>(start / grid_.cols);
    const signed char inside =
        containsPointExactly(Point2(grid_.x0 + (c + 0.5) * grid_.cell, grid_.y0 + (r + 0.5) * grid_.cell)) ? 1 : 0;
    grid_.status[start] = inside;
    stack.assign(1, start);
    while (!stack.empty()) {
      const size_t k = stack.back();
      stack.pop_back();
      const int kc = static_cast<int>(k % grid_.cols), kr = static_cast<int>(k / grid_.cols);
      const int next[4][2] = {{kc - 1, kr}, {kc + 1, kr}, {kc, kr - 1}, {kc, kr + 1}};
      for (const auto& [nc, nr] : next) {
        if (nc < 0 || nr < 0 || nc >= grid_.cols || nr >= grid_.rows) continue;
        const size_t m = static_cast<size_t>(nr) * grid_.cols + nc;
        if (grid_.status[m] != 2) continue;
        grid_.status[m] = inside;
        stack.push_back(m);
      }
    }
  }
}

bool Area::containsPoint(const Point2& p) const {
  if (!std::isfinite(p.x()) || !std::isfinite(p.y())) return false;
  if (p.x() < bbox_.xmin() || p.x() > bbox_.xmax() || p.y() < bbox_.ymin() || p.y() > bbox_.ymax())
    return false;
  if (grid_.cols > 0) {
    const signed char known = grid_.status[static_cast<size_t>(grid_.row(p.y())) * grid_.cols + grid_.col(p.x())];
    // A point exactly on a cell's side may belong to the cell beside it: only a
    // point strictly inside an empty cell takes the cell's side.
    const double fx = (p.x() - grid_.x0) / grid_.cell, fy = (p.y() - grid_.y0) / grid_.cell;
    const bool interior = fx - std::floor(fx) > 1e-9 && std::ceil(fx) - fx > 1e-9 && fy - std::floor(fy) > 1e-9 &&
                          std::ceil(fy) - fy > 1e-9;
    if (known >= 0 && interior) return known == 1;
  }
  return containsPointExactly(p);
}

bool Area::containsPointExactly(const Point2& p) const {
  for (size_t k = 0; k < parts_.size(); ++k) {
    const CGAL::Bbox_2& box = part_boxes_[k];
    if (p.x() < box.xmin() || p.x() > box.xmax() || p.y() < box.ymin() || p.y() > box.ymax()) continue;
    const PolygonWithHoles2& part = parts_[k];
    bool in_outer = false;
    switch (part.outer_boundary().bounded_side(p)) {
      case CGAL::ON_BOUNDED_SIDE:
      case CGAL::ON_BOUNDARY:
        in_outer = true;
        break;
      case CGAL::ON_UNBOUNDED_SIDE:
        in_outer = false;
        break;
    }
    if (!in_outer) continue;
    bool in_hole = false;
    for (auto h = part.holes_begin(); h != part.holes_end() && !in_hole; ++h) {
      switch (h->bounded_side(p)) {
        case CGAL::ON_BOUNDED_SIDE:  // strictly inside a hole: outside the area
          in_hole = true;
          break;
        case CGAL::ON_BOUNDARY:  // a hole's rim belongs to the area
        case CGAL::ON_UNBOUNDED_SIDE:
          break;
      }
    }
    if (!in_hole) return true;
  }
  return false;
}

bool Area::contains(double north, double east) const { return containsPoint(Point2(east, north)); }

double Area::distanceToEdge(const Point2& p) const {
  // A scan: only the smoother's grading of a flight inside a volume asks.
  double best = std::numeric_limits<double>::infinity();
  for (const Edge& e : edges_) best = std::min(best, CGAL::squared_distance(p, Kernel::Segment_2(e.a, e.b)));
  return std::sqrt(best);
}

double Area::distanceToEdgeWithin(const Point2& a, const Point2& b, double limit_m) const {
  const CGAL::Bbox_2 s_box = segmentBox(a, b);
  const CGAL::Bbox_2 box(s_box.xmin() - limit_m, s_box.ymin() - limit_m, s_box.xmax() + limit_m,
                         s_box.ymax() + limit_m);
  if (!boxesOverlap(box, bbox_)) return limit_m;
  const Segment2 s(a, b);
  double best = limit_m * limit_m;
  anyEdgeIn(box, [&](const Edge& e) {  // visits every edge near the segment: the test never holds
    best = std::min(best, CGAL::squared_distance(s, Segment2(e.a, e.b)));
    return false;
  });
  return std::sqrt(best);
}

bool Area::intersects(const Point2& a, const Point2& b) const {
  CGAL::Bbox_2 box = segmentBox(a, b);
  if (!boxesOverlap(box, bbox_)) return false;
  // Either the segment touches a boundary, or it lies wholly on one side of
  // every edge: then one end tells whether it is inside (the edges' boxes are
  // a cheap filter; a point-in-polygon test visits every edge).
  const Segment2 s(a, b);
  return anyEdgeIn(box, [&](const Edge& e) { return CGAL::do_intersect(s, Segment2(e.a, e.b)); }) || containsPoint(a);
}

template <class Test>
bool Area::anyEdgeIn(const CGAL::Bbox_2& box, const Test& test) const {
  auto tested = [&](const Edge& e) { return boxesOverlap(box, e.box) && test(e); };
  if (!grid_.edges.empty()) {  // only the edges whose cells the box covers
    for (int r = grid_.row(box.ymin()); r <= grid_.row(box.ymax()); ++r)
      for (int c = grid_.col(box.xmin()); c <= grid_.col(box.xmax()); ++c)
        for (unsigned i : grid_.edges[static_cast<size_t>(r) * grid_.cols + c])
          if (tested(edges_[i])) return true;
    return false;
  }
  for (const auto& e : edges_)
    if (tested(e)) return true;
  return false;
}

bool Area::withinDistance(const Point2& a, const Point2& b, double clearance_m) const {
  if (!(clearance_m > 0)) return intersects(a, b);
  const CGAL::Bbox_2 s_box = segmentBox(a, b);
  const CGAL::Bbox_2 box(s_box.xmin() - clearance_m, s_box.ymin() - clearance_m, s_box.xmax() + clearance_m,
                         s_box.ymax() + clearance_m);
  if (!boxesOverlap(box, bbox_)) return false;
  const Segment2 s(a, b);
  const double limit = clearance_m * clearance_m;
  // Near an edge (touching one included: the computed distance of segments
  // that touch is within rounding of 0, far below any clearance used), or
  // else wholly inside, which one end tells. Below a micrometre, rounding
  // could matter, so the exact test decides contact first.
  if (limit < 1e-12 && intersects(a, b)) return true;
  return anyEdgeIn(box, [&](const Edge& e) { return CGAL::squared_distance(s, Segment2(e.a, e.b)) < limit; }) ||
         containsPoint(a);
}

double Area::area_m2() const {
  double total = 0.0;
  for (const auto& part : parts_) {
    total += std::abs(part.outer_boundary().area());
    for (auto h = part.holes_begin(); h != part.holes_end(); ++h) total -= std::abs(h->area());
  }
  return total;
}

Point2 Area::centroid() const {
  // Area-weighted centroid of the rings (holes subtract).
  double cx = 0.0, cy = 0.0, total = 0.0;
  auto ring = [&](const Polygon2& poly, double sign) {
    double a = 0.0, x = 0.0, y = 0.0;
    for (auto e = poly.edges_begin(); e != poly.edges_end(); ++e) {
      double cross = e->source().x() * e->target().y() - e->target().x() * e->source().y();
      a += cross;
      x += (e->source().x() + e->target().x()) * cross;
      y += (e->source().y() + e->target().y()) * cross;
    }
    double s = (a >= 0 ? 1.0 : -1.0) * sign;
    cx += s * x / 6.0;
    cy += s * y / 6.0;
    total += s * a / 2.0;
  };
  for (const auto& part : parts_) {
    ring(part.outer_boundary(), 1.0);
    for (auto h = part.holes_begin(); h != part.holes_end(); ++h) ring(*h, -1.0);
  }
  if (total == 0.0) return Point2((bbox_.xmin() + bbox_.xmax()) / 2, (bbox_.ymin() + bbox_.ymax()) / 2);
  return Point2(cx / total, cy / total);
}

namespace {
bool finite(const Point3& p) { return std::isfinite(p.north) && std::isfinite(p.east) && std::isfinite(p.h); }
}  // namespace

// Non-finite input cannot be shown to be clear, so it counts as inside.
bool PrismVolume::contains(const Point3& p) const {
  if (!finite(p)) return true;
  return band_.contains(p.h) && area_.contains(p.north, p.east);
}

bool PrismVolume::intersectsSegment(const Point3& a, const Point3& b) const { return nearSegment(a, b, 0.0); }

bool PrismVolume::nearSegment(const Point3& a, const Point3& b, double clearance_m) const {
  if (!finite(a) || !finite(b)) return true;
  const AltitudeBand band{band_.floor_m - clearance_m, band_.ceiling_m + clearance_m};
  double t0 = 0.0, t1 = 1.0;
  double dh = b.h - a.h;
  if (dh == 0.0) {
    if (!band.contains(a.h)) return false;
  } else {
    // Parameter range where floor <= h <= ceiling (closed, so conservative),
    // widened by a hair so that rounding in the clip cannot lose a contact.
    double tf = (band.floor_m - a.h) / dh;
    double tc = band.unlimited() ? (dh > 0 ? INFINITY : -INFINITY) : (band.ceiling_m - a.h) / dh;
    double lo = std::min(tf, tc), hi = std::max(tf, tc);
    t0 = std::max(0.0, lo - 1e-9);
    t1 = std::min(1.0, hi + 1e-9);
    if (t0 > t1) return false;
  }
  Point2 p0(a.east + (b.east - a.east) * t0, a.north + (b.north - a.north) * t0);
  Point2 p1(a.east + (b.east - a.east) * t1, a.north + (b.north - a.north) * t1);
  return area_.withinDistance(p0, p1, clearance_m);
}

double PrismVolume::depth(const Point3& p) const {
  if (!contains(p)) return 0.0;
  const double up = band_.unlimited() ? 0.0 : band_.ceiling_m - p.h;
  const double down = band_.floor_m > 0.0 ? p.h - band_.floor_m : std::numeric_limits<double>::infinity();
  const double vertical = std::min(up, down);
  return area_.distanceToEdge(Point2(p.east, p.north)) + (std::isfinite(vertical) ? vertical : 0.0);
}

double PrismVolume::signedDistance(const Point3& a, const Point3& b, double limit_m) const {
  if (!finite(a) || !finite(b)) return -limit_m;  // as contains(): non-finite input counts as inside
  const double low = std::min(a.h, b.h), high = std::max(a.h, b.h);
  const double vertical = std::max(band_.floor_m - high, band_.unlimited() ? -limit_m : low - band_.ceiling_m);
  if (vertical >= limit_m) return limit_m;
  const CGAL::Bbox_2 reach(std::min(a.east, b.east) - limit_m, std::min(a.north, b.north) - limit_m,
                           std::max(a.east, b.east) + limit_m, std::max(a.north, b.north) + limit_m);
  if (!boxesOverlap(reach, area_.bbox())) return limit_m;  // most chunks of a flight: far off
  const Point2 a2(a.east, a.north), b2(b.east, b.north);
  const bool a_in = area_.contains(a.north, a.east), b_in = area_.contains(b.north, b.east);
  double horizontal = 0.0;  // a segment across the area with both ends outside
  if (a_in || b_in)
    horizontal = -std::max(a_in ? area_.distanceToEdgeWithin(a2, a2, limit_m) : 0.0,
                           b_in ? area_.distanceToEdgeWithin(b2, b2, limit_m) : 0.0);
  else if (!area_.intersects(a2, b2))
    horizontal = area_.distanceToEdgeWithin(a2, b2, limit_m);
  return std::min(std::max(horizontal, vertical), limit_m);
}

}  // namespace dzbrief
