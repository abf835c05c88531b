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

/// The track the pilot steers along: the plan's, moved by `shift` (the
/// hand-over point's move, see flyLikeAPilot) in proportion to share(h),
/// which is nil above `move_from` times the hand-over height, grows
/// linearly to the whole move at the hand-over, and shrinks linearly to nil
/// at the ground, where the pilot means to touch down on the plan's
/// touchdown.
class TrackReference {
 public:
  TrackReference(const std::vector<FlightSample>& plan, NorthEast shift, double handover_m, double move_from)
      : plan_(plan), shift_(shift), handover_m_(handover_m), move_from_(move_from) {}

  PlanPoint at(double h) const {
    // The first sample at or below h (the plan descends monotonically).
    auto it = std::lower_bound(plan_.begin(), plan_.end(), h,
                               [](const FlightSample& s, double v) { return s.state.h > v; });
    const size_t j = std::clamp<size_t>(static_cast<size_t>(it - plan_.begin()), 1, plan_.size() - 1);
    const FlightSample& a = plan_[j - 1];
    const FlightSample& b = plan_[j];
    const double u = std::clamp(a.state.h > b.state.h ? (a.state.h - h) / (a.state.h - b.state.h) : 1.0, 0.0, 1.0);
    const NorthEast pa = moved(a), pb = moved(b);
    return {pa.north + u * (pb.north - pa.north), pa.east + u * (pb.east - pa.east),
            a.state.heading + u * wrapPi(b.state.heading - a.state.heading),
            std::atan2(pb.east - pa.east, pb.north - pa.north), a.bank + u * (b.bank - a.bank)};
  }

 private:
  double share(double h) const {
    if (handover_m_ <= 0.0) return 0.0;
    if (h <= handover_m_) return std::max(0.0, h / handover_m_);
    return std::clamp((move_from_ - h / handover_m_) / std::max(move_from_ - 1.0, 1e-9), 0.0, 1.0);
  }
  NorthEast moved(const FlightSample& s) const {
    const double k = share(s.state.h);
    return {s.state.north + k * shift_.north, s.state.east + k * shift_.east};
  }

  const std::vector<FlightSample>& plan_;
  NorthEast shift_;
  double handover_m_;
  double move_from_;
};

/// RK4 over dt with the bank ramping linearly from b0 to b1, in steps of at
/// most max_step (so that a track sampled every 0.1 s is flown as
/// accurately as the independent check re-flies it).
FlightState rk4(const CanopyModel& canopy, const WindProfile& wind, FlightState s, double b0, double b1, double dt,
                double max_step) {
  const int n = std::max(1, static_cast<int>(std::ceil(dt / max_step - 1e-9)));
  const double h = dt / n;
  BankTermsMemo memo;
  for (int k = 0; k < n; ++k) {
    const double from = b0 + (b1 - b0) * k / n, to = b0 + (b1 - b0) * (k + 1) / n;
    s = rk4Step(canopy, wind, s, h, [&](const FlightState&, double tau) { return from + (to - from) * tau / h; }, memo);
  }
  return s;
}

}  // namespace

std::vector<FlightSample> flyLikeAPilot(const std::vector<FlightSample>& plan, const WindProfile& forecast,
                                        const CanopyModel& canopy, const WindProfile& wind,
                                        const FinalApproachRules& rules, double final_heading_rad,
                                        const PilotParams& p) {
  std::vector<FlightSample> out;
  if (plan.empty()) return out;
  // The hand-over point moved by the pilot's estimate of how much further
  // the final will go than planned, over its descent at wings level: the
  // surface wind's error (windsock against forecast), and, where the site
  // lands into the wind and the windsock turned the final, the turn of the
  // final's own glide through the air.
  const WindVector sock = wind.surface(), planned = forecast.surface();
  const double final_s = p.adjust_handover ? rules.handover_m / canopy.sinkRate(0.0) : 0.0;
  const double planned_final = rules.finalHeading(planned), glide = canopy.horizontalAirspeed(0.0);
  const NorthEast further{
      (sock.north - planned.north + glide * (std::cos(final_heading_rad) - std::cos(planned_final))) * final_s,
      (sock.east - planned.east + glide * (std::sin(final_heading_rad) - std::sin(planned_final))) * final_s};
  const TrackReference track(plan, {-further.north, -further.east}, rules.handover_m, p.move_handover_from);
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
      const PlanPoint here = track.at(cur.state.h);
      const double off_right = -(cur.state.north - here.north) * std::sin(here.course) +
                               (cur.state.east - here.east) * std::cos(here.course);
      const double correction = std::clamp(off_right / p.final_correction_distance_m, -1.0, 1.0) *
                                degToRad(std::min(p.final_correction_deg, 0.8 * radToDeg(rules.heading_tolerance_rad)));
      command = rules.gain * wrapPi(final_heading_rad - correction - cur.state.heading);
    } else {
      // Fly the plan's turns (its bank a reaction time ahead), and steer back
      // onto its track: aim at the point lookahead_s ahead on the track,
      // crabbing for the wind felt now.
      const PlanPoint here = track.at(cur.state.h);
      const PlanPoint ahead = track.at(cur.state.h - p.reaction_s * canopy.sinkRate(cur.bank));
      const double off_right = -(cur.state.north - here.north) * std::sin(here.course) +
                               (cur.state.east - here.east) * std::cos(here.course);
      const WindVector w = wind.at(cur.state.h);
      const double v = canopy.horizontalAirspeed(cur.bank);
      double course = here.course - std::atan2(off_right, std::max(1.0, lookahead_m * 3.0));
      double feed_forward = ahead.bank;
      // Behind the plan along its track (a stronger headwind, a weaker
      // tailwind): the pilot cuts towards where the plan will be later,
      // lagging_s of glide further on, as pilots cut a base short when low.
      const double behind = (here.north - cur.state.north) * std::cos(here.course) +
                            (here.east - cur.state.east) * std::sin(here.course);
      if (p.catch_up_m > 0.0 && behind > 0.0) {
        const double cut = std::min(1.0, behind / p.catch_up_m);
        const double lagging_s = behind / canopy.horizontalAirspeed(0.0);
        const PlanPoint later = track.at(cur.state.h - (p.lookahead_s + lagging_s) * canopy.sinkRate(0.0));
        const double bearing = std::atan2(later.east - cur.state.east, later.north - cur.state.north);
        course += cut * wrapPi(bearing - course);
        feed_forward *= 1.0 - cut;
      }
      const double cross = -w.north * std::sin(course) + w.east * std::cos(course);  // across the course, to its right
      const double crab = std::asin(std::clamp(-cross / v, -1.0, 1.0));
      double target = course + crab;
      // Lining up: in the last lineup_s of glide above the hand-over, the
      // heading is kept no further off the final than the plan's own at
      // this height, plus lineup_margin_deg: a pilot who is late turns onto
      // final no later than the plan does.
      if (p.lineup_s > 0.0 && cur.state.h < rules.handover_m + p.lineup_s * canopy.sinkRate(0.0)) {
        const double allowed = std::abs(wrapPi(here.heading - final_heading_rad)) + degToRad(p.lineup_margin_deg);
        const double off = wrapPi(target - final_heading_rad);
        if (std::abs(off) > allowed) {
          target = final_heading_rad + std::copysign(allowed, off);
          feed_forward = 0.0;
        }
      }
      command = feed_forward + p.heading_gain * wrapPi(target - cur.state.heading);
    }
    // Within the canopy's limit and the site's low-down limit, as briefed;
    // the latter three reaction times ahead, so that the lagging bank is
    // down to it (95%) before the height where it applies.
    const double limit = std::min({max_bank, rules.bankLimitAt(cur.state.h),
                                   rules.bankLimitAt(cur.state.h - 3.0 * p.reaction_s * canopy.sinkRate(cur.bank))});
    command = std::clamp(command, -limit, limit);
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
