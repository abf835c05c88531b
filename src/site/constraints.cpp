#include "site/constraints.h"

#include <CGAL/squared_distance_2.h>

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

double ConstraintSet::distanceToLandingArea(double north, double east) const {
  if (landingAreaAt(north, east)) return 0.0;
  Point2 p(east, north);
  double best = std::numeric_limits<double>::infinity();
  for (const auto* f : landing_)
    for (const auto& part : f->drawn.parts())
      for (auto e = part.outer_boundary().edges_begin(); e != part.outer_boundary().edges_end(); ++e)
        best = std::min(best, CGAL::squared_distance(p, *e));
  return std::sqrt(best);
}

}  // namespace dzbrief
