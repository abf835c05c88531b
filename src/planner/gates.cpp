#include "planner/gates.h"

#include <algorithm>
#include <cmath>
#include <map>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "core/unit_words.h"
#include "core/units.h"
#include "planner/verifier.h"

namespace dzbrief {

namespace {

/// findGates, or with `first_only` the first gate found (none: no final).
std::vector<Gate> gatesOf(const FlightSimulator& sim, const FlightCheck& check, double spacing_m,
                          double heading_step_deg, size_t max_points, std::string* why_none, bool first_only) {
  std::vector<Gate> gates, past_taken_spots;
  // In a load, finals that come down on (or pass low over) a spot where an
  // earlier-planned canopy lands are mostly dead ends for the search: that
  // canopy holds the spot once down (Traffic::nearATouchdownSpot).
  const Traffic* traffic = check.constraints().traffic();
  const double h0 = sim.rules().handover_m;
  // Why finals handed over on the final heading failed, for why_none: the
  // rule, without where. (Finals handed over far off it mostly fail on the
  // turn, whatever the wind.)
  std::map<std::string, size_t> broken;
  double track_rad = std::nan("");  // the ground track of the final flown on the final heading
  // Hand-overs within 90 deg of the final heading first; the headings
  // beyond only when none of those gives a final. Such finals begin with a
  // turn of more than 90 deg below the hand-over height, but a site can leave
  // no other (Two fields at 315 deg/10 kt: a tree line, no-fly below 600 ft,
  // beside the main field stands across every straighter final into it), and
  // without gates the search has nothing to aim at. Those finals squeeze
  // past the obstacle, so the second sweep is at most 5 deg and 10 m apart
  // (at the planner's 15 deg and 20 m it found only U-turns there, 1.66
  // rad^2 s of final; at 5 deg and 10 m, finals from 110 deg off, 0.99).
  // It runs only where the first finds nothing.
  std::vector<double> near, far;  // offsets from the final heading, degrees
  for (double offset = -90.0; offset <= 90.0 + 1e-9; offset += heading_step_deg) near.push_back(offset);
  const double far_step_deg = std::min(heading_step_deg, 5.0);
  for (double offset = 90.0 + far_step_deg; offset < 270.0 - 1e-9; offset += far_step_deg) far.push_back(offset);
  for (const std::vector<double>* sweep : {&near, &far}) {
    const double min_spacing_m = sweep == &far ? std::min(spacing_m, 10.0) : spacing_m;
    const size_t most_points = sweep == &far ? std::max<size_t>(max_points, 600) : std::max<size_t>(max_points, 1);
    for (const SiteFeature* lz : check.constraints().landingAreas()) {
      // Wider spacing on large areas, so that the number of candidates stays bounded.
      const double spacing = std::max(min_spacing_m, std::sqrt(lz->drawn.area_m2() / most_points));
      std::vector<Point2> points;
      const auto& b = lz->drawn.bbox();
      for (double n = b.ymin() + spacing / 2; n < b.ymax(); n += spacing)
        for (double e = b.xmin() + spacing / 2; e < b.xmax(); e += spacing)
          if (lz->drawn.contains(n, e)) points.emplace_back(e, n);
      for (const double offset : *sweep) {
        const double heading = wrapPi(sim.finalHeading() + degToRad(offset));
        // The law's final from (0, 0, hand-over) with this heading; a final from
        // any other hand-over point is this one moved sideways.
        const std::vector<FlightSample> probe = sim.trajectory({0.0, 0.0, h0, heading, 0.0}, {}, kVerifyStep);
        const FlightState& end = probe.back().state;
        if (std::abs(offset) < 1e-6) track_rad = std::atan2(end.east, end.north);
        if (end.h > 0.0) {
          if (why_none && std::abs(offset) < 1e-6) ++broken["does not come down within the flight time"];
          continue;
        }
        std::vector<FlightSample> moved(probe);
        for (const Point2& touchdown : points) {
          const double dn = touchdown.y() - end.north, de = touchdown.x() - end.east;
          bool safe = true;
          for (size_t i = 0; i < probe.size() && safe; ++i) {
            moved[i].state.north = probe[i].state.north + dn;
            moved[i].state.east = probe[i].state.east + de;
            safe = check.okIgnoringTraffic(moved[i > 0 ? i - 1 : 0], moved[i]);
            if (!safe && why_none && std::abs(offset) < 1e-6) {
              const std::string v = check.violation(moved[i > 0 ? i - 1 : 0], moved[i]);
              ++broken[v.substr(0, v.find(" at t="))];
            }
          }
          if (!safe) continue;
          const bool onto_a_taken_spot =
              traffic && std::any_of(moved.begin(), moved.end(), [&](const FlightSample& s) {
                return traffic->nearATouchdownSpot(s.state.north, s.state.east, s.state.h, kSearchSeparationMarginM);
              });
          (onto_a_taken_spot ? past_taken_spots : gates).push_back({dn, de, heading, end.cost});
          if (first_only) return {gates.empty() ? past_taken_spots.back() : gates.back()};
        }
      }
    }
    if (!gates.empty() || !past_taken_spots.empty()) break;
  }
  if (gates.empty() && past_taken_spots.empty() && why_none) {
    const auto most = std::max_element(broken.begin(), broken.end(),
                                       [](const auto& a, const auto& b) { return a.second < b.second; });
    *why_none = fmt::format(
        "no final into a landing area: the site's final-approach law, flown from the hand-over at {} on any "
        "heading, comes down in no landing area without breaking a rule",
        heightWords(h0));
    std::vector<std::string> on_final;
    if (std::isfinite(track_rad))
      on_final.push_back(fmt::format("it tracks {:.0f} deg over the ground in this wind", radToDeg(wrapTwoPi(track_rad))));
    if (most != broken.end()) on_final.push_back("most often it " + most->first);
    if (!on_final.empty())
      *why_none += fmt::format("; handed over on the final heading {:.0f} deg, {}", radToDeg(wrapTwoPi(sim.finalHeading())),
                               fmt::join(on_final, ", and "));
  }
  // Gates only guide the search, and a spot taken later than this canopy
  // lands is no obstacle: when every gate is near a taken spot, keep them all.
  return gates.empty() ? past_taken_spots : gates;
}

}  // namespace

std::vector<Gate> findGates(const FlightSimulator& sim, const FlightCheck& check, double spacing_m,
                            double heading_step_deg, size_t max_points, std::string* why_none) {
  return gatesOf(sim, check, spacing_m, heading_step_deg, max_points, why_none, false);
}

bool hasAFinal(const FlightSimulator& sim, const FlightCheck& check, double spacing_m, double heading_step_deg,
               size_t max_points, std::string* why_none) {
  return !gatesOf(sim, check, spacing_m, heading_step_deg, max_points, why_none, true).empty();
}

}  // namespace dzbrief
