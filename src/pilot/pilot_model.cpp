#include "pilot/pilot_model.h"

#include <algorithm>
#include <cmath>

#include "core/units.h"

namespace dzbrief {

namespace {

struct NorthEast {
  double north, east;
};

/// The plan where it passes height h: position, air heading, ground course
/// and bank (linear between samples; the first or last sample beyond them).
struct PlanPoint {
  double north, east, heading, course, bank;
};

PlanPoint planAtHeight(const std::vector<FlightSample>& plan, double h) {
  // The first sample at or below h (the plan descends monotonically).
  auto it = std::lower_bound(plan.begin(), plan.end(), h, [](const FlightSample& s, double v) { return s.state.h > v; });
  const size_t j = std::clamp<size_t>(static_cast<size_t>(it - plan.begin()), 1, plan.size() - 1);
  const FlightSample& a = plan[j - 1];
  const FlightSample& b = plan[j];
  const double u = std::clamp(a.state.h > b.state.h ? (a.state.h - h) / (a.state.h - b.state.h) : 1.0, 0.0, 1.0);
  return {a.state.north + u * (b.state.north - a.state.north), a.state.east + u * (b.state.east - a.state.east),
          a.state.heading + u * wrapPi(b.state.heading - a.state.heading),
          std::atan2(b.state.east - a.state.east, b.state.north - a.state.north), a.bank + u * (b.bank - a.bank)};
}

/// RK4 over dt with the bank ramping linearly from b0 to b1, in steps of at
/// most max_step (so that a track sampled every 0.1 s is flown as
/// accurately as the independent check re-flies it).
FlightState rk4(const CanopyModel& canopy, const WindProfile& wind, FlightState s, double b0, double b1, double dt,
                double max_step) {
  const int n = std::max(1, static_cast<int>(std::ceil(dt / max_step - 1e-9)));
  const double h = dt / n;
  for (int k = 0; k < n; ++k) {
    const double from = b0 + (b1 - b0) * k / n, to = b0 + (b1 - b0) * (k + 1) / n;
    s = rk4Step(canopy, wind, s, h, [&](const FlightState&, double tau) { return from + (to - from) * tau / h; });
  }
  return s;
}

}  // namespace

std::vector<FlightSample> flyLikeAPilot(const std::vector<FlightSample>& plan, const CanopyModel& canopy,
                                        const WindProfile& wind, const FinalApproachRules& rules,
                                        double final_heading_rad, const PilotParams& p) {
  std::vector<FlightSample> out;
  if (plan.empty()) return out;
  FlightSample cur = plan.front();
  cur.state.cost = 0;
  const double max_bank = canopy.maxBank();
  const double lookahead_m = p.lookahead_s * canopy.sinkRate(0.0);
  const double t_end = plan.front().t + 3600.0;
  // Each step the bank ramps from the sample's bank towards the command, so
  // that the track's rows (bank at each instant, linear between) say exactly
  // what was flown.
  while (cur.state.h > 0.0 && cur.t < t_end) {
    double command;
    cur.final_approach = cur.state.h <= rules.handover_m;
    if (cur.final_approach) {
      // The law, on the final heading turned by up to final_correction_deg
      // towards the plan's own final ground track (at the same height): a
      // pilot keeps the target ahead, and the site's heading tolerance
      // allows that much. On the plan, the correction is nil.
      const PlanPoint here = planAtHeight(plan, cur.state.h);
      const double off_right = -(cur.state.north - here.north) * std::sin(here.course) +
                               (cur.state.east - here.east) * std::cos(here.course);
      const double correction = std::clamp(off_right / p.final_correction_distance_m, -1.0, 1.0) *
                                degToRad(std::min(p.final_correction_deg, 0.8 * radToDeg(rules.heading_tolerance_rad)));
      command = rules.gain * wrapPi(final_heading_rad - correction - cur.state.heading);
    } else {
      // Fly the plan's turns (its bank a reaction time ahead), and steer back
      // onto its track: aim at the point lookahead_s ahead on the track,
      // crabbing for the wind felt now.
      const PlanPoint here = planAtHeight(plan, cur.state.h);
      const PlanPoint ahead = planAtHeight(plan, cur.state.h - p.reaction_s * canopy.sinkRate(cur.bank));
      const double off_right = -(cur.state.north - here.north) * std::sin(here.course) +
                               (cur.state.east - here.east) * std::cos(here.course);
      const WindVector w = wind.at(cur.state.h);
      const double v = canopy.horizontalAirspeed(cur.bank);
      const double course = here.course - std::atan2(off_right, std::max(1.0, lookahead_m * 3.0));
      const double cross = -w.north * std::sin(course) + w.east * std::cos(course);  // across the course, to its right
      const double crab = std::asin(std::clamp(-cross / v, -1.0, 1.0));
      command = ahead.bank + p.heading_gain * wrapPi(course + crab - cur.state.heading);
    }
    command = std::clamp(command, -max_bank, max_bank);
    out.push_back(cur);
    double dt = p.step_s;
    const double max_roll = degToRad(p.max_roll_rate_deg_s) * dt;
    const double next_bank =
        std::clamp(cur.bank + std::clamp((command - cur.bank) * std::min(1.0, dt / p.reaction_s), -max_roll, max_roll),
                   -max_bank, max_bank);
    FlightState next = rk4(canopy, wind, cur.state, cur.bank, next_bank, dt, p.rk4_step_s);
    double bank_after = next_bank;
    if (next.h < 0.0) {  // stop at the ground
      dt *= cur.state.h / (cur.state.h - next.h);
      bank_after = cur.bank + (next_bank - cur.bank) * dt / p.step_s;
      next = rk4(canopy, wind, cur.state, cur.bank, bank_after, dt, p.rk4_step_s);
      next.h = 0.0;
    }
    cur.t += dt;
    cur.state = next;
    cur.bank = bank_after;
  }
  cur.final_approach = cur.state.h <= rules.handover_m;
  out.push_back(cur);
  return out;
}

}  // namespace dzbrief
