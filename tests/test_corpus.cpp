// The bad-input corpus (tests/corpus/): every entry point fed broken files and
// values. Each case must end with a clear message naming the input and the
// problem, a documented exit status, no partial output, no crash, and in
// bounded time.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "test_util.h"

using dzbrief::testing::readAll;
using dzbrief::testing::ScratchDir;
using dzbrief::testing::sourcePath;
namespace fs = std::filesystem;

namespace {

struct Case {
  std::string args;     ///< after "dzbrief"; OUT is replaced by a fresh folder
  int status;           ///< the documented exit status
  std::string message;  ///< must appear on stderr
};

std::string corpus(const std::string& name) { return sourcePath("tests/corpus/" + name); }

void run(const Case& c) {
  ScratchDir out;
  std::string args = c.args;
  for (size_t p; (p = args.find("OUT")) != std::string::npos;) args.replace(p, 3, out.path());
  auto t0 = std::chrono::steady_clock::now();
  dzbrief::testing::CommandResult r = dzbrief::testing::runDzbrief(args);
  double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::string& err = r.err;
  ASSERT_EQ(r.signal, 0) << args << ": crashed\n" << err;
  EXPECT_EQ(r.status, c.status) << args << "\n" << err;
  EXPECT_NE(err.find(c.message), std::string::npos) << args << "\nexpected: " << c.message << "\ngot: " << err;
  EXPECT_LT(seconds, 120.0) << args;
  // No partial output: nothing for bad input, only the summary without a plan.
  std::vector<std::string> written;
  // The folder's manifest (hidden) is dzbrief's bookkeeping, not output.
  for (const auto& e : fs::directory_iterator(out.path()))
    if (e.path().filename() != ".dzbrief-manifest.json") written.push_back(e.path().filename().string());
  if (c.status == 2) EXPECT_TRUE(written.empty()) << args << " wrote " << (written.empty() ? "" : written[0]);
  if (c.status == 1 && args.rfind("plan", 0) == 0)
    EXPECT_EQ(written, std::vector<std::string>{"summary.json"}) << args;
}

}  // namespace

TEST(Corpus, SiteFiles) {
  const Case cases[] = {
      {"site check " + corpus("truncated-site.json"), 2, "truncated-site.json: invalid JSON at byte 61"},
      {"site check " + corpus("wrong-type-site.json"), 2, "\"canopy.airspeed_ms\" must be a number"},
      {"site check " + corpus("huge-number-site.json"), 2, "\"canopy.airspeed\": the airspeed must be more than 0 and at most 60 m/s"},
      {"site check " + corpus("nan-site.json"), 2, "nan-site.json: invalid JSON"},
      {"site check " + corpus("inf-site.json"), 2, "inf-site.json: invalid JSON"},
      {"site check " + corpus("non-utf8-site.json"), 2, "ill-formed UTF-8"},
      {"site check " + corpus("empty-site.json"), 2, "empty-site.json: the file is empty"},
      {"site check " + corpus("nested-json-site.json"), 2, "\"name\" must be a string"},
      {"site check " + corpus("empty-collection-site.json"), 2, "empty-collection.geojson: the FeatureCollection has no features"},
      {"site check " + corpus("nested-site.json"), 2, "nested.geojson: not a readable GeoJSON FeatureCollection"},
      {"site check " + corpus("missing-map-site.json"), 2, "missing.geojson: cannot read: No such file"},
      {"site check " + corpus("missing-map-site.json"), 2, "missing-map-site.json: \"map\" points to"},
      {"site check " + corpus("below-ground-site.json"), 2, "\"opening.height\" must be above the landing area"},
      {"site check " + sourcePath("tests/corpus"), 2, "is a directory, not a file"},
      {"plan --site " + corpus("truncated-site.json") + " --out OUT", 2, "invalid JSON"},
      {"brief --site " + corpus("wrong-type-site.json") + " --out OUT", 2, "must be a number"},
  };
  for (const auto& c : cases) run(c);
}

TEST(Corpus, WindFilesAndValues) {
  const std::string site = sourcePath("sites/paper-sample.json");
  const Case cases[] = {
      {"plan --site " + site + " --out OUT --winds " + corpus("short-row-winds.csv"), 2, "short-row-winds.csv: line 2: expected 3 values"},
      {"plan --site " + site + " --out OUT --winds " + corpus("no-group-metar.txt"), 2, "no wind group (dddffKT"},
      {"plan --site " + site + " --out OUT --winds " + sourcePath("tests/corpus"), 2, "is a directory"},
      {"plan --site " + site + " --out OUT --winds " + corpus("empty-site.json"), 2, "the file is empty"},
      {"plan --site " + site + " --out OUT --iterations 100 --winds " + corpus("too-strong-winds.csv"), 1, "at or above the canopy's airspeed"},
      {"plan --site " + site + " --out OUT --iterations 100 --wind-from 90 --wind-speed 1e400kt", 2, "not a finite number"},
      {"plan --site " + site + " --out OUT --iterations 100 --wind-from nan --wind-speed 5kt", 2, "not a finite number"},
      {"plan --site " + site + " --out OUT --iterations 100 --wind-from 90 --wind-speed 45kt", 1, "at or above the canopy's airspeed"},
      {"brief --site " + site + " --out OUT --wind-grid 0:0:1@99999kt", 2, "--wind-grid"},
  };
  for (const auto& c : cases) run(c);
}

TEST(Corpus, StartsFlagsAndOutputs) {
  const std::string site = sourcePath("sites/paper-sample.json");
  const Case cases[] = {
      {"plan --site " + site + " --out OUT --start -1000,0,-5,0", 2, "below the ground"},
      {"plan --site " + site + " --out OUT --start 0,0,200,0", 2, "inside no-fly volume 1"},
      {"plan --site " + site + " --out OUT --start nan,0,900,0", 2, "not a finite number"},
      {"plan --site " + site + " --out OUT --iterations", 2, "--iterations needs a value"},
      {"plan --site " + site + " --out OUT --iterations 99999999999", 2, "\"99999999999\" is too large"},
      {"plan --site " + site + " --out OUT --frobnicate", 2, "unknown option --frobnicate"},
      {"plan --site " + site + " --out /proc/version/plans", 2, "cannot create the directory"},
      {"plan --site " + site + " --out " + site, 2, "exists and is not a directory"},
      {"bench --out OUT --runs 0", 2, "--runs: must be from 1 to 1000"},
      {"site frob " + site, 2, "unknown command \"frob\""},
  };
  for (const auto& c : cases) run(c);
}

// A valid map with a 100,000-vertex polygon: checked, and planned, in bounded time.
TEST(Corpus, HugePolygon) {
  ScratchDir dir;
  std::ofstream map(dir.file("map.geojson"));
  map.precision(12);
  map << R"({"type": "FeatureCollection", "features": [)"
      << R"({"type": "Feature", "properties": {"name": "LZ", "kind": "landing_area"}, "geometry": {"type": "Polygon",)"
      << R"( "coordinates": [[[35.021, 32.775], [35.025, 32.775], [35.025, 32.778], [35.021, 32.778], [35.021, 32.775]]]}},)"
      << R"({"type": "Feature", "properties": {"name": "Wiggly", "kind": "no_fly", "ceiling_m": 600}, "geometry": {"type": "Polygon", "coordinates": [[)";
  const int n = 100000;
  for (int i = 0; i <= n; ++i) {
    double a = 2 * M_PI * (i % n) / n, r = 0.003 + 0.0004 * std::sin(a * 997);
    map << (i ? ", " : "") << "[" << 35.0231 + 0.012 + r * std::cos(a) << ", " << 32.7767 + r * std::sin(a) << "]";
  }
  map << "]]}}]}";
  map.close();
  std::ofstream(dir.file("site.json"))
      << R"({"name": "Huge", "map": "map.geojson", "origin": {"lat_deg": 32.7767, "lon_deg": 35.0231},
            "opening": {"north_m": -800, "east_m": 0, "height_m": 1000, "heading_deg": 0}})";
  run({"site check " + dir.file("site.json"), 0, ": OK: Huge, 2 features"});
  ScratchDir out;
  auto t0 = std::chrono::steady_clock::now();
  int raw = std::system((std::string(DZBRIEF_EXE) + " plan --site " + dir.file("site.json") + " --out " + out.path() +
                         " --iterations 300 >/dev/null 2>&1")
                            .c_str());
  ASSERT_TRUE(WIFEXITED(raw));
  EXPECT_LE(WEXITSTATUS(raw), 1);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 120.0);
}

// #20: GDAL's own reason for a map it cannot read reaches the user, not only
// "not a readable GeoJSON FeatureCollection".
TEST(Corpus, GdalsReasonIsPassedOn) {
  ScratchDir dir;
  std::ofstream(dir.file("map.geojson")) << R"({"type": "FeatureCollection", "features": [{"type": "Feature",
      "properties": {"name": "Deep", "kind": "no_fly"}, "geometry": {"type": "Polygon", "coordinates": )"
                                         << std::string(20000, '[') << std::string(20000, ']') << "}}]}";
  std::ofstream(dir.file("site.json"))
      << R"({"name": "Deep", "map": "map.geojson", "time_zone": "UTC", "origin": {"lat_deg": 32.7767, "lon_deg": 35.0231},
            "opening": {"north_m": -800, "east_m": 0, "height_m": 1000, "heading_deg": 0}})";
  run({"site check " + dir.file("site.json"), 2, "Too many nested objects and/or arrays"});
}
