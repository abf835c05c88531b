#include "site/constraints.h"

#include <CGAL/squared_distance_2.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace dzbrief {

ConstraintSet::ConstraintSet(const Site& site, double clearance_m, const std::vector<int>& goal_areas)
    : site_(site), clearance_m_(clearance_m) {
  const auto& features = site.map.features;
  for (size_t i = 0; i < features.size(); ++i) {
    const SiteFeature& f = features[i];
    if (f.kind == FeatureKind::kNoFly)
      volumes_.push_back({PrismVolume(f.area, f.band), &f});
    else if (goal_areas.empty() || std::find(goal_areas.begin(), goal_areas.end(), static_cast<int>(i)) != goal_areas.end())
      landing_.push_back(&f);
  }
  buildGrid();
}

void ConstraintSet::setTraffic(const Traffic* traffic, double opening_clock_s) {
  traffic_ = traffic && !traffic->empty() ? traffic : nullptr;
  opening_clock_s_ = opening_clock_s;
}

const TrafficTrack* ConstraintSet::trafficHit(double t, const Point3& p) const {
  if (!traffic_) return nullptr;
  return traffic_->conflict(opening_clock_s_ + t, p.north, p.east, p.h,
                            separationMargin());
}

const TrafficTrack* ConstraintSet::trafficLandingHit(double t, double north, double east) const {
  if (!traffic_) return nullptr;
  return traffic_->landingConflict(opening_clock_s_ + t, north, east,
                                   separationMargin());
}

void ConstraintSet::buildGrid() {
  if (volumes_.empty()) return;
  CGAL::Bbox_2 all = volumes_.front().feature->area.bbox();
  for (const auto& v : volumes_) all += v.feature->area.bbox();
  constexpr int kMaxSide = 256;
  grid_.cell_m = std::max({10.0, (all.xmax() - all.xmin()) / kMaxSide, (all.ymax() - all.ymin()) / kMaxSide});
  grid_.east0 = all.xmin();
  grid_.north0 = all.ymin();
  grid_.east1 = all.xmax();
  grid_.north1 = all.ymax();
  grid_.cols = std::min(kMaxSide, static_cast<int>((all.xmax() - all.xmin()) / grid_.cell_m) + 1);
  grid_.rows = std::min(kMaxSide, static_cast<int>((all.ymax() - all.ymin()) / grid_.cell_m) + 1);
  grid_.cells.assign(static_cast<size_t>(grid_.cols) * grid_.rows, {});
  auto cell = [&](double v, double v0, int n) { return std::clamp(static_cast<int>((v - v0) / grid_.cell_m), 0, n - 1); };
  for (unsigned i = 0; i < volumes_.size(); ++i) {
    const CGAL::Bbox_2 b = volumes_[i].feature->area.bbox();
    for (int r = cell(b.ymin(), grid_.north0, grid_.rows); r <= cell(b.ymax(), grid_.north0, grid_.rows); ++r)
      for (int c = cell(b.xmin(), grid_.east0, grid_.cols); c <= cell(b.xmax(), grid_.east0, grid_.cols); ++c)
        grid_.cells[static_cast<size_t>(r) * grid_.cols + c].push_back(i);
  }
}

double ConstraintSet::keptClearance() const { return clearance_m_ + site_.landing_rules.volume_clearance_m; }

std::vector<unsigned> ConstraintSet::volumesNear(const Point3& a, const Point3& b, double margin_m) const {
  std::vector<unsigned> near;
  const double clear = keptClearance() + margin_m;
  visitCandidates(a, b, clear, [&](unsigned i) {
    if (volumes_[i].prism.nearSegment(a, b, clear)) near.push_back(i);
    return true;
  });
  std::sort(near.begin(), near.end());
  near.erase(std::unique(near.begin(), near.end()), near.end());
  return near;
}

double ConstraintSet::clearanceFrom(unsigned i, const Point3& a, const Point3& b, double limit_m) const {
  const double kept = keptClearance();
  return volumes_.at(i).prism.signedDistance(a, b, limit_m + kept) - kept;
}

template <class Visit>
void ConstraintSet::visitCandidates(const Point3& a, const Point3& b, double clear, const Visit& visit) const {
  if (volumes_.empty()) return;
  const double e_lo = std::min(a.east, b.east) - clear, e_hi = std::max(a.east, b.east) + clear;
  const double n_lo = std::min(a.north, b.north) - clear, n_hi = std::max(a.north, b.north) + clear;
  // Non-finite points (every volume reports them as a hit) and long segments scan every volume.
  const double span = std::max(e_hi - e_lo, n_hi - n_lo);
  if (!std::isfinite(e_lo + e_hi + n_lo + n_hi) || span > 3 * grid_.cell_m) {
    for (unsigned i = 0; i < volumes_.size(); ++i)
      if (!visit(i)) return;
    return;
  }
  if (e_lo > grid_.east1 || e_hi < grid_.east0 || n_lo > grid_.north1 || n_hi < grid_.north0) return;
  // Cells as the footprints were entered: clamped to the grid.
  auto cell = [&](double v, double v0, int n) { return std::clamp(static_cast<int>((v - v0) / grid_.cell_m), 0, n - 1); };
  for (int r = cell(n_lo, grid_.north0, grid_.rows); r <= cell(n_hi, grid_.north0, grid_.rows); ++r)
    for (int c = cell(e_lo, grid_.east0, grid_.cols); c <= cell(e_hi, grid_.east0, grid_.cols); ++c)
      for (unsigned i : grid_.cells[static_cast<size_t>(r) * grid_.cols + c])
        if (!visit(i)) break;
}

const SiteFeature* ConstraintSet::volumeHit(const Point3& a, const Point3& b) const {
  const double clear = keptClearance();
  // The lowest-index volume hit, as a scan in map order would find.
  unsigned best = static_cast<unsigned>(volumes_.size());
  visitCandidates(a, b, clear, [&](unsigned i) {
    if (i >= best) return false;  // ascending: nothing lower is left in this cell
    if (volumes_[i].prism.nearSegment(a, b, clear)) best = i;
    return true;
  });
  return best < volumes_.size() ? volumes_[best].feature : nullptr;
}

double ConstraintSet::volumeDepth(const Point3& p) const {
  double deepest = 0.0;
  for (const auto& v : volumes_) deepest = std::max(deepest, v.prism.depth(p));
  return deepest;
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

double ConstraintSet::touchdownMargin() const { return site_.landing_rules.touchdown_margin_m; }

double ConstraintSet::touchdownMiss(double north, double east) const {
  if (!std::isfinite(north) || !std::isfinite(east)) return std::numeric_limits<double>::infinity();
  const double margin = touchdownMargin() + clearance_m_;
  double best = std::numeric_limits<double>::infinity();
  for (const auto* f : landing_) {
    const bool inside = f->drawn.contains(north, east);
    const double need = margin + f->edge_deviation_m;  // the chords may lie just outside the mapped edge
    if (inside && !(need > 0.0)) return 0.0;  // the common case needs no edge distances
    const double edge = nearestEdgePoint(f->drawn, Point2(east, north)).first;
    best = std::min(best, inside ? std::max(0.0, need - edge) : edge + need);
  }
  return best;
}

}  // namespace dzbrief
