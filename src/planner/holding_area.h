#pragma once
// The holding area at the decision height: where a canopy may be at that
// height, on the plan's heading there, and still land safely by flying the
// rest of the plan from there.
//
// Wind depends on height only, so the rest of a plan flown from a point moved
// by (dn, de) is the same flight moved by (dn, de). Each cell of a grid around
// the plan's own decision point is tried by flying that remainder from the
// cell's centre through the planner's verifier (the same rules and clearance
// as the plan), outwards from the plan's own cell: the area is the connected
// region of safe cells that holds the plan's decision point. The area found is an under-estimate: a pilot who arrives
// elsewhere may still have a safe pattern, just not this one.

#include <vector>

#include "planner/landing_planner.h"

namespace dzbrief {

struct HoldingArea {
  bool found = false;   ///< the plan passes the decision height above its hand-over
  FlightSample entry;   ///< the plan's own point at the decision height
  double height_m = 0;
  double cell_m = 0;
  /// Centres (north, east) of the cells from which the remainder verifies.
  std::vector<std::pair<double, double>> cells;
  size_t tried = 0;  ///< cells flown: the area and the unsafe ring around it
  double time_s = 0;
};

/// Cells of cell_m, within a square of +-radius_m about the plan's decision
/// point, connected (side by side or corner to corner) to the plan's own cell.
/// Empty (found false) without a verified plan, or when the plan opens below
/// the decision height or reaches it below the hand-over.
HoldingArea holdingArea(const PlanRequest& in, const PlanOutcome& outcome, double cell_m = 25.0,
                        double radius_m = 500.0);

/// The part of a schedule after `t_s` seconds.
BankSchedule scheduleAfter(const BankSchedule& schedule, double t_s);

}  // namespace dzbrief
