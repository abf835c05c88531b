#include "planner/gates.h"

#include <cmath>

#include "core/units.h"
#include "planner/verifier.h"

namespace dzbrief {

std::vector<Gate> findGates(const FlightSimulator& sim, const FlightCheck& check, double spacing_m,
                            double heading_step_deg) {
  std::vector<Gate> gates;
  const double h0 = sim.rules().handover_m;
  for (double offset = -90.0; offset <= 90.0 + 1e-9; offset += heading_step_deg) {
    const double heading = wrapPi(sim.finalHeading() + degToRad(offset));
    // Where the law lands from (0, 0, hand-over) with this heading.
    auto probe = sim.trajectory({0.0, 0.0, h0, heading, 0.0}, {}, kVerifyStep);
    const FlightState& end = probe.back().state;
    for (const SiteFeature* lz : check.constraints().landingAreas()) {
      const auto& b = lz->drawn.bbox();
      for (double n = b.ymin() + spacing_m / 2; n < b.ymax(); n += spacing_m)
        for (double e = b.xmin() + spacing_m / 2; e < b.xmax(); e += spacing_m) {
          if (!lz->drawn.contains(n, e)) continue;
          Gate g{n - end.north, e - end.east, heading};
          if (verifyPlan(sim, check, {g.north, g.east, h0, g.heading, 0.0}, {}).verified) gates.push_back(g);
        }
    }
  }
  return gates;
}

}  // namespace dzbrief
