#include "planner/flight_check.h"

#include <algorithm>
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

// A search (a ConstraintSet with a clearance) also keeps this far inside the
// angular rules below, for the same reason as its clearance: the independent
// check re-flies the plan with its own integrator.
constexpr double kSearchAngleMarginRad = 0.5 * 3.141592653589793 / 180.0;
}  // namespace

FlightCheck::Rule FlightCheck::firstBroken(const FlightSample& from, const FlightSample& to,
                                            const FlightSample** where, const SiteFeature** volume,
                                            const TrafficTrack** other, bool with_traffic) const {
  if (where) *where = &to;
  const double max_bank = sim_.canopy().maxBank() + 1e-9;
  if (!(std::abs(to.bank) <= max_bank) || !(std::abs(from.bank) <= max_bank)) return Rule::kBank;
  const FinalApproachRules& rules = sim_.rules();
  const double angle_margin = constraints_.clearance() > 0.0 ? kSearchAngleMarginRad : 0.0;
  for (const FlightSample* s : {&from, &to})
    if (std::abs(s->bank) > rules.bankLimitAt(s->state.h) - angle_margin + 1e-9) {
      if (where) *where = s;
      return Rule::kLowBank;
    }
  if (!constraints_.insideWorkspace(point(to))) return Rule::kWorkspace;
  if (const SiteFeature* f = constraints_.volumeHit(point(from), point(to))) {
    if (volume) *volume = f;
    return Rule::kVolume;
  }
  if (with_traffic && constraints_.traffic()) {
    for (const FlightSample* s : {&from, &to})
      if (const TrafficTrack* k = constraints_.trafficHit(s->t, point(*s))) {
        if (where) *where = s;
        if (other) *other = k;
        return Rule::kSeparation;
      }
    // A canopy planned earlier may come down later, onto this one's spot.
    if (to.state.h <= 0.0)
      if (const TrafficTrack* k = constraints_.trafficLandingHit(to.t, to.state.north, to.state.east)) {
        if (where) *where = &to;
        if (other) *other = k;
        return Rule::kLandingSeparation;
      }
  }
  if (to.final_approach && !from.final_approach && handoverHeadingExcess(to) > 0.0) return Rule::kHandoverHeading;
  for (const FlightSample* s : {&from, &to}) {
    if (s->state.h >= rules.final_m) continue;
    if (where) *where = s;
    if (std::abs(s->bank) > rules.bank_tolerance_rad + 1e-12) return Rule::kFinalBank;
    if (std::abs(wrapPi(sim_.finalHeading() - s->state.heading)) > rules.heading_tolerance_rad + 1e-12)
      return Rule::kFinalHeading;
  }
  if (where) *where = &to;
  if (to.state.h <= 0.0 && constraints_.touchdownMiss(to.state.north, to.state.east) > 0.0)
    return Rule::kOutsideLanding;
  return Rule::kNone;
}

double FlightCheck::handoverHeadingExcess(const FlightSample& to) const {
  const double angle_margin = constraints_.clearance() > 0.0 ? kSearchAngleMarginRad : 0.0;
  const double allowed = sim_.rules().handover_heading_tolerance_rad - angle_margin + 1e-12;
  return std::max(std::abs(wrapPi(sim_.finalHeading() - to.state.heading)) - allowed, 0.0);
}

std::string FlightCheck::violation(const FlightSample& from, const FlightSample& to) const {
  const FlightSample* where = &to;
  const SiteFeature* volume = nullptr;
  const TrafficTrack* other = nullptr;
  switch (firstBroken(from, to, &where, &volume, &other)) {
    case Rule::kNone:
      return {};
    case Rule::kBank:
      return "bank exceeds the canopy limit" + at(*where);
    case Rule::kLowBank:
      return "banks more than the site's " + std::to_string(std::lround(radToDeg(sim_.rules().low_bank_limit_rad))) +
             " deg below " + std::to_string(std::lround(metresToFeet(sim_.rules().low_bank_height_m))) + " ft" + at(*where);
    case Rule::kHandoverHeading:
      return "reaches the hand-over more than " +
             std::to_string(std::lround(radToDeg(sim_.rules().handover_heading_tolerance_rad))) +
             " deg off the final heading" + at(*where);
    case Rule::kWorkspace:
      return "leaves the workspace" + at(*where);
    case Rule::kVolume:
      return "enters no-fly volume " + std::to_string(volume->index) + " '" + volume->name + "'" + at(*where);
    case Rule::kSeparation:
      return "comes within the load's separation of " + other->name + at(*where);
    case Rule::kLandingSeparation:
      return "touches down where " + other->name + " comes down or passes low while it holds the spot" + at(*where);
    case Rule::kFinalBank:
      return "banks more than the final-approach tolerance below the final height" + at(*where);
    case Rule::kFinalHeading:
      return "is not on the final heading below the final height" + at(*where);
    case Rule::kOutsideLanding:
      return (constraints_.touchdownMargin() > 0
                  ? "touches down outside the landing area or within " +
                        std::to_string(static_cast<int>(std::lround(constraints_.touchdownMargin()))) +
                        " m of its edge"
                  : std::string("touches down outside the landing area")) +
             at(*where);
  }
  return "unknown rule";
}

}  // namespace dzbrief
