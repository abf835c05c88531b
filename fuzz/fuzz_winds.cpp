// Fuzzes every wind parser; bad input may only ever raise InputError.
#include <cstdint>
#include <string>

#include "core/diagnostics.h"
#include "weather/wind_sources.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  dzbrief::WindSourceOptions o;
  o.station = "ONT";
  o.field_elevation_m = 382;
  try { dzbrief::parseProfileCsv(text, "f"); } catch (const dzbrief::InputError&) {}
  try { dzbrief::parseMetar(text, "f"); } catch (const dzbrief::InputError&) {}
  try { dzbrief::parseWindsAloft(text, "f", o); } catch (const dzbrief::InputError&) {}
  try { dzbrief::parseOpenMeteo(text, "f", o); } catch (const dzbrief::InputError&) {}
  o.hour = 10;
  try { dzbrief::parseOpenMeteo(text, "f", o); } catch (const dzbrief::InputError&) {}
  return 0;
}
