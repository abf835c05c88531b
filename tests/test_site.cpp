// Site files and maps: GDAL reading real GeoJSON, the local frame, and every
// kind of bad input named with its file, feature and problem.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <sstream>

#include "core/units.h"
#include "site/constraints.h"
#include "site/geo_frame.h"
#include "site/site.h"
#include "test_util.h"

using namespace dzbrief;
using dzbrief::testing::ScratchDir;
using dzbrief::testing::sourcePath;

namespace {

const GeoPoint kOrigin{32.7767, 35.0231};

// A GeoJSON ring around a local rectangle (metres), approximately converted.
std::string ring(double n0, double e0, double n1, double e1) {
  auto ll = [](double n, double e) {
    std::ostringstream o;
    o.precision(12);
    o << "[" << kOrigin.lon_deg + e / (111320.0 * std::cos(degToRad(kOrigin.lat_deg))) << ", "
      << kOrigin.lat_deg + n / 110950.0 << "]";
    return o.str();
  };
  return "[[" + ll(n0, e0) + ", " + ll(n0, e1) + ", " + ll(n1, e1) + ", " + ll(n1, e0) + ", " + ll(n0, e0) + "]]";
}

std::string feature(const std::string& props, const std::string& coords, const std::string& type = "Polygon") {
  return R"({"type": "Feature", "properties": {)" + props + R"(}, "geometry": {"type": ")" + type +
         R"(", "coordinates": )" + coords + "}}";
}

std::string collection(const std::vector<std::string>& features, const std::string& extra = "") {
  std::string s = R"({"type": "FeatureCollection", )" + extra + R"("features": [)";
  for (size_t i = 0; i < features.size(); ++i) s += (i ? ", " : "") + features[i];
  return s + "]}";
}

const std::string kLanding = feature(R"("name": "LZ", "kind": "landing_area")", ring(-100, -100, 100, 100));
const std::string kBand = feature(R"("name": "Band", "kind": "no_fly", "floor_m": 150, "ceiling_m": 300)",
                                  ring(-100, -100, 100, 100));

std::string siteJson(const std::string& extra = "",
                     const std::string& opening = R"({"north_m": -800, "east_m": 0, "height_m": 1000, "heading_deg": 0})") {
  return R"({"name": "Test site", "map": "map.geojson", "origin": {"lat_deg": 32.7767, "lon_deg": 35.0231},
             "opening": )" + opening + R"(, "workspace": {"half_width_m": 1500, "ceiling_m": 1500})" + extra + "}";
}

// Loads a site made of `site` and `map`; returns all diagnostics as text.
std::string problems(const std::string& site, const std::string& map, bool* loaded = nullptr) {
  ScratchDir dir;
  dir.write("map.geojson", map);
  std::string path = dir.write("site.json", site);
  DiagnosticList diags(path);
  auto s = loadSite(path, diags);
  if (loaded) *loaded = s != nullptr;
  std::string out;
  for (const auto& d : diags.items()) out += d.str() + "\n";
  // Every error names the file it is about.
  for (const auto& d : diags.items()) EXPECT_FALSE(d.file.empty()) << d.str();
  EXPECT_EQ(s == nullptr, diags.hasErrors()) << out;
  return out;
}

void expectRejected(const std::string& site, const std::string& map, const std::string& needle) {
  bool loaded = true;
  std::string text = problems(site, map, &loaded);
  EXPECT_FALSE(loaded) << "should have been rejected: " << needle;
  EXPECT_NE(text.find(needle), std::string::npos) << "expected \"" << needle << "\" in:\n" << text;
}

}  // namespace

TEST(LocalFrame, GoldenRoundTrips) {
  LocalFrame frame(kOrigin);
  // Golden values from gdaltransform (PROJ aeqd about the origin).
  GeoPoint ne = frame.toGeo({200, 200});
  EXPECT_NEAR(ne.lat_deg, 32.7785034000740, 1e-10);
  EXPECT_NEAR(ne.lon_deg, 35.0252347901538, 1e-10);
  for (LocalPoint p : {LocalPoint{0, 0}, LocalPoint{-1500, 500}, LocalPoint{1234.5, -987.6}}) {
    LocalPoint back = frame.toLocal(frame.toGeo(p));
    EXPECT_NEAR(back.north, p.north, 0.01);
    EXPECT_NEAR(back.east, p.east, 0.01);
  }
  LocalPoint o = frame.toLocal(kOrigin);
  EXPECT_NEAR(o.north, 0.0, 1e-6);
  EXPECT_NEAR(o.east, 0.0, 1e-6);
  EXPECT_THROW(LocalFrame(GeoPoint{std::nan(""), 0}), std::invalid_argument);
  EXPECT_THROW(LocalFrame(GeoPoint{95, 0}), std::invalid_argument);
}

TEST(Site, PaperSampleLoadsExactly) {
  DiagnosticList diags;
  auto site = loadSite(sourcePath("sites/paper-sample.json"), diags);
  ASSERT_TRUE(site) << (diags.items().empty() ? "" : diags.items()[0].str());
  ASSERT_EQ(site->map.features.size(), 2u);
  const SiteFeature& lz = site->map.features[0];
  EXPECT_EQ(lz.kind, FeatureKind::kLandingArea);
  EXPECT_NEAR(lz.area.area_m2(), 160000.0, 1.0);
  EXPECT_TRUE(lz.area.contains(199.99, 199.99));
  EXPECT_FALSE(lz.area.contains(200.02, 0));
  const SiteFeature& band = site->map.features[1];
  EXPECT_EQ(band.kind, FeatureKind::kNoFly);
  EXPECT_DOUBLE_EQ(band.band.floor_m, 150.0);
  EXPECT_DOUBLE_EQ(band.band.ceiling_m, 300.0);
  FlightState s = site->openingState(site->wind);
  EXPECT_DOUBLE_EQ(s.north, -1500.0);
  EXPECT_DOUBLE_EQ(s.east, 500.0);
  EXPECT_DOUBLE_EQ(s.h, 1000.0);
  EXPECT_NEAR(site->wind.surface().north, -3.0, 1e-12);
  EXPECT_NEAR(site->canopy.airspeed_ms, 19.2, 1e-12);
  ConstraintSet c(*site);
  EXPECT_EQ(c.volumeCount(), 1u);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(c.insideWorkspace({nan, 0, 500}));
  EXPECT_FALSE(c.insideWorkspace({0, 0, std::numeric_limits<double>::infinity()}));
  EXPECT_FALSE(c.insideWorkspace({0, 0, -0.1}));
  EXPECT_FALSE(c.insideWorkspace({1500.1, 0, 500}));
}

TEST(Site, NearestPointInLandingAreaKeepsTheMargin) {
  DiagnosticList diags;
  auto site = loadSite(sourcePath("sites/paper-sample.json"), diags);
  ASSERT_TRUE(site);
  ConstraintSet c(*site);  // the landing area is the square with corners at +-200 m
  auto near = [&](double n, double e, double margin, double want_n, double want_e) {
    Point2 q = c.nearestPointInLandingArea(n, e, margin);
    EXPECT_NEAR(q.y(), want_n, 0.02) << n << ", " << e;
    EXPECT_NEAR(q.x(), want_e, 0.02) << n << ", " << e;
  };
  near(50, -30, 1, 50, -30);      // deep inside: the point itself
  near(199.5, 10, 1, 199, 10);    // inside, too near the north edge: pulled in
  near(260, 10, 1, 199, 10);      // outside: the nearest point, then the margin
  near(10, -500, 5, 10, -195);    // outside to the west
  near(300, 300, 1, 199.3, 199.3);  // off a corner: along the line to the corner
  // Non-finite input never returns a point outside the area.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Point2 q = c.nearestPointInLandingArea(nan, 0, 1);
  EXPECT_TRUE(c.landingAreaAt(q.y(), q.x()));
}

TEST(Site, ClearanceGrowsVolumesAndTheTouchdownMargin) {
  DiagnosticList diags;
  auto site = loadSite(sourcePath("sites/paper-sample.json"), diags);
  ASSERT_TRUE(site);
  const ConstraintSet exact(*site), kept(*site, 1.0);
  const SiteFeature& band = site->map.features[1];  // 150 m to 300 m
  const Point2 mid = band.area.centroid();
  // 0.5 m above the ceiling and 0.5 m below the floor: clear, but not by 1 m.
  for (double h : {300.5, 149.5}) {
    const Point3 a{mid.y() - 1, mid.x(), h}, b{mid.y() + 1, mid.x(), h};
    EXPECT_EQ(exact.volumeHit(a, b), nullptr) << h;
    EXPECT_EQ(kept.volumeHit(a, b), &band) << h;
  }
  const Point3 high{mid.y(), mid.x(), 301.5};
  EXPECT_EQ(kept.volumeHit(high, high), nullptr);  // 1.5 m above: clear of both
  // Beside the outline: 0.5 m east of its easternmost point.
  const double east = band.area.bbox().xmax() + 0.5;
  double north = 0;
  for (const auto& v : band.area.parts().front().outer_boundary().vertices())
    if (v.x() == band.area.bbox().xmax()) north = v.y();
  const Point3 beside{north, east, 200};
  EXPECT_EQ(exact.volumeHit(beside, beside), nullptr);
  EXPECT_EQ(kept.volumeHit(beside, beside), &band);
  // The clearance joins the touchdown margin (0 here): 0.5 m inside the edge misses by 0.5 m.
  EXPECT_DOUBLE_EQ(exact.touchdownMiss(199.5, 0), 0.0);
  EXPECT_NEAR(kept.touchdownMiss(199.5, 0), 0.5, 0.02);
  EXPECT_DOUBLE_EQ(kept.touchdownMiss(150, 0), 0.0);
}

// What the smoother keeps clear of (SmoothParams::watch_margin_m) agrees
// with what volumeHit counts as a hit: negative clearance exactly when hit.
TEST(Site, ClearanceFromAVolumeIsBeyondWhatVolumeHitKeeps) {
  DiagnosticList diags;
  auto site = loadSite(sourcePath("sites/paper-sample.json"), diags);
  ASSERT_TRUE(site);
  const ConstraintSet kept(*site, 1.0);
  ASSERT_EQ(kept.volumeCount(), 1u);
  const SiteFeature& band = site->map.features[1];  // 150 m to 300 m
  const double east = band.area.bbox().xmax();
  double north = 0;
  for (const auto& v : band.area.parts().front().outer_boundary().vertices())
    if (v.x() == band.area.bbox().xmax()) north = v.y();
  for (const double off : {0.5, 1.5, 8.0}) {
    const Point3 p{north, east + off, 200};
    EXPECT_NEAR(kept.clearanceFrom(0, p, p, 15.0), off - 1.0, 1e-6) << off;
    EXPECT_EQ(kept.clearanceFrom(0, p, p, 15.0) < 0, kept.volumeHit(p, p) != nullptr) << off;
    EXPECT_EQ(kept.volumesNear(p, p, 10.0), std::vector<unsigned>{0}) << off;
  }
  const Point3 far{north, east + 30, 200};
  EXPECT_TRUE(kept.volumesNear(far, far, 10.0).empty());
  EXPECT_NEAR(kept.clearanceFrom(0, far, far, 15.0), 15.0, 1e-9);  // no further than the limit
}

TEST(Site, TouchdownMissCountsTheEdgeMargin) {
  DiagnosticList diags;
  auto site = loadSite(sourcePath("sites/paper-sample.json"), diags);
  ASSERT_TRUE(site);
  {
    ConstraintSet c(*site);  // no margin: anywhere in the square
    EXPECT_DOUBLE_EQ(c.touchdownMiss(199.5, 0), 0.0);
    EXPECT_NEAR(c.touchdownMiss(230, 0), 30.0, 0.02);
  }
  site->landing_rules.touchdown_margin_m = 10;
  ConstraintSet c(*site);
  EXPECT_DOUBLE_EQ(c.touchdownMiss(150, -20), 0.0);
  EXPECT_NEAR(c.touchdownMiss(195, 0), 5.0, 0.02);   // inside, 5 m from the north edge
  EXPECT_NEAR(c.touchdownMiss(0, -210), 20.0, 0.02);  // outside: the distance plus the margin
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(c.touchdownMiss(nan, 0) == 0.0);
  EXPECT_FALSE(c.touchdownMiss(0, std::numeric_limits<double>::infinity()) == 0.0);
}

TEST(Site, AValidSmallSiteLoadsWithHolesAndMultiPolygons) {
  std::string holed = feature(R"("name": "Ring", "kind": "no_fly", "ceiling_ft": 1000)",
                              "[" + ring(300, 300, 700, 700).substr(1, ring(300, 300, 700, 700).size() - 2) + ", " +
                                  ring(400, 400, 600, 600).substr(1, ring(400, 400, 600, 600).size() - 2) + "]");
  std::string multi = feature(R"("name": "Twins", "kind": "no_fly")",
                              "[" + ring(-700, -700, -600, -600) + ", " + ring(-700, 600, -600, 700) + "]",
                              "MultiPolygon");
  ScratchDir dir;
  dir.write("map.geojson", collection({kLanding, holed, multi}));
  auto site = loadSiteOrThrow(dir.write("site.json", siteJson()));
  ASSERT_EQ(site->map.features.size(), 3u);
  const SiteFeature& ring_f = site->map.features[1];
  ASSERT_EQ(ring_f.drawn.parts().size(), 1u);
  EXPECT_EQ(ring_f.drawn.parts()[0].number_of_holes(), 1u);
  EXPECT_TRUE(ring_f.area.contains(350, 350));   // in the ring
  EXPECT_FALSE(ring_f.area.contains(500, 500));  // in its hole
  EXPECT_NEAR(ring_f.band.ceiling_m, 304.8, 1e-9);
  const SiteFeature& twins = site->map.features[2];
  ASSERT_EQ(twins.drawn.parts().size(), 2u);
  EXPECT_TRUE(twins.area.contains(-650, -650));
  EXPECT_TRUE(twins.area.contains(-650, 650));
  EXPECT_FALSE(twins.area.contains(-650, 0));  // between the two parts
}

TEST(Site, ThePatternSectionSetsTheLowTurnRules) {
  ScratchDir dir;
  dir.write("map.geojson", collection({kLanding}));
  auto site = loadSiteOrThrow(dir.write("site.json", siteJson(R"(, "pattern": {"decision_height_ft": 1200,
      "max_bank_below_ft": 1000, "max_bank_below_deg": 15, "handover_heading_tolerance_deg": 20})")));
  EXPECT_NEAR(site->decision_height_m, 365.76, 1e-9);
  EXPECT_NEAR(site->final_approach.low_bank_height_m, 304.8, 1e-9);
  EXPECT_NEAR(site->final_approach.bankLimitAt(300), degToRad(15), 1e-12);
  EXPECT_GT(site->final_approach.bankLimitAt(310), 3.0);  // no site limit above the height
  EXPECT_NEAR(site->final_approach.handover_heading_tolerance_rad, degToRad(20), 1e-12);
}
TEST(SiteErrors, ALowTurnHeightWithoutItsLimit) {
  expectRejected(siteJson(R"(, "pattern": {"max_bank_below_ft": 1000})"), collection({kLanding}),
                 "give \"max_bank_below_ft\" (or _m) and \"max_bank_below_deg\" together");
}
TEST(SiteErrors, APatternTypo) {
  expectRejected(siteJson(R"(, "pattern": {"decision_hieght_ft": 1000})"), collection({kLanding}),
                 "\"pattern.decision_hieght_ft\" is not a known key");
}
TEST(SiteErrors, InvalidJson) { expectRejected("{\"name\": ", collection({kLanding}), "invalid JSON at byte"); }
TEST(SiteErrors, EmptyFile) { expectRejected("  \n", collection({kLanding}), "the file is empty"); }
TEST(SiteErrors, UnknownKey) { expectRejected(siteJson(R"(, "colour": "red")"), collection({kLanding}), "\"colour\" is not a known key"); }
TEST(SiteErrors, WrongType) { expectRejected(siteJson(R"(, "canopy": {"glide_ratio": "three"})"), collection({kLanding}), "\"canopy.glide_ratio\" must be a number"); }
TEST(SiteErrors, InvalidGeoJson) { expectRejected(siteJson(), "{\"type\": \"FeatureCollection\", \"features\": [", "not a readable GeoJSON"); }
TEST(SiteErrors, EmptyCollection) { expectRejected(siteJson(), collection({}), "has no features"); }
TEST(SiteErrors, NotWgs84) {
  expectRejected(siteJson(),
                 collection({kLanding}, R"("crs": {"type": "name", "properties": {"name": "urn:ogc:def:crs:EPSG::3857"}}, )"),
                 "must be WGS84");
}
TEST(SiteErrors, UnknownKind) {
  expectRejected(siteJson(), collection({kLanding, feature(R"("name": "Pond", "kind": "lake")", ring(500, 500, 600, 600))}),
                 "feature 1 'Pond': unknown kind \"lake\"");
}
TEST(SiteErrors, MissingName) {
  expectRejected(siteJson(), collection({kLanding, feature(R"("kind": "no_fly")", ring(500, 500, 600, 600))}),
                 "feature 1: has no name");
}
TEST(SiteErrors, FloorNotBelowCeiling) {
  expectRejected(siteJson(),
                 collection({kLanding, feature(R"("name": "Bad", "kind": "no_fly", "floor_m": 300, "ceiling_m": 300)",
                                               ring(500, 500, 600, 600))}),
                 "feature 1 'Bad': floor_m 300 must be below ceiling_m 300: swap them, or raise the ceiling");
  // In the author's units, whichever they used.
  expectRejected(siteJson(),
                 collection({kLanding, feature(R"("name": "Bad", "kind": "no_fly", "floor_ft": 500, "ceiling_ft": 200)",
                                               ring(500, 500, 600, 600))}),
                 "feature 1 'Bad': floor_ft 500 must be below ceiling_ft 200: swap them, or raise the ceiling");
}
TEST(SiteErrors, NegativeAltitude) {
  expectRejected(siteJson(),
                 collection({kLanding, feature(R"("name": "Bad", "kind": "no_fly", "floor_ft": -10)", ring(500, 500, 600, 600))}),
                 "floor must not be negative (-10 ft)");
}
TEST(SiteErrors, NonFiniteAltitude) {
  expectRejected(siteJson(),
                 collection({kLanding, feature(R"("name": "Bad", "kind": "no_fly", "ceiling_m": "inf")", ring(500, 500, 600, 600))}),
                 "ceiling_m must be finite");
}
TEST(SiteErrors, BothMetresAndFeet) {
  expectRejected(siteJson(),
                 collection({kLanding, feature(R"("name": "Bad", "kind": "no_fly", "ceiling_m": 300, "ceiling_ft": 1000)",
                                               ring(500, 500, 600, 600))}),
                 "give ceiling_m or ceiling_ft, not both");
}
TEST(SiteErrors, SelfIntersectingPolygon) {
  std::string r = ring(500, 500, 600, 600);
  // Swap two corners to make a bow tie.
  std::string bowtie = feature(R"("name": "Bowtie", "kind": "no_fly")",
                               "[[[35.03, 32.78], [35.04, 32.79], [35.04, 32.78], [35.03, 32.79], [35.03, 32.78]]]");
  expectRejected(siteJson(), collection({kLanding, bowtie}), "feature 1 'Bowtie': outer ring is not simple");
}
TEST(SiteErrors, DegeneratePolygon) {
  std::string flat = feature(R"("name": "Line", "kind": "no_fly")",
                             "[[[35.03, 32.78], [35.04, 32.79], [35.03, 32.78], [35.03, 32.78]]]");
  expectRejected(siteJson(), collection({kLanding, flat}), "feature 1 'Line': outer ring is degenerate");
}
TEST(SiteErrors, NoLandingArea) { expectRejected(siteJson(), collection({kBand}), "no landing area"); }
TEST(SiteErrors, LandingAreaUnderAGroundVolume) {
  std::string cover = feature(R"("name": "Runway", "kind": "no_fly", "ceiling_m": 457)", ring(-200, -50, 200, 50));
  expectRejected(siteJson(), collection({kLanding, cover}), "feature 1 'Runway': covers the landing area 'LZ' at the ground");
}
TEST(SiteErrors, OpeningInsideAVolume) {
  std::string high = feature(R"("name": "Stack", "kind": "no_fly", "floor_m": 900, "ceiling_m": 1200)", ring(-900, -100, -700, 100));
  expectRejected(siteJson(), collection({kLanding, high}), "the opening point is inside no-fly volume 1 'Stack'");
}
TEST(SiteErrors, OpeningOutsideTheWorkspace) {
  expectRejected(siteJson("", R"({"north_m": -2000, "east_m": 0, "height_m": 1000, "heading_deg": 0})"),
                 collection({kLanding}), "outside the workspace");
}
TEST(SiteErrors, FeatureFarOutsideTheWorkspace) {
  expectRejected(siteJson(), collection({kLanding, feature(R"("name": "Elsewhere", "kind": "no_fly")", ring(50000, 0, 50100, 100))}),
                 "feature 1 'Elsewhere': lies far outside the workspace");
}
TEST(SiteErrors, DirectoryAsSiteFile) {
  ScratchDir dir;
  DiagnosticList diags;
  EXPECT_EQ(loadSite(dir.path(), diags), nullptr);
  ASSERT_FALSE(diags.items().empty());
  EXPECT_NE(diags.items()[0].str().find("is a directory"), std::string::npos);
}

// #20: the volume index answers as a scan of every volume would, on a map of
// hundreds of small volumes: random segments, segments along cell and volume
// edges, long ones, and non-finite ones.
TEST(ConstraintIndex, AgreesWithAScanOfEveryVolume) {
  std::vector<std::string> features{kLanding};
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) {
      const double n = -1400 + i * 70.0, e = -1400 + j * 70.0;
      if (std::abs(n) < 300 && std::abs(e) < 300) continue;
      features.push_back(feature("\"name\": \"Box " + std::to_string(i) + "-" + std::to_string(j) +
                                     "\", \"kind\": \"no_fly\", \"floor_m\": " + std::to_string((i * 7 + j) % 3 * 100),
                                 ring(n, e, n + 30, e + 30)));
    }
  ScratchDir dir;
  dir.write("map.geojson", collection(features));
  auto site = loadSiteOrThrow(dir.write("site.json", siteJson()));
  ConstraintSet index(*site);
  std::vector<std::pair<PrismVolume, const SiteFeature*>> volumes;  // built once: an Area is costly to copy
  for (const auto& f : site->map.features)
    if (f.kind == FeatureKind::kNoFly) volumes.emplace_back(PrismVolume(f.area, f.band), &f);
  auto scan = [&](const Point3& a, const Point3& b) -> const SiteFeature* {
    for (const auto& [volume, f] : volumes)
      if (volume.intersectsSegment(a, b)) return f;
    return nullptr;
  };
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> pos(-1500, 1500), step(-8, 8), height(0, 400);
  size_t hits = 0;
  auto expectSame = [&](const Point3& a, const Point3& b) {
    const SiteFeature* expected = scan(a, b);
    EXPECT_EQ(index.volumeHit(a, b), expected) << a.north << "," << a.east << " -> " << b.north << "," << b.east;
    hits += expected != nullptr;
  };
  for (int k = 0; k < 20000; ++k) {
    const Point3 a{pos(rng), pos(rng), height(rng)};
    expectSame(a, {a.north + step(rng), a.east + step(rng), a.h - std::abs(step(rng))});
  }
  for (double n = -1400; n <= 0; n += 70) {  // along the volumes' own edges and corners
    expectSame({n, -1400, 50}, {n, -1370, 50});
    expectSame({n + 30, -1400, 50}, {n + 30, -1400, 50});
    expectSame({n, -1500, 250}, {n, 1500, 250});  // long: crosses many cells
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  expectSame({nan, 0, 100}, {0, 0, 100});
  EXPECT_GT(hits, 100u);  // the test exercised hits, not only misses
}

// #20: edges are straight in longitude/latitude (RFC 7946). A 10 km east-west
// edge at 39 N bows about 1.6 m away from its chord in the site frame; after
// densification the projected no-fly area contains every point of the
// lon/lat edge, and a landing area's margin covers the chords' last millimetres.
TEST(SiteGeometry, LongEdgesFollowTheMapNotTheChord) {
  ScratchDir dir;
  const double lat0 = 39.0, lon0 = -105.0;
  const double dlon = 10000.0 / (111320.0 * std::cos(degToRad(lat0)));  // about 10 km
  auto box = [&](double south, double north) {
    std::ostringstream o;
    o.precision(12);
    o << "[[[" << lon0 - dlon / 2 << "," << south << "],[" << lon0 + dlon / 2 << "," << south << "],[" << lon0 + dlon / 2
      << "," << north << "],[" << lon0 - dlon / 2 << "," << north << "],[" << lon0 - dlon / 2 << "," << south << "]]]";
    return o.str();
  };
  const double south = lat0 + 0.004, north = lat0 + 0.006;  // a 10 km by 220 m strip, 450 m north of the origin
  dir.write("map.geojson", collection({feature(R"("name": "LZ", "kind": "landing_area")", box(lat0 - 0.0005, lat0 + 0.0005)),
                                       feature(R"("name": "Ridge", "kind": "no_fly")", box(south, north))}));
  auto site = loadSiteOrThrow(dir.write("site.json", R"({"name": "Long edges", "map": "map.geojson", "time_zone": "UTC",
      "origin": {"lat_deg": 39.0, "lon_deg": -105.0}, "opening": {"north_m": -800, "east_m": 0, "height_m": 1000, "heading_deg": 0},
      "workspace": {"half_width_m": 6000, "ceiling_m": 1500}})"));
  const SiteFeature& lz = site->map.features[0];
  const SiteFeature& ridge = site->map.features[1];
  EXPECT_GT(ridge.drawn.parts()[0].outer_boundary().size(), 4u);  // densified
  EXPECT_LE(ridge.edge_deviation_m, kEdgeToleranceM);
  EXPECT_GT(ridge.edge_deviation_m, 0.0);
  // Without densification the southern edge's middle would lie ~1.6 m from its chord.
  const LocalPoint west = site->frame->toLocal({south, lon0 - dlon / 2}), east = site->frame->toLocal({south, lon0 + dlon / 2});
  const LocalPoint middle = site->frame->toLocal({south, lon0});
  EXPECT_GT(std::abs(middle.north - (west.north + east.north) / 2), 1.0);
  // Every point of the lon/lat edges, projected, is inside the no-fly area used for planning.
  for (int i = 0; i <= 2000; ++i) {
    const double lon = lon0 - dlon / 2 + dlon * i / 2000.0;
    for (double lat : {south, north}) {
      const LocalPoint p = site->frame->toLocal({lat, lon});
      EXPECT_TRUE(ridge.area.contains(p.north, p.east)) << lat << "," << lon;
    }
  }
  // A landing point just outside the true edge of the landing area is refused
  // (the chords there lie up to edge_deviation_m further out), and one 2 cm
  // inside it is accepted.
  ConstraintSet constraints(*site);
  for (int i = 1; i < 200; ++i) {
    const double lon = lon0 - dlon / 2 + dlon * i / 200.0;
    const LocalPoint edge = site->frame->toLocal({lat0 + 0.0005, lon});
    EXPECT_GT(constraints.touchdownMiss(edge.north + 1e-4, edge.east), 0.0) << lon;
    EXPECT_EQ(constraints.touchdownMiss(edge.north - 0.02, edge.east), 0.0) << lon;
  }
  EXPECT_LE(lz.edge_deviation_m, kEdgeToleranceM);
}

// Roads, power lines and masts drawn as lines and points, the way geojson.io
// and QGIS users draw them: a corridor of the buffer's width each side.
namespace {

std::string lonLat(double n, double e) {
  std::ostringstream o;
  o.precision(12);
  o << "[" << kOrigin.lon_deg + e / (111320.0 * std::cos(degToRad(kOrigin.lat_deg))) << ", "
    << kOrigin.lat_deg + n / 110950.0 << "]";
  return o.str();
}

std::unique_ptr<Site> siteWith(const std::string& map, ScratchDir& dir) {
  dir.write("map.geojson", map);
  DiagnosticList diags;
  auto site = loadSite(dir.write("site.json", siteJson(R"(, "time_zone": "Asia/Jerusalem")")), diags);
  for (const auto& d : diags.items()) ADD_FAILURE() << d.str();
  return site;
}

}  // namespace

TEST(SiteLines, ALineStringWithABufferIsACorridor) {
  ScratchDir dir;
  const std::string line = "[" + lonLat(-400, -300) + ", " + lonLat(-400, 300) + "]";
  auto site = siteWith(
      collection({kLanding, feature(R"("name": "Power line", "kind": "no_fly", "buffer_m": 20)", line, "LineString")}),
      dir);
  ASSERT_TRUE(site);
  const SiteFeature& f = site->map.features[1];
  EXPECT_TRUE(f.buffered);
  // Within 20 m of the line (beside it and past its ends) is inside; a little
  // beyond the circumscribing polygon (20 m / cos(pi/32) = 20.1 m) is outside.
  // The line was placed by approximate degrees, so allow for that: 0.5 m.
  for (auto [n, e] : {std::pair{-400.0, 0.0}, {-381.0, 0.0}, {-419.0, 100.0}, {-400.0, 319.0}, {-400.0, -319.0}})
    EXPECT_TRUE(f.area.contains(n, e)) << n << " " << e;
  for (auto [n, e] : {std::pair{-378.0, 0.0}, {-422.0, 0.0}, {-400.0, 323.0}, {-385.0, 318.0}})
    EXPECT_FALSE(f.area.contains(n, e)) << n << " " << e;
}

TEST(SiteLines, PointsAndMultiLinesAreBufferedToo) {
  ScratchDir dir;
  const std::string masts = "[" + lonLat(500, 500) + ", " + lonLat(500, -500) + "]";
  const std::string roads = "[[" + lonLat(-700, -600) + ", " + lonLat(-600, -600) + ", " + lonLat(-600, -500) + "], [" +
                            lonLat(700, 600) + ", " + lonLat(600, 600) + "]]";
  auto site = siteWith(collection({kLanding,
                                   feature(R"("name": "Masts", "kind": "no_fly", "buffer_ft": 100)", masts, "MultiPoint"),
                                   feature(R"("name": "Roads", "kind": "no_fly", "buffer_m": 10)", roads,
                                           "MultiLineString"),
                                   feature(R"("name": "Mast", "kind": "no_fly", "ceiling_ft": 300, "buffer_m": 15)",
                                           lonLat(0, 800), "Point")}),
                       dir);
  ASSERT_TRUE(site);
  EXPECT_TRUE(site->map.features[1].area.contains(500, 500 - 29));  // 100 ft = 30.5 m
  EXPECT_TRUE(site->map.features[1].area.contains(500, -500));
  EXPECT_FALSE(site->map.features[1].area.contains(500, 0));
  EXPECT_TRUE(site->map.features[2].area.contains(-600, -595));  // along the first road's corner
  EXPECT_TRUE(site->map.features[2].area.contains(650, 600));
  EXPECT_FALSE(site->map.features[2].area.contains(0, 0));
  EXPECT_TRUE(site->map.features[3].area.contains(0, 810));
  EXPECT_FALSE(site->map.features[3].area.contains(0, 820));
}

TEST(SiteLines, ALineWithoutAWidthOrAsALandingAreaSaysHowToFixIt) {
  const std::string line = "[" + lonLat(-400, -300) + ", " + lonLat(-400, 300) + "]";
  expectRejected(siteJson(), collection({kLanding, feature(R"("name": "Road", "kind": "no_fly")", line, "LineString")}),
                 "give it a width with \"buffer_m\" (or \"buffer_ft\")");
  expectRejected(siteJson(),
                 collection({kLanding, feature(R"("name": "Strip", "kind": "landing_area", "buffer_m": 10)", line,
                                               "LineString")}),
                 "a landing area must be a Polygon or MultiPolygon, not a LineString");
}

TEST(SiteLandingOrder, PriorityAndOffFieldAreRead) {
  auto area = [](const std::string& props) { return feature(props, ring(-100, -100, 100, 100)); };
  expectRejected(siteJson(), collection({area(R"("name": "A", "kind": "landing_area", "priority": "first")")}),
                 "feature 0 'A': \"priority\" must be a whole number from 1 (the main area) to 99, not \"first\"");
  expectRejected(siteJson(), collection({area(R"("name": "A", "kind": "landing_area", "priority": 0)")}), "not \"0\"");
  expectRejected(siteJson(), collection({area(R"("name": "A", "kind": "landing_area", "off_field": "maybe")")}),
                 "feature 0 'A': \"off_field\" must be true or false, not \"maybe\"");
  bool loaded = false;
  const std::string text = problems(
      siteJson(), collection({area(R"("name": "A", "kind": "landing_area", "priority": 2, "off_field": true)"),
                              feature(R"("name": "B", "kind": "no_fly", "floor_m": 150, "priority": 1)",
                                      ring(300, 300, 400, 400))}),
      &loaded);
  EXPECT_TRUE(loaded) << text;
  EXPECT_NE(text.find("feature 1 'B': \"priority\" and \"off_field\" are for landing areas; ignored"), std::string::npos)
      << text;
}

TEST(SiteLandingOrder, GroupsGoByPriorityWithOffFieldLast) {
  std::vector<SiteFeature> f(5);
  for (auto& x : f) x.kind = FeatureKind::kLandingArea;
  f[0].off_field = true;          // off-field, priority 1: still last
  f[1].priority = 2;
  f[2].kind = FeatureKind::kNoFly;  // not a landing area
  f[4].priority = 2;                // ties share a group
  const std::vector<std::vector<int>> groups = landingAreaGroups(f);
  ASSERT_EQ(groups.size(), 3u);
  EXPECT_EQ(groups[0], std::vector<int>({3}));
  EXPECT_EQ(groups[1], std::vector<int>({1, 4}));
  EXPECT_EQ(groups[2], std::vector<int>({0}));
}
