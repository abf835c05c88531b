#include "canopy/flight.h"

#include <algorithm>
#include <cmath>

#include "core/units.h"

namespace dzbrief {

double bankAt(const BankSchedule& schedule, double t) {
  for (const auto& seg : schedule) {
    if (t < seg.duration_s) return seg.bank_start + (seg.bank_end - seg.bank_start) * t / seg.duration_s;
    t -= seg.duration_s;
  }
  return schedule.empty() ? 0.0 : schedule.back().bank_end;
}

BankSchedule scheduleOf(const std::vector<FlightSample>& flown) {
  BankSchedule out;
  if (flown.empty()) return out;
  for (size_t i = 1; i < flown.size() && !flown[i - 1].final_approach; ++i)
    out.push_back({flown[i - 1].bank, flown[i].bank, flown[i].t - flown[i - 1].t});
  const double last = out.empty() ? flown.front().bank : out.back().bank_end;
  out.push_back({last, last, 3600.0});
  return out;
}

FlightSimulator::FlightSimulator(const CanopyModel& canopy, const WindProfile& wind,
                                 FinalApproachRules rules, double law_dt)
    : canopy_(canopy), wind_(wind), rules_(rules), law_dt_(law_dt) {
  final_heading_ = rules_.finalHeading(wind_.surface());
}

double FinalApproachRules::finalHeading(const WindVector& surface) const {
  const bool calm = surface.isCalm();
  const double into = calm ? calm_heading_rad : surface.fromRad();
  if (landing_headings_rad.empty()) return wrapPi(into);
  double best = landing_headings_rad.front();
  for (double h : landing_headings_rad)
    if (std::abs(wrapPi(h - into)) < std::abs(wrapPi(best - into)) - 1e-12) best = h;
  return wrapPi(best);
}

double FlightSimulator::lawBank(const FlightState& s) const {
  double bank = rules_.gain * wrapPi(final_heading_ - s.heading);
  return std::clamp(bank, -canopy_.maxBank(), canopy_.maxBank());
}

FlightEnd FlightSimulator::fly(const FlightState& start, const BankSchedule& schedule, double max_dt,
                               bool to_touchdown, const Visitor& visit, double t0) const {
  double total = 0.0;
  for (const auto& seg : schedule) total += seg.duration_s;
  const double law_step = std::min(max_dt, law_dt_);
  size_t seg_index = 0;
  double seg_time = 0.0;  // time flown in the current segment
  BankTermsMemo memo;     // a ramp's banks, each asked for twice
  auto segBank = [&](size_t i, double tau) {
    const BankSegment& seg = schedule[i];
    if (seg.duration_s <= 0.0) return seg.bank_end;
    return seg.bank_start + (seg.bank_end - seg.bank_start) * std::clamp(tau / seg.duration_s, 0.0, 1.0);
  };
  auto skipEmpty = [&] {
    while (seg_index < schedule.size() && seg_time >= schedule[seg_index].duration_s - 1e-12) {
      ++seg_index;
      seg_time = 0.0;
    }
  };

  FlightSample cur;
  cur.t = t0;
  cur.state = start;
  skipEmpty();
  cur.final_approach = start.h <= rules_.handover_m;
  cur.bank = cur.final_approach ? lawBank(start) : (seg_index < schedule.size() ? segBank(seg_index, 0.0) : 0.0);
  if (!visit(cur, cur)) return FlightEnd::kAborted;

  while (true) {
    if (cur.state.h <= 0.0) return FlightEnd::kTouchdown;
    FlightSample next;
    double dt;
    if (cur.state.h <= rules_.handover_m) {
      double elapsed = cur.t - t0;
      if (!to_touchdown && elapsed >= total - 1e-9) return FlightEnd::kScheduleEnd;
      dt = to_touchdown ? law_step : std::min(law_step, total - elapsed);
      auto law = [this](const FlightState& x, double) { return lawBank(x); };
      next.state = rk4Step(canopy_, wind_, cur.state, dt, law, memo);
      if (next.state.h < 0.0) {  // land exactly on the ground
        dt *= cur.state.h / (cur.state.h - next.state.h);
        next.state = rk4Step(canopy_, wind_, cur.state, dt, law, memo);
        next.state.h = 0.0;
      }
      next.final_approach = true;
      next.bank = lawBank(next.state);
    } else {
      if (seg_index >= schedule.size()) return FlightEnd::kScheduleEnd;
      const BankSegment& seg = schedule[seg_index];
      dt = std::min(max_dt, seg.duration_s - seg_time);
      const bool constant = seg.bank_start == seg.bank_end;
      if (constant) {
        double bank = seg.bank_start;
        next.state = canopy_.flyConstantBank(cur.state, bank, dt, wind_);
        if (next.state.h < rules_.handover_m) {  // stop exactly at the hand-over
          dt = (cur.state.h - rules_.handover_m) / canopy_.sinkRate(bank);
          next.state = canopy_.flyConstantBank(cur.state, bank, dt, wind_);
          next.state.h = rules_.handover_m;
        }
      } else {
        double tau0 = seg_time;
        size_t i = seg_index;
        auto ramp = [&, tau0, i](const FlightState&, double tau) { return segBank(i, tau0 + tau); };
        dt = std::min(dt, law_step);
        next.state = rk4Step(canopy_, wind_, cur.state, dt, ramp, memo);
        if (next.state.h < rules_.handover_m) {
          dt *= (cur.state.h - rules_.handover_m) / (cur.state.h - next.state.h);
          next.state = rk4Step(canopy_, wind_, cur.state, dt, ramp, memo);
          next.state.h = rules_.handover_m;
        }
      }
      seg_time += dt;
      skipEmpty();
      next.final_approach = next.state.h <= rules_.handover_m;
      if (next.final_approach)
        next.bank = lawBank(next.state);
      else
        next.bank = seg_index < schedule.size() ? segBank(seg_index, seg_time) : seg.bank_end;
    }
    next.t = cur.t + dt;
    if (!visit(cur, next)) return FlightEnd::kAborted;
    cur = next;
  }
}

std::vector<FlightSample> FlightSimulator::trajectory(const FlightState& start, const BankSchedule& schedule,
                                                      double max_dt, bool to_touchdown) const {
  std::vector<FlightSample> out;
  fly(start, schedule, max_dt, to_touchdown, [&](const FlightSample& from, const FlightSample& to) {
    if (out.empty()) out.push_back(from);
    if (&from != &to) out.push_back(to);
    return true;
  });
  return out;
}

}  // namespace dzbrief
