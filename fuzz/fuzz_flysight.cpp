// Fuzzes the FlySight reader and the canopy-flight analysis.
#include <cstdint>
#include <string>

#include "core/diagnostics.h"
#include "flysight/track.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    dzbrief::Track t = dzbrief::parseFlySight(text, "f");
    dzbrief::CanopyPhase p = dzbrief::findCanopyPhase(t);
    dzbrief::analyseCanopyFlight(t, p);
  } catch (const dzbrief::InputError&) {
  }
  return 0;
}
