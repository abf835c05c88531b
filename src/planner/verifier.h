#pragma once
// Independent re-check of a plan: its bank schedule is flown again from the
// start in chunks of at most 0.1 s and every chunk is checked against every
// rule. Only a plan that passes here is ever presented as safe.

#include <string>
#include <vector>

#include "planner/flight_check.h"

namespace dzbrief {

struct VerifiedPlan {
  bool verified = false;
  std::string failure;  ///< the first rule broken, when not verified
  std::vector<FlightSample> samples;
  double cost = 0.0;           ///< integral of bank^2 dt, rad^2 s
  double flight_time_s = 0.0;
  double max_bank_rad = 0.0;
  double handover_time_s = -1.0;  ///< when the final-approach law took over
  double final_leg_m = 0.0;       ///< ground distance flown below the final height
  double final_ground_speed_ms = 0.0;
  double max_chord_error_m = 0.0;  ///< bound on the arc's distance from the checked chords
};

/// Largest sample spacing the verifier accepts.
constexpr double kVerifyStep = 0.1;

VerifiedPlan verifyPlan(const FlightSimulator& sim, const FlightCheck& check, const FlightState& start,
                        const BankSchedule& schedule, double max_dt = kVerifyStep);

}  // namespace dzbrief
