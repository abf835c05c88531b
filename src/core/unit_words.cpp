#include "core/unit_words.h"

#include <fmt/format.h>

#include "core/units.h"

namespace dzbrief {

std::string heightWords(double h_m) { return fmt::format("{:.0f} ft ({:.0f} m)", metresToFeet(h_m), h_m); }

std::string speedWords(double speed_ms) {
  return fmt::format("{:.0f} kt ({:.1f} m/s)", msToKnots(speed_ms), speed_ms);
}

}  // namespace dzbrief
