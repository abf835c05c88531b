#pragma once
// Flying a bank schedule: the pilot's part above the hand-over height, then
// the proportional final-approach law into the surface wind until touchdown.

#include <functional>
#include <limits>
#include <vector>

#include "canopy/canopy_model.h"
#include "canopy/wind.h"
#include "core/units.h"

namespace dzbrief {

/// Rules that make the last part of every flight a straight final into the wind.
struct FinalApproachRules {
  double handover_m = 160.0;  ///< below this the law phi = gain * (psi_wind - psi) flies
  double final_m = 100.0;     ///< below this the flight must be settled into the wind
  double gain = 0.5;          ///< rad of bank per rad of heading error
  double heading_tolerance_rad = 0.17453292519943295;  ///< 10 deg, below final_m
  double bank_tolerance_rad = 0.08726646259971647;     ///< 5 deg, below final_m
  double goal_height_m = 5.0;  ///< the landing area is reached at or below this height
  /// Final heading when the surface wind is calm (e.g. the runway direction).
  double calm_heading_rad = 0.0;
  /// The landing directions a site allows (e.g. along its runways). Empty:
  /// always straight into the wind, as in the paper. Otherwise the final is
  /// flown on the allowed direction closest to into-wind.
  std::vector<double> landing_headings_rad;
  /// Below this height the bank may not exceed low_bank_limit_rad, so that
  /// no plan makes a steep turn near the ground (0: no such rule).
  double low_bank_height_m = 0.0;
  double low_bank_limit_rad = 0.0;
  /// At the hand-over the heading must be within this of the final heading,
  /// so that the law never needs a big turn low (pi: no such rule).
  double handover_heading_tolerance_rad = 3.141592653589793;

  /// The largest bank allowed at height h (the canopy's own limit aside).
  double bankLimitAt(double h) const {
    return low_bank_height_m > 0.0 && h < low_bank_height_m ? low_bank_limit_rad : 3.141592653589793;
  }

  /// The heading of the final approach for a surface wind, radians in (-pi, pi].
  double finalHeading(const WindVector& surface) const;
};

/// A piece of the pilot's schedule: bank changes linearly in time from
/// bank_start to bank_end (constant when they are equal).
struct BankSegment {
  double bank_start = 0.0;
  double bank_end = 0.0;
  double duration_s = 0.0;
};
using BankSchedule = std::vector<BankSegment>;

/// The bank a schedule commands t seconds into it (its last bank after its end).
double bankAt(const BankSchedule& schedule, double t);

/// A point of a flown trajectory.
struct FlightSample {
  double t = 0.0;
  FlightState state;
  double bank = 0.0;          ///< bank commanded at this instant
  bool final_approach = false;  ///< the law is flying
};

/// The bank of a flown trajectory (a pilot's, say) as a schedule: linear
/// between its samples until the final-approach law takes over, then held
/// for an hour, so that the simulator flying it repeats the flight.
BankSchedule scheduleOf(const std::vector<FlightSample>& flown);

enum class FlightEnd { kTouchdown, kScheduleEnd, kAborted };

/// The terms of the last bank asked for (CanopyModel::atBank), kept: a
/// bank ramp's RK4 stages ask for each bank twice (the middle two stages
/// share one, and a step starts on the bank the last one ended on), and
/// those terms are a sine, a cosine and a square root of the flight
/// model's inner loop. An equal bank gives the same terms (+0 and -0 a turn
/// rate of either sign of zero, which adds nothing either way).
class BankTermsMemo {
 public:
  const BankTerms& at(const CanopyModel& canopy, double bank) {
    if (!(bank == bank_)) {  // NaN at first: never equal
      bank_ = bank;
      terms_ = canopy.atBank(bank);
    }
    return terms_;
  }

 private:
  double bank_ = std::numeric_limits<double>::quiet_NaN();
  BankTerms terms_{};
};

/// One RK4 step of the canopy model from `s`, with the bank a function of
/// the state and the time into the step (e.g. a law, or a ramp):
/// `bank(const FlightState&, double tau) -> double`. `memo` may carry the
/// last bank's terms over from the step before.
template <typename Bank>
FlightState rk4Step(const CanopyModel& canopy, const WindProfile& wind, const FlightState& s, double dt,
                    const Bank& bank, BankTermsMemo& memo) {
  auto f = [&](const FlightState& x, double tau) {
    const double phi = bank(x, tau);
    return canopy.rates(x, phi, memo.at(canopy, phi), wind);
  };
  auto add = [](const FlightState& x, const FlightRates& k, double h) {
    FlightState y = x;
    y.north += h * k.north;
    y.east += h * k.east;
    y.h += h * k.h;
    y.heading += h * k.heading;
    y.cost += h * k.cost;
    return y;
  };
  const FlightRates k1 = f(s, 0.0);
  const FlightRates k2 = f(add(s, k1, dt / 2), dt / 2);
  const FlightRates k3 = f(add(s, k2, dt / 2), dt / 2);
  const FlightRates k4 = f(add(s, k3, dt), dt);
  FlightState out = s;
  out.north += dt / 6 * (k1.north + 2 * k2.north + 2 * k3.north + k4.north);
  out.east += dt / 6 * (k1.east + 2 * k2.east + 2 * k3.east + k4.east);
  out.h += dt / 6 * (k1.h + 2 * k2.h + 2 * k3.h + k4.h);
  out.heading = wrapPi(s.heading + dt / 6 * (k1.heading + 2 * k2.heading + 2 * k3.heading + k4.heading));
  out.cost += dt / 6 * (k1.cost + 2 * k2.cost + 2 * k3.cost + k4.cost);
  return out;
}

/// Integrates the canopy model over schedules. Constant-bank pieces are exact
/// (closed form); the law and bank ramps use RK4 with steps of at most law_dt.
class FlightSimulator {
 public:
  FlightSimulator(const CanopyModel& canopy, const WindProfile& wind, FinalApproachRules rules,
                  double law_dt = 0.1);

  const CanopyModel& canopy() const { return canopy_; }
  const WindProfile& wind() const { return wind_; }
  const FinalApproachRules& rules() const { return rules_; }
  /// Heading of the final approach (see FinalApproachRules::finalHeading).
  double finalHeading() const { return final_heading_; }
  /// The final-approach law's bank for a state, clamped to the canopy limit.
  double lawBank(const FlightState& s) const;

  /// Called with consecutive samples; return false to stop the flight.
  using Visitor = std::function<bool(const FlightSample& from, const FlightSample& to)>;

  /// Flies the schedule from `start` (at time t0), splitting it into chunks of
  /// at most max_dt seconds. Below the hand-over height the law replaces the
  /// schedule. With to_touchdown the law flies on to the ground however long
  /// the schedule is; otherwise the flight stops when the schedule's time is up.
  /// The first sample passed to visit is the start.
  FlightEnd fly(const FlightState& start, const BankSchedule& schedule, double max_dt,
                bool to_touchdown, const Visitor& visit, double t0 = 0.0) const;

  /// Convenience: every sample of fly().
  std::vector<FlightSample> trajectory(const FlightState& start, const BankSchedule& schedule,
                                       double max_dt, bool to_touchdown = true) const;

 private:
  const CanopyModel& canopy_;
  const WindProfile& wind_;
  FinalApproachRules rules_;
  double law_dt_;
  double final_heading_;
};

}  // namespace dzbrief
