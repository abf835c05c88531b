#pragma once
// The sheet of a whole load: every canopy's track in its own colour on one
// map, marks every 30 s of the load's clock, each touchdown numbered in
// landing order, the closest approach of any pair and where it is, and a
// table of the jumpers. (Each jumper's own sheet is a briefing sheet with
// the others drawn faintly: SheetContext::others.)

#include <cairo.h>

#include <string>
#include <vector>

#include "canopy/flight.h"
#include "render/canvas.h"
#include "site/site.h"
#include "site/traffic.h"

namespace dzbrief {

struct LoadSheetJumper {
  std::string name;
  std::string canopy;
  double opening_h_m = 0.0;
  double opening_clock_s = 0.0;
  double touchdown_clock_s = 0.0;
  bool verified = false;
  size_t landing_order = 0;  ///< 0: no plan
  double cost = 0.0;
  std::vector<FlightSample> samples;  ///< t from its own opening
  std::string problem;  ///< without a plan: why, and what to change
};

struct LoadSheetData {
  std::string load_name;
  std::string date, version;
  std::string wind;  ///< e.g. "Wind from 270° at 10 kt (5.1 m/s)"
  SeparationRule rule;
  bool verified = false;  ///< every jumper verified and every pair separated
  bool separated = true;  ///< every pair of the plans there are kept apart
  std::string verdict;    ///< "15 of 15 verified, separated" or what failed
  /// The closest approach: words, and where (site metres); has_closest false for a load of one.
  bool has_closest = false;
  std::string closest;
  double closest_north = 0.0, closest_east = 0.0;
  std::vector<LoadSheetJumper> jumpers;  ///< in exit order
};

/// The colour of the i-th jumper's track (exit order), on the load sheet and in its legend.
Rgb loadTrackColour(size_t i);

/// "3:05": seconds on the load's clock as minutes and seconds.
std::string loadClockText(double t_s);

/// Draws the load sheet in kSheetWidth x kSheetHeight pixel space.
void drawLoadSheet(cairo_t* cr, const Site& site, const LoadSheetData& data);

}  // namespace dzbrief
