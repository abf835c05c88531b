// Fuzzes the site loader: the first byte picks whether the bytes are the site
// file (with a valid map) or the GeoJSON map (with a valid site file).
#include <unistd.h>

#include <cstdint>
#include <fstream>
#include <string>

#include "core/diagnostics.h"
#include "site/site.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  static const std::string dir = [] {
    char tmpl[] = "/tmp/dzbrief-fuzz-XXXXXX";
    return std::string(mkdtemp(tmpl));
  }();
  const std::string site = dir + "/site.json", map = dir + "/map.geojson";
  const std::string bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  const std::string good_site =
      R"({"name": "F", "map": "map.geojson", "origin": {"lat_deg": 32.7767, "lon_deg": 35.0231},
          "opening": {"north_m": -800, "east_m": 0, "height_m": 1000, "heading_deg": 0}})";
  const std::string good_map =
      R"({"type": "FeatureCollection", "features": [{"type": "Feature", "properties": {"name": "LZ", "kind":
          "landing_area"}, "geometry": {"type": "Polygon", "coordinates": [[[35.021, 32.775], [35.025, 32.775],
          [35.025, 32.778], [35.021, 32.778], [35.021, 32.775]]]}}]})";
  std::ofstream(site, std::ios::binary) << (data[0] & 1 ? bytes : good_site);
  std::ofstream(map, std::ios::binary) << (data[0] & 1 ? good_map : bytes);
  dzbrief::DiagnosticList diags(site);
  auto loaded = dzbrief::loadSite(site, diags);
  if (!loaded && !diags.hasErrors()) __builtin_trap();  // a rejection must say why
  return 0;
}
