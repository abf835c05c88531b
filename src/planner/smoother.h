#pragma once
// Polishes a plan into a smooth one of lower cost: the pilot's bank becomes
// piecewise linear between knots a few seconds apart, and a (1+1) evolution
// strategy moves the knots to lower the integral of bank^2 while every
// candidate is flown to touchdown (in 0.5 s steps) and checked against every
// rule. The result is the cheapest safe candidate that also passes the dense
// 0.1 s verification.

#include "planner/flight_check.h"
#include "planner/gates.h"

namespace dzbrief {

struct SmoothOptions {
  double knot_spacing_s = 6.0;
  unsigned evaluations = 3000;  ///< flights to try
  double time_s = 0.0;          ///< wall-clock limit as well, when > 0
  unsigned seed = 1;
  /// Safe final-approach gates to aim the hand-over at (may be empty).
  const std::vector<Gate>* gates = nullptr;
};

struct SmoothResult {
  bool found = false;  ///< a safe schedule was found
  bool smooth = true;  ///< bank piecewise linear (false: the input's pieces, re-banked)
  BankSchedule schedule;
  double cost = 0.0;
  unsigned evaluations = 0;
};

/// Starts from `initial` (any schedule; it need not be safe once resampled)
/// and returns the cheapest safe smooth schedule met.
SmoothResult smoothSchedule(const FlightSimulator& sim, const FlightCheck& check, const FlightState& start,
                            const BankSchedule& initial, const SmoothOptions& options);

}  // namespace dzbrief
