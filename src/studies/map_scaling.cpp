#include "studies/map_scaling.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "core/units.h"
#include "planner/landing_planner.h"
#include "render/site_layer.h"
#include "site/site.h"

namespace dzbrief {

namespace {

double secondsOf(const std::function<void()>& work) {
  const auto t0 = std::chrono::steady_clock::now();
  work();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// A GeoJSON ring from local metres, through the site's own frame.
std::string ring(const LocalFrame& frame, const std::vector<LocalPoint>& points) {
  std::string out = "[";
  for (size_t i = 0; i <= points.size(); ++i) {
    const GeoPoint g = frame.toGeo(points[i % points.size()]);
    out += fmt::format("{}[{:.9f},{:.9f}]", i ? "," : "", g.lon_deg, g.lat_deg);
  }
  return out + "]";
}

std::string featureJson(const std::string& name, const std::string& kind, const std::string& ring_json) {
  return fmt::format(R"({{"type":"Feature","properties":{{"name":"{}","kind":"{}"}},"geometry":{{"type":"Polygon","coordinates":[{}]}}}})",
                     name, kind, ring_json);
}

// The sample's site file with its map replaced.
std::string siteWithMap(const std::string& sample_site, const std::string& map_path, const std::string& dir,
                        const std::string& name) {
  std::ifstream in(sample_site);
  nlohmann::json site = nlohmann::json::parse(in);
  site["map"] = std::filesystem::absolute(map_path).string();
  const std::string path = (std::filesystem::path(dir) / (name + "-site.json")).string();
  std::ofstream(path) << site.dump(1);
  return path;
}

}  // namespace

std::vector<MapScalingRow> runMapScaling(const std::string& sample_site, const std::string& dir, unsigned iterations) {
  const std::unique_ptr<Site> sample = loadSiteOrThrow(sample_site);
  const LocalFrame& frame = *sample->frame;
  const std::string landing =
      featureJson("Landing area", "landing_area", ring(frame, {{-100, -100}, {-100, 100}, {100, 100}, {100, -100}}));
  // One outline of 100,000 vertices: a wavy lake north-east of the landing area.
  std::vector<LocalPoint> wavy;
  for (int i = 0; i < 100000; ++i) {
    const double a = 2 * kPi * i / 100000, r = 250 + 30 * std::sin(50 * a);
    wavy.push_back({600 + r * std::cos(a), 600 + r * std::sin(a)});
  }
  const std::string wavy_map = (std::filesystem::path(dir) / "wavy.geojson").string();
  std::ofstream(wavy_map) << R"({"type":"FeatureCollection","features":[)" << landing << ","
                          << featureJson("Wavy lake", "no_fly", ring(frame, wavy)) << "]}";
  // 22,500 squares of 3 m, 18 m apart north-south, 7 m east-west, east of the landing area.
  std::string many = R"({"type":"FeatureCollection","features":[)" + landing;
  for (int i = 0; i < 150; ++i)
    for (int j = 0; j < 150; ++j) {
      const double n = -1400 + i * 18.0, e = 300 + j * 7.0;
      many += "," + featureJson(fmt::format("Box {}-{}", i, j), "no_fly", ring(frame, {{n, e}, {n, e + 3}, {n + 3, e + 3}, {n + 3, e}}));
    }
  const std::string many_map = (std::filesystem::path(dir) / "many.geojson").string();
  std::ofstream(many_map) << many << "]}";

  std::vector<MapScalingRow> rows;
  const std::pair<std::string, std::string> maps[] = {
      {"paper sample", sample_site},
      {"100k-vertex outline", siteWithMap(sample_site, wavy_map, dir, "wavy")},
      {"22,500 volumes", siteWithMap(sample_site, many_map, dir, "many")}};
  for (const auto& [name, path] : maps) {
    MapScalingRow row;
    row.map = name;
    std::unique_ptr<Site> site;
    row.check_s = secondsOf([&] { site = loadSiteOrThrow(path); });
    row.features = site->map.features.size();
    for (const auto& f : site->map.features)
      for (const auto& part : f.area.parts()) row.vertices += part.outer_boundary().size();
    row.render_s = secondsOf([&] { renderSitePng(*site); });
    PlanRequest in = PlanRequest::forSite(*site);
    in.settings.iterations = iterations;
    in.settings.threads = 1;
    PlanOutcome outcome;
    row.plan_s = secondsOf([&] { outcome = planLanding(in); });
    row.verified = outcome.verified();
    rows.push_back(row);
  }
  return rows;
}

}  // namespace dzbrief
