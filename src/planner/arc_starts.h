#pragma once
// Arc starts: a bank held constant from the opening to the hand-over, the
// bank that turns the canopy onto a final-approach gate's heading, one for
// each way round. The smoother's structured starts (coarsePatterns) are the
// same for every site; where a site's obstacles leave finals only from far
// off the final heading (Two fields at 315 deg/10 kt: a tree line, no-fly
// below 600 ft, beside the main field), its cheap plans are a wide loop
// that none of them descends into, and the loops they give spend the
// height turning (2.5 rad^2 s against 1.2). An arc start, polished with its
// gate as the aim, is such a loop. Arc starts only seed the smoother, which
// checks every rule; the Polisher uses them only where every gate is more
// than 90 deg off the final heading.

#include <vector>

#include "canopy/flight.h"
#include "planner/gates.h"

namespace dzbrief {

struct ArcStart {
  BankSchedule schedule;  ///< one constant-bank piece to the hand-over
  Gate gate;              ///< the gate whose heading it turns to, and the polish's aim
  /// The arc's cost and the law's final from the gate, rad^2 s. For that
  /// turn, no schedule of the same length costs less than the constant
  /// bank (the mean of bank^2 is at least the square of the mean bank), so
  /// the sum is about the least a plan through that gate can cost.
  double expected_cost = 0.0;
};

/// For each of the gates' hand-over headings (its gates' most central one),
/// the arcs that turn from `start` onto it the short way and the long way
/// round, and each once more round (when the canopy can bank that much).
/// The cheapest of each way round and number of turns, cheapest first; at
/// most `max_starts`.
std::vector<ArcStart> arcStartsToGates(const FlightSimulator& sim, const FlightState& start,
                                       const std::vector<Gate>& gates, size_t max_starts);

}  // namespace dzbrief
