// Fuzzes every wind parser and the combination of sources; bad input may only
// ever raise InputError.
#include <cstdint>
#include <string>

#include "core/diagnostics.h"
#include "weather/wind_sources.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  dzbrief::WindSourceOptions o;
  o.station = "ONT";
  o.field_elevation_m = 382;
  o.time_zone = "America/Los_Angeles";
  o.reference_utc = dzbrief::UtcTime(std::chrono::seconds(1797000000));  // December 2026
  std::vector<std::vector<dzbrief::WindCondition>> sources;
  auto attempt = [&](auto parse) {
    try {
      sources.push_back(parse());
    } catch (const dzbrief::InputError&) {
    }
  };
  attempt([&] { return std::vector<dzbrief::WindCondition>{dzbrief::parseProfileCsv(text, "f")}; });
  attempt([&] { return std::vector<dzbrief::WindCondition>{dzbrief::parseMetar(text, "f", o)}; });
  attempt([&] { return std::vector<dzbrief::WindCondition>{dzbrief::parseWindsAloft(text, "f", o)}; });
  attempt([&] { return dzbrief::parseOpenMeteo(text, "f", o); });
  for (size_t i = 0; i < sources.size(); ++i) {
    try {
      dzbrief::combineWinds({sources[i]}, {"f"});
      dzbrief::selectValidTimes(sources[i], o.reference_utc, std::nullopt, o.time_zone);
    } catch (const dzbrief::InputError&) {
    }
  }
  return 0;
}
