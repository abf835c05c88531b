// Altitude-banded CGAL volumes: golden hit/miss cases, holes, bands, swept segments.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "site/site_map.h"
#include "site/volumes.h"

using namespace dzbrief;

namespace {

Polygon2 square(double cx, double cy, double half) {
  Polygon2 p;
  p.push_back(Point2(cx - half, cy - half));
  p.push_back(Point2(cx + half, cy - half));
  p.push_back(Point2(cx + half, cy + half));
  p.push_back(Point2(cx - half, cy + half));
  return p;
}

Area squareArea(double half) { return Area({PolygonWithHoles2(square(0, 0, half))}); }

Area squareWithHole(double half, double hole_half) {
  PolygonWithHoles2 p(square(0, 0, half));
  Polygon2 hole = square(0, 0, hole_half);
  hole.reverse_orientation();
  p.add_hole(hole);
  return Area({p});
}

}  // namespace

TEST(Area, GoldenPointsInsideOutsideAndOnTheBoundary) {
  Area a = squareArea(200);
  EXPECT_TRUE(a.contains(0, 0));
  EXPECT_TRUE(a.contains(199.999, -199.999));
  EXPECT_TRUE(a.contains(200, 0));  // the boundary belongs to the area
  EXPECT_FALSE(a.contains(200.001, 0));
  EXPECT_FALSE(a.contains(0, -1000));
  EXPECT_NEAR(a.area_m2(), 160000.0, 1e-6);
  EXPECT_NEAR(a.centroid().x(), 0.0, 1e-9);
}

TEST(Area, HolesAreOutsideButTheirRimIsInside) {
  Area a = squareWithHole(200, 50);
  EXPECT_FALSE(a.contains(0, 0));
  EXPECT_TRUE(a.contains(50, 0));
  EXPECT_TRUE(a.contains(100, 100));
  EXPECT_NEAR(a.area_m2(), 160000.0 - 10000.0, 1e-6);
  // A segment wholly inside the hole touches nothing; one leaving it does.
  EXPECT_FALSE(a.intersects(Point2(-10, -10), Point2(10, 10)));
  EXPECT_TRUE(a.intersects(Point2(0, 0), Point2(0, 60)));
}

TEST(Area, MultiPolygonParts) {
  Area a({PolygonWithHoles2(square(-500, 0, 50)), PolygonWithHoles2(square(500, 0, 50))});
  EXPECT_TRUE(a.contains(0, -500));   // north 0, east -500
  EXPECT_TRUE(a.contains(0, 500));
  EXPECT_FALSE(a.contains(0, 0));
  EXPECT_FALSE(a.intersects(Point2(-400, 100), Point2(400, 100)));
  EXPECT_TRUE(a.intersects(Point2(-600, 0), Point2(600, 0)));
}

TEST(PrismVolume, BandIsHalfOpenForPoints) {
  PrismVolume v(squareArea(200), AltitudeBand{150, 300});
  EXPECT_FALSE(v.contains({0, 0, 149.999}));
  EXPECT_TRUE(v.contains({0, 0, 150}));
  EXPECT_TRUE(v.contains({0, 0, 299.999}));
  EXPECT_FALSE(v.contains({0, 0, 300}));
  EXPECT_FALSE(v.contains({0, 500, 200}));
  PrismVolume ground(squareArea(10), AltitudeBand{});
  EXPECT_TRUE(ground.contains({0, 0, 0}));
  EXPECT_TRUE(ground.contains({0, 0, 1e6}));  // unlimited ceiling
}

// The depth the smoother grades a flight inside a volume by: metres to the
// nearest edge (a hole's rim included) plus metres to the way out vertically.
TEST(PrismVolume, DepthIsTheWayOutSidewaysPlusTheWayOutVertically) {
  const PrismVolume ground_up(squareArea(100), AltitudeBand{0.0, 300.0});
  EXPECT_NEAR(ground_up.depth({0, 0, 100}), 100 + 200, 1e-9);  // a ground-up band: out only over the ceiling
  EXPECT_NEAR(ground_up.depth({90, -20, 290}), 10 + 10, 1e-9);
  EXPECT_EQ(ground_up.depth({0, 0, 300}), 0.0);   // the ceiling is outside (half-open band)
  EXPECT_EQ(ground_up.depth({0, 150, 100}), 0.0);  // beside it
  const PrismVolume aloft(squareArea(100), AltitudeBand{300.0, 600.0});
  EXPECT_NEAR(aloft.depth({0, 50, 350}), 50 + 50, 1e-9);  // nearer the floor than the ceiling
  const PrismVolume unlimited(squareWithHole(100, 20), AltitudeBand{});
  EXPECT_NEAR(unlimited.depth({0, 50, 5000}), 30, 1e-9);  // no way out above: only sideways, here into the hole
  EXPECT_EQ(unlimited.depth({0, 0, 100}), 0.0);            // in the hole
}

// The clearance the smoother keeps (SmoothParams::watch_margin_m): of the
// whole segment, so that it changes smoothly as a flight's chunks slide past
// a corner; the larger of the horizontal and the vertical way out.
TEST(PrismVolume, SignedDistanceIsHowFarASegmentPassesOutsideOrHowDeepItsDeeperEndIs) {
  const PrismVolume ground_up(squareArea(100), AltitudeBand{0.0, 300.0});
  const double limit = 500;
  EXPECT_NEAR(ground_up.signedDistance({-50, 130, 100}, {50, 130, 100}, limit), 30, 1e-9);  // beside, 30 m east
  // Past the north-east corner (100, 100) between its ends: the chord n + e = 280 passes
  // 80/sqrt(2) = 56.57 m from it, nearer than either end (58.3 m).
  EXPECT_NEAR(ground_up.signedDistance({150, 130, 100}, {130, 150, 100}, limit), 80 / std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(ground_up.signedDistance({0, 0, 350}, {10, 0, 350}, limit), 50, 1e-9);   // over the ceiling
  EXPECT_NEAR(ground_up.signedDistance({0, 90, 100}, {0, 95, 100}, limit), -10, 1e-9);  // inside: the deeper end
  EXPECT_NEAR(ground_up.signedDistance({0, 250, 320}, {0, 250, 320}, limit), 150, 1e-9);  // the larger way out
  EXPECT_EQ(ground_up.signedDistance({0, 1000, 100}, {10, 1000, 100}, 50), 50.0);          // no further than the limit
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(ground_up.signedDistance({nan, 0, 100}, {0, 0, 100}, 50), -50.0);  // non-finite: inside, as contains()
  const PrismVolume aloft(squareArea(100), AltitudeBand{300.0, std::numeric_limits<double>::infinity()});
  EXPECT_NEAR(aloft.signedDistance({0, 0, 250}, {0, 10, 240}, limit), 50, 1e-9);  // under the floor: its higher end
}

TEST(PrismVolume, SegmentClippingACornerBetweenTwoSamplesIsCaught) {
  PrismVolume v(squareArea(200), AltitudeBand{150, 300});
  // Both ends outside the square; the chord cuts its north-east corner.
  Point3 a{130, 260, 200}, b{260, 130, 199};
  EXPECT_FALSE(v.contains(a));
  EXPECT_FALSE(v.contains(b));
  EXPECT_TRUE(v.intersectsSegment(a, b));
  // The same chord shifted just clear of the corner (north + east = 410 > 400) misses.
  EXPECT_FALSE(v.intersectsSegment({150, 260, 200}, {260, 150, 199}));
}

TEST(PrismVolume, SegmentsAreClippedToTheBand) {
  PrismVolume v(squareArea(200), AltitudeBand{150, 300});
  Point3 high_outside{-500, 0, 250}, low_inside{0, 0, 100};
  // Height reaches 150 at t = 2/3 where north = -167: over the area while still in the band.
  EXPECT_TRUE(v.intersectsSegment(high_outside, low_inside));
  Point3 far_outside{-1000, 0, 250};
  // Height reaches 150 at north = -333, still outside: over the area only below the band.
  EXPECT_FALSE(v.intersectsSegment(far_outside, low_inside));
  // Flying level above the ceiling over the area.
  EXPECT_FALSE(v.intersectsSegment({-500, 0, 301}, {500, 0, 301}));
  // Level inside the band across the area.
  EXPECT_TRUE(v.intersectsSegment({-500, 0, 200}, {500, 0, 200}));
  // A degenerate segment is a point test.
  EXPECT_TRUE(v.intersectsSegment({0, 0, 200}, {0, 0, 200}));
}

TEST(PrismVolume, NonFiniteInputsNeverCountAsClear) {
  PrismVolume v(squareArea(200), AltitudeBand{0, 300});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(v.contains({nan, 0, 10}));
  EXPECT_TRUE(v.contains({0, 5000, inf}));
  EXPECT_TRUE(v.intersectsSegment({-5000, 0, 10}, {nan, 0, 10}));
  // An area never claims a non-finite point (a landing area must not accept one).
  EXPECT_FALSE(squareArea(200).contains(nan, 0));
  EXPECT_FALSE(squareArea(200).contains(0, -inf));
  Area empty;
  EXPECT_FALSE(empty.contains(0, 0));
}

TEST(Buffer, GrowsTheAreaByTheDistance) {
  Area a = squareArea(100);
  Area b = bufferArea(a, 50);
  EXPECT_TRUE(b.contains(149, 0));
  EXPECT_TRUE(b.contains(0, -149));
  EXPECT_TRUE(b.contains(135, 135));    // corner: within 50 m of (100, 100)
  EXPECT_FALSE(b.contains(152, 0));
  EXPECT_FALSE(b.contains(137, 137));   // 52 m from the corner
  EXPECT_GT(b.area_m2(), a.area_m2());
}

// #20: an outline of many vertices is answered through an edge grid; every
// answer must equal CGAL's own predicates on the whole outline: random points
// and segments, points on the outline's vertices, on the grid's cell sides and
// inside a hole.
TEST(Area, ManyVertexOutlinesAnswerAsCgalDoes) {
  Polygon2 wavy;
  for (int i = 0; i < 4000; ++i) {
    const double a = 2 * M_PI * i / 4000, r = 250 + 30 * std::sin(50 * a);
    wavy.push_back(Point2(r * std::cos(a), r * std::sin(a)));
  }
  PolygonWithHoles2 part(wavy);
  Polygon2 hole = square(0, 0, 40);
  hole.reverse_orientation();
  part.add_hole(hole);
  const Area area({part});
  auto exactContains = [&](const Point2& p) {
    if (part.outer_boundary().bounded_side(p) == CGAL::ON_UNBOUNDED_SIDE) return false;
    return hole.bounded_side(p) != CGAL::ON_BOUNDED_SIDE;
  };
  auto exactIntersects = [&](const Point2& a, const Point2& b) {
    if (exactContains(a) || exactContains(b)) return true;
    const Segment2 s(a, b);
    for (auto e = part.outer_boundary().edges_begin(); e != part.outer_boundary().edges_end(); ++e)
      if (CGAL::do_intersect(s, *e)) return true;
    for (auto e = hole.edges_begin(); e != hole.edges_end(); ++e)
      if (CGAL::do_intersect(s, *e)) return true;
    return false;
  };
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> pos(-300, 300), step(-6, 6), long_step(-60, 60);
  size_t inside = 0, crossing = 0;
  for (int k = 0; k < 24000; ++k) {
    const Point2 p(pos(rng), pos(rng));
    const Point2 q = k < 20000 ? Point2(p.x() + step(rng), p.y() + step(rng)) : Point2(p.x() + long_step(rng), p.y() + long_step(rng));
    const bool in = exactContains(p);
    EXPECT_EQ(area.contains(p.y(), p.x()), in) << p;
    inside += in;
    const bool hit = exactIntersects(p, q);
    EXPECT_EQ(area.intersects(p, q), hit) << p << " -> " << q;
    crossing += hit && !in && !exactContains(q);
  }
  for (size_t i = 0; i < wavy.size(); i += 97)
    EXPECT_TRUE(area.contains(wavy[i].y(), wavy[i].x())) << i << " " << wavy[i] << " exact " << exactContains(wavy[i]);
  const CGAL::Bbox_2 b = area.bbox();
  const double cell = std::max(b.xmax() - b.xmin(), b.ymax() - b.ymin()) / 64;  // sqrt(4004 edges) -> 64 cells
  for (int i = 0; i <= 64; ++i) {  // on the grid's lines
    const Point2 p(b.xmin() + i * cell, b.ymin() + 37 * cell);
    EXPECT_EQ(area.contains(p.y(), p.x()), exactContains(p)) << p;
  }
  EXPECT_FALSE(area.contains(0, 0));  // in the hole
  EXPECT_TRUE(area.contains(0, 40));  // on the hole's rim
  EXPECT_GT(inside, 5000u);
  EXPECT_GT(crossing, 20u);
}

TEST(Area, ThinDiagonalOutlinesOfFewVerticesAnswerAsCgalDoes) {
  // A runway drawn as 4 vertices at 128 deg, and the same runway buffered
  // (36 vertices): one long edge's box covers the whole outline, which is
  // where a grid of edge boxes would classify nothing. Points, segments and
  // segments within a clearance, against CGAL on the raw polygon.
  Polygon2 runway;
  const double c = std::cos(0.66), s = std::sin(0.66);
  for (auto [along, across] : {std::pair{-800.0, -15.0}, {800.0, -15.0}, {800.0, 15.0}, {-800.0, 15.0}})
    runway.push_back(Point2(along * c - across * s, along * s + across * c));
  const Area raw({PolygonWithHoles2(runway)});
  for (const Area& area : {raw, bufferArea(raw, 20.0)}) {
    const Polygon2& ring = area.parts().front().outer_boundary();
    auto exactContains = [&](const Point2& p) { return ring.bounded_side(p) != CGAL::ON_UNBOUNDED_SIDE; };
    auto exactDistance2 = [&](const Point2& a, const Point2& b) {
      const Segment2 seg(a, b);
      double best = std::numeric_limits<double>::infinity();
      for (auto e = ring.edges_begin(); e != ring.edges_end(); ++e) {
        if (CGAL::do_intersect(seg, *e)) return 0.0;
        best = std::min(best, CGAL::squared_distance(seg, *e));
      }
      return exactContains(a) ? 0.0 : best;
    };
    std::mt19937 rng(9);
    std::uniform_real_distribution<double> pos(-700, 700), step(-15, 15);
    size_t inside = 0, near = 0;
    for (int k = 0; k < 20000; ++k) {
      const Point2 p(pos(rng), pos(rng)), q(p.x() + step(rng), p.y() + step(rng));
      const bool in = exactContains(p);
      ASSERT_EQ(area.contains(p.y(), p.x()), in) << ring.size() << " vertices, " << p;
      inside += in;
      const double d2 = exactDistance2(p, q);
      ASSERT_EQ(area.intersects(p, q), d2 == 0.0) << ring.size() << " vertices, " << p << " -> " << q;
      ASSERT_EQ(area.withinDistance(p, q, 10.0), d2 < 100.0) << ring.size() << " vertices, " << p << " -> " << q;
      near += d2 > 0.0 && d2 < 100.0;
    }
    for (auto v = ring.vertices_begin(); v != ring.vertices_end(); ++v) EXPECT_TRUE(area.contains(v->y(), v->x())) << *v;
    EXPECT_GT(inside, 300u) << ring.size();
    EXPECT_GT(near, 100u) << ring.size();
  }
}
