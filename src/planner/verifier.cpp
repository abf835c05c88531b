#include "planner/verifier.h"

#include <algorithm>
#include <cmath>

#include "core/units.h"

namespace dzbrief {

VerifiedPlan verifyPlan(const FlightSimulator& sim, const FlightCheck& check, const FlightState& start,
                        const BankSchedule& schedule, double max_dt) {
  VerifiedPlan out;
  max_dt = std::min(max_dt, kVerifyStep);
  const CanopyModel& canopy = sim.canopy();
  FlightEnd end = sim.fly(start, schedule, max_dt, true, [&](const FlightSample& a, const FlightSample& b) {
    if (out.samples.empty()) out.samples.push_back(a);
    if (&a != &b) out.samples.push_back(b);
    std::string why = check.violation(a, b);
    if (!why.empty()) {
      out.failure = why;
      return false;
    }
    // A chord of an arc of radius r spanning angle w*dt lies within
    // r (1 - cos(w dt / 2)) of it.
    double dt = b.t - a.t;
    double bank = std::max(std::abs(a.bank), std::abs(b.bank));
    if (bank > 0 && dt > 0) {
      double r = canopy.turnRadius(bank);
      out.max_chord_error_m =
          std::max(out.max_chord_error_m, r * (1.0 - std::cos(canopy.turnRate(bank) * dt / 2.0)));
    }
    return true;
  });
  if (end == FlightEnd::kAborted) return out;
  if (end != FlightEnd::kTouchdown) {
    out.failure = "the plan ends above the hand-over height without reaching the ground";
    return out;
  }
  const FlightSample& last = out.samples.back();
  if (check.constraints().touchdownMiss(last.state.north, last.state.east) > 0.0) {
    out.failure = "the flight does not end in the landing area";
    return out;
  }
  if (last.state.h > sim.rules().goal_height_m) {
    out.failure = "the flight ends above the goal height";
    return out;
  }
  out.verified = true;
  out.cost = last.state.cost;
  out.flight_time_s = last.t - out.samples.front().t;
  for (size_t i = 0; i < out.samples.size(); ++i) {
    const FlightSample& s = out.samples[i];
    out.max_bank_rad = std::max(out.max_bank_rad, std::abs(s.bank));
    if (s.final_approach && out.handover_time_s < 0) out.handover_time_s = s.t;
    if (i > 0 && s.state.h < sim.rules().final_m) {
      const FlightSample& p = out.samples[i - 1];
      out.final_leg_m += std::hypot(s.state.north - p.state.north, s.state.east - p.state.east);
    }
  }
  // Ground speed over the last second of the final.
  for (size_t i = out.samples.size() - 1; i-- > 0;) {
    const FlightSample& p = out.samples[i];
    if (last.t - p.t >= 1.0 || i == 0) {
      out.final_ground_speed_ms =
          std::hypot(last.state.north - p.state.north, last.state.east - p.state.east) / (last.t - p.t);
      break;
    }
  }
  return out;
}

}  // namespace dzbrief
