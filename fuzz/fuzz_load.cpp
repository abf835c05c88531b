// Fuzzes the load-file reader (and the openings it gives) against a small
// site with canopy classes: every input is read or refused with a message.
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <memory>
#include <string>

#include "core/diagnostics.h"
#include "load/load_file.h"
#include "site/site.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string dir = [] {
    char tmpl[] = "/tmp/dzbrief-fuzz-load-XXXXXX";
    return std::string(mkdtemp(tmpl));
  }();
  static const std::unique_ptr<dzbrief::Site> site = [] {
    std::ofstream(dir + "/site.json", std::ios::binary)
        << R"({"name": "F", "map": "map.geojson", "origin": {"lat_deg": 32.7767, "lon_deg": 35.0231},
               "opening": {"north_m": -800, "east_m": 0, "height_m": 1000, "heading_deg": 0},
               "load": {"canopy_classes": {"student": {"airspeed_ms": 10, "glide_ratio": 2.7, "max_bank_deg": 25},
                                           "sport": {}}}})";
    std::ofstream(dir + "/map.geojson", std::ios::binary)
        << R"({"type": "FeatureCollection", "features": [{"type": "Feature", "properties": {"name": "LZ", "kind":
              "landing_area"}, "geometry": {"type": "Polygon", "coordinates": [[[35.021, 32.775], [35.025, 32.775],
              [35.025, 32.778], [35.021, 32.778], [35.021, 32.775]]]}}]})";
    return dzbrief::loadSiteOrThrow(dir + "/site.json");
  }();
  const std::string path = dir + "/load.json";
  std::ofstream(path, std::ios::binary) << std::string(reinterpret_cast<const char*>(data), size);
  try {
    const dzbrief::LoadSpec load = dzbrief::loadLoadFile(path, *site);
    if (load.jumpers.empty()) __builtin_trap();  // a load that reads has jumpers
    for (const dzbrief::LoadJumper& j : dzbrief::loadJumpers(load, *site, site->wind))
      if (!std::isfinite(j.opening.north + j.opening.east + j.opening.h + j.opening_clock_s)) __builtin_trap();
  } catch (const dzbrief::InputError& e) {
    if (std::string(e.what()).empty()) __builtin_trap();  // a refusal must say why
  }
  return 0;
}
