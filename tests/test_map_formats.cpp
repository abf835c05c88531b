// One small site in every map format dzbrief reads. The source is a KML saved
// the way Google Earth saves one (styles, a folder, a LookAt, altitudes,
// clockwise rings, MultiGeometry, ExtendedData). GeoJSON, KMZ and GeoPackage
// copies are made from it by GDAL's own writers, so no copy is written by
// hand. Every geometry type a site may use is in it: Polygon, MultiPolygon,
// LineString, MultiLineString, Point and MultiPoint.

#include <gtest/gtest.h>

#include <gdal_priv.h>
#include <ogrsf_frmts.h>
#include <gdal_utils.h>

#include <cmath>
#include <functional>
#include <map>

#include <nlohmann/json.hpp>

#include "site/site.h"
#include "site/site_map.h"
#include "test_util.h"

using namespace dzbrief;
using dzbrief::testing::readAll;
using dzbrief::testing::ScratchDir;
using dzbrief::testing::sourcePath;

namespace {

const char* kKml = "tests/data/maps/meadow-google-earth.kml";
const char* kSite = "tests/data/maps/meadow-kml.json";

/// `from` rewritten by GDAL (ogr2ogr's options) into `to`.
void translate(const std::string& from, const std::string& to, std::vector<std::string> options) {
  GDALAllRegister();
  GDALDatasetUniquePtr in(GDALDataset::Open(from.c_str(), GDAL_OF_VECTOR));
  ASSERT_TRUE(in) << from;
  std::vector<char*> argv;
  for (auto& o : options) argv.push_back(o.data());
  argv.push_back(nullptr);
  GDALVectorTranslateOptions* opts = GDALVectorTranslateOptionsNew(argv.data(), nullptr);
  GDALDatasetH source = GDALDataset::ToHandle(in.get());
  GDALDatasetH out = GDALVectorTranslate(to.c_str(), nullptr, 1, &source, opts, nullptr);
  GDALVectorTranslateOptionsFree(opts);
  ASSERT_NE(out, nullptr) << to;
  GDALClose(out);
}

/// The site file, pointed at `map` (absolute), in `dir`.
std::string siteFor(const ScratchDir& dir, const std::string& map) {
  std::string text = readAll(sourcePath(kSite));
  const std::string key = "\"meadow-google-earth.kml\"";
  text.replace(text.find(key), key.size(), "\"" + map + "\"");
  return dir.write("site-" + std::filesystem::path(map).extension().string().substr(1) + ".json", text);
}

struct Loaded {
  std::unique_ptr<Site> site;
  DiagnosticList diags;
  std::string warnings() const {
    std::string out;
    for (const auto& d : diags.items()) out += d.str() + "\n";
    return out;
  }
};

Loaded load(const std::string& site_file) {
  Loaded l;
  l.site = loadSite(site_file, l.diags);
  return l;
}

const SiteFeature& named(const Site& site, const std::string& name) {
  for (const auto& f : site.map.features)
    if (f.name == name) return f;
  throw std::runtime_error("no feature " + name);
}

}  // namespace

TEST(MapFormats, GoogleEarthKmlHoldsEveryGeometryType) {
  Loaded k = load(sourcePath(kSite));
  ASSERT_TRUE(k.site) << k.warnings();
  EXPECT_FALSE(k.diags.hasErrors()) << k.warnings();
  // LIBKML's own fields (Name, description, tessellate...) are not the author's unknown properties.
  EXPECT_EQ(k.warnings().find("unknown property"), std::string::npos) << k.warnings();
  ASSERT_EQ(k.site->map.features.size(), 6u);
  const Site& s = *k.site;
  const SiteFeature& lz = named(s, "Main field & target");  // <name> with an XML entity
  EXPECT_EQ(lz.kind, FeatureKind::kLandingArea);
  EXPECT_NEAR(lz.drawn.area_m2(), 200 * 150, 0.01 * 200 * 150);  // drawn as 200 m x 150 m, clockwise
  const SiteFeature& hangars = named(s, "Hangars");  // MultiGeometry of two polygons
  EXPECT_EQ(hangars.drawn.parts().size(), 2u);
  EXPECT_NEAR(hangars.band.ceiling_m, 300 * 0.3048, 1e-9);
  EXPECT_DOUBLE_EQ(hangars.buffer_m, 10);
  EXPECT_FALSE(hangars.buffered);
  const SiteFeature& line = named(s, "Power line");  // LineString with altitudes
  EXPECT_TRUE(line.buffered);
  EXPECT_DOUBLE_EQ(line.buffer_m, 30);
  EXPECT_NEAR(line.band.ceiling_m, 200 * 0.3048, 1e-9);
  // Two segments of about 900 m each, 60 m wide, with round ends.
  EXPECT_NEAR(line.drawn.area_m2(), 1800 * 60 + M_PI * 30 * 30, 0.02 * 1800 * 60);
  const SiteFeature& fences = named(s, "Fences");  // MultiGeometry of two lines, buffer in feet
  EXPECT_EQ(fences.drawn.parts().size(), 2u);
  EXPECT_NEAR(fences.buffer_m, 50 * 0.3048, 1e-9);
  const SiteFeature& mast = named(s, "Radio mast at Mühlematt");  // a Point; a non-ASCII name
  EXPECT_EQ(mast.drawn.parts().size(), 1u);
  // The 32-gon contains the 60 m circle: between its area and the circumscribed 32-gon's.
  EXPECT_GE(mast.drawn.area_m2(), M_PI * 60 * 60);
  EXPECT_LE(mast.drawn.area_m2(), 32 * 60 * 60 * std::tan(M_PI / 32) * 1.001);
  EXPECT_EQ(named(s, "Wind turbines").drawn.parts().size(), 2u);  // MultiGeometry of two points
}

TEST(MapFormats, GdalsGeoJsonKmzAndGeoPackageCopiesReadTheSame) {
  ScratchDir dir;
  Loaded k = load(sourcePath(kSite));
  ASSERT_TRUE(k.site);
  const std::map<std::string, std::vector<std::string>> formats = {
      {"geojson", {"-f", "GeoJSON"}}, {"kmz", {"-f", "LIBKML"}}, {"gpkg", {"-f", "GPKG"}}};
  for (const auto& [ext, options] : formats) {
    const std::string map = dir.file("meadow." + ext);
    translate(sourcePath(kKml), map, options);
    Loaded c = load(siteFor(dir, map));
    ASSERT_TRUE(c.site) << ext << "\n" << c.warnings();
    ASSERT_EQ(c.site->map.features.size(), k.site->map.features.size()) << ext;
    for (const auto& want : k.site->map.features) {
      const SiteFeature& got = named(*c.site, want.name);
      EXPECT_EQ(got.kind, want.kind) << ext << " " << want.name;
      EXPECT_EQ(got.buffered, want.buffered) << ext << " " << want.name;
      EXPECT_DOUBLE_EQ(got.buffer_m, want.buffer_m) << ext << " " << want.name;
      EXPECT_DOUBLE_EQ(got.band.floor_m, want.band.floor_m) << ext << " " << want.name;
      EXPECT_DOUBLE_EQ(got.band.ceiling_m, want.band.ceiling_m) << ext << " " << want.name;
      EXPECT_EQ(got.area.parts().size(), want.area.parts().size()) << ext << " " << want.name;
      EXPECT_NEAR(got.area.area_m2(), want.area.area_m2(), 1e-6 * want.area.area_m2()) << ext << " " << want.name;
    }
  }
}

// Points with a height (lon, lat, z), as Google Earth, GPS units and QGIS
// export them: GDAL gives a GeoJSON layer of one 3D geometry type, without
// a "crs" member (RFC 7946), WGS 84's 3D CRS (EPSG:4979), which was refused
// as "not WGS 84". The heights are not read.
TEST(MapFormats, GeoJsonWithHeightsOnEveryPointReadsTheSame) {
  ScratchDir dir;
  nlohmann::json map = nlohmann::json::parse(readAll(sourcePath("geojson/paper-sample.geojson")));
  for (auto& feature : map["features"])
    for (auto& ring : feature["geometry"]["coordinates"])
      for (auto& point : ring) point.push_back(412.5);
  const std::string map_file = dir.write("sample-z.geojson", map.dump());
  {
    GDALAllRegister();
    GDALDatasetUniquePtr written(GDALDataset::Open(map_file.c_str(), GDAL_OF_VECTOR));
    ASSERT_TRUE(written);
    const OGRSpatialReference* srs = written->GetLayer(0)->GetSpatialRef();
    ASSERT_TRUE(srs);
    EXPECT_EQ(srs->GetAxesCount(), 3);  // what this test is about
  }
  std::string site = readAll(sourcePath("sites/paper-sample.json"));
  const std::string key = "\"../geojson/paper-sample.geojson\"";
  site.replace(site.find(key), key.size(), "\"" + map_file + "\"");
  Loaded flat = load(sourcePath("sites/paper-sample.json"));
  Loaded z = load(dir.write("site.json", site));
  ASSERT_TRUE(flat.site && z.site) << z.warnings();
  EXPECT_FALSE(z.diags.hasErrors()) << z.warnings();
  ASSERT_EQ(z.site->map.features.size(), flat.site->map.features.size());
  for (const auto& want : flat.site->map.features)
    EXPECT_NEAR(named(*z.site, want.name).area.area_m2(), want.area.area_m2(), 1e-9 * want.area.area_m2()) << want.name;
}

// A ring whose last point is not its first (RFC 7946 asks for the first
// repeated): GDAL closes it and warns without naming a feature; the site
// check names it, and the area read is that of the closed ring.
TEST(MapFormats, AnUnclosedRingIsReadClosedAndNamed) {
  ScratchDir dir;
  nlohmann::json map = nlohmann::json::parse(readAll(sourcePath("geojson/elsinore.geojson")));
  size_t opened = 0;
  for (auto& feature : map["features"])
    if (feature["geometry"]["type"] == "Polygon") {
      feature["geometry"]["coordinates"][0].erase(feature["geometry"]["coordinates"][0].size() - 1);
      ++opened;
    }
  nlohmann::json site = nlohmann::json::parse(readAll(sourcePath("sites/elsinore.json")));
  site["map"] = dir.write("elsinore-open-rings.geojson", map.dump());
  site.erase("$schema");
  const Loaded closed = load(sourcePath("sites/elsinore.json"));
  const Loaded open = load(dir.write("site.json", site.dump()));
  ASSERT_TRUE(closed.site && open.site) << open.warnings();
  EXPECT_EQ(closed.warnings().find("not closed"), std::string::npos) << closed.warnings();
  EXPECT_NE(open.warnings().find("feature 0 'Main landing area': a polygon ring is not closed"), std::string::npos)
      << open.warnings();
  ASSERT_EQ(opened, 5u);  // every feature but the Corydon Rd power line, a line
  EXPECT_NE(open.warnings().find("(so do 4 more features)"), std::string::npos) << open.warnings();
  for (const auto& want : closed.site->map.features)
    EXPECT_NEAR(named(*open.site, want.name).area.area_m2(), want.area.area_m2(), 1e-9 * want.area.area_m2())
        << want.name;
}

// A map written latitude first is told so: near the equator's degrees it
// lands far outside the workspace, elsewhere off the globe (Elsinore's
// longitude -117 read as a latitude).
TEST(MapFormats, AMapWrittenLatitudeFirstIsToldSo) {
  ScratchDir dir;
  for (const char* site_name : {"paper-sample", "elsinore"}) {
    nlohmann::json site = nlohmann::json::parse(readAll(sourcePath(std::string("sites/") + site_name + ".json")));
    nlohmann::json map = nlohmann::json::parse(readAll(sourcePath("sites/" + site["map"].get<std::string>())));
    std::function<void(nlohmann::json&)> swap = [&](nlohmann::json& c) {
      if (c.at(0).is_number()) {
        std::swap(c[0], c[1]);
        return;
      }
      for (auto& inner : c) swap(inner);
    };
    for (auto& feature : map["features"]) swap(feature["geometry"]["coordinates"]);
    site["map"] = dir.write(std::string(site_name) + "-swapped.geojson", map.dump());
    site.erase("$schema");
    const Loaded l = load(dir.write(std::string(site_name) + "-swapped.json", site.dump()));
    EXPECT_FALSE(l.site) << site_name;
    EXPECT_NE(l.warnings().find("so the map gives latitude first. GeoJSON, KML and GDAL want longitude first: [lon, lat]"),
              std::string::npos)
        << site_name << ": " << l.warnings();
  }
  EXPECT_EQ(latitudeFirstHint(35.0231, 32.7767, GeoPoint{32.7767, 35.0231}), "");  // the right way round
}

TEST(MapFormats, ClockwiseGeoJsonIsWarnedAboutAndRewrittenByGdal) {
  ScratchDir dir;
  const std::string map = dir.file("meadow.geojson");
  translate(sourcePath(kKml), map, {"-f", "GeoJSON"});  // GDAL keeps the KML's clockwise rings
  Loaded before = load(siteFor(dir, map));
  ASSERT_TRUE(before.site) << before.warnings();
  EXPECT_NE(before.warnings().find("feature 0 'Main field & target': its outer rings run clockwise"),
            std::string::npos)
      << before.warnings();
  EXPECT_NE(before.warnings().find("--fix-orientation"), std::string::npos);
  const std::string fixed = dir.write("fixed.geojson", geoJsonInRfc7946Orientation(map));
  Loaded after = load(siteFor(dir, fixed));
  ASSERT_TRUE(after.site) << after.warnings();
  EXPECT_EQ(after.warnings().find("clockwise"), std::string::npos) << after.warnings();
  for (const auto& want : before.site->map.features)
    EXPECT_NEAR(named(*after.site, want.name).area.area_m2(), want.area.area_m2(), 1e-6 * want.area.area_m2());
  // Only GeoJSON has an orientation rule to fix.
  EXPECT_THROW(geoJsonInRfc7946Orientation(sourcePath(kKml)), InputError);
}

TEST(MapFormats, ProblemsNameTheFileTheFeatureAndTheFix) {
  ScratchDir dir;
  std::string kml = readAll(sourcePath(kKml));
  // The power line without its buffer.
  const std::string buffer = "<Data name=\"buffer_m\"><value>30</value></Data>";
  ASSERT_NE(kml.find(buffer), std::string::npos);
  std::string bare = kml;
  bare.erase(bare.find(buffer), buffer.size());
  Loaded b = load(siteFor(dir, dir.write("bare.kml", bare)));
  EXPECT_FALSE(b.site);
  EXPECT_NE(b.warnings().find("bare.kml: feature 2 'Power line': a LineString has no area: give it a width with "
                              "\"buffer_m\""),
            std::string::npos)
      << b.warnings();
  // A GeoPackage in UTM: the author is told which CRS to save in.
  const std::string utm = dir.file("utm.gpkg");
  translate(sourcePath(kKml), utm, {"-f", "GPKG", "-t_srs", "EPSG:32632"});
  Loaded u = load(siteFor(dir, utm));
  EXPECT_FALSE(u.site);
  EXPECT_NE(u.warnings().find("must be WGS84 longitude/latitude"), std::string::npos) << u.warnings();
  EXPECT_NE(u.warnings().find("EPSG:4326"), std::string::npos) << u.warnings();
  // A MultiGeometry that mixes a polygon and a line.
  std::string mixed = kml;
  const std::string multi = "<MultiGeometry><Polygon>";
  mixed.replace(mixed.find(multi), multi.size(),
                "<MultiGeometry><LineString><coordinates>7.45,46.953 7.451,46.953</coordinates></LineString><Polygon>");
  Loaded m = load(siteFor(dir, dir.write("mixed.kml", mixed)));
  EXPECT_FALSE(m.site);
  EXPECT_NE(m.warnings().find("'Hangars': a geometry collection (KML MultiGeometry) must hold one kind"),
            std::string::npos)
      << m.warnings();
  // Not a map at all.
  Loaded n = load(siteFor(dir, dir.write("notes.kml", "shopping list")));
  EXPECT_FALSE(n.site);
  EXPECT_NE(n.warnings().find("notes.kml: not a readable KML/KMZ file"), std::string::npos) << n.warnings();
}
