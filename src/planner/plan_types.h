#pragma once
// What goes into a plan and what comes out of the search.

#include <string>

#include "canopy/canopy_model.h"
#include "canopy/flight.h"
#include "canopy/wind.h"
#include "site/site.h"

namespace dzbrief {

/// One planning problem: a site plus the conditions of the day. Flags on the
/// command line override the site's defaults before this is built.
struct PlanInputs {
  const Site* site = nullptr;
  CanopyParams canopy;
  WindProfile wind;
  SurfaceWindSpread surface_spread;  ///< gusts and a variable direction: checked, not flown
  FlightState start;
  PlannerSettings settings;

  /// The site's defaults: its canopy, wind, opening for that wind and planner settings.
  static PlanInputs forSite(const Site& site) {
    PlanInputs in;
    in.site = &site;
    in.canopy = site.canopy;
    in.wind = site.wind;
    in.start = site.openingState(site.wind);
    in.settings = site.planner;
    return in;
  }
};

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
