#pragma once
// What comes out of the search (what goes in: planner/plan_request.h).

#include <string>

#include "canopy/canopy_model.h"
#include "canopy/flight.h"
#include "canopy/wind.h"
#include "planner/plan_request.h"

namespace dzbrief {

/// The raw result of a search, before verification.
struct SearchResult {
  bool found = false;  ///< an exact solution reached the goal
  BankSchedule schedule;
  double cost = 0.0;   ///< cost the search assigned to it
  unsigned iterations = 0;
  size_t tree_states = 0;
  size_t pruned_states = 0;  ///< nodes freed by pruning
  size_t witnesses = 0;      ///< SST's witness set at the end
  double planning_time_s = 0.0;
};

}  // namespace dzbrief
