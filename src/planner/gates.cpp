#include "planner/gates.h"

#include <algorithm>
#include <cmath>

#include "core/units.h"
#include "planner/verifier.h"

namespace dzbrief {

std::vector<Gate> findGates(const FlightSimulator& sim, const FlightCheck& check, double spacing_m,
                            double heading_step_deg, size_t max_points) {
  std::vector<Gate> gates;
  const double h0 = sim.rules().handover_m;
  for (const SiteFeature* lz : check.constraints().landingAreas()) {
    // Wider spacing on large areas, so that the number of candidates stays bounded.
    const double spacing = std::max(spacing_m, std::sqrt(lz->drawn.area_m2() / std::max<size_t>(max_points, 1)));
    std::vector<Point2> points;
    const auto& b = lz->drawn.bbox();
    for (double n = b.ymin() + spacing / 2; n < b.ymax(); n += spacing)
      for (double e = b.xmin() + spacing / 2; e < b.xmax(); e += spacing)
        if (lz->drawn.contains(n, e)) points.emplace_back(e, n);
    for (double offset = -90.0; offset <= 90.0 + 1e-9; offset += heading_step_deg) {
      const double heading = wrapPi(sim.finalHeading() + degToRad(offset));
      // The law's final from (0, 0, hand-over) with this heading; a final from
      // any other hand-over point is this one moved sideways.
      const std::vector<FlightSample> probe = sim.trajectory({0.0, 0.0, h0, heading, 0.0}, {}, kVerifyStep);
      const FlightState& end = probe.back().state;
      if (end.h > 0.0) continue;
      std::vector<FlightSample> moved(probe);
      for (const Point2& touchdown : points) {
        const double dn = touchdown.y() - end.north, de = touchdown.x() - end.east;
        bool safe = true;
        for (size_t i = 0; i < probe.size() && safe; ++i) {
          moved[i].state.north = probe[i].state.north + dn;
          moved[i].state.east = probe[i].state.east + de;
          safe = check.okIgnoringTraffic(moved[i > 0 ? i - 1 : 0], moved[i]);
        }
        if (safe) gates.push_back({dn, de, heading});
      }
    }
  }
  return gates;
}

}  // namespace dzbrief
