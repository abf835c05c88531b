#include "site/constraints.h"

#include <CGAL/squared_distance_2.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace dzbrief {

ConstraintSet::ConstraintSet(const Site& site) : site_(site) {
  for (const auto& f : site.map.features) {
    if (f.kind == FeatureKind::kNoFly)
      volumes_.push_back({PrismVolume(f.area, f.band), &f});
    else
      landing_.push_back(&f);
  }
}

const SiteFeature* ConstraintSet::volumeHit(const Point3& a, const Point3& b) const {
  for (const auto& v : volumes_)
    if (v.prism.intersectsSegment(a, b)) return v.feature;
  return nullptr;
}

bool ConstraintSet::insideWorkspace(const Point3& p) const {
  return site_.workspace.contains(p.north, p.east, p.h);
}

const SiteFeature* ConstraintSet::landingAreaAt(double north, double east) const {
  for (const auto* f : landing_)
    if (f->drawn.contains(north, east)) return f;
  return nullptr;
}

Point2 ConstraintSet::landingTargetNear(double north, double east) const {
  Point2 best(0, 0);
  double best_d = std::numeric_limits<double>::infinity();
  for (const auto* f : landing_) {
    Point2 c = f->drawn.centroid();
    double d = std::hypot(c.x() - east, c.y() - north);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best;
}

namespace {
// Distance from p to the nearest edge (outer or hole) of an area, and that edge's nearest point.
std::pair<double, Point2> nearestEdgePoint(const Area& area, const Point2& p) {
  double best = std::numeric_limits<double>::infinity();
  Point2 at = p;
  auto visit = [&](const Polygon2& ring) {
    for (auto e = ring.edges_begin(); e != ring.edges_end(); ++e) {
      const double d = CGAL::squared_distance(p, *e);
      if (d < best) {
        best = d;
        const Segment2& s = *e;
        const double len2 = s.squared_length();
        double t = len2 > 0 ? ((p - s.source()) * (s.target() - s.source())) / len2 : 0.0;
        at = s.source() + std::clamp(t, 0.0, 1.0) * (s.target() - s.source());
      }
    }
  };
  for (const auto& part : area.parts()) {
    visit(part.outer_boundary());
    for (auto h = part.holes_begin(); h != part.holes_end(); ++h) visit(*h);
  }
  return {std::sqrt(best), at};
}
}  // namespace

Point2 ConstraintSet::nearestPointInLandingArea(double north, double east, double margin_m) const {
  const Point2 p(east, north);
  Point2 best = landingTargetNear(north, east);
  double best_d = std::numeric_limits<double>::infinity();
  for (const auto* f : landing_) {
    const bool inside = f->drawn.contains(north, east);
    auto [d, edge] = nearestEdgePoint(f->drawn, p);
    if (inside && d >= margin_m) return p;
    // Step `margin_m` inwards from the nearest edge point, along the line to p.
    const double len = std::hypot(p.x() - edge.x(), p.y() - edge.y());
    if (len < 1e-9) continue;
    const double sign = inside ? 1.0 : -1.0;
    const Point2 q(edge.x() + sign * margin_m * (p.x() - edge.x()) / len,
                   edge.y() + sign * margin_m * (p.y() - edge.y()) / len);
    const double moved = std::hypot(q.x() - p.x(), q.y() - p.y());
    if (f->drawn.contains(q.y(), q.x()) && moved < best_d) {
      best_d = moved;
      best = q;
    }
  }
  return best;
}

double ConstraintSet::touchdownMiss(double north, double east) const {
  if (!std::isfinite(north) || !std::isfinite(east)) return std::numeric_limits<double>::infinity();
  const double margin = site_.final_approach.touchdown_margin_m;
  double best = std::numeric_limits<double>::infinity();
  for (const auto* f : landing_) {
    const bool inside = f->drawn.contains(north, east);
    if (inside && !(margin > 0.0)) return 0.0;  // the common case needs no edge distances
    const double edge = nearestEdgePoint(f->drawn, Point2(east, north)).first;
    best = std::min(best, inside ? std::max(0.0, margin - edge) : edge + margin);
  }
  return best;
}

}  // namespace dzbrief
