#include "planner/flight_check.h"

#include <cmath>
#include <cstdio>

#include "core/units.h"

namespace dzbrief {

namespace {
std::string at(const FlightSample& s) {
  char buf[160];
  std::snprintf(buf, sizeof buf, " at t=%.1f s (%.0f m N, %.0f m E, %.0f ft / %.0f m)", s.t, s.state.north,
                s.state.east, metresToFeet(s.state.h), s.state.h);
  return buf;
}
Point3 point(const FlightSample& s) { return {s.state.north, s.state.east, s.state.h}; }
}  // namespace

std::string FlightCheck::violation(const FlightSample& from, const FlightSample& to) const {
  const double max_bank = sim_.canopy().maxBank() + 1e-9;
  if (!(std::abs(to.bank) <= max_bank) || !(std::abs(from.bank) <= max_bank))
    return "bank exceeds the canopy limit" + at(to);
  if (!constraints_.insideWorkspace(point(to))) return "leaves the workspace" + at(to);
  if (const SiteFeature* f = constraints_.volumeHit(point(from), point(to)))
    return "enters no-fly volume " + std::to_string(f->index) + " '" + f->name + "'" + at(to);
  const FinalApproachRules& rules = sim_.rules();
  for (const FlightSample* s : {&from, &to}) {
    if (s->state.h >= rules.final_m) continue;
    if (std::abs(s->bank) > rules.bank_tolerance_rad + 1e-12)
      return "banks more than the final-approach tolerance below the final height" + at(*s);
    if (std::abs(wrapPi(sim_.finalHeading() - s->state.heading)) > rules.heading_tolerance_rad + 1e-12)
      return "is not on the final heading below the final height" + at(*s);
  }
  if (to.state.h <= 0.0 && !constraints_.landingAreaAt(to.state.north, to.state.east))
    return "touches down outside the landing area" + at(to);
  return {};
}

}  // namespace dzbrief
